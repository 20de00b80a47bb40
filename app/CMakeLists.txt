# The commands. Each is a thin main over the libraries; errors become exit codes in
# tool_main.hpp.
foreach(tool info normals gen)
  add_executable(meshlit-${tool} meshlit_${tool}.cpp)
  target_link_libraries(meshlit-${tool} PRIVATE meshlit::meshio CLI11::CLI11 nlohmann_json::nlohmann_json meshlit_warnings)
  target_include_directories(meshlit-${tool} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()

add_executable(meshlit-bench meshlit_bench.cpp bench_normals.cpp bench_load.cpp bench_render.cpp
  bench_overlays.cpp bench_pipeline.cpp bench_batch.cpp offscreen_osmesa.cpp)
set_target_properties(meshlit-bench PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(meshlit-bench PRIVATE OSMesa meshlit::lighting meshlit::meshio CLI11::CLI11
  nlohmann_json::nlohmann_json VTK::FiltersCore VTK::IOPLY VTK::IOGeometry VTK::IOImage VTK::CommonDataModel
  VTK::RenderingOpenGL2 VTK::RenderingCore meshlit_warnings ${CMAKE_DL_LIBS})
target_include_directories(meshlit-bench PRIVATE ${PROJECT_SOURCE_DIR})
vtk_module_autoinit(TARGETS meshlit-bench MODULES VTK::RenderingOpenGL2)

# meshlit-shot renders through OSMesa: libOSMesa comes before VTK on the link line, and the
# executable exports the GLX/GLEW entry points of offscreen_osmesa.cpp (ENABLE_EXPORTS).
add_executable(meshlit-shot meshlit_shot.cpp shot_item.cpp shot_batch.cpp pages.cpp offscreen_osmesa.cpp)
set_target_properties(meshlit-shot PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(meshlit-shot PRIVATE OSMesa meshlit::lighting meshlit::meshio CLI11::CLI11
  nlohmann_json::nlohmann_json VTK::RenderingOpenGL2 VTK::RenderingCore VTK::IOImage
  VTK::CommonDataModel meshlit_warnings ${CMAKE_DL_LIBS})
target_include_directories(meshlit-shot PRIVATE ${PROJECT_SOURCE_DIR})
vtk_module_autoinit(TARGETS meshlit-shot MODULES VTK::RenderingOpenGL2)

# The desktop app: Qt 5 Widgets and VTK's QVTKOpenGLNativeWidget on X11 OpenGL. Never the
# OSMesa glue.
find_package(Qt5 REQUIRED COMPONENTS Widgets)
find_package(VTK REQUIRED COMPONENTS GUISupportQt)
# The window and its panels, a library so that the app's Qt tests drive the very same code.
add_library(meshlit_app_ui STATIC main_window.cpp main_window_keys.cpp main_window.hpp scene_panel.cpp
  scene_panel.hpp diagnostics_panel.cpp diagnostics_panel.hpp)
set_target_properties(meshlit_app_ui PROPERTIES AUTOMOC ON)
target_link_libraries(meshlit_app_ui PUBLIC meshlit::lighting meshlit::meshio Qt5::Widgets VTK::GUISupportQt
  VTK::RenderingOpenGL2 VTK::RenderingCore VTK::InteractionStyle VTK::FiltersSources VTK::FiltersCore
  PRIVATE meshlit_warnings)
target_include_directories(meshlit_app_ui PUBLIC ${PROJECT_SOURCE_DIR})
add_executable(meshlit meshlit_app.cpp)
target_link_libraries(meshlit PRIVATE meshlit_app_ui meshlit_warnings)
vtk_module_autoinit(TARGETS meshlit MODULES VTK::RenderingOpenGL2 VTK::GUISupportQt VTK::InteractionStyle)

# meshlit-study renders through OSMesa too (the same glue, exported), and draws its plots with
# VTK's charts offscreen.
add_executable(meshlit-study meshlit_study.cpp offscreen_osmesa.cpp)
set_target_properties(meshlit-study PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(meshlit-study PRIVATE OSMesa meshlit::lighting meshlit::meshio CLI11::CLI11
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContextOpenGL2 VTK::RenderingOpenGL2 VTK::RenderingCore
  VTK::IOImage VTK::CommonDataModel VTK::RenderingFreeType VTK::InteractionStyle VTK::FiltersCore meshlit_warnings
  ${CMAKE_DL_LIBS})
target_include_directories(meshlit-study PRIVATE ${PROJECT_SOURCE_DIR})
vtk_module_autoinit(TARGETS meshlit-study MODULES VTK::RenderingOpenGL2 VTK::RenderingContextOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
