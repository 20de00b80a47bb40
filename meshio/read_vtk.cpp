// VTK's .vtp and legacy .vtk polydata, through VTK's own readers. The only meshio file that
// includes VTK, so the rest of meshio builds and links without it.

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <string>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkStringOutputWindow.h>
#include <vtkXMLPolyDataReader.h>

#include "meshio/builder.hpp"
#include "meshio/read.hpp"
#include "meshio/vtk_check.hpp"

namespace meshlit::detail {
namespace {

// VTK reports read errors through its error events (and vtkOutputWindow, which we silence).
struct ErrorCatcher {
  std::string first;
  static void on_error(vtkObject*, unsigned long, void* self, void* call_data) {
    auto* me = static_cast<ErrorCatcher*>(self);
    if (me->first.empty() && call_data) {
      std::string s = static_cast<const char*>(call_data);
      // VTK prefixes "ERROR: In file, line N\nclass (ptr): "; keep the last line.
      while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
      const std::size_t nl = s.find_last_of('\n');
      me->first = nl == std::string::npos ? s : s.substr(nl + 1);
      // "vtkXMLPolyDataReader (0x5560...): ..." : the address means nothing to a user.
      const std::size_t open = me->first.find(" (0x");
      const std::size_t close = open == std::string::npos ? open : me->first.find("): ", open);
      if (close != std::string::npos) me->first.erase(open, close + 1 - open);
    }
  }
};

}  // namespace

void read_vtk_polydata(const std::string& path, bool xml, MeshBuilder& b) {
  // VTK reads the bytes, never the path: only a regular file's bytes get this far.
  read_vtk_bytes(read_file_bytes(path), xml, b);
}

void read_vtk_bytes(const std::string& bytes, bool xml, MeshBuilder& b) {
  const std::string& path = b.path();
  std::string legacy, patched;
  if (xml) {
    patched = check_vtp(bytes, path);
  } else {
    legacy = check_legacy_vtk(bytes, path);
    if (legacy.size() > std::size_t(std::numeric_limits<int>::max()))
      throw InputError(path, "", "a legacy VTK file of 2 GiB or more (VTK 9.1 reads at most 2 GiB from memory)");
  }
  // Errors reach the observer; anything VTK would print goes to a string window meanwhile.
  ErrorCatcher errors;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(&ErrorCatcher::on_error);
  cb->SetClientData(&errors);
  vtkSmartPointer<vtkOutputWindow> previous = vtkOutputWindow::GetInstance();
  vtkNew<vtkStringOutputWindow> quiet;
  vtkOutputWindow::SetInstance(quiet);
  // The XML parser also logs straight to stderr through vtkLogger: quiet that too, so that the
  // user sees the one line the InputError makes.
  const vtkLogger::Verbosity was = vtkLogger::GetCurrentVerbosityCutoff();
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  struct Restore {
    vtkOutputWindow* w;
    vtkLogger::Verbosity v;
    ~Restore() {
      vtkOutputWindow::SetInstance(w);
      vtkLogger::SetStderrVerbosity(v);
    }
  } restore{previous, was};
  vtkPolyData* pd = nullptr;
  vtkNew<vtkXMLPolyDataReader> xml_reader;
  vtkNew<vtkPolyDataReader> legacy_reader;
  if (xml) {
    xml_reader->AddObserver(vtkCommand::ErrorEvent, cb);
    xml_reader->ReadFromInputStringOn();
    xml_reader->SetInputString(patched.empty() ? bytes : patched);
    xml_reader->Update();
    pd = xml_reader->GetOutput();
  } else {
    legacy_reader->AddObserver(vtkCommand::ErrorEvent, cb);
    legacy_reader->ReadFromInputStringOn();
    legacy_reader->SetBinaryInputString(legacy.data(), static_cast<int>(legacy.size()));
    const bool is_polydata = legacy_reader->IsFilePolyData();
    if (!is_polydata)
      throw InputError(path, "header",
                       errors.first.empty()
                           ? "not a legacy VTK POLYDATA file"
                           : "not readable as VTK polydata (" + errors.first + ")");
    legacy_reader->Update();
    pd = legacy_reader->GetOutput();
  }
  if (!errors.first.empty())
    throw InputError(path, "", "VTK could not read it (" + errors.first + ")");
  if (!pd || !pd->GetPoints() || pd->GetNumberOfPoints() == 0)
    throw InputError(path, "", "no points: the mesh is empty");

  vtkPoints* pts = pd->GetPoints();
  const vtkIdType nv = pts->GetNumberOfPoints();
  b.reserve(std::size_t(nv), std::size_t(pd->GetNumberOfPolys() + pd->GetNumberOfStrips()));
  double p[3];
  for (vtkIdType i = 0; i < nv; ++i) {
    pts->GetPoint(i, p);
    b.add_vertex(p[0], p[1], p[2], Place{0, std::size_t(i), "point"});
  }
  // The point normals (legacy NORMALS, a .vtp's active PointData Normals) are the file's vertex
  // normals: each face corner gets its point's, as PLY's per-vertex normals are given, so that
  // a copy of a vertex keeps its normal too.
  vtkDataArray* normals = pd->GetPointData() ? pd->GetPointData()->GetNormals() : nullptr;
  if (normals && (normals->GetNumberOfComponents() != 3 || normals->GetNumberOfTuples() < nv))
    normals = nullptr;
  std::vector<std::uint32_t> idx;
  std::vector<Vec3d> fn;
  auto copy_ids = [&](vtkIdType n, const vtkIdType* ids, const Place& place) {
    idx.resize(std::size_t(n));
    fn.resize(normals ? std::size_t(n) : 0);
    for (vtkIdType k = 0; k < n; ++k) {
      if (ids[k] < 0 || ids[k] >= nv) b.bad_index(ids[k], place);
      idx[std::size_t(k)] = static_cast<std::uint32_t>(ids[k]);
      if (normals) {
        double t[3];
        normals->GetTuple(ids[k], t);
        fn[std::size_t(k)] = Vec3d(t[0], t[1], t[2]);
      }
    }
  };
  auto corner_normals = [&]() { return normals ? fn.data() : nullptr; };
  vtkIdType n;
  const vtkIdType* ids;
  std::size_t cell = 0;
  vtkCellArray* polys = pd->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(n, ids); ++cell) {
    copy_ids(n, ids, Place{0, cell, "polygon"});
    b.add_face(idx.data(), idx.size(), Place{0, cell, "polygon"}, corner_normals());
  }
  // Strips have no polygon form: each becomes its triangles, alternating the winding back.
  vtkCellArray* strips = pd->GetStrips();
  std::size_t strip = 0;
  for (strips->InitTraversal(); strips->GetNextCell(n, ids); ++strip) {
    for (vtkIdType k = 0; k + 2 < n; ++k) {
      const vtkIdType tri[3] = {ids[k], ids[k + 1 + (k & 1)], ids[k + 2 - (k & 1)]};
      copy_ids(3, tri, Place{0, strip, "strip"});
      b.add_face(idx.data(), 3, Place{0, strip, "strip"}, corner_normals());
    }
    ++b.report().triangle_strips_split;
    b.note("strip " + std::to_string(strip) + ": " + std::to_string(std::max<vtkIdType>(n - 2, 0)) +
           " triangles");
  }
  const vtkIdType skipped = pd->GetNumberOfVerts() + pd->GetNumberOfLines();
  if (skipped > 0)
    b.note(std::to_string(skipped) + " vertex and line cells ignored (they have no surface)");
}

}  // namespace meshlit::detail
