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
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QTimer>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QTreeWidget>
#include <QWheelEvent>
#include <QSurfaceFormat>
#include <QTest>
#include <QtTest/qtestspontaneevent.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include <QRegularExpression>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkProperty.h>

#include "app/diagnostics_panel.hpp"
#include "app/main_window.hpp"
#include "app/scene_panel.hpp"
#include "contract.hpp"
#include "lighting/overlays.hpp"
#include "lighting/scene_json.hpp"
#include "meshio/info.hpp"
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

struct Rgb8 {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;  // rows from the top, as PNG
};
Rgb8 read_png(const std::string& path) {
  vtkNew<vtkPNGReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  vtkImageData* im = r->GetOutput();
  Rgb8 out;
  out.w = im->GetDimensions()[0];
  out.h = im->GetDimensions()[1];
  if (im->GetNumberOfScalarComponents() != 3) return {};
  const auto* p = static_cast<const unsigned char*>(im->GetScalarPointer());
  out.rgb.resize(std::size_t(out.w) * std::size_t(out.h) * 3);
  for (int y = 0; y < out.h; ++y)  // VTK's rows run from the bottom
    std::copy_n(p + std::size_t(out.h - 1 - y) * std::size_t(out.w) * 3, std::size_t(out.w) * 3,
                out.rgb.data() + std::size_t(y) * std::size_t(out.w) * 3);
  return out;
}

// A 5 x 5 grid of unit quads in z = 0 over [0, 5]^2 with the quads at cells (1, 1) and (3, 3)
// left out: three boundary loops, the outer border (its box centred at (2.5, 2.5)) and two
// square holes (centred at (1.5, 1.5) and (3.5, 3.5)). Written by the test, so what it
// expects comes from these numbers alone.
std::string write_grid_with_two_holes() {
  const std::string path = std::string(MESHLIT_OUT) + "/app-two-holes.obj";
  std::ofstream o(path);
  for (int j = 0; j <= 5; ++j)
    for (int i = 0; i <= 5; ++i) o << "v " << i << " " << j << " 0\n";
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      if ((i == 1 && j == 1) || (i == 3 && j == 3)) continue;
      const int a = j * 6 + i + 1;
      o << "f " << a << " " << a + 1 << " " << a + 7 << " " << a + 6 << "\n";
    }
  return path;
}

glm::dvec3 focal_point(MainWindow& w) {
  vtkCamera* c =
      w.view_widget()->renderWindow()->GetRenderers()->GetFirstRenderer()->GetActiveCamera();
  glm::dvec3 f;
  c->GetFocalPoint(&f.x);
  return f;
}

// The highlight's colour, magenta (1, 0, 1), within 8/255; the centroid of those pixels.
std::size_t magenta(const Rgb8& im, double* cx = nullptr, double* cy = nullptr) {
  std::size_t n = 0;
  double sx = 0, sy = 0;
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const unsigned char* p = &im.rgb[3 * (std::size_t(y) * std::size_t(im.w) + std::size_t(x))];
      if (p[0] >= 247 && p[1] <= 8 && p[2] >= 247) {
        ++n;
        sx += x;
        sy += y;
      }
    }
  if (cx && n) *cx = sx / double(n);
  if (cy && n) *cy = sy / double(n);
  return n;
}

int row_of(DiagnosticsPanel* d, const char* kind) {
  for (int r = 0; r < d->rows()->topLevelItemCount(); ++r)
    if (d->rows()->topLevelItem(r)->text(0) == kind) return r;
  return -1;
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

  // The Diagnostics panel counts the grid's three loops; selecting the row frames the first
  // loop (its box's centre becomes the focal point, the picture centred on the highlight),
  // Next and Previous step through the others, and the highlight goes with a new mesh.
  void diagnosticsSelectionFramesEachLoop() {
    MainWindow w;
    w.view_widget()->setFixedSize(200, 200);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(write_grid_with_two_holes(), true)), QString());
    w.wait_for_diagnostics();
    DiagnosticsPanel* d = w.diagnostics();
    const int loops = row_of(d, "boundary loops");
    QVERIFY(loops >= 0);
    QCOMPARE(d->rows()->topLevelItem(loops)->text(1), QString("3"));
    QCOMPARE(d->rows()->topLevelItem(row_of(d, "non-manifold edges"))->text(1), QString("0"));
    const std::string before = std::string(MESHLIT_OUT) + "/app-diag-none.png";
    QVERIFY(w.save_screenshot(before));
    QCOMPARE(magenta(read_png(before)), std::size_t(0));

    const std::vector<glm::dvec3> centres = {{2.5, 2.5, 0}, {1.5, 1.5, 0}, {3.5, 3.5, 0}};
    auto which = [&]() {
      const glm::dvec3 f = focal_point(w);
      for (std::size_t k = 0; k < centres.size(); ++k)
        if (glm::length(f - centres[k]) < 1e-9) return int(k);
      return -1;
    };
    d->rows()->setCurrentItem(d->rows()->topLevelItem(loops));  // as a click does
    QCOMPARE(d->current_row(), loops);
    const int first = which();
    QVERIFY2(first >= 0, "the focal point is no loop's centre");
    QVERIFY2(!w.scene().camera.position && !w.scene().camera.focal_point,
             "the close-up was written into the scene (a saved scene would keep it)");
    const std::string shot = std::string(MESHLIT_OUT) + "/app-diag-loop.png";
    QVERIFY(w.save_screenshot(shot));
    double cx = 0, cy = 0;
    const Rgb8 im = read_png(shot);
    QVERIFY2(magenta(im, &cx, &cy) > 40, "no highlight drawn");
    // Each loop is symmetric about its centre: its highlight's pixels centre on the image's.
    QVERIFY2(std::abs(cx - 99.5) < 3 && std::abs(cy - 99.5) < 3,
             qPrintable(QString("highlight centred at (%1, %2)").arg(cx).arg(cy)));

    QTest::mouseClick(d->next_button(), Qt::LeftButton);
    const int second = which();
    QVERIFY(second >= 0 && second != first);
    d->next();
    const int third = which();
    QVERIFY(third >= 0 && third != first && third != second);
    d->next();  // wraps around
    QCOMPARE(which(), first);
    QTest::mouseClick(d->previous_button(), Qt::LeftButton);
    QCOMPARE(which(), third);

    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    QCOMPARE(d->current_row(), -1);
    QVERIFY(w.save_screenshot(shot));
    QCOMPARE(magenta(read_png(shot)), std::size_t(0));
  }

  // The box with two faces wound inward: the panel's "orient faces" gives 8 vertices, closed,
  // volume +8 (1 x 2 x 4), no flipped edge left; unticking gives back the file's winding.
  void orientToggleFixesTheBoxsWinding() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(
                 w.open_path(std::string(MESHLIT_TEST_DATA) + "/fix_cube_inconsistent_winding.obj",
                             true)),
             QString());
    w.wait_for_diagnostics();
    const int flipped = row_of(w.diagnostics(), "flipped edges");
    QCOMPARE(w.diagnostics()->rows()->topLevelItem(flipped)->text(1), QString("6"));
    QVERIFY(!mesh_info(*w.mesh()).volume);
    w.panel()->orient_box()->click();
    QVERIFY(w.orient());
    w.wait_for_diagnostics();
    const MeshInfo i = mesh_info(*w.mesh());
    QCOMPARE(w.mesh()->mesh.n_vertices(), std::size_t(8));
    QVERIFY(i.closed() && i.winding_consistent());
    QVERIFY(i.volume && std::abs(*i.volume - 8) < 1e-12);
    QCOMPARE(w.mesh()->report.faces_flipped, std::size_t(2));
    QCOMPARE(w.diagnostics()->rows()->topLevelItem(flipped)->text(1), QString("0"));
    w.panel()->orient_box()->click();
    QVERIFY(!w.orient());
    w.wait_for_diagnostics();
    QCOMPARE(w.diagnostics()->rows()->topLevelItem(flipped)->text(1), QString("6"));
  }

  // Every action with a shortcut is in the key table, Help > Keys lists each one with its key,
  // and no two share a key (Qt fires neither of two ambiguous shortcuts).
  void keyTableIsHelpKeys() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // What Help > Keys shows, read off the dialog it opens (then closed).
    QString help;
    QTimer::singleShot(0, [&help] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        help = box->text();
        box->accept();
      }
    });
    QAction* keys_action = nullptr;
    for (const KeyBinding& k : w.keys())
      if (k.text == "Keys") keys_action = k.action;
    QVERIFY(keys_action);
    keys_action->trigger();
    QVERIFY2(!help.isEmpty(), "Help > Keys showed no dialog");
    std::set<QString> seen;
    for (const KeyBinding& k : w.keys()) {
      const QString key = k.key.toString(QKeySequence::NativeText);
      QVERIFY2(seen.insert(key).second, qPrintable("two actions on " + key));
      QVERIFY2(help.contains(QRegularExpression(
                   "\\n  " + QRegularExpression::escape(key) + " *\\t[A-Za-z]+: " +
                   QRegularExpression::escape(k.text) + "\\n")),
               qPrintable("Help > Keys lacks " + key + " " + k.text));
    }
    int with_shortcut = 0;
    for (QAction* a : w.findChildren<QAction*>())
      if (!a->shortcut().isEmpty()) {
        ++with_shortcut;
        QVERIFY2(seen.count(a->shortcut().toString(QKeySequence::NativeText)),
                 qPrintable("not in the key table: " + a->text()));
      }
    QCOMPARE(with_shortcut, int(w.keys().size()));
    QVERIFY(w.keys().size() >= 15);
    QVERIFY(seen.count("Ctrl+O") && seen.count("W"));
  }

  // docs/app.md's key table names exactly the keys the window has ("`Alt+1` … `Alt+7`" is
  // the seven of them).
  void keysInTheDocs() {
    MainWindow w;
    std::ifstream in(MESHLIT_APP_DOC);
    std::string line;
    bool in_keys = false;
    std::set<QString> documented;
    while (std::getline(in, line)) {
      if (line.rfind("## ", 0) == 0) in_keys = line == "## Keys";
      if (!in_keys || line.rfind("| `", 0) != 0) continue;
      const QString cell = QString::fromStdString(line).section('|', 1, 1);
      QStringList keys;
      QRegularExpressionMatchIterator it = QRegularExpression("`([^`]+)`").globalMatch(cell);
      while (it.hasNext()) keys << it.next().captured(1);
      if (cell.contains(QString::fromUtf8("…")) && keys.size() == 2) {
        const QString prefix = keys[0].chopped(1);
        for (int k = keys[0].back().digitValue(); k <= keys[1].back().digitValue(); ++k)
          documented.insert(prefix + QString::number(k));
      } else {
        for (const QString& k : keys) documented.insert(k);
      }
    }
    QVERIFY2(documented.size() >= 15, "no key table found in docs/app.md");
    std::set<QString> bound;
    for (const KeyBinding& k : w.keys()) bound.insert(k.key.toString(QKeySequence::NativeText));
    for (const QString& k : bound)
      QVERIFY2(documented.count(k), qPrintable("docs/app.md does not list " + k));
    for (const QString& k : documented)
      QVERIFY2(bound.count(k), qPrintable("docs/app.md lists " + k + ", which is bound to nothing"));
  }

  // VTK's own keys do nothing: 3 (red/blue stereo) stays off, and w is meshlit's one
  // wireframe (the overlay), never VTK's (which would draw every actor as lines).
  void vtkKeysAreBlockedAndWIsTheOneWireframe() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    w.view_widget()->setFocus();
    vtkRenderWindow* rw = w.view_widget()->renderWindow();
    vtkRenderer* ren = rw->GetRenderers()->GetFirstRenderer();
    const double focal_before[3] = {ren->GetActiveCamera()->GetFocalPoint()[0],
                                    ren->GetActiveCamera()->GetFocalPoint()[1],
                                    ren->GetActiveCamera()->GetFocalPoint()[2]};
    for (char c : std::string("3sjtfpuce")) QTest::keyClick(w.view_widget(), c);
    QVERIFY(!rw->GetStereoRender());
    QVERIFY(w.isVisible());  // e would have ended the interaction
    vtkActorCollection* actors = ren->GetActors();
    actors->InitTraversal();
    for (vtkActor* a = actors->GetNextActor(); a; a = actors->GetNextActor())
      QCOMPARE(a->GetProperty()->GetRepresentation(), VTK_SURFACE);
    QVERIFY(!w.overlay_flags().wireframe);
    QTest::keyClick(w.view_widget(), Qt::Key_W);
    QVERIFY(w.overlay_flags().wireframe);
    actors->InitTraversal();
    for (vtkActor* a = actors->GetNextActor(); a; a = actors->GetNextActor())
      QCOMPARE(a->GetProperty()->GetRepresentation(), VTK_SURFACE);
    QTest::keyClick(w.view_widget(), Qt::Key_W);
    QVERIFY(!w.overlay_flags().wireframe);
    QCOMPARE(ren->GetActiveCamera()->GetFocalPoint()[0], focal_before[0]);  // f: fly-to
    QCOMPARE(ren->GetActiveCamera()->GetFocalPoint()[1], focal_before[1]);
    QCOMPARE(ren->GetActiveCamera()->GetFocalPoint()[2], focal_before[2]);
  }

  // Five notches over a light's position scroll the panel and leave the light where it is;
  // once the spin box has the focus, the wheel is its own.
  void wheelOverThePanelScrollsItAndMovesNoLight() {
    MainWindow w;
    w.resize(700, 420);  // the panel is taller than its dock: it scrolls
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QScrollArea* area = nullptr;
    for (QScrollArea* a : w.findChildren<QScrollArea*>())
      if (a->widget() == w.panel()) area = a;
    QVERIFY(area);
    QScrollBar* bar = area->verticalScrollBar();
    QVERIFY2(bar->maximum() > 0, "the panel does not scroll at this size: the check cannot tell");
    bar->setValue(bar->maximum() / 2);
    QDoubleSpinBox* spin = w.panel()->light_position(0);
    QLineEdit* edit = spin->findChild<QLineEdit*>();  // where the pointer is, over the box
    QVERIFY(edit);
    w.view_widget()->setFocus();
    const double value = spin->value();
    const glm::dvec4 light = w.scene().lights[0].position;
    const int scrolled = bar->value();
    auto wheel = [&](QWidget* target, int notches) {
      for (int k = 0; k < notches; ++k) {
        QWheelEvent e(QPointF(5, 5), target->mapToGlobal(QPoint(5, 5)), QPoint(0, 0),
                      QPoint(0, -120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
        // As from the window system: Qt passes an event the line edit ignores on to the
        // spin box and its parents only when it is spontaneous.
        QSpontaneKeyEvent::setSpontaneous(&e);
        qApp->notify(target, &e);  // sendEvent would make it not spontaneous again
      }
    };
    wheel(edit, 5);
    QCOMPARE(spin->value(), value);
    QVERIFY(w.scene().lights[0].position == light);
    QVERIFY2(bar->value() > scrolled, "the panel did not scroll");
    spin->setFocus();
    QVERIFY(spin->hasFocus());
    wheel(edit, 5);
    QVERIFY(spin->value() != value);
    QVERIFY(w.scene().lights[0].position != light);
  }

  // Before any mesh the view says how to open one; the background is edited as RGB.
  void emptyWindowSaysHowToOpenOne() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.empty_text()->isVisible());
    QCOMPARE(w.empty_text()->text(), QString("Open a mesh (Ctrl+O) or drop one here"));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    QVERIFY(!w.empty_text()->isVisible());
    QCOMPARE(w.panel()->background_button()->text().split(' ').size(), 3);
  }

  // Anti-aliasing on: 4 samples, and the silhouette's pixels change while the flat inside
  // of the image (most of it) does not.
  void antiAliasingToggleSmoothsTheSilhouette() {
    MainWindow w;
    w.view_widget()->setFixedSize(200, 150);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(QString::fromStdString(w.open_path(MESHLIT_SCENE, true)), QString());
    const std::string off = std::string(MESHLIT_OUT) + "/app-aa-off.png",
                      on = std::string(MESHLIT_OUT) + "/app-aa-on.png";
    QVERIFY(w.save_screenshot(off));
    QAction* toggle = nullptr;
    for (const KeyBinding& k : w.keys())
      if (k.text.startsWith("Anti-aliasing")) toggle = k.action;
    QVERIFY(toggle);
    toggle->trigger();
    QCOMPARE(w.multisamples(), 4);
    QVERIFY(w.save_screenshot(on));
    const double f = differing_fraction(off, on);
    QVERIFY2(f > 0.003 && f < 0.25, qPrintable(QString("%1 of pixels changed").arg(f)));
    toggle->trigger();
    QCOMPARE(w.multisamples(), 0);
    QVERIFY(w.save_screenshot(on));
    QCOMPARE(differing_fraction(off, on), 0.0);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  AppTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "app_test.moc"
