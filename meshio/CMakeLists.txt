# meshlit::meshio: mesh files in and out, normals, mesh statistics, surface generators.
# Depends on OpenMesh; VTK only for its .vtp/.vtk readers (read_vtk.cpp), privately.
add_library(meshlit_meshio
  atomic_file.cpp
  builder.cpp
  bulk_build.cpp
  diagnostics.cpp
  errors.cpp
  face_adder.cpp
  generators.cpp
  info.cpp
  normal_error.cpp
  normals.cpp
  om_format.cpp
  orient.cpp
  read.cpp
  read_obj.cpp
  read_off.cpp
  read_om.cpp
  read_ply.cpp
  read_stl.cpp
  read_vtk.cpp
  vtk_check_legacy.cpp
  vtk_check_vtp.cpp
  teapot.cpp
  write.cpp
)
add_library(meshlit::meshio ALIAS meshlit_meshio)
# zlib: vtk_check_vtp.cpp decompresses a .vtp's cell offsets to bound what VTK will allocate.
find_package(ZLIB REQUIRED)
target_include_directories(meshlit_meshio PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meshlit_meshio
  PUBLIC OpenMeshCore Threads::Threads
  PRIVATE meshlit_warnings ZLIB::ZLIB VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)
