// meshlit-bench normals: every face method x vertex weighting x precision (and creases) on a
// torus with exact normals, timed beside OpenMesh's update_normals, vtkPolyDataNormals, a plain
// flat-array loop and a memcpy of the same bytes, all in one run.

#include <array>
#include <cstdio>
#include <cstring>
#include <string>

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <nlohmann/json.hpp>

#include "app/bench.hpp"
#include "app/bench_timer.hpp"
#include "meshio/generators.hpp"
#include "meshio/normal_error.hpp"
#include "meshio/normals.hpp"
#include "meshio/read.hpp"

namespace meshlit {
namespace {

struct Row {
  std::string name;
  Timing t;
  AngleStats err;
  bool has_err = false;
};

// The reachable reference: one pass over float positions and a flat triangle index array,
// cross products scattered into the vertices, then normalized. No robustness at all.
void flat_loop(const std::vector<float>& pos, const std::vector<std::uint32_t>& tri,
               std::vector<float>& out) {
  std::fill(out.begin(), out.end(), 0.f);
  for (std::size_t i = 0; i < tri.size(); i += 3) {
    const float* a = &pos[3 * tri[i]];
    const float* b = &pos[3 * tri[i + 1]];
    const float* c = &pos[3 * tri[i + 2]];
    const float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0)
      for (float& x : n) x /= len;
    for (int k = 0; k < 3; ++k) {
      float* o = &out[3 * tri[i + std::size_t(k)]];
      o[0] += n[0];
      o[1] += n[1];
      o[2] += n[2];
    }
  }
  for (std::size_t v = 0; v < out.size(); v += 3) {
    const float len =
        std::sqrt(out[v] * out[v] + out[v + 1] * out[v + 1] + out[v + 2] * out[v + 2]);
    if (len > 0)
      for (int k = 0; k < 3; ++k) out[v + std::size_t(k)] /= len;
  }
}

}  // namespace

int bench_normals(const BenchOptions& o) {
  const int res = resolution_for_faces(Surface::torus, o.faces);
  ExactSurface surf = make_surface({Surface::torus, res, o.irregular, 1});
  const Mesh& mesh = surf.mesh;
  const std::size_t nf = mesh.n_faces(), nv = mesh.n_vertices();
  std::vector<Row> rows;
  auto emit = [&](const Row& r, const nlohmann::json& extra) {
    rows.push_back(r);
    if (!o.json) return;
    nlohmann::json j = {{"bench", "normals"},  {"case", r.name},
                        {"faces", nf},         {"vertices", nv},
                        {"ms", r.t.median_ms}, {"min_ms", r.t.min_ms},
                        {"runs", r.t.runs},    {"faces_per_s", double(nf) / (r.t.median_ms / 1e3)}};
    if (r.has_err) {
      j["mean_deg"] = r.err.mean_degrees;
      j["p95_deg"] = r.err.p95_degrees;
      j["max_deg"] = r.err.max_degrees;
    }
    if (extra.is_object()) j.update(extra);
    std::printf("%s\n", j.dump().c_str());
  };

  // The index cache the renderer keeps, built once from the mesh.
  FaceTable table;
  const Timing t_table = time_it(o.runs, [&] { table = face_table(mesh); });
  emit({"face_table", t_table, {}, false}, {});
  // The table from the record a reader keeps while it builds the mesh (LoadedMesh::face_start,
  // corner_vertex): copied (face_table), or viewed where it lies (recorded_face_table, the
  // renderer's way since this stop: its cost is the extent's pass over the points).
  double t_record = 0, t_view = 0;
  {
    std::vector<std::array<double, 3>> p(nv);
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) p[v][std::size_t(k)] = table.points[v][k];
    std::vector<std::vector<int>> f(nf);
    for (std::size_t i = 0; i < nf; ++i)
      for (std::uint32_t c = table.face_start[i]; c < table.face_start[i + 1]; ++c)
        f[i].push_back(int(table.corner_vertex[c]));
    const LoadedMesh read = mesh_from_polygons(p, f, "torus");
    FaceTable from_record;
    const Timing t = time_it(o.runs, [&] { from_record = face_table(read); });
    t_record = t.median_ms;
    emit({"face_table(reader's record)", t, {}, false}, {});
    FaceTableView view;
    const Timing tv = time_it(o.runs, [&] { recorded_face_table(read, view); });
    t_view = tv.median_ms;
    emit({"recorded_face_table(a view)", tv, {}, false}, {});
  }
  FaceTable table_adj;
  const Timing t_table_adj = time_it(o.runs, [&] { table_adj = face_table(mesh, true); });
  emit({"face_table+adjacency", t_table_adj, {}, false}, {});

  double newell_uniform_double = 0, newell_uniform_double_2t = 0;
  for (FaceNormalMethod fm : {FaceNormalMethod::newell, FaceNormalMethod::cross})
    for (VertexWeighting w : {VertexWeighting::uniform, VertexWeighting::area,
                              VertexWeighting::angle, VertexWeighting::max})
      for (bool single : {false, true})
        for (double crease : {180.0, 30.0, -2.0}) {
          // -2: no creases, two threads
          const int threads = crease == -2 ? 2 : 1;
          if (crease == -2)
            crease = 180;
          else if (crease < 180 && fm == FaceNormalMethod::cross)
            continue;
          const NormalOptions no{fm, w, crease, threads};
          const std::string name = std::string(to_string(fm)) + "+" + to_string(w) + "+" +
                                   (single ? "float" : "double") +
                                   (crease < 180 ? "+crease30" : "") +
                                   (threads == 2 ? "+2threads" : "");
          if (!o.only.empty() && name.find(o.only) == std::string::npos) continue;
          const FaceTable& t = crease < 180 ? table_adj : table;
          Row r;
          r.name = name;
          r.has_err = true;
          if (single) {
            Normals<float> n;
            r.t = time_it(o.runs, [&] { compute_normals(t, no, n); });
            std::vector<Vec3f> per_vertex(nv);
            for (std::size_t v = 0; v < nv; ++v) per_vertex[v] = n.vertex[v];
            r.err = angle_error(per_vertex, surf.normals);
          } else {
            Normals<double> n;
            r.t = time_it(o.runs, [&] { compute_normals(t, no, n); });
            std::vector<Vec3d> per_vertex(nv);
            for (std::size_t v = 0; v < nv; ++v) per_vertex[v] = n.vertex[v];
            r.err = angle_error(per_vertex, surf.normals);
          }
          if (fm == FaceNormalMethod::newell && w == VertexWeighting::uniform && !single &&
              crease == 180 && threads == 1)
            newell_uniform_double = r.t.median_ms;
          if (fm == FaceNormalMethod::newell && w == VertexWeighting::uniform && !single &&
              threads == 2)
            newell_uniform_double_2t = r.t.median_ms;
          emit(r, {{"face_method", to_string(fm)},
                   {"weighting", to_string(w)},
                   {"precision", single ? "float" : "double"},
                   {"crease_deg", crease},
                   {"threads", threads}});
        }

  // The renderer's call for Gouraud and Phong: vertex normals only (no face normal kept).
  double vertex_only = 0, vertex_only_2t = 0;
  for (int threads : {1, 2}) {
    NormalOptions no{FaceNormalMethod::newell, VertexWeighting::uniform, 180, threads};
    no.face_normals = false;
    const std::string name =
        std::string("newell+uniform+double") + (threads == 2 ? "+2threads" : "") + "+vertex_only";
    if (!o.only.empty() && name.find(o.only) == std::string::npos) continue;
    Normals<double> n;
    Row r{name, time_it(o.runs, [&] { compute_normals(table, no, n); }), {}, true};
    std::vector<Vec3d> per_vertex(n.vertex.begin(), n.vertex.end());
    r.err = angle_error(per_vertex, surf.normals);
    (threads == 2 ? vertex_only_2t : vertex_only) = r.t.median_ms;
    emit(r, {{"face_method", "newell"}, {"weighting", "uniform"}, {"precision", "double"},
             {"crease_deg", 180}, {"threads", threads}, {"face_normals", false}});
  }

  // Peer: OpenMesh's update_normals on a float triangle mesh (uniform: the sum of unit face
  // normals), the form most OpenMesh users have.
  {
    OpenMesh::TriMesh_ArrayKernelT<> om;
    om.reserve(nv, nf * 3 / 2, nf);
    for (std::size_t v = 0; v < nv; ++v) {
      const Vec3d& p = mesh.point(Mesh::VertexHandle(int(v)));
      om.add_vertex(OpenMesh::Vec3f(float(p[0]), float(p[1]), float(p[2])));
    }
    for (std::size_t f = 0; f < nf; ++f) {
      const std::uint32_t b = table.face_start[f];
      om.add_face(OpenMesh::VertexHandle(int(table.corner_vertex[b])),
                  OpenMesh::VertexHandle(int(table.corner_vertex[b + 1])),
                  OpenMesh::VertexHandle(int(table.corner_vertex[b + 2])));
    }
    om.request_face_normals();
    om.request_vertex_normals();
    Row r{
        "openmesh_update_normals(float)", time_it(o.runs, [&] { om.update_normals(); }), {}, true};
    std::vector<Vec3f> vn(nv);
    for (std::size_t v = 0; v < nv; ++v) vn[v] = om.normal(OpenMesh::VertexHandle(int(v)));
    r.err = angle_error(vn, surf.normals);
    emit(r, {{"peer", true}});
  }
  // Peer: the same on meshlit's own double polygon mesh.
  {
    Mesh copy = mesh;
    copy.request_face_normals();
    copy.request_vertex_normals();
    Row r{"openmesh_update_normals(double,poly)",
          time_it(o.runs, [&] { copy.update_normals(); }),
          {},
          true};
    std::vector<Vec3d> vn(nv);
    for (std::size_t v = 0; v < nv; ++v) vn[v] = copy.normal(Mesh::VertexHandle(int(v)));
    r.err = angle_error(vn, surf.normals);
    emit(r, {{"peer", true}});
  }
  // Peer: vtkPolyDataNormals, splitting and consistency off (point normals only).
  std::vector<float> pos(3 * nv);
  std::vector<std::uint32_t> tri(3 * nf);
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) pos[3 * v + std::size_t(k)] = float(table.points[v][k]);
  for (std::size_t i = 0; i < tri.size(); ++i) tri[i] = table.corner_vertex[i];
  {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToFloat();
    pts->SetNumberOfPoints(vtkIdType(nv));
    for (std::size_t v = 0; v < nv; ++v) pts->SetPoint(vtkIdType(v), &table.points[v][0]);
    vtkNew<vtkCellArray> polys;
    for (std::size_t f = 0; f < nf; ++f) {
      const vtkIdType ids[3] = {tri[3 * f], tri[3 * f + 1], tri[3 * f + 2]};
      polys->InsertNextCell(3, ids);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(polys);
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(pd);
    normals->SplittingOff();
    normals->ConsistencyOff();
    normals->AutoOrientNormalsOff();
    normals->ComputePointNormalsOn();
    normals->ComputeCellNormalsOff();
    Row r{"vtkPolyDataNormals",
          time_it(o.runs,
                  [&] {
                    normals->Modified();
                    normals->Update();
                  }),
          {},
          true};
    vtkDataArray* a = normals->GetOutput()->GetPointData()->GetNormals();
    std::vector<Vec3d> vn(nv);
    for (std::size_t v = 0; v < nv; ++v) a->GetTuple(vtkIdType(v), &vn[v][0]);
    r.err = angle_error(vn, surf.normals);
    emit(r, {{"peer", true}});
  }
  // The reachable reference and the floor.
  {
    std::vector<float> out(3 * nv);
    Row r{
        "flat_loop(float,1 thread)", time_it(o.runs, [&] { flat_loop(pos, tri, out); }), {}, true};
    std::vector<Vec3f> vn(nv);
    for (std::size_t v = 0; v < nv; ++v) vn[v] = Vec3f(out[3 * v], out[3 * v + 1], out[3 * v + 2]);
    r.err = angle_error(vn, surf.normals);
    emit(r, {{"reference", true}});
    const std::size_t bytes = pos.size() * 4 + tri.size() * 4 + out.size() * 4;
    std::vector<char> src(bytes, 1), dst(bytes);
    emit({"memcpy(same bytes)",
          time_it(o.runs, [&] { std::memcpy(dst.data(), src.data(), bytes); }),
          {},
          false},
         {{"bytes", bytes}});
  }

  if (!o.json) {
    std::printf("normals on a %s torus: %zu triangles, %zu vertices (median of %d runs)\n",
                o.irregular ? "irregular" : "regular", nf, nv, o.runs);
    std::printf("%-38s %9s %10s %11s %11s %11s\n", "case", "ms", "Mfaces/s", "mean deg", "p95 deg",
                "max deg");
    for (const Row& r : rows) {
      std::printf("%-38s %9.2f %10.1f", r.name.c_str(), r.t.median_ms,
                  double(nf) / r.t.median_ms / 1e3);
      if (r.has_err)
        std::printf(" %11.3g %11.3g %11.3g", r.err.mean_degrees, r.err.p95_degrees,
                    r.err.max_degrees);
      std::printf("\n");
    }
    auto find = [&](const std::string& n) {
      for (const Row& r : rows)
        if (r.name == n) return r.t.median_ms;
      return 0.0;
    };
    const double om = find("openmesh_update_normals(float)"), vtk = find("vtkPolyDataNormals"),
                 flat = find("flat_loop(float,1 thread)"), mc = find("memcpy(same bytes)");
    std::printf("\nratios (peer time / meshlit time; > 1 means meshlit is faster)\n");
    std::printf("  update_normals / (face_table + newell+uniform+double)  %.2f  (goal >= 2)\n",
                om / (t_table.median_ms + newell_uniform_double));
    std::printf("  update_normals / newell+uniform+double, table built    %.2f  (goal >= 3)\n",
                om / newell_uniform_double);
    std::printf("  update_normals / (reader's record + newell+uniform+double+2threads)  %.2f\n",
                om / (t_record + newell_uniform_double_2t));
    std::printf("  update_normals / (reader's record copied + newell+uniform+double+2threads+vertex_only)"
                "  %.2f\n",
                om / (t_record + vertex_only_2t));
    std::printf("  update_normals / (recorded view + newell+uniform+double+2threads+vertex_only)"
                "  %.2f  (the renderer's call; goal >= 2)\n",
                om / (t_view + vertex_only_2t));
    std::printf("  update_normals / newell+uniform+double+2threads+vertex_only, table built  %.2f"
                "  (goal >= 3)\n",
                om / vertex_only_2t);
    std::printf("  update_normals / newell+uniform+double+vertex_only, table built  %.2f  (1 thread)\n",
                om / vertex_only);
    std::printf("  vtkPolyDataNormals / newell+uniform+double             %.2f  (goal >= 10)\n",
                vtk / newell_uniform_double);
    std::printf("robust options against the flat loop (time / flat loop; goal <= 3)\n");
    for (const Row& r : rows)
      if (r.has_err && r.name.find('+') != std::string::npos)
        std::printf("  %-36s %.2f\n", r.name.c_str(), r.t.median_ms / flat);
    std::printf("  update_normals / newell+uniform+double+2threads, table built  %.2f\n",
                om / newell_uniform_double_2t);
    std::printf("  newell+uniform+double+2threads / memcpy  %.1f  (goal <= 4)\n",
                newell_uniform_double_2t / mc);
  }
  return 0;
}

}  // namespace meshlit
