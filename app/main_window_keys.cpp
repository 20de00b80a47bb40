#include "app/main_window.hpp"

#include "app/diagnostics_panel.hpp"
#include "app/scene_panel.hpp"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QInputDialog>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>

namespace meshlit {

namespace {
// The mouse's bindings, for Help > Keys (VTK's trackball camera style does them).
const char* const kMouseHelp[][2] = {
    {"left drag", "turn the camera (trackball)"},
    {"middle drag, Shift+left drag", "pan"},
    {"wheel, right drag", "zoom"},
    {"Ctrl+left click", "probe the surface: the lighting terms, face, vertex and file line"},
};
}  // namespace

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  add_key(file, "File", "&Open mesh or scene...", QKeySequence("Ctrl+O"), [this] {
    const QString p = QFileDialog::getOpenFileName(
        this, "Open", QString(),
        "Meshes and scenes (*.obj *.off *.ply *.stl *.om *.vtp *.vtk *.json)");
    if (!p.isEmpty()) open_path(p.toStdString());
  });
  add_key(file, "File", "&Save scene...", QKeySequence("Ctrl+S"), [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, "Save scene", QString(), "Scenes (*.json)");
    std::string err;
    if (!p.isEmpty() && !save_scene(p.toStdString(), &err))
      QMessageBox::warning(this, "meshlit", QString::fromStdString(err));
  });
  add_key(file, "File", "&Export screenshot...", QKeySequence("Ctrl+E"), [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, "Export screenshot", QString(), "PNG (*.png)");
    if (!p.isEmpty()) save_screenshot(p.toStdString());
  });
  add_key(file, "File", "&Quit", QKeySequence("Ctrl+Q"), [this] { close(); });

  QMenu* inspect = menuBar()->addMenu("&Inspect");
  auto toggle = [this, inspect](const char* name, const char* key, bool OverlayFlags::*flag) {
    add_key(inspect, "Inspect", name, QKeySequence(key), {}, true);
    connect(keys_.back().action, &QAction::toggled, this, [this, flag](bool on) {
      flags_.*flag = on;
      render();
    });
  };
  toggle("&Wireframe: the polygons' own edges", "W", &OverlayFlags::wireframe);
  toggle("&Vertex normals", "N", &OverlayFlags::vertex_normals);
  toggle("&Face normals", "Shift+N", &OverlayFlags::face_normals);
  toggle("&Light markers", "L", &OverlayFlags::lights);
  toggle("&Suspects: degenerate faces, Newell/cross apart", "D", &OverlayFlags::suspect_faces);
  toggle("&Boundary edges, a colour per loop", "B", &OverlayFlags::boundary);
  toggle("&Non-manifold edges and vertices", "Shift+B", &OverlayFlags::non_manifold);
  toggle("F&lipped faces (winding against their neighbours')", "Shift+F", &OverlayFlags::flipped);
  toggle("&Components, a colour each", "Shift+C", &OverlayFlags::components);
  inspect->addAction("Disagreement angle...", this, [this] {
    bool ok = false;
    const double a = QInputDialog::getDouble(
        this, "meshlit",
        "Mark faces whose Newell and cross-product normals differ by more than (degrees)",
        flags_.disagreement_degrees, 0, 180, 2, &ok);
    if (ok) {
      flags_.disagreement_degrees = a;
      render();
    }
  });
  inspect->addSeparator();
  add_key(inspect, "Inspect", "Next instance of the selected diagnostic", QKeySequence("."),
          [this] { diagnostics_->next(); });
  add_key(inspect, "Inspect", "Previous instance of the selected diagnostic", QKeySequence(","),
          [this] { diagnostics_->previous(); });
  add_key(inspect, "Inspect", "&Orient faces coherently (--orient)", QKeySequence("O"),
          [this] { panel_->orient_box()->toggle(); });

  QMenu* viewm = menuBar()->addMenu("&View");
  add_key(viewm, "Camera", "&Reset the camera (frame the mesh)", QKeySequence("R"),
          [this] { set_view(scene_.camera.view); });
  QMenu* standard = viewm->addMenu("&Standard view");
  for (int v = 0; v <= int(Camera::View::iso); ++v) {
    QString name = to_string(Camera::View(v));
    name[0] = name[0].toUpper();
    add_key(standard, "Camera", name, QKeySequence(QString("Alt+%1").arg(v + 1)),
            [this, v] { set_view(Camera::View(v)); });
  }
  QMenu* upm = viewm->addMenu("&Up axis");
  const std::pair<const char*, glm::dvec3> axes[] = {{"+X", {1, 0, 0}}, {"-X", {-1, 0, 0}},
                                                     {"+Y", {0, 1, 0}}, {"-Y", {0, -1, 0}},
                                                     {"+Z", {0, 0, 1}}, {"-Z", {0, 0, -1}}};
  for (const auto& [name, axis] : axes)
    upm->addAction(name, this, [this, axis = axis] { set_up_axis(axis); });
  viewm->addSeparator();
  add_key(viewm, "View", "&Anti-aliasing (4 samples)", QKeySequence("A"), {}, true);
  connect(keys_.back().action, &QAction::toggled, this,
          [this](bool on) { set_multisamples(on ? 4 : 0); });
  viewm->addSeparator();
  add_key(viewm, "Shading", "Flat shading", QKeySequence("Ctrl+1"),
          [this] { panel_->shading()->setCurrentIndex(int(Shading::flat)); });
  add_key(viewm, "Shading", "Gouraud shading", QKeySequence("Ctrl+2"),
          [this] { panel_->shading()->setCurrentIndex(int(Shading::gouraud)); });
  add_key(viewm, "Shading", "Phong shading", QKeySequence("Ctrl+3"),
          [this] { panel_->shading()->setCurrentIndex(int(Shading::phong)); });
  add_key(viewm, "Shading", "Flip between two shading modes", QKeySequence("M"),
          [this] { flip_shading(); });
  add_key(viewm, "Shading", "Blinn / Phong highlight", QKeySequence("H"), [this] {
    scene_.specular = scene_.specular == Highlight::blinn ? Highlight::phong : Highlight::blinn;
    panel_->refresh();
    apply();
  });
  QMenu* help = menuBar()->addMenu("&Help");
  add_key(help, "Help", "&Keys", QKeySequence(QKeySequence::HelpContents),
          [this] { QMessageBox::information(this, "meshlit keys", keys_help()); });
}

void MainWindow::add_key(QMenu* menu, const QString& menu_name, const QString& text,
                         const QKeySequence& key, const std::function<void()>& run,
                         bool checkable) {
  QAction* a = menu->addAction(text);
  a->setShortcut(key);
  a->setCheckable(checkable);
  if (run) connect(a, &QAction::triggered, this, run);
  keys_.push_back({menu_name, QString(text).remove('&'), key, a});
}

QString MainWindow::keys_help() const {
  QString t = "Keys\n";
  for (const KeyBinding& k : keys_)
    t += QString("  %1\t%2: %3\n")
             .arg(k.key.toString(QKeySequence::NativeText), -10)
             .arg(k.menu)
             .arg(k.text);
  t += "Mouse\n";
  for (const auto& [what, does] : kMouseHelp) t += QString("  %1\t%2\n").arg(what, -10).arg(does);
  return t;
}

}  // namespace meshlit
