# meshlit::lighting: the scene (structs, JSON), the lighting model on the CPU (GLM), the GLSL
# assembled per scene, and the thin VTK adapter that draws a scene (vtk_scene.cpp) and writes
# its images (vtk_image.cpp).

# The GLSL terms, embedded at build time as string constants (meshlit::glsl::<file name>).
file(GLOB glsl_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/glsl/*.glsl)
set(glsl_header ${CMAKE_CURRENT_BINARY_DIR}/generated/lighting/glsl_snippets.hpp)
set(glsl_text "#pragma once\n// Generated from lighting/glsl/*.glsl by lighting/CMakeLists.txt: do not edit.\nnamespace meshlit::glsl {\n")
foreach(f ${glsl_files})
  get_filename_component(name ${f} NAME_WE)
  file(READ ${f} body)
  string(APPEND glsl_text "inline constexpr const char* ${name} = R\"meshlit_glsl(${body})meshlit_glsl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
string(APPEND glsl_text "}  // namespace meshlit::glsl\n")
file(GENERATE OUTPUT ${glsl_header} CONTENT "${glsl_text}")

add_library(meshlit_lighting
  exact.cpp
  fold.cpp
  model.cpp
  mtl.cpp
  scene_json.cpp
  shader.cpp
  camera.cpp
  study.cpp
  study_report.cpp
  study_robustness.cpp
  vtk_image.cpp
  vtk_scene.cpp
  face_values_mapper.cpp
  vtk_probe.cpp
  overlays.cpp
)
add_library(meshlit::lighting ALIAS meshlit_lighting)
target_include_directories(meshlit_lighting PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(meshlit_lighting
  PUBLIC meshlit::meshio glm::glm
  PRIVATE nlohmann_json::nlohmann_json meshlit_warnings PNG::PNG
    VTK::RenderingCore VTK::RenderingOpenGL2 VTK::CommonDataModel VTK::CommonCore VTK::IOImage
    VTK::FiltersCore VTK::FiltersSources)
