#include "app/scene_panel.hpp"

#include <cmath>

#include <QAbstractScrollArea>
#include <QCheckBox>
#include <QCoreApplication>
#include <QEvent>
#include <QScrollBar>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

namespace meshlit {
namespace {

QColor to_qcolor(const Rgba& c) {
  auto u = [](double x) { return int(std::lround(std::clamp(x, 0.0, 1.0) * 255)); };
  return QColor(u(c.r), u(c.g), u(c.b), u(c.a));
}
Rgba from_qcolor(const QColor& q) {
  return Rgba(q.redF(), q.greenF(), q.blueF(), q.alphaF());
}

// The button shows the colour and its numbers: RGBA, or RGB where the field has no alpha.
void paint(QPushButton* b, const Rgba& c, bool alpha = true) {
  const QColor q = to_qcolor(c);
  QString text =
      QString("%1 %2 %3").arg(c.r, 0, 'g', 3).arg(c.g, 0, 'g', 3).arg(c.b, 0, 'g', 3);
  if (alpha) text += QString(" %1").arg(c.a, 0, 'g', 3);
  b->setText(text);
  b->setStyleSheet(QString("background-color: %1; color: %2")
                       .arg(q.name())
                       .arg(q.lightness() > 128 ? "black" : "white"));
}

QDoubleSpinBox* spin(QWidget* parent, double lo, double hi, double step, int decimals = 3) {
  auto* s = new QDoubleSpinBox(parent);
  s->setRange(lo, hi);
  s->setSingleStep(step);
  s->setDecimals(decimals);
  return s;
}

QWidget* row(QWidget* parent, std::initializer_list<QWidget*> widgets) {
  auto* w = new QWidget(parent);
  auto* l = new QHBoxLayout(w);
  l->setContentsMargins(0, 0, 0, 0);
  for (QWidget* x : widgets) l->addWidget(x);
  return w;
}

// Shininess on a log slider: 0..400 maps to 10^(v/100) - 1, so 0 .. 9999.
double shininess_of(int v) {
  return std::pow(10.0, v / 100.0) - 1;
}
int slider_of(double s) {
  return int(std::lround(100 * std::log10(s + 1)));
}

}  // namespace

ScenePanel::ScenePanel(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  // -- the whole scene
  auto* g = new QGroupBox("Scene", this);
  auto* f = new QFormLayout(g);
  shading_ = new QComboBox(g);
  shading_->addItems({"flat", "gouraud", "phong"});
  highlight_ = new QComboBox(g);
  highlight_->addItems({"blinn", "phong"});
  face_ = new QComboBox(g);
  face_->addItems({"newell", "cross"});
  vertex_ = new QComboBox(g);
  vertex_->addItems({"uniform", "area", "angle", "max", "file"});
  crease_ = spin(g, 0, 180, 5, 1);
  two_sided_ = new QCheckBox(g);
  orient_ = new QCheckBox(g);
  orient_->setToolTip(
      "--orient: make each component's winding coherent (closed ones outward); the mesh is "
      "read again");
  global_ambient_ = new QPushButton(g);
  background_ = new QPushButton(g);
  f->addRow("shading", shading_);
  f->addRow("highlight", highlight_);
  f->addRow("face normals", face_);
  f->addRow("vertex normals", vertex_);
  f->addRow("crease angle", crease_);
  f->addRow("two-sided", two_sided_);
  f->addRow("orient faces", orient_);
  f->addRow("global ambient", global_ambient_);
  f->addRow("background (RGB)", background_);
  top->addWidget(g);
  // -- lights
  auto* lg = new QGroupBox("Lights", this);
  auto* lf = new QFormLayout(lg);
  light_choice_ = new QComboBox(lg);
  add_light_ = new QPushButton("add", lg);
  remove_light_ = new QPushButton("remove", lg);
  light_type_ = new QComboBox(lg);
  light_type_->addItems({"point", "directional", "spot"});
  light_frame_ = new QComboBox(lg);
  light_frame_->addItems({"camera", "world", "object"});
  light_ambient_ = new QPushButton(lg);
  light_diffuse_ = new QPushButton(lg);
  light_specular_ = new QPushButton(lg);
  for (int i = 0; i < 3; ++i) {
    position_[i] = spin(lg, -1e6, 1e6, 0.1);
    attenuation_[i] = spin(lg, 0, 1e6, 0.05);
    spot_dir_[i] = spin(lg, -1e3, 1e3, 0.1);
  }
  cutoff_ = spin(lg, 0, 90, 1, 2);
  exponent_ = spin(lg, 0, 1e4, 1, 2);
  lf->addRow("light", row(lg, {light_choice_, add_light_, remove_light_}));
  lf->addRow("type", light_type_);
  lf->addRow("frame", light_frame_);
  lf->addRow("ambient", light_ambient_);
  lf->addRow("diffuse", light_diffuse_);
  lf->addRow("specular", light_specular_);
  lf->addRow("position", row(lg, {position_[0], position_[1], position_[2]}));
  lf->addRow("attenuation", row(lg, {attenuation_[0], attenuation_[1], attenuation_[2]}));
  lf->addRow("spot direction", row(lg, {spot_dir_[0], spot_dir_[1], spot_dir_[2]}));
  lf->addRow("spot cutoff", cutoff_);
  lf->addRow("spot exponent", exponent_);
  top->addWidget(lg);
  // -- materials
  auto* mg = new QGroupBox("Material", this);
  auto* mf = new QFormLayout(mg);
  side_ = new QComboBox(mg);
  side_->addItems({"front", "back"});
  mat_ambient_ = new QPushButton(mg);
  mat_diffuse_ = new QPushButton(mg);
  mat_specular_ = new QPushButton(mg);
  mat_emissive_ = new QPushButton(mg);
  shininess_ = new QSlider(Qt::Horizontal, mg);
  shininess_->setRange(0, 400);
  shininess_value_ = new QLabel(mg);
  mf->addRow("side", side_);
  mf->addRow("ambient", mat_ambient_);
  mf->addRow("diffuse (alpha)", mat_diffuse_);
  mf->addRow("specular", mat_specular_);
  mf->addRow("emissive", mat_emissive_);
  mf->addRow("shininess", row(mg, {shininess_, shininess_value_}));
  top->addWidget(mg);
  top->addStretch();
  for (QWidget* w : findChildren<QWidget*>())
    if (qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QAbstractSlider*>(w) ||
        qobject_cast<QComboBox*>(w)) {
      w->setFocusPolicy(Qt::StrongFocus);  // not on the wheel alone
      w->installEventFilter(this);
    }

  // -- edits
  connect(shading_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { edit(true, [&] { scene_->shading = Shading(i); }); });
  connect(highlight_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { edit(false, [&] { scene_->specular = Highlight(i); }); });
  connect(face_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { edit(true, [&] { scene_->normals.face = FaceNormalSource(i); }); });
  connect(vertex_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { edit(true, [&] { scene_->normals.vertex = VertexNormalSource(i); }); });
  connect(crease_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { edit(true, [&] { scene_->normals.crease_angle_degrees = v; }); });
  connect(orient_, &QCheckBox::toggled, this, [this](bool on) { emit orient_toggled(on); });
  connect(two_sided_, &QCheckBox::toggled, this,
          [this](bool on) { edit(false, [&] { scene_->two_sided = on; }); });
  auto colour = [this](QPushButton* b, const std::function<Rgba&()>& field, bool mesh = false) {
    connect(b, &QPushButton::clicked, this, [this, b, field, mesh] {
      if (!scene_) return;
      const QColor q = QColorDialog::getColor(to_qcolor(field()), this, "colour",
                                              QColorDialog::ShowAlphaChannel);
      if (q.isValid()) edit(mesh, [&] { field() = from_qcolor(q); });
      paint(b, field());
    });
  };
  colour(global_ambient_, [this]() -> Rgba& { return scene_->global_ambient; });
  connect(background_, &QPushButton::clicked, this, [this] {
    const QColor q =
        QColorDialog::getColor(to_qcolor(Rgba(scene_->background, 1)), this, "background");
    if (q.isValid())
      edit(false, [&] { scene_->background = Rgb(q.redF(), q.greenF(), q.blueF()); });
  });
  colour(light_ambient_, [this]() -> Rgba& { return current_light()->ambient; });
  colour(light_diffuse_, [this]() -> Rgba& { return current_light()->diffuse; });
  colour(light_specular_, [this]() -> Rgba& { return current_light()->specular; });
  connect(light_choice_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { show_light(); });
  connect(add_light_, &QPushButton::clicked, this, [this] {
    if (!scene_ || scene_->lights.size() >= Scene::kMaxLights) return;
    edit(false, [&] {
      Light l;
      l.position = {0, 1, 2, 1};
      scene_->lights.push_back(l);
    });
    refresh();
    light_choice_->setCurrentIndex(int(scene_->lights.size()) - 1);
  });
  connect(remove_light_, &QPushButton::clicked, this, [this] {
    const int i = light_choice_->currentIndex();
    if (!scene_ || i < 0 || i >= int(scene_->lights.size())) return;
    edit(false, [&] { scene_->lights.erase(scene_->lights.begin() + i); });
    refresh();
  });
  connect(light_type_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int t) {
    edit(false, [&] {
      Light* l = current_light();
      if (!l) return;
      const bool was_point = l->position.w != 0;
      if (t == 1 && was_point) l->position = glm::dvec4(glm::dvec3(l->position) / l->position.w, 0);
      if (t != 1 && !was_point) l->position.w = 1;
      if (t == 2 && !l->spot) l->spot = Spotlight{};
      if (t != 2) l->spot.reset();
    });
    show_light();
  });
  connect(light_frame_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    edit(false, [&] {
      if (Light* l = current_light()) l->frame = LightFrame(i);
    });
  });
  for (int k = 0; k < 3; ++k) {
    connect(position_[k], qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, k](double v) {
              edit(false, [&] {
                if (Light* l = current_light())
                  l->position[k] = l->position.w == 0 ? v : v * l->position.w;
              });
            });
    connect(attenuation_[k], qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, k](double v) {
              edit(false, [&] {
                Light* l = current_light();
                if (!l) return;
                glm::dvec3 a = l->attenuation;
                a[k] = v;
                if (a != glm::dvec3(0)) l->attenuation = a;  // not all zero (the contract)
              });
            });
    connect(spot_dir_[k], qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, k](double v) {
              edit(false, [&] {
                Light* l = current_light();
                if (!l || !l->spot) return;
                glm::dvec3 d = l->spot->direction;
                d[k] = v;
                if (d != glm::dvec3(0)) l->spot->direction = d;
              });
            });
  }
  connect(cutoff_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    edit(false, [&] {
      if (Light* l = current_light(); l && l->spot) l->spot->cutoff_degrees = v;
    });
  });
  connect(exponent_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    edit(false, [&] {
      if (Light* l = current_light(); l && l->spot) l->spot->exponent = v;
    });
  });
  // Material fields: set as overrides of the side shown (front over the defaults, back over
  // the front), so a saved scene says only what the person set.
  auto mat = [this](QPushButton* b, std::optional<Rgba> MaterialOverrides::*field,
                    Rgba Material::*value) {
    connect(b, &QPushButton::clicked, this, [this, b, field, value] {
      if (!scene_) return;
      const bool back = side_->currentIndex() == 1;
      const Material front = resolve(Material{}, scene_->material);
      const Material shown = back ? resolve(front, scene_->back_material) : front;
      const QColor q = QColorDialog::getColor(to_qcolor(shown.*value), this, "colour",
                                              QColorDialog::ShowAlphaChannel);
      if (q.isValid())
        edit(false,
             [&] { (back ? scene_->back_material : scene_->material).*field = from_qcolor(q); });
      show_material();
      (void)b;
    });
  };
  mat(mat_ambient_, &MaterialOverrides::ambient, &Material::ambient);
  mat(mat_diffuse_, &MaterialOverrides::diffuse, &Material::diffuse);
  mat(mat_specular_, &MaterialOverrides::specular, &Material::specular);
  mat(mat_emissive_, &MaterialOverrides::emissive, &Material::emissive);
  connect(side_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { show_material(); });
  connect(shininess_, &QSlider::valueChanged, this, [this](int v) {
    edit(false, [&] {
      (side_->currentIndex() == 1 ? scene_->back_material : scene_->material).shininess =
          shininess_of(v);
    });
    shininess_value_->setText(QString::number(shininess_of(v), 'g', 4));
  });
}

bool ScenePanel::eventFilter(QObject* watched, QEvent* event) {
  auto* w = qobject_cast<QWidget*>(watched);
  if (event->type() != QEvent::Wheel || !w || w->hasFocus()) return false;
  // Unfocused: the wheel scrolls the panel's scroll area instead, if it has one.
  for (QWidget* p = parentWidget(); p; p = p->parentWidget())
    if (auto* area = qobject_cast<QAbstractScrollArea*>(p)) {
      QCoreApplication::sendEvent(area->viewport(), event);
      return true;
    }
  return true;
}

void ScenePanel::edit(bool mesh_settings, const std::function<void()>& change) {
  if (syncing_ || !scene_) return;
  change();
  emit changed(mesh_settings);
}

Light* ScenePanel::current_light() {
  const int i = light_choice_->currentIndex();
  if (!scene_ || i < 0 || i >= int(scene_->lights.size())) return nullptr;
  return &scene_->lights[std::size_t(i)];
}

void ScenePanel::set_scene(Scene* scene) {
  scene_ = scene;
  refresh();
}

void ScenePanel::refresh() {
  if (!scene_) return;
  syncing_ = true;
  shading_->setCurrentIndex(int(scene_->shading));
  highlight_->setCurrentIndex(int(scene_->specular));
  face_->setCurrentIndex(int(scene_->normals.face));
  vertex_->setCurrentIndex(int(scene_->normals.vertex));
  crease_->setValue(scene_->normals.crease_angle_degrees);
  two_sided_->setChecked(scene_->two_sided);
  paint(global_ambient_, scene_->global_ambient);
  paint(background_, Rgba(scene_->background, 1), false);
  const int keep = light_choice_->currentIndex();
  light_choice_->clear();
  for (std::size_t i = 0; i < scene_->lights.size(); ++i)
    light_choice_->addItem(QString("light %1").arg(i + 1));
  light_choice_->setCurrentIndex(std::min(std::max(keep, 0), int(scene_->lights.size()) - 1));
  syncing_ = false;
  show_light();
  show_material();
}

void ScenePanel::show_light() {
  syncing_ = true;
  const Light* l = current_light();
  for (QWidget* w :
       std::initializer_list<QWidget*>{light_type_, light_frame_, light_ambient_, light_diffuse_,
                                       light_specular_, cutoff_, exponent_, remove_light_})
    w->setEnabled(l != nullptr);
  if (l) {
    light_type_->setCurrentIndex(l->spot ? 2 : l->position.w == 0 ? 1 : 0);
    light_frame_->setCurrentIndex(int(l->frame));
    paint(light_ambient_, l->ambient);
    paint(light_diffuse_, l->diffuse);
    paint(light_specular_, l->specular);
    const double w = l->position.w == 0 ? 1 : l->position.w;
    for (int k = 0; k < 3; ++k) {
      position_[k]->setValue(l->position[k] / w);
      attenuation_[k]->setValue(l->attenuation[k]);
      spot_dir_[k]->setValue(l->spot ? l->spot->direction[k] : 0);
      spot_dir_[k]->setEnabled(l->spot.has_value());
      attenuation_[k]->setEnabled(l->position.w != 0);
    }
    cutoff_->setValue(l->spot ? l->spot->cutoff_degrees : 90);
    exponent_->setValue(l->spot ? l->spot->exponent : 0);
    cutoff_->setEnabled(l->spot.has_value());
    exponent_->setEnabled(l->spot.has_value());
  }
  add_light_->setEnabled(scene_ && scene_->lights.size() < Scene::kMaxLights);
  syncing_ = false;
}

void ScenePanel::show_material() {
  if (!scene_) return;
  syncing_ = true;
  const Material front = resolve(Material{}, scene_->material);
  const Material m = side_->currentIndex() == 1 ? resolve(front, scene_->back_material) : front;
  paint(mat_ambient_, m.ambient);
  paint(mat_diffuse_, m.diffuse);
  paint(mat_specular_, m.specular);
  paint(mat_emissive_, m.emissive);
  shininess_->setValue(slider_of(m.shininess));
  shininess_value_->setText(QString::number(m.shininess, 'g', 4));
  syncing_ = false;
}

}  // namespace meshlit
