#pragma once
// The accuracy study behind meshlit-study: every accuracy choice measured for error and for
// time on the same work, as rows. Normals against the analytic normals of the generators
// (sphere, ellipsoid, torus, uv-sphere; regular and irregular; several resolutions), with
// OpenMesh's update_normals and vtkPolyDataNormals beside them; images of each shading mode,
// highlight model and lighting place against the exact ray-traced sphere (exact.hpp) in three
// scenes (a tight highlight, a spotlight's edge, a near light) at several resolutions; and
// multisampling against the exact coverage of the silhouette. Rendering is the caller's (the
// study knows no GL context), given as a function.

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "lighting/exact.hpp"
#include "lighting/scene.hpp"
#include "meshio/mesh.hpp"

namespace meshlit {

struct StudyRow {
  std::string study, choice, subject;
  double resolution = 0;  // faces
  std::string metric;     // mean_deg, p95_deg, max_deg, mean_err, p99_err, shader_build
  double value = 0, ms = 0;
};

struct StudyOptions {
  bool quick = false;                                // fewer resolutions, smaller images
  std::function<void(const std::string&)> progress;  // called after each step
};

struct StudyImage {
  std::vector<unsigned char> rgb;  // rows from the bottom
  double frame_ms = 0, build_ms = 0;
};
// How the study asks for a render: meshlit's shaders, the lighting in the application (cpu), or
// VTK's stock mapper with its own lighting (the peer: its frame time only).
enum class StudyPipeline { shader, cpu, stock };
// Renders `mesh` under `scene` (its size, camera, shading) with `samples` multisamples.
using StudyRenderer = std::function<StudyImage(const LoadedMesh& mesh, const Scene& scene,
                                               int samples, StudyPipeline pipeline)>;

struct HeatMap {
  std::string name;           // "tight-highlight-gouraud"
  std::vector<double> error;  // per pixel, 8-bit units; -1 outside the silhouette
  int width = 0, height = 0;
};

struct ImageScene {
  const char* name;
  const char* json;
};
extern const ImageScene kStudyScenes[3];

// Steps the study will report through `progress`.
int study_steps(bool quick);

void study_normals(const StudyOptions& o, std::vector<StudyRow>& rows);
// What robustness costs: the naive cross product, the origin-based Newell sum and the naive
// cross in float beside meshlit's cross and Newell (FaceNormalMethod), on hard single polygons
// (a needle far from the origin, a polygon at 1e+-30 and 1e+-200, near-collinear edges) and an
// ordinary triangle: the angle to the exact normal (exact_newell_unit) in degrees, NaN where
// the form loses the normal (zero, NaN or infinite), and the time per million faces, every
// form timed in this run on the same faces writing one unit normal per face.
void study_robustness(const StudyOptions& o, std::vector<StudyRow>& rows);
void study_images(const StudyOptions& o, const StudyRenderer& render, std::vector<StudyRow>& rows,
                  std::vector<HeatMap>& heat);

// Mean and 99th percentile of the largest channel error, 8-bit units, over the pixels fully
// inside the exact silhouette (coverage 1); per_pixel (optional) gets each pixel's, -1 outside.
std::pair<double, double> image_error(const std::vector<unsigned char>& rgb,
                                      const ExactImage& exact, std::vector<double>* per_pixel);

// The exact Newell vector sum p_i x p_(i+1) of the polygon p[0..n-1] as the double points
// are, computed without rounding (each product split exactly by fma, the sums by error-free
// transformations) and rounded once at the end, to a unit vector; zero where it is exactly zero.
// For n = 3 it is the exact (p1 - p0) x (p2 - p0). Throws std::domain_error for a coordinate
// that is not finite, or so much smaller than the polygon's largest that a product could underflow.
Vec3d exact_newell_unit(const Vec3d* p, std::size_t n);

// A row's choice as the CSV's columns, each part of the choice named ("" where it does not
// apply: no shading in the normals study, no weighting for flat shading). highlight is always
// named where something is shaded by meshlit. implementation: "meshlit", "meshlit (lighting on
// the cpu)", a peer's name, or "naive" for the textbook forms of the robustness study.
struct ChoiceColumns {
  std::string shading, highlight, face, weighting, precision, crease, samples, implementation;
};
// Throws std::invalid_argument for a choice the study does not make (so none is written blank).
ChoiceColumns choice_columns(const std::string& study, const std::string& choice);
// The CSV: study, the columns above, subject, faces, metric, value, ms.
std::string study_csv(const std::vector<StudyRow>& rows);

// The points of `pts` (time, error) that no other point beats in both, by increasing time.
std::vector<std::pair<double, double>> pareto_front(std::vector<std::pair<double, double>> pts);

// The Markdown report: the tables and the plain-words findings, all from `rows`. `figures` is
// the folder of the CSV and PNGs as the report should link it.
std::string study_report(const std::vector<StudyRow>& rows, const std::string& command,
                         double total_s, const std::string& figures);

}  // namespace meshlit
