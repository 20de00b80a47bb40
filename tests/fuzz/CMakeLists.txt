# Fuzz targets (libFuzzer, clang only): cmake -DMESHLIT_FUZZ=ON with CC=clang CXX=clang++.
# The libraries are built with the same instrumentation (ASan + UBSan + fuzzer coverage);
# Debian's OpenMesh and VTK are not instrumented, so only meshlit's own code is explored.
foreach(format obj off ply stl)
  add_executable(fuzz_${format} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE MESHLIT_FUZZ_FORMAT="${format}")
  target_link_libraries(fuzz_${format} PRIVATE meshlit::meshio)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE meshlit::lighting)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
# .om through meshlit's own reader; legacy .vtk and .vtp through the checks in vtk_check_legacy.cpp and vtk_check_vtp.cpp
# and then VTK's readers (issue 10). They take bytes, as read_mesh_file hands them on.
add_executable(fuzz_om fuzz_om.cpp)
add_executable(fuzz_vtk fuzz_vtk.cpp)
add_executable(fuzz_vtp fuzz_vtk.cpp)
target_compile_definitions(fuzz_vtk PRIVATE MESHLIT_FUZZ_XML=0)
target_compile_definitions(fuzz_vtp PRIVATE MESHLIT_FUZZ_XML=1)
foreach(target fuzz_om fuzz_vtk fuzz_vtp)
  target_link_libraries(${target} PRIVATE meshlit::meshio)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
