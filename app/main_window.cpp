#include "app/main_window.hpp"

#include "app/diagnostics_panel.hpp"
#include "app/scene_panel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <QAction>
#include <QApplication>
#include <QBuffer>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QFontDatabase>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QMimeData>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QVBoxLayout>

#include "lighting/mtl.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/atomic_file.hpp"
#include "meshio/diagnostics.hpp"
#include "meshio/errors.hpp"
#include "meshio/orient.hpp"
#include "meshio/read.hpp"

namespace meshlit {
namespace fs = std::filesystem;

namespace {
// Ctrl+left click probes; the command then aborts the event, so VTK's camera style does not
// also start turning the view.
class ProbeClick : public vtkCommand {
 public:
  static ProbeClick* New() { return new ProbeClick; }
  MainWindow* window = nullptr;
  void Execute(vtkObject* caller, unsigned long, void*) override {
    auto* interactor = static_cast<vtkRenderWindowInteractor*>(caller);
    if (!interactor->GetControlKey()) return;
    const int* xy = interactor->GetEventPosition();
    window->probe_at(xy[0], xy[1]);
    AbortFlagOn();
  }
};

// Swallows the key events VTK's interactor style would act on.
class BlockVtkKeys : public vtkCommand {
 public:
  static BlockVtkKeys* New() { return new BlockVtkKeys; }
  void Execute(vtkObject*, unsigned long, void*) override { AbortFlagOn(); }
};
}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), view_(std::make_unique<SceneView>()) {
  setWindowTitle("meshlit");
  setAcceptDrops(true);
  widget_ = new QVTKOpenGLNativeWidget(this);
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  window->SetMultiSamples(0);  // the CLI's default too (docs/rendering.md)
  widget_->setRenderWindow(window);
  window->AddRenderer(view_->renderer());
  setCentralWidget(widget_);
  {
    // Over the empty view; transparent to the mouse, so a drop still reaches the window.
    auto* layout = new QVBoxLayout(widget_);
    empty_text_ = new QLabel("Open a mesh (Ctrl+O) or drop one here", widget_);
    empty_text_->setAlignment(Qt::AlignCenter);
    empty_text_->setAttribute(Qt::WA_TransparentForMouseEvents);
    empty_text_->setStyleSheet("color: #c8c8c8; font-size: 16pt; background: transparent");
    layout->addWidget(empty_text_);
  }
  panel_ = new ScenePanel;
  auto* dock = new QDockWidget("Scene", this);
  dock->setObjectName("scene");
  auto* scroll = new QScrollArea(dock);
  scroll->setWidget(panel_);
  scroll->setWidgetResizable(true);
  dock->setWidget(scroll);
  addDockWidget(Qt::RightDockWidgetArea, dock);
  panel_->set_scene(&scene_);
  connect(panel_, &ScenePanel::changed, this, [this](bool mesh_settings) {
    if (!mesh_) return;
    if (mesh_settings) {
      try {
        view_->set_mesh(*mesh_, scene_);
      } catch (const InputError& e) {
        QMessageBox::warning(this, "meshlit", QString::fromStdString(e.what()));
        return;
      }
    }
    apply();
  });
  connect(panel_, &ScenePanel::orient_toggled, this, [this](bool on) {
    const std::string error = set_orient(on);
    if (!error.empty()) QMessageBox::warning(this, "meshlit", QString::fromStdString(error));
  });
  diagnostics_ = new DiagnosticsPanel;
  auto* diagnostics_dock = new QDockWidget("Diagnostics", this);
  diagnostics_dock->setObjectName("diagnostics");
  diagnostics_dock->setWidget(diagnostics_);
  addDockWidget(Qt::RightDockWidgetArea, diagnostics_dock);
  connect(diagnostics_, &DiagnosticsPanel::selected, this,
          [this](const FaultInstance* i) { show_instance(i); });
  status_ = new QLabel(this);
  statusBar()->addWidget(status_);
  overlays_ = std::make_unique<Overlays>(view_->renderer());
  auto* probe_dock = new QDockWidget("Probe (Ctrl+click the surface)", this);
  probe_dock->setObjectName("probe");
  probe_text_ = new QLabel(probe_dock);
  probe_text_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  probe_text_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  probe_text_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  probe_dock->setWidget(probe_text_);
  addDockWidget(Qt::BottomDockWidgetArea, probe_dock);
  // Ctrl+left click probes instead of turning the camera.
  vtkNew<ProbeClick> click;
  click->window = this;
  widget_->interactor()->AddObserver(vtkCommand::LeftButtonPressEvent, click, 1.0);
  // VTK's own keys (3: red/blue stereo, w/s: its wireframe, e/q: quit, j/t, f, p, u, r...)
  // are not meshlit's: every key the view gets goes through the table below instead.
  vtkNew<BlockVtkKeys> block;
  widget_->interactor()->AddObserver(vtkCommand::CharEvent, block, 1.0);
  widget_->interactor()->AddObserver(vtkCommand::KeyPressEvent, block, 1.0);

  build_menus();
}

MainWindow::~MainWindow() {
  for (std::future<void>& f : diagnosing_) f.wait();
}

std::string MainWindow::open_path(const std::string& path, bool quiet) {
  try {
    Scene scene = scene_;
    std::string dir = scene_dir_;
    std::string mesh_path = path;
    if (lowercase_extension(path) == "json") {
      scene = read_scene_file(path);
      dir = fs::path(path).parent_path().string();
      if (dir.empty()) dir = ".";
      if (scene.mesh.empty()) throw InputError(path, "mesh", "the scene names no mesh to open");
      mesh_path = (fs::path(dir) / scene.mesh).string();
    }
    // In place, not through make_shared: a LoadedMesh does not move, it copies (shot_item.cpp).
    std::shared_ptr<LoadedMesh> mesh(new LoadedMesh(read_mesh_file(mesh_path)));
    if (orient_) orient_mesh(*mesh);
    // --mtl only: the scene format's material defaults are OpenGL's, not the mesh file's.
    MaterialOverrides from_file;
    if (use_mtl_ && !mesh->material_library.empty()) {
      const std::string mtl = material_library_path(mesh_path, mesh->material_library);
      if (!mtl.empty()) from_file = read_mtl_for(mesh_path, mtl);
    }
    scene.material = layered(from_file, scene.material);
    apply_camera_flags(camera_flags_, scene.camera);  // checked in main
    if (background_) scene.background = *background_;
    view_->set_mesh(*mesh, scene);  // these throw before anything is replaced
    {
      const Material front = resolve(Material{}, scene.material),
                     back = resolve(front, scene.back_material);
      view_->set_scene(scene, front, back, true);
    }
    mesh_ = std::move(mesh);
    mesh_path_ = mesh_path;
    scene_ = scene;
    scene_dir_ = dir;
    mesh_changed();
    panel_->refresh();
    apply();
    setWindowTitle(QString::fromStdString("meshlit - " + path));
    return {};
  } catch (const InputError& e) {
    if (mesh_) {  // keep the mesh and scene it had
      view_->set_mesh(*mesh_, scene_);
      apply();
    }
    if (!quiet) QMessageBox::warning(this, "meshlit", QString::fromStdString(e.what()));
    return e.what();
  }
}

void MainWindow::mesh_changed() {
  overlays_->set_mesh(*mesh_);
  empty_text_->hide();
  diagnostics_->clear();
  diagnostics_->set_status("Looking for faults...");
  // Never waited for here: a thread still looking at an older mesh finishes on its own and
  // its rows are dropped (the generation), so opening mesh after mesh never blocks.
  diagnosing_.erase(std::remove_if(diagnosing_.begin(), diagnosing_.end(),
                                   [](const std::future<void>& f) {
                                     return f.wait_for(std::chrono::seconds(0)) ==
                                            std::future_status::ready;
                                   }),
                    diagnosing_.end());
  const long generation = ++diagnostics_generation_;
  diagnosing_.push_back(std::async(std::launch::async, [this, mesh = mesh_, generation] {
    const auto t0 = std::chrono::steady_clock::now();
    auto rows = std::make_shared<std::vector<Diagnostic>>();
    QString failed;
    try {
      *rows = diagnose(*mesh);
    } catch (const std::exception& e) {  // memory, most likely: say so rather than wait forever
      failed = QString("Could not look for faults: %1").arg(e.what());
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // Back on the window's thread; the destructor waits for these threads, so `this` lives.
    QMetaObject::invokeMethod(
        this,
        [this, rows, generation, ms, failed] {
          if (generation != diagnostics_generation_) return;  // a newer mesh is looked at
          if (!failed.isEmpty()) {
            diagnostics_->set_status(failed);
            return;
          }
          diagnostics_->set_diagnostics(std::move(*rows));
          diagnostics_->set_status(QString("found in %1 ms").arg(ms, 0, 'f', 0));
        },
        Qt::QueuedConnection);
  }));
}

void MainWindow::wait_for_diagnostics() {
  if (diagnosing_.empty()) return;
  diagnosing_.back().wait();
  QCoreApplication::processEvents();  // delivers the rows
}

std::string MainWindow::set_orient(bool on) {
  orient_ = on;
  if (panel_->orient_box()->isChecked() != on) {
    const QSignalBlocker quiet(panel_->orient_box());
    panel_->orient_box()->setChecked(on);
  }
  if (!mesh_) return {};
  // Read again rather than kept twice: unticking gives back the file's own winding.
  try {
    std::shared_ptr<LoadedMesh> mesh(new LoadedMesh(read_mesh_file(mesh_path_)));
    if (on) orient_mesh(*mesh);
    view_->set_mesh(*mesh, scene_);
    mesh_ = std::move(mesh);
  } catch (const InputError& e) {
    return e.what();
  }
  mesh_changed();
  apply();
  return {};
}

void MainWindow::set_multisamples(int samples) {
  widget_->renderWindow()->SetMultiSamples(samples);
  for (KeyBinding& k : keys_)  // --samples 4 ticks View > Anti-aliasing too
    if (k.text.startsWith("Anti-aliasing")) {
      const QSignalBlocker quiet(k.action);
      k.action->setChecked(samples > 0);
    }
  // The plan depends on it (Phong's fold test stays under multisampling): set the scene again.
  if (mesh_)
    apply();
  else
    render();
}

int MainWindow::multisamples() const {
  return widget_->renderWindow()->GetMultiSamples();
}

void MainWindow::show_instance(const FaultInstance* instance) {
  overlays_->set_highlight(instance);
  if (instance && mesh_) {
    vtkCamera* c = view_->renderer()->GetActiveCamera();
    CameraPose now;
    c->GetPosition(&now.position.x);
    c->GetFocalPoint(&now.focal_point.x);
    c->GetViewUp(&now.view_up.x);
    now.view_angle_degrees = c->GetViewAngle();
    const glm::dmat4 m = view_->model();
    const Bounds box = transformed_bounds(
        {glm::dvec3(instance->lo[0], instance->lo[1], instance->lo[2]),
         glm::dvec3(instance->hi[0], instance->hi[1], instance->hi[2])},
        m);
    const Vec3d lo = mesh_->mesh.n_vertices() ? mesh_->mesh.point(Mesh::VertexHandle(0)) : Vec3d(0);
    Bounds all{glm::dvec3(lo[0], lo[1], lo[2]), glm::dvec3(lo[0], lo[1], lo[2])};
    for (const auto v : mesh_->mesh.vertices()) {
      const Vec3d& p = mesh_->mesh.point(v);
      all.lo = glm::min(all.lo, glm::dvec3(p[0], p[1], p[2]));
      all.hi = glm::max(all.hi, glm::dvec3(p[0], p[1], p[2]));
    }
    all = transformed_bounds(all, m);
    // A vertex or a tiny edge is seen from a tenth of the mesh's size, with what is around it.
    const double min_radius = 0.1 * glm::length(all.hi - all.lo);
    const int* size = widget_->renderWindow()->GetSize();
    const CameraPose pose = close_up(now, box, min_radius, size[0], size[1]);
    // VTK's camera only: the scene's camera stays what the person set (a saved scene keeps
    // it), and an edit that does not touch the camera keeps this view.
    c->SetPosition(&pose.position.x);
    c->SetFocalPoint(&pose.focal_point.x);
    c->SetViewUp(&pose.view_up.x);
    view_->renderer()->ResetCameraClippingRange();
  }
  render();
}

void MainWindow::apply() {
  if (!mesh_) return;
  const Material front = resolve(Material{}, scene_.material),
                 back = resolve(front, scene_.back_material);
  try {
    view_->set_scene(scene_, front, back, true);
  } catch (const InputError& e) {  // a camera the edit made impossible: say so, draw on
    status_->setText(QString::fromStdString(e.what()));
    return;
  }
  render();
}

void MainWindow::set_view(Camera::View view) {
  Camera& c = scene_.camera;
  c.view = view;
  c.position.reset();
  c.focal_point.reset();
  c.clipping_range.reset();
  c.azimuth_degrees = c.elevation_degrees = 0;
  c.zoom = 1;
  apply();
}

void MainWindow::set_up_axis(const glm::dvec3& up) {
  scene_.camera.view_up = up;
  set_view(scene_.camera.view);
}

void MainWindow::flip_shading() {
  const Shading now = scene_.shading;
  panel_->shading()->setCurrentIndex(
      int(other_shading_ == now ? (now == Shading::flat ? Shading::phong : Shading::flat)
                                : other_shading_));
  other_shading_ = now;
}

std::optional<Probe> MainWindow::probe_at(int x, int y) {
  if (!mesh_) return std::nullopt;
  if (overlays_->marker()) {  // the pixel as the surface shows it, not the last marker over it
    overlays_->set_marker(std::nullopt);
    render();
  }
  std::optional<Probe> p = probe(*view_, *mesh_, widget_->renderWindow(), x, y);
  if (!p) {
    probe_text_->setText("off the surface");
    return p;
  }
  // Indices as the file counts them from 0; OBJ's own vertex numbers count from 1.
  const std::string no_lines = why_no_lines(*mesh_);
  QString t = QString("face %1%2   nearest vertex %3%4%5%6\n")
                  .arg(p->file.face)
                  .arg(no_lines.empty() ? QString(", line %1").arg(p->file.face_line) : "")
                  .arg(p->file.vertex)
                  .arg(mesh_->format == "obj" ? QString(" (OBJ's %1)").arg(p->file.vertex + 1) : "")
                  .arg(no_lines.empty() ? QString(", line %1").arg(p->file.vertex_line) : "")
                  .arg(no_lines.empty() ? "" : QString("   line: none (%1)")
                                                   .arg(QString::fromStdString(no_lines)));
  t += QString("world (%1, %2, %3)   eye (%4, %5, %6)   normal (%7, %8, %9)%10\n")
           .arg(p->world.x, 0, 'g', 5)
           .arg(p->world.y, 0, 'g', 5)
           .arg(p->world.z, 0, 'g', 5)
           .arg(p->eye.x, 0, 'g', 5)
           .arg(p->eye.y, 0, 'g', 5)
           .arg(p->eye.z, 0, 'g', 5)
           .arg(p->normal_eye.x, 0, 'f', 4)
           .arg(p->normal_eye.y, 0, 'f', 4)
           .arg(p->normal_eye.z, 0, 'f', 4)
           .arg(p->back ? "   (back face: back material)" : "");
  for (std::size_t i = 0; i < p->shade.lights.size(); ++i) {
    const LightTerms& l = p->shade.lights[i];
    t += QString(
             "light %1: att %2  spot %3  n.l %4  spec %5   ambient (%6 %7 %8) diffuse (%9 %10 %11) "
             "specular (%12 %13 %14)\n")
             .arg(i + 1)
             .arg(l.attenuation, 0, 'g', 4)
             .arg(l.spot, 0, 'g', 4)
             .arg(l.diffuse, 0, 'f', 4)
             .arg(l.specular, 0, 'g', 4)
             .arg(l.ambient_rgb.r, 0, 'f', 3)
             .arg(l.ambient_rgb.g, 0, 'f', 3)
             .arg(l.ambient_rgb.b, 0, 'f', 3)
             .arg(l.diffuse_rgb.r, 0, 'f', 3)
             .arg(l.diffuse_rgb.g, 0, 'f', 3)
             .arg(l.diffuse_rgb.b, 0, 'f', 3)
             .arg(l.specular_rgb.r, 0, 'f', 3)
             .arg(l.specular_rgb.g, 0, 'f', 3)
             .arg(l.specular_rgb.b, 0, 'f', 3);
  }
  const Rgba c = p->shade.colour;
  t += QString("reference %1 %2 %3   on screen %4 %5 %6 (0..255)")
           .arg(std::lround(c.r * 255))
           .arg(std::lround(c.g * 255))
           .arg(std::lround(c.b * 255))
           .arg(p->screen.r)
           .arg(p->screen.g)
           .arg(p->screen.b);
  probe_text_->setText(t);
  overlays_->set_marker(p->model);
  render();
  return p;
}

void MainWindow::render() {
  overlays_->update(*view_, flags_);
  const auto t0 = std::chrono::steady_clock::now();
  widget_->renderWindow()->Render();
  frame_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  update_status();
}

int MainWindow::program_builds() const {
  return view_->stats().program_builds;
}

void MainWindow::update_status() {
  if (!mesh_) return;
  status_->setText(QString("%1 vertices, %2 faces   frame %3 ms   shader build %4 ms (%5 programs)")
                       .arg(mesh_->file_vertex_count)
                       .arg(mesh_->mesh.n_faces())
                       .arg(frame_ms_, 0, 'f', 1)
                       .arg(build_ms_, 0, 'f', 1)
                       .arg(view_->stats().program_builds));
}

bool MainWindow::save_scene(const std::string& path, std::string* error) {
  // Whole or not at all (meshio/atomic_file.hpp): a failure keeps the previous file.
  try {
    write_file_atomically(path, scene_to_json(scene_));
  } catch (const OutputError& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool MainWindow::save_screenshot(const std::string& path, int width, int height,
                                 std::string* error) {
  vtkRenderWindow* w = widget_->renderWindow();
  // At another size: the view is resized for the shot, then given back its own.
  const QSize before = widget_->size();
  const bool resized = width > 0 && height > 0 && QSize(width, height) != before;
  if (resized) {
    widget_->setFixedSize(width, height);
    QApplication::processEvents();
  }
  render();
  bool ok = true;
  try {
    write_image(w, path);
  } catch (const std::exception& e) {  // OutputError, or InputError for another extension
    if (error)
      *error = e.what();
    else
      QMessageBox::warning(this, "meshlit", QString::fromStdString(e.what()));
    ok = false;
  }
  if (resized) {
    widget_->setMinimumSize(0, 0);
    widget_->setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX);
    widget_->resize(before);
  }
  return ok;
}

bool MainWindow::save_window_image(const std::string& path, std::string* error) {
  render();
  QByteArray png;
  QBuffer buffer(&png);
  buffer.open(QIODevice::WriteOnly);
  try {
    if (!grab().save(&buffer, "PNG")) throw OutputError(path, "cannot encode the window as PNG");
    write_file_atomically(path, png.constData(), std::size_t(png.size()));
  } catch (const OutputError& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool MainWindow::select_diagnostic(const std::string& kind) {
  const auto& rows = diagnostics_->diagnostics();
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r].kind == kind) {
      diagnostics_->select(int(r));
      return true;
    }
  return false;
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (e->mimeData()->hasUrls()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  const QList<QUrl> urls = e->mimeData()->urls();
  if (!urls.isEmpty()) open_path(urls.first().toLocalFile().toStdString());
}

}  // namespace meshlit
