#pragma once
// Private to meshlit::lighting (it has VTK in it): the polydata mapper that hands flat shading
// its per-face values. VTK 9.1's own mapper does the same for cell normals and scalars (a
// texture buffer read by gl_PrimitiveID); this one does it for any float array, so that a
// flat-shaded mesh keeps its shared vertices instead of one vertex per face corner.

#include <map>
#include <vector>

#include <vtkOpenGLPolyDataMapper.h>

#include "meshio/normals.hpp"

class vtkCellArray;
class vtkFloatArray;
class vtkOpenGLBufferObject;
class vtkTextureObject;

namespace meshlit {

// True when `polys` holds triangles only, in 32-bit storage: their connectivity is then the
// index buffer as it is (FaceValuesMapper::BuildIBO).
bool connectivity_is_triangle_list(vtkCellArray* polys);

// The input's cell data array (floats, 8 per drawn triangle, two RGBA texels) that becomes
// the texture buffer `meshlitFaceValues` (lighting/glsl/face_values.glsl says what it holds).
inline constexpr const char* kFaceValuesArray = "meshlitFaceValues";

// The most triangles flat shading can draw when the GL holds at most `max_texels` texels in a
// texture buffer (GL_MAX_TEXTURE_BUFFER_SIZE; two a triangle); 0 or less means none was
// reported (no context current) and takes llvmpipe's 2^27.
std::size_t flat_triangle_limit(long long max_texels);

// Fills `out` (named kFaceValuesArray) with each drawn triangle's values, the triangles in the
// order they are drawn: each face's fan from its first corner, faces in order.
void fill_face_values(const FaceTableView& table, const std::vector<Vec3d>& face_normals,
                      vtkFloatArray* out);

class FaceValuesMapper : public vtkOpenGLPolyDataMapper {
 public:
  static FaceValuesMapper* New();
  vtkTypeMacro(FaceValuesMapper, vtkOpenGLPolyDataMapper);
  void ReleaseGraphicsResources(vtkWindow* window) override;
  // Flat varyings from each triangle's first vertex (the polygon's own first) instead of GL's
  // last: flat shading lit per fragment starts its lit point there (shader.cpp). Off by
  // default: llvmpipe then orders a triangle's corners otherwise, and a pixel on an edge
  // between two triangles can go to the other one.
  void set_first_vertex_provokes(bool on) { first_vertex_provokes_ = on; }
  // Whether the last program VTK was to build failed to compile or link. VTK 9.1 dereferences
  // the missing program when the first build of a mapper fails (UpdateShaders), so the sources
  // are tried in VTK's shader cache first (VTK's own call then finds them there) and a failed
  // set is swapped for a blank program that draws nothing; the caller reports the failure.
  bool build_failed() const { return build_failed_; }

 protected:
  FaceValuesMapper();
  ~FaceValuesMapper() override;
  void BuildBufferObjects(vtkRenderer* ren, vtkActor* act) override;
  // For a surface of triangles (what SceneView::set_mesh makes), the index buffer is the
  // cells' connectivity uploaded as it is, every triangle kept; anything else is VTK's build.
  void BuildIBO(vtkRenderer* ren, vtkActor* act, vtkPolyData* poly) override;
  void BuildShaders(std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren,
                    vtkActor* act) override;
  void RenderPieceStart(vtkRenderer* ren, vtkActor* act) override;
  void RenderPieceFinish(vtkRenderer* ren, vtkActor* act) override;
  void SetMapperShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren,
                                 vtkActor* act) override;

 private:
  FaceValuesMapper(const FaceValuesMapper&) = delete;
  void operator=(const FaceValuesMapper&) = delete;
  vtkTextureObject* texture_ = nullptr;
  vtkOpenGLBufferObject* buffer_ = nullptr;
  bool have_values_ = false;
  bool first_vertex_provokes_ = false;
  bool build_failed_ = false;
};

}  // namespace meshlit
