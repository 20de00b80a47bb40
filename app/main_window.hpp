#pragma once
// The desktop app's window: the 3D view (QVTKOpenGLNativeWidget, X11 OpenGL) on the same
// renderer as meshlit-shot (lighting/vtk_scene.hpp), and a panel that edits the scene live.
// Edits that change only values re-render at once; a structural one rebuilds the shader once.

#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QKeySequence>
#include <QMainWindow>

#include "lighting/overlays.hpp"
#include "lighting/camera.hpp"
#include "lighting/scene.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/mesh.hpp"

class QMenu;
class QVTKOpenGLNativeWidget;
class QAction;
class QLabel;

namespace meshlit {

class SceneView;
class ScenePanel;
class DiagnosticsPanel;
struct FaultInstance;

// A key of the app, as Help > Keys lists it and as its action is bound: the one table both
// come from (MainWindow::keys), so they cannot drift apart.
struct KeyBinding {
  QString menu;  // "File", "View", "Inspect", "Camera", "Shading"
  QString text;  // what it does, in the menu's words
  QKeySequence key;
  QAction* action = nullptr;
};

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a mesh (any mesh format) or a scene (.json). On a bad file, shows the one-line
  // error in a message box (unless `quiet`) and keeps what it had; returns the error, or "".
  std::string open_path(const std::string& path, bool quiet = false);
  bool save_scene(const std::string& path, std::string* error = nullptr);
  // The view's last frame as a PNG (the window's size, or size x size if given, re-rendered).
  // On failure the one-line error goes to `error` if given, else to a message box.
  bool save_screenshot(const std::string& path, int width = 0, int height = 0,
                       std::string* error = nullptr);
  // The whole window, panels and all, as a PNG (written whole or not at all).
  bool save_window_image(const std::string& path, std::string* error);
  // Selects the first instance of the Diagnostics row `kind` ("boundary loops"); false when
  // there is no such kind.
  bool select_diagnostic(const std::string& kind);
  void render();

  const Scene& scene() const { return scene_; }
  Scene& edit_scene() { return scene_; }
  void apply();  // pushes the scene to the view and renders
  QVTKOpenGLNativeWidget* view_widget() const { return widget_; }
  // The panels, for tests that drive the window as a person would.
  ScenePanel* panel() const { return panel_; }
  DiagnosticsPanel* diagnostics() const { return diagnostics_; }
  // The panel's rows are found on a thread of their own (2.5 s for 1.3M faces): the window
  // opens a mesh without waiting for them. This waits, and fills the panel.
  void wait_for_diagnostics();
  // Every key and what it does (the menus' shortcuts), and Help > Keys' text made from them
  // and from the mouse's bindings.
  const std::vector<KeyBinding>& keys() const { return keys_; }
  QString keys_help() const;
  // --orient in the app (the Scene panel's "orient faces"): the mesh is read again and, when
  // on, each component's winding made coherent (meshio/orient.hpp). Returns the error, or "".
  std::string set_orient(bool on);
  bool orient() const { return orient_; }
  // --mtl: an OBJ's material library fills the material of meshes opened after this.
  void set_use_mtl(bool on) { use_mtl_ = on; }
  // Anti-aliasing: 0 (off) or 4 samples.
  void set_multisamples(int samples);
  int multisamples() const;
  // The text shown over an empty view.
  QLabel* empty_text() const { return empty_text_; }
  // Frames a Diagnostics instance (lighting/camera.hpp close_up) and highlights it; nullptr
  // removes the highlight and keeps the camera.
  void show_instance(const FaultInstance* instance);
  const LoadedMesh* mesh() const { return mesh_.get(); }

  // The pixel probe at view pixel (x, y), origin bottom left: shows the reference's terms there
  // beside the colour on screen, and returns them (nullopt off the surface). Ctrl+click does it.
  std::optional<Probe> probe_at(int x, int y);
  OverlayFlags& overlay_flags() { return flags_; }
  // Flips the shading between the current mode and the last other one (key M), same camera.
  void flip_shading();
  int program_builds() const;
  // Camera flags from the command line, applied over every scene opened after this.
  void set_camera_flags(const CameraFlags& flags) { camera_flags_ = flags; }
  // --background, over every scene opened after this.
  void set_background(const std::optional<Rgb>& background) { background_ = background; }
  // A standard view of the framing camera (View menu): the scene's explicit position and focal
  // point, azimuth, elevation and zoom are cleared so that the view is what is seen.
  void set_view(Camera::View view);
  void set_up_axis(const glm::dvec3& up);

 protected:
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;

 private:
  void update_status();
  // The menus and the key table (keys_) they are built from (main_window_keys.cpp).
  void build_menus();
  void add_key(QMenu* menu, const QString& menu_name, const QString& text, const QKeySequence& key,
               const std::function<void()>& run, bool checkable = false);
  void mesh_changed();  // the overlays, diagnostics and empty text follow a new mesh

  QVTKOpenGLNativeWidget* widget_ = nullptr;
  std::unique_ptr<SceneView> view_;
  // Shared with the thread that looks for the Diagnostics panel's faults.
  std::shared_ptr<const LoadedMesh> mesh_;
  std::vector<std::future<void>> diagnosing_;  // the newest last
  long diagnostics_generation_ = 0;
  Scene scene_;
  std::string scene_dir_ = ".";
  ScenePanel* panel_ = nullptr;
  DiagnosticsPanel* diagnostics_ = nullptr;
  std::vector<KeyBinding> keys_;
  QLabel* empty_text_ = nullptr;
  std::string mesh_path_;
  bool orient_ = false;
  bool use_mtl_ = false;
  std::unique_ptr<Overlays> overlays_;
  OverlayFlags flags_;
  QLabel* probe_text_ = nullptr;
  Shading other_shading_ = Shading::flat;
  QLabel* status_ = nullptr;
  double frame_ms_ = 0, build_ms_ = 0;
  CameraFlags camera_flags_;
  std::optional<Rgb> background_;
};

}  // namespace meshlit
