// The desktop app in a real X window (Xvfb, started by the test's command: xvfb-run), driven
// with Qt Test as a person would: open a scene, change the shading, move a light, load a bad
// file, save the scene. Its view is compared with meshlit-shot's render of the same scene (the
// same renderer, so the images agree within the golden-image threshold: at most 0.2 % of pixels
// off by more than 2/255).

#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSurfaceFormat>
#include <QTest>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/main_window.hpp"
#include "app/scene_panel.hpp"
#include "contract.hpp"
#include "lighting/overlays.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"

using namespace meshlit;

namespace {

// Pixels of two PNGs whose largest channel difference exceeds 2, as a fraction; -1 if they
// cannot be compared.
double differing_fraction(const std::string& a, const std::string& b) {
  vtkNew<vtkPNGReader> ra, rb;
  ra->SetFileName(a.c_str());
  rb->SetFileName(b.c_str());
  ra->Update();
  rb->Update();
  vtkImageData* ia = ra->GetOutput();
  vtkImageData* ib = rb->GetOutput();
  if (ia->GetDimensions()[0] != ib->GetDimensions()[0] ||
      ia->GetDimensions()[1] != ib->GetDimensions()[1] || ia->GetNumberOfScalarComponents() != 3 ||
      ib->GetNumberOfScalarComponents() != 3)
    return -1;
  const auto* pa = static_cast<const unsigned char*>(ia->GetScalarPointer());
  const auto* pb = static_cast<const unsigned char*>(ib->GetScalarPointer());
  const std::size_t n = std::size_t(ia->GetDimensions()[0]) * std::size_t(ia->GetDimensions()[1]);
  std::size_t over = 0;
  for (std::size_t p = 0; p < n; ++p) {
    int d = 0;
    for (std::size_t k = 0; k < 3; ++k)
      d = std::max(d, std::abs(int(pa[3 * p + k]) - int(pb[3 * p + k])));
    if (d > 2) ++over;
  }
  return double(over) / double(n);
}

// Pixels of the view's last frame in the probe marker's colour, within `radius` of (x, y)
// (any radius: the whole frame).
int marker_pixels(MainWindow& w, int x, int y, int radius = 1 << 20) {
  vtkRenderWindow* rw = w.view_widget()->renderWindow();
  const int width = rw->GetSize()[0], height = rw->GetSize()[1];
  const std::vector<unsigned char> rgb = read_rgb(rw);
  int n = 0;
  for (int j = std::max(0, y - radius); j < std::min(height, y + radius + 1); ++j)
    for (int i = std::max(0, x - radius); i < std::min(width, x + radius + 1); ++i) {
      const unsigned char* p = &rgb[3 * (std::size_t(j) * std::size_t(width) + std::size_t(i))];
      if (p[0] == std::lround(255 * kMarkerRgb[0]) && p[1] == std::lround(255 * kMarkerRgb[1]) &&
          p[2] == std::lround(255 * kMarkerRgb[2]))
        ++n;
    }
  return n;
}

QString probe_text(MainWindow& w) {
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    if (d->windowTitle().startsWith("Probe"))
      if (auto* label = qobject_cast<QLabel*>(d->widget())) return label->text();
  return {};
}

}  // namespace

class AppTest : public QObject {
  Q_OBJECT

 private slots:
  void viewMatchesMeshlitShot() {
    MainWindow w;
    w.view_widget()->setFixedSize(200, 150);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    const std::string out = std::string(MESHLIT_OUT) + "/app-view.png";
    QVERIFY(w.save_screenshot(out));
    const double f = differing_fraction(out, MESHLIT_SHOT_REFERENCE);
    QVERIFY2(f >= 0 && f <= 0.002,
             qPrintable(QString("%1 of pixels differ from meshlit-shot's").arg(f)));
  }

  void viewMenuTopOfAZUpTorusMatchesMeshlitShot() {
    // View > Up axis > +Z, then View > Standard view > Top, as a person would pick them: the
    // picture is meshlit-shot's --up +Z --view top (and not the edge-on front view before it).
    MainWindow w;
    w.view_widget()->setFixedSize(200, 150);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_TORUS, true)), QString());
    auto action = [&w](const char* text) {
      for (QAction* a : w.findChildren<QAction*>())
        if (a->text() == text) return a;
      return static_cast<QAction*>(nullptr);
    };
    const std::string front = std::string(MESHLIT_OUT) + "/app-torus-front.png",
                      top = std::string(MESHLIT_OUT) + "/app-torus-top.png";
    QVERIFY(action("+Z") && action("Top"));
    action("+Z")->trigger();  // z up, seen from the front: edge-on
    QVERIFY(w.save_screenshot(front));
    action("Top")->trigger();
    QVERIFY(w.save_screenshot(top));
    const double same = differing_fraction(top, MESHLIT_SHOT_TOP_REFERENCE);
    QVERIFY2(same >= 0 && same <= 0.002,
             qPrintable(QString("%1 of pixels differ from meshlit-shot --view top").arg(same)));
    QVERIFY2(differing_fraction(front, MESHLIT_SHOT_TOP_REFERENCE) > 0.05,
             "the first view already looked like the top view: the check cannot tell");
  }

  void shadingRebuildsOnceMovingALightDoesNot() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    const int built = w.program_builds();
    const glm::dvec4 before = w.scene().lights[0].position;
    w.panel()->light_position(0)->setValue(w.panel()->light_position(0)->value() -
                                           1.5);  // as typing would
    QVERIFY(w.scene().lights[0].position != before);
    QCOMPARE(w.program_builds(), built);
    w.panel()->shading()->setCurrentText("flat");
    QCOMPARE(w.scene().shading, Shading::flat);
    QCOMPARE(w.program_builds(), built + 1);
    // Adding a light changes the structure: one more program.
    QTest::mouseClick(w.panel()->add_light_button(), Qt::LeftButton);
    QCOMPARE(int(w.scene().lights.size()), 2);
    QCOMPARE(w.program_builds(), built + 2);
  }

  void badFileKeepsTheMesh() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    const std::size_t faces = w.mesh()->mesh.n_faces();
    const std::string error = w.open_path(MESHLIT_BAD_MESH, true);
    QVERIFY2(error.find("bad_nan.obj:line 3") != std::string::npos,
             error.c_str());  // the CLI's line
    QCOMPARE(w.mesh()->mesh.n_faces(), faces);
  }

  void probeShowsTheReferenceBesideTheScreen() {
    // At the middle of the teapot the reference's colour (Phong, the very point and normal the
    // shader lit) is the pixel's, within the image checks' 2/255 plus rounding.
    MainWindow w;
    w.view_widget()->setFixedSize(200, 150);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    w.render();
    const std::optional<Probe> p = w.probe_at(100, 60);
    QVERIFY(p.has_value());
    QCOMPARE(int(p->shade.lights.size()), 1);
    for (int k = 0; k < 3; ++k)
      QVERIFY2(std::abs(p->screen[k] - int(std::lround(p->shade.colour[k] * 255))) <= 3,
               qPrintable(QString("channel %1: screen %2, reference %3")
                              .arg(k)
                              .arg(p->screen[k])
                              .arg(p->shade.colour[k] * 255)));
    QVERIFY(!w.probe_at(2, 2).has_value());  // the background
  }

  void probeNamesTheFilesFaceNearestVertexAndLinesAndMarksThePoint() {
    // A 3 x 3 grid of unit quads in z = 0 over [-1.5, 1.5]^2, written with comments, blank
    // lines and a face the loader drops before the quads, so that file face, mesh face,
    // index and line all differ; the lines are counted as they are written.
    const std::string path = std::string(MESHLIT_OUT) + "/app-probe-grid.obj";
    std::string text;
    int line = 0;
    auto add_line = [&](const std::string& s) {
      text += s + "\n";
      return ++line;
    };
    std::vector<int> vertex_line, face_line;
    add_line("# a 3 x 3 grid for the probe");
    add_line("");
    for (int j = 0; j <= 3; ++j)
      for (int i = 0; i <= 3; ++i)
        vertex_line.push_back(
            add_line("v " + std::to_string(i - 1.5) + " " + std::to_string(j - 1.5) + " 0"));
    add_line("# dropped: file face 0");
    face_line.push_back(add_line("f 1 2 1"));
    add_line("");
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const int a = 1 + j * 4 + i;  // OBJ counts from 1
        face_line.push_back(add_line("f " + std::to_string(a) + " " + std::to_string(a + 1) + " " +
                                 std::to_string(a + 5) + " " + std::to_string(a + 4)));
      }
    std::ofstream(path, std::ios::binary) << text;

    MainWindow w;
    w.view_widget()->setFixedSize(200, 150);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(path, true)), QString());
    QCOMPARE(int(w.mesh()->mesh.n_faces()), 9);
    w.render();
    // A point of quad (i 2, j 1), file face 1 + 3 j + i = 6, nearest its corner (0.5, -0.5):
    // file vertex 4 j + i = 6 (OBJ's 7). Its pixel by the contract's camera.
    Scene s = w.scene();
    s.width = 200;
    s.height = 150;
    std::vector<contract::V3> corners;
    for (const auto& v : w.mesh()->mesh.vertices())
      corners.push_back({w.mesh()->mesh.point(v)[0], w.mesh()->mesh.point(v)[1], 0});
    const glm::dvec2 at = contract::project(contract::camera(s, corners), 200, 150, {0.75, -0.2, 0});
    const int x = int(at.x), y = int(at.y);
    QCOMPARE(marker_pixels(w, x, y), 0);
    const std::optional<Probe> p = w.probe_at(x, y);
    QVERIFY(p.has_value());
    QCOMPARE(int(p->file.face), 6);
    QCOMPARE(int(p->mesh_face), 5);
    QCOMPARE(int(p->file.vertex), 6);
    QCOMPARE(int(p->file.face_line), face_line[6]);
    QCOMPARE(int(p->file.vertex_line), vertex_line[6]);
    const QString said = probe_text(w);
    QVERIFY2(said.contains(QString("face 6, line %1").arg(face_line[6])), qPrintable(said));
    QVERIFY2(said.contains(QString("nearest vertex 6 (OBJ's 7), line %1").arg(vertex_line[6])),
             qPrintable(said));
    // The marker: on the probed pixel's neighbourhood, nowhere far from it.
    QVERIFY2(marker_pixels(w, x, y, 3) > 0, "no marker at the probed point");
    QCOMPARE(marker_pixels(w, x, y, 12), marker_pixels(w, x, y));
    QVERIFY(w.save_screenshot(std::string(MESHLIT_OUT) + "/app-probe-marker.png"));
    // Probing the same pixel again reads the surface there, not the marker over it.
    const std::optional<Probe> again = w.probe_at(x, y);
    QVERIFY(again.has_value());
    QVERIFY(again->screen != glm::ivec3(255, 0, 255));
    QVERIFY(marker_pixels(w, x, y, 3) > 0);
    // The background: no point, no marker.
    QVERIFY(!w.probe_at(2, 2).has_value());
    QCOMPARE(marker_pixels(w, x, y), 0);
    QCOMPARE(probe_text(w), QString("off the surface"));
    // Opening a mesh takes the marker away, even the same file again (where a marker kept in
    // the mesh's coordinates would still be on view).
    QVERIFY(w.probe_at(x, y).has_value());
    QVERIFY(marker_pixels(w, x, y) > 0);
    QCOMPARE(QString::fromStdString(w.open_path(path, true)), QString());
    QCOMPARE(marker_pixels(w, x, y), 0);
    QVERIFY(w.probe_at(x, y).has_value());
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_TORUS, true)), QString());
    QCOMPARE(marker_pixels(w, x, y), 0);
  }

  void probeOfABinaryFileSaysItHasNoLines() {
    MainWindow w;
    w.view_widget()->setFixedSize(200, 150);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_BINARY_PLY, true)), QString());
    w.render();
    const std::optional<Probe> p = w.probe_at(100, 75);
    QVERIFY(p.has_value());
    QCOMPARE(int(p->file.face_line), 0);
    QVERIFY2(probe_text(w).contains("line: none (binary PLY)"), qPrintable(probe_text(w)));
  }

  void overlaysDoNotRebuildTheLitShaderAndFlipKeepsTheCamera() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    const int built = w.program_builds();
    w.overlay_flags() = {true, true, true, true, true, 5};
    w.render();
    QCOMPARE(w.program_builds(), built);
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(w.view_widget(), Qt::Key_M);  // flip to the other mode and back
    QCOMPARE(w.scene().shading, Shading::flat);
    QTest::keyClick(w.view_widget(), Qt::Key_M);
    QCOMPARE(w.scene().shading, Shading::phong);
  }

  void savedSceneLoadsBackIdentically() {
    MainWindow w;
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    w.edit_scene().two_sided = true;
    const std::string path = std::string(MESHLIT_OUT) + "/app-saved.json";
    QVERIFY(w.save_scene(path));
    const Scene back = read_scene_file(path);
    QCOMPARE(QString::fromStdString(scene_to_json(back)),
             QString::fromStdString(scene_to_json(w.scene())));
    for (const auto& e : std::filesystem::directory_iterator(MESHLIT_OUT))
      QVERIFY2(e.path().filename().string().find(".meshlit-") == std::string::npos,
               "a temporary was left");
  }

  // A scene that cannot be saved keeps the file it would replace and says why in one line;
  // a screenshot that cannot be written says why instead of a message box when asked.
  void failedSavesKeepTheOldFileAndSayWhy() {
    MainWindow w;
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    const std::string file = std::string(MESHLIT_OUT) + "/app-not-a-folder";
    std::ofstream(file) << "keep\n";
    std::string error;
    QVERIFY(!w.save_scene(file + "/x.json", &error));
    QCOMPARE(QString::fromStdString(error),
             QString::fromStdString(file + "/x.json: cannot create: Not a directory"));
    QVERIFY(!w.save_screenshot(file + "/x.png", 0, 0, &error));
    QCOMPARE(QString::fromStdString(error),
             QString::fromStdString(file + "/x.png: cannot create: Not a directory"));
    QVERIFY(!w.save_scene("/dev/full", &error));
    QVERIFY(error.find("is a character device") != std::string::npos);
    std::ifstream in(file);
    std::string text;
    std::getline(in, text);
    QCOMPARE(QString::fromStdString(text), QString("keep"));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  AppTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "app_test.moc"
