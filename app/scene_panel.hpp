#pragma once
// The app's scene panel: every field of the scene a person edits live. It edits a Scene it is
// given and says what changed: `changed(true)` when the mesh must be rebuilt (shading or
// normals), `changed(false)` when only the scene's values or structure did. Its "orient faces"
// box is not part of the scene: it says `orient_toggled`, and the window reads the mesh again.
//
// The mouse wheel over the panel scrolls it: a spin box, slider or list takes the wheel only
// while it has the keyboard focus (click it, or Tab to it), so scrolling past a control never
// changes a light.

#include <functional>

#include <QWidget>

#include "lighting/scene.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTabWidget;

namespace meshlit {

class ScenePanel : public QWidget {
  Q_OBJECT

 public:
  explicit ScenePanel(QWidget* parent = nullptr);
  void set_scene(Scene* scene);  // the panel edits *scene from now on and shows its values
  void refresh();                // show the scene's values again (after an outside change)

  QComboBox* shading() const { return shading_; }
  QComboBox* light_choice() const { return light_choice_; }
  QDoubleSpinBox* light_position(int axis) const { return position_[axis]; }
  QPushButton* add_light_button() const { return add_light_; }
  QSlider* shininess() const { return shininess_; }
  QCheckBox* orient_box() const { return orient_; }
  QPushButton* background_button() const { return background_; }

 signals:
  void changed(bool mesh_settings);
  void orient_toggled(bool on);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void edit(bool mesh_settings, const std::function<void()>& change);
  Light* current_light();
  void show_light();
  void show_material();

  Scene* scene_ = nullptr;
  bool syncing_ = false;
  QComboBox *shading_, *highlight_, *face_, *vertex_;
  QDoubleSpinBox* crease_;
  QCheckBox *two_sided_, *orient_;
  QPushButton *global_ambient_, *background_;
  QComboBox *light_choice_, *light_type_, *light_frame_;
  QPushButton *add_light_, *remove_light_;
  QPushButton *light_ambient_, *light_diffuse_, *light_specular_;
  QDoubleSpinBox *position_[3], *attenuation_[3], *spot_dir_[3], *cutoff_, *exponent_;
  QComboBox* side_;  // front or back material
  QPushButton *mat_ambient_, *mat_diffuse_, *mat_specular_, *mat_emissive_;
  QSlider* shininess_;
  QLabel* shininess_value_;
};

}  // namespace meshlit
