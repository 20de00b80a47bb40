#include "lighting/face_values_mapper.hpp"

#include <algorithm>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLBufferObject.h>
#include <vtkOpenGLHelper.h>
#include <vtkOpenGLIndexBufferObject.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLShaderCache.h>
#include <vtkShader.h>
#include <vtkSmartPointer.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkShaderProgram.h>
#include <vtkTextureObject.h>
#include <vtkTypeInt32Array.h>
#include <vtk_glew.h>

namespace meshlit {

std::size_t flat_triangle_limit(long long max_texels) {
  const long long texels = max_texels > 0 ? max_texels : (1ll << 27);
  return std::size_t(texels / 2);
}

void fill_face_values(const FaceTableView& table, const std::vector<Vec3d>& face_normals,
                      vtkFloatArray* out) {
  std::size_t triangles = 0;
  for (std::size_t face = 0; face < table.face_count(); ++face)
    triangles += table.face_start[face + 1] - table.face_start[face] - 2;
  out->SetName(kFaceValuesArray);
  out->SetNumberOfComponents(8);
  out->SetNumberOfTuples(vtkIdType(triangles));
  float* fv = out->GetPointer(0);
  for (std::size_t face = 0; face < table.face_count(); ++face) {
    const std::uint32_t b = table.face_start[face], e = table.face_start[face + 1];
    const Vec3d& first = table.points[table.corner_vertex[b]];
    Vec3d sum(0);  // relative to the first vertex: exact for a face far from the origin
    for (std::uint32_t c = b; c < e; ++c) sum += table.points[table.corner_vertex[c]] - first;
    const Vec3d d = sum / double(e - b);  // not (first + mean) - first: that rounds at |first|
    const Vec3d& n = face_normals[face];
    const float value[8] = {float(n[0]), float(n[1]), float(n[2]), 0.f,
                            float(d[0]), float(d[1]), float(d[2]), 0.f};
    for (std::uint32_t c = b + 1; c + 1 < e; ++c, fv += 8) std::copy(value, value + 8, fv);
  }
}

vtkStandardNewMacro(FaceValuesMapper);

FaceValuesMapper::FaceValuesMapper()
    : texture_(vtkTextureObject::New()), buffer_(vtkOpenGLBufferObject::New()) {
  buffer_->SetType(vtkOpenGLBufferObject::TextureBuffer);
}

FaceValuesMapper::~FaceValuesMapper() {
  texture_->Delete();
  buffer_->Delete();
}

void FaceValuesMapper::ReleaseGraphicsResources(vtkWindow* window) {
  texture_->ReleaseGraphicsResources(window);
  buffer_->ReleaseGraphicsResources();
  have_values_ = false;
  vtkOpenGLPolyDataMapper::ReleaseGraphicsResources(window);
}

void FaceValuesMapper::BuildBufferObjects(vtkRenderer* ren, vtkActor* act) {
  vtkOpenGLPolyDataMapper::BuildBufferObjects(ren, act);
  vtkPolyData* poly = GetInput();
  vtkFloatArray* values =
      poly ? vtkFloatArray::SafeDownCast(poly->GetCellData()->GetArray(kFaceValuesArray)) : nullptr;
  auto* window = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
  have_values_ = values && values->GetNumberOfValues() >= 4;
  if (!have_values_) {
    // A mode without per-face values keeps no copy of the last mesh's on the GPU.
    texture_->ReleaseGraphicsResources(window);
    buffer_->ReleaseGraphicsResources();
    return;
  }
  texture_->SetContext(window);
  buffer_->Upload(values->GetPointer(0), std::size_t(values->GetNumberOfValues()),
                  vtkOpenGLBufferObject::TextureBuffer);
  texture_->CreateTextureBuffer(unsigned(values->GetNumberOfValues() / 4), 4, VTK_FLOAT, buffer_);
}

bool connectivity_is_triangle_list(vtkCellArray* polys) {
  if (!polys || polys->IsStorage64Bit()) return false;
  vtkTypeInt32Array* offsets = polys->GetOffsetsArray32();
  const vtkIdType cells = polys->GetNumberOfCells();
  if (polys->GetNumberOfConnectivityIds() != 3 * cells) return false;
  const std::int32_t* off = offsets->GetPointer(0);
  for (vtkIdType c = 0; c <= cells; ++c)
    if (off[c] != 3 * c) return false;
  return true;
}

// VTK's build walks the cells into a fresh vector that grows by doubling (about 28 MB written
// at 1M faces, all of it page faults, for a 12 MB buffer) and leaves out each triangle two of
// whose corners lie at one point. Leaving one out renumbers gl_PrimitiveID for every triangle
// after it, and flat shading reads each triangle's values by that ID: a face after a sliver
// was lit with its neighbour's normal. Here every triangle is kept; one of zero area covers no
// pixel, so nothing else in the image changes.
void FaceValuesMapper::BuildIBO(vtkRenderer* ren, vtkActor* act, vtkPolyData* poly) {
  vtkProperty* prop = act->GetProperty();
  vtkCellArray* polys = poly->GetPolys();
  const bool plain = prop->GetRepresentation() == VTK_SURFACE && !prop->GetEdgeVisibility() &&
                     !prop->GetVertexVisibility() && poly->GetNumberOfVerts() == 0 &&
                     poly->GetNumberOfLines() == 0 && poly->GetNumberOfStrips() == 0 &&
                     connectivity_is_triangle_list(polys);
  if (!plain) {
    vtkOpenGLPolyDataMapper::BuildIBO(ren, act, poly);
    return;
  }
  // Rebuilt when the cells change; never taken for VTK's own build's state, or it for this one.
  TempState.Clear();
  TempState.Append(polys->GetNumberOfCells() ? polys->GetMTime() : 0, "prim2 mtime");
  TempState.Append(polys, "meshlit's triangle list");
  if (!(IBOBuildState != TempState)) return;
  IBOBuildState = TempState;
  EdgeValues.clear();
  Primitives[PrimitivePoints].IBO->IndexCount = 0;
  Primitives[PrimitiveLines].IBO->IndexCount = 0;
  Primitives[PrimitiveTriStrips].IBO->IndexCount = 0;
  vtkOpenGLIndexBufferObject* tris = Primitives[PrimitiveTris].IBO;
  const std::size_t n = std::size_t(polys->GetNumberOfConnectivityIds());
  if (n == 0) {
    tris->IndexCount = 0;
    return;
  }
  static_assert(sizeof(std::int32_t) == sizeof(unsigned int));
  tris->Upload(reinterpret_cast<const unsigned int*>(polys->GetConnectivityArray32()->GetPointer(0)),
               n, vtkOpenGLBufferObject::ElementArrayBuffer);
  tris->IndexCount = n;
}

void FaceValuesMapper::BuildShaders(std::map<vtkShader::Type, vtkShader*> shaders,
                                    vtkRenderer* ren, vtkActor* act) {
  vtkOpenGLPolyDataMapper::BuildShaders(shaders, ren, act);
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  // The cache rewrites the sources it is given (its own substitutions, the outputs counted
  // from gl_FragData): it gets copies, and VTK's call then rewrites the originals the same way
  // and finds the program by them.
  std::map<vtkShader::Type, vtkShader*> copies;
  std::vector<vtkSmartPointer<vtkShader>> kept;
  for (const auto& [type, shader] : shaders) {
    kept.push_back(vtkSmartPointer<vtkShader>::New());
    kept.back()->SetType(type);
    kept.back()->SetSource(shader->GetSource());
    copies[type] = kept.back();
  }
  build_failed_ = window && !window->GetShaderCache()->ReadyShaderProgram(copies);
  if (!build_failed_) return;
  shaders[vtkShader::Vertex]->SetSource(
      "//VTK::System::Dec\nin vec4 vertexMC;\nuniform mat4 MCDCMatrix;\n"
      "void main() { gl_Position = MCDCMatrix * vertexMC; }\n");
  shaders[vtkShader::Geometry]->SetSource("");
  shaders[vtkShader::Fragment]->SetSource(
      "//VTK::System::Dec\n//VTK::Output::Dec\nvoid main() { gl_FragData[0] = vec4(0.0); }\n");
}

void FaceValuesMapper::RenderPieceStart(vtkRenderer* ren, vtkActor* act) {
  vtkOpenGLPolyDataMapper::RenderPieceStart(ren, act);  // builds the buffers when stale
  if (have_values_) texture_->Activate();
  // VTK does not track this state: it is put back to GL's default (the last) after the draw.
  if (first_vertex_provokes_) glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);
}

void FaceValuesMapper::RenderPieceFinish(vtkRenderer* ren, vtkActor* act) {
  if (have_values_) texture_->Deactivate();
  if (first_vertex_provokes_) glProvokingVertex(GL_LAST_VERTEX_CONVENTION);
  vtkOpenGLPolyDataMapper::RenderPieceFinish(ren, act);
}

void FaceValuesMapper::SetMapperShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren,
                                                 vtkActor* act) {
  vtkOpenGLPolyDataMapper::SetMapperShaderParameters(cellBO, ren, act);
  if (have_values_ && cellBO.Program->IsUniformUsed("meshlitFaceValues"))
    cellBO.Program->SetUniformi("meshlitFaceValues", texture_->GetTextureUnit());
}

}  // namespace meshlit
