# Unit tests (label "unit": no GL), and the commands run on real files (label "cli").
include(GoogleTest)

add_executable(meshio_tests normals_test.cpp read_test.cpp atomic_file_test.cpp file_lines_test.cpp
  bulk_build_test.cpp)
target_link_libraries(meshio_tests PRIVATE meshlit::meshio GTest::gtest_main meshlit_warnings)
target_compile_definitions(meshio_tests PRIVATE
  MESHLIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MESHLIT_SAMPLE_DATA="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(meshio_tests TEST_FILTER "-LargeInput.*" PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# Large inputs that a linear reader loads in well under a second (a quadratic one took minutes).
gtest_discover_tests(meshio_tests TEST_FILTER "LargeInput.*" PROPERTIES LABELS unit TIMEOUT 20 DISCOVERY_TIMEOUT 60)
# Memory running out inside a reader (its own program: it replaces operator new).
add_executable(out_of_memory_tests out_of_memory_test.cpp)
target_link_libraries(out_of_memory_tests PRIVATE meshlit::meshio GTest::gtest_main meshlit_warnings)
target_compile_definitions(out_of_memory_tests PRIVATE MESHLIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(out_of_memory_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# Where meshlit-shot's memory comes from (app/pages.hpp): one case a process, as it changes malloc.
add_executable(pages_tests pages_test.cpp ${PROJECT_SOURCE_DIR}/app/pages.cpp)
target_link_libraries(pages_tests PRIVATE GTest::gtest_main meshlit_warnings)
target_include_directories(pages_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(pages_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# Inspection measures and --orient (docs/inspection.md).
target_sources(meshio_tests PRIVATE inspect_test.cpp)

add_executable(lighting_tests scene_test.cpp model_test.cpp camera_unit_test.cpp study_test.cpp fold_test.cpp)
target_link_libraries(lighting_tests PRIVATE meshlit::lighting GTest::gtest_main meshlit_warnings)
# vtkCamera is the oracle of the elevation test (camera_unit_test.cpp).
target_link_libraries(lighting_tests PRIVATE VTK::RenderingCore)
# docs/scene.schema.json against the scene reader (keys, defaults, examples), and against data/scenes.
target_sources(lighting_tests PRIVATE schema_agreement_test.cpp)
target_link_libraries(lighting_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(lighting_tests PRIVATE MESHLIT_SCENE_SCHEMA="${PROJECT_SOURCE_DIR}/docs/scene.schema.json")
# Its test cases are made from the schema: a changed schema rebuilds the test and rediscovers them.
set_source_files_properties(schema_agreement_test.cpp PROPERTIES OBJECT_DEPENDS ${PROJECT_SOURCE_DIR}/docs/scene.schema.json)
gtest_discover_tests(lighting_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
add_test(NAME schema_validatesDataScenes COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/schema_test.py ${PROJECT_SOURCE_DIR}/docs/scene.schema.json ${PROJECT_SOURCE_DIR}/data/scenes)
set_tests_properties(schema_validatesDataScenes PROPERTIES LABELS unit)

# The commands, on real files, as a user runs them.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
file(GLOB samples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/meshes/*)
foreach(sample ${samples})
  get_filename_component(name ${sample} NAME)
  add_test(NAME info_sample_${name} COMMAND ${expect} 0 "" $<TARGET_FILE:meshlit-info> ${sample})
  set_tests_properties(info_sample_${name} PROPERTIES LABELS cli)
endforeach()
set(td ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(out ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME info_noArguments COMMAND ${expect} 2 "MESH is required" $<TARGET_FILE:meshlit-info>)
add_test(NAME info_unknownFlag COMMAND ${expect} 2 "--frobnicate" $<TARGET_FILE:meshlit-info> --frobnicate x.obj)
add_test(NAME info_help COMMAND ${expect} 0 "" $<TARGET_FILE:meshlit-info> --help)
add_test(NAME info_missingFile COMMAND ${expect} 3 "nowhere.obj: cannot open: No such file" $<TARGET_FILE:meshlit-info> ${td}/nowhere.obj)
add_test(NAME info_unknownExtension COMMAND ${expect} 3 "unknown mesh format '.xyz'" $<TARGET_FILE:meshlit-info> ${td}/../expect_exit.sh.xyz)
add_test(NAME normals_writesObjWithCreases COMMAND ${expect} 0 "" $<TARGET_FILE:meshlit-normals>
  ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj -o ${out}/cube-creased.obj --vertex-normals angle --crease 60)
add_test(NAME normals_badCrease COMMAND ${expect} 2 "--crease" $<TARGET_FILE:meshlit-normals>
  ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj -o ${out}/x.obj --crease 200)
add_test(NAME normals_badOutputFolder COMMAND ${expect} 1 "x.obj: cannot create: No such file or directory" $<TARGET_FILE:meshlit-normals>
  ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj -o ${out}/no/such/folder/x.obj)
add_test(NAME gen_badResolution COMMAND ${expect} 2 "resolution" $<TARGET_FILE:meshlit-gen> torus --resolution 1 -o ${out}/t.obj)
# meshlit-gen writes every format, and what it writes reads back.
foreach(ext obj ply off stl om)
  add_test(NAME gen_torusAs_${ext} COMMAND sh -c "$<TARGET_FILE:meshlit-gen> torus --irregular --resolution 12 -o ${out}/gen.${ext} && $<TARGET_FILE:meshlit-info> ${out}/gen.${ext}")
  set_tests_properties(gen_torusAs_${ext} PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "closed")
endforeach()
# A box wound inconsistently (OpenMesh refuses some of its faces and the loader copies
# vertices): meshlit-normals writes the file's 8 vertices and its faces on them, closed.
foreach(ext obj off ply)
  add_test(NAME normals_inconsistentCubeKeeps8VerticesAs_${ext} COMMAND sh -c "$<TARGET_FILE:meshlit-normals> ${td}/fix_cube_inconsistent_winding.obj -o ${out}/inconsistent.${ext} 2>/dev/null && $<TARGET_FILE:meshlit-info> --json ${out}/inconsistent.${ext} | grep '\"vertices\":8,' | grep -q '\"boundary_edges\":0,'")
  set_tests_properties(normals_inconsistentCubeKeeps8VerticesAs_${ext} PROPERTIES LABELS cli)
endforeach()
# meshlit-info counts on the file's topology: the same box is closed, no vertex non-manifold.
add_test(NAME info_inconsistentCubeIsClosed COMMAND sh -c "$<TARGET_FILE:meshlit-info> --json ${td}/fix_cube_inconsistent_winding.obj | grep '\"boundary_edges\":0,' | grep '\"non_manifold_vertices\":0,' | grep '\"flipped_edges\":6,' | grep -q '\"closed\":true,' && $<TARGET_FILE:meshlit-info> ${td}/fix_cube_inconsistent_winding.obj | grep -q '^boundary  *0 edges (closed)$'")
set_tests_properties(info_inconsistentCubeIsClosed PROPERTIES LABELS cli)
add_test(NAME bench_normalsQuick COMMAND $<TARGET_FILE:meshlit-bench> normals --faces 20000 --runs 1 --json)
add_test(NAME bench_loadQuick COMMAND $<TARGET_FILE:meshlit-bench> load --faces 20000 --runs 1 --dir ${out})
set_tests_properties(info_noArguments info_unknownFlag info_help info_missingFile
  info_unknownExtension normals_writesObjWithCreases normals_badCrease normals_badOutputFolder
  gen_badResolution bench_normalsQuick bench_loadQuick PROPERTIES LABELS cli)

# Image checks through OSMesa (label "osmesa"): the test binary carries the OSMesa glue, as
# meshlit-shot does, and needs no X server.
add_executable(render_tests render_test.cpp flat_test.cpp fixed_function_test.cpp camera_test.cpp ${PROJECT_SOURCE_DIR}/app/offscreen_osmesa.cpp)
set_target_properties(render_tests PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(render_tests PRIVATE OSMesa meshlit::lighting meshlit::meshio GTest::gtest_main nlohmann_json::nlohmann_json
  VTK::RenderingOpenGL2 VTK::RenderingCore VTK::IOImage VTK::CommonDataModel meshlit_warnings ${CMAKE_DL_LIBS})
target_compile_definitions(render_tests PRIVATE
  MESHLIT_SAMPLE_DATA="${PROJECT_SOURCE_DIR}/data" MESHLIT_BASELINES="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
vtk_module_autoinit(TARGETS render_tests MODULES VTK::RenderingOpenGL2)
gtest_discover_tests(render_tests PROPERTIES LABELS osmesa ENVIRONMENT "DISPLAY=" DISCOVERY_TIMEOUT 60)

# meshlit-shot as a user runs it: no DISPLAY, exit codes, one-line errors, nothing half-written.
set(shot $<TARGET_FILE:meshlit-shot>)
set(scenes ${PROJECT_SOURCE_DIR}/data/scenes)
add_test(NAME shot_sampleScene COMMAND env -u DISPLAY ${shot} --scene ${scenes}/teapot-brass.json --size 160x120 -o ${out}/shot.png --stats)
set_tests_properties(shot_sampleScene PROPERTIES PASS_REGULAR_EXPRESSION "\"total_ms\"")
add_test(NAME shot_meshOnlyDefaultScene COMMAND ${expect} 0 "" env -u DISPLAY ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --size 64x48 -o ${out}/cube.png)
add_test(NAME shot_everyShadingAndCpu COMMAND sh -c "for m in flat gouraud phong; do env -u DISPLAY ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/icosphere.obj --shading $m --size 64x48 -o ${out}/m.png || exit 1; done; env -u DISPLAY ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/icosphere.obj --lighting cpu --size 64x48 -o ${out}/m.png")
# A mesh on the command line wins over the scene's `mesh`: the scene's (missing) mesh is never
# read, and the image is that of the same scene without a mesh of its own.
add_test(NAME shot_commandLineMeshWinsOverTheScenes COMMAND sh -c "printf '{\"mesh\": \"nowhere.obj\", \"size\": [64, 48]}' > ${out}/named.json && printf '{\"size\": [64, 48]}' > ${out}/unnamed.json && env -u DISPLAY ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --scene ${out}/named.json -o ${out}/named.png && env -u DISPLAY ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --scene ${out}/unnamed.json -o ${out}/unnamed.png && cmp ${out}/named.png ${out}/unnamed.png && ${expect} 3 nowhere.obj env -u DISPLAY ${shot} --scene ${out}/named.json -o ${out}/x.png")
# A mesh whose vertices all coincide draws nothing (zero-area faces only): the background, exit 0
# (VTK builds no program for it, which is not a failed build).
add_test(NAME shot_aMeshAtOnePointRendersTheBackground COMMAND sh -c "printf 'v 1 2 3\\nv 1 2 3\\nv 1 2 3\\nf 1 2 3\\n' > ${out}/one_point.obj && ${expect} 0 '' env -u DISPLAY ${shot} ${out}/one_point.obj --size 64x48 -o ${out}/one_point.png")
add_test(NAME shot_tooManySamples COMMAND ${expect} 2 "--samples" ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --samples 8 -o ${out}/x.png)
add_test(NAME shot_noMesh COMMAND ${expect} 2 "no mesh" ${shot} -o ${out}/x.png)
add_test(NAME shot_badSize COMMAND ${expect} 2 "--size" ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --size 10by10 -o ${out}/x.png)
add_test(NAME shot_badMesh COMMAND ${expect} 3 "bad_nan.obj:line 3" ${shot} ${td}/bad_nan.obj -o ${out}/x.png)
add_test(NAME shot_badScene COMMAND ${expect} 3 "lights[0].spot.cutoff" ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --scene ${td}/bad_spot_cutoff.json -o ${out}/x.png)
# A failed render keeps an existing output as it was and leaves no partial file.
add_test(NAME shot_failureKeepsOutput COMMAND sh -c "echo keep > ${out}/keep.png && ! ${shot} ${td}/bad_nan.obj -o ${out}/keep.png 2>/dev/null && test \"$(cat ${out}/keep.png)\" = keep && ! ls ${out}/keep.png.partial* 2>/dev/null")
set_tests_properties(shot_sampleScene shot_meshOnlyDefaultScene shot_everyShadingAndCpu shot_tooManySamples
  shot_noMesh shot_badSize shot_badMesh shot_badScene shot_failureKeepsOutput PROPERTIES LABELS "cli;osmesa")
add_test(NAME shot_turntableWritesNumberedFrames COMMAND sh -c "rm -f ${out}/tt-*.png; env -u DISPLAY ${shot} --scene ${scenes}/object-light.json --size 64x48 --turntable 3 -o ${out}/tt.png && test -s ${out}/tt-0001.png && test -s ${out}/tt-0003.png && ! test -e ${out}/tt-0004.png")
set_tests_properties(shot_turntableWritesNumberedFrames PROPERTIES LABELS "cli;osmesa")
add_test(NAME shot_beyondSinglePrecision COMMAND ${expect} 3 "reaches 1e+19, beyond the 1e18" ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --scene ${td}/bad_far_transform.json -o ${out}/x.png)
set_tests_properties(shot_beyondSinglePrecision PROPERTIES LABELS "cli;osmesa")
add_test(NAME bench_renderQuick COMMAND env -u DISPLAY $<TARGET_FILE:meshlit-bench> render --faces 20000 --runs 1 --json --dir ${out})
set_tests_properties(bench_renderQuick PROPERTIES LABELS "cli;osmesa" PASS_REGULAR_EXPRESSION "no-specialize frame")
add_test(NAME shot_viewUpAlongFramedView COMMAND ${expect} 3 "view_up is parallel" ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --scene ${td}/bad_view_up_framed.json -o ${out}/x.png)
# The file's own normals: a cube whose OBJ has vn per corner renders with them.
add_test(NAME shot_fileNormals COMMAND sh -c "$<TARGET_FILE:meshlit-normals> ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj -o ${out}/cube-vn.obj --crease 60 && env -u DISPLAY ${shot} ${out}/cube-vn.obj --vertex-normals file --size 64x48 -o ${out}/vn.png")
add_test(NAME shot_fileNormalsMissing COMMAND ${expect} 3 "has none" ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --vertex-normals file -o ${out}/x.png)
set_tests_properties(shot_viewUpAlongFramedView shot_fileNormals shot_fileNormalsMissing PROPERTIES LABELS "cli;osmesa")
# A valid scene whose mesh is out of view (the camera looks away, or the clipping range holds
# none of it) renders the background and exits 0; the scenes are written by the test itself.
add_test(NAME shot_meshOutOfViewRendersBackground COMMAND ${expect} 0 "" sh -c "printf '{\"camera\": {\"position\": [0, 0, 5], \"focal_point\": [0, 0, 10]}}' > ${out}/away.json && printf '{\"camera\": {\"clipping_range\": [0.1, 0.2]}}' > ${out}/clipped.json && env -u DISPLAY ${shot} --scene ${out}/away.json ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --size 64x48 -o ${out}/away.png && env -u DISPLAY ${shot} --scene ${out}/clipped.json ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj --size 64x48 -o ${out}/clipped.png")
set_tests_properties(shot_meshOutOfViewRendersBackground PROPERTIES LABELS "cli;osmesa")
# An OBJ's mtllib fills the material only under --mtl (meshlit's extension): pixels predicted
# from the equation both ways, in meshlit-shot and (under Xvfb) in the app; both --help say so.
add_test(NAME shot_mtlOnlyWithTheFlag COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mtl_opt_in_test.py ${shot})
set_tests_properties(shot_mtlOnlyWithTheFlag PROPERTIES LABELS "cli;osmesa")
add_test(NAME shot_helpNamesMtl COMMAND sh -c "${shot} --help | grep -q -- '--mtl' && $<TARGET_FILE:meshlit> --help | grep -q -- '--mtl'")
set_tests_properties(shot_helpNamesMtl PROPERTIES LABELS cli)
# Overlays (lighting/overlays.hpp, docs/inspection.md): image checks through OSMesa, and the
# --show / --background flags of both tools.
target_sources(render_tests PRIVATE overlay_test.cpp)
target_compile_definitions(render_tests PRIVATE MESHLIT_TEST_DATA="${td}")
set(box ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj)
add_test(NAME shot_showUnknownOverlay COMMAND ${expect} 2 "--show: unknown overlay 'bogus'" ${shot} ${box} --show wireframe,bogus -o ${out}/x.png)
add_test(NAME app_showUnknownOverlay COMMAND ${expect} 2 "--show: unknown overlay 'bogus'" $<TARGET_FILE:meshlit> --show bogus ${box})
add_test(NAME shot_backgroundOutOfRange COMMAND ${expect} 2 "--background: expected R,G,B" ${shot} ${box} --background 0,1.5,0 -o ${out}/x.png)
add_test(NAME app_backgroundNotANumber COMMAND ${expect} 2 "--background: expected R,G,B" $<TARGET_FILE:meshlit> --background nan,0,0 ${box})
add_test(NAME shot_showEveryOverlay COMMAND ${expect} 0 "" env -u DISPLAY ${shot} ${td}/fix_cube_inconsistent_winding.obj
  --show wireframe,vertex-normals,face-normals,lights,suspects,boundary,non-manifold,flipped,components
  --glyph-scale 0.1 --background 1,1,1 --turntable 2 --size 64x48 -o ${out}/overlays.png)
set_tests_properties(shot_showUnknownOverlay app_showUnknownOverlay shot_backgroundOutOfRange app_backgroundNotANumber
  PROPERTIES LABELS cli)
set_tests_properties(shot_showEveryOverlay PROPERTIES LABELS "cli;osmesa")

# The desktop app in a real X window: Xvfb is started by the test's own command (xvfb-run).
# Its reference image comes from meshlit-shot (a fixture), never from OSMesa in this process.
find_package(Qt5 REQUIRED COMPONENTS Test)
add_executable(app_tests app_test.cpp)
set_target_properties(app_tests PROPERTIES AUTOMOC ON)
target_link_libraries(app_tests PRIVATE meshlit_app_ui Qt5::Test VTK::IOImage meshlit_warnings)
target_include_directories(app_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(app_tests PRIVATE
  MESHLIT_SCENE="${PROJECT_SOURCE_DIR}/data/scenes/teapot-brass.json"
  MESHLIT_BAD_MESH="${CMAKE_CURRENT_SOURCE_DIR}/data/bad_nan.obj"
  MESHLIT_OUT="${CMAKE_CURRENT_BINARY_DIR}"
  MESHLIT_SHOT_REFERENCE="${CMAKE_CURRENT_BINARY_DIR}/app-reference.png"
  MESHLIT_TORUS="${PROJECT_SOURCE_DIR}/data/meshes/quadtorus.obj"
  MESHLIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MESHLIT_APP_DOC="${PROJECT_SOURCE_DIR}/docs/app.md"
  MESHLIT_BINARY_PLY="${CMAKE_CURRENT_SOURCE_DIR}/data/ok_cube_binary_le.ply"
  MESHLIT_SHOT_TOP_REFERENCE="${CMAKE_CURRENT_BINARY_DIR}/app-reference-top.png")
vtk_module_autoinit(TARGETS app_tests MODULES VTK::RenderingOpenGL2 VTK::GUISupportQt VTK::InteractionStyle)
# Qt wants a private runtime folder; CI has none.
set(xdg ${CMAKE_CURRENT_BINARY_DIR}/xdg-runtime)
file(MAKE_DIRECTORY ${xdg})
file(CHMOD ${xdg} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
add_test(NAME app_referenceFromShot COMMAND env -u DISPLAY ${shot} --scene ${PROJECT_SOURCE_DIR}/data/scenes/teapot-brass.json --size 200x150 -o ${CMAKE_CURRENT_BINARY_DIR}/app-reference.png)
add_test(NAME app_topReferenceFromShot COMMAND env -u DISPLAY ${shot} ${PROJECT_SOURCE_DIR}/data/meshes/quadtorus.obj --up +Z --view top --size 200x150 -o ${CMAKE_CURRENT_BINARY_DIR}/app-reference-top.png)
set_tests_properties(app_referenceFromShot app_topReferenceFromShot PROPERTIES FIXTURES_SETUP app_reference LABELS "app;osmesa")
add_test(NAME app_mtlOnlyWithTheFlag COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mtl_opt_in_test.py ${shot} $<TARGET_FILE:meshlit>)
set_tests_properties(app_mtlOnlyWithTheFlag PROPERTIES LABELS app TIMEOUT 60
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;XDG_RUNTIME_DIR=${xdg}")
add_test(NAME app_window COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:app_tests>)
set_tests_properties(app_window PROPERTIES FIXTURES_REQUIRED app_reference LABELS app
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;XDG_RUNTIME_DIR=${xdg}")
add_test(NAME app_screenshotCommand COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:meshlit> --screenshot ${CMAKE_CURRENT_BINARY_DIR}/app-cli.png --size 160x120 ${PROJECT_SOURCE_DIR}/data/scenes/emissive.json)
add_test(NAME app_screenshotBadFile COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" ${expect} 3 "bad_nan.obj:line 3" $<TARGET_FILE:meshlit> --screenshot ${CMAKE_CURRENT_BINARY_DIR}/x.png ${td}/bad_nan.obj)
set_tests_properties(app_screenshotCommand app_screenshotBadFile PROPERTIES LABELS app
  ENVIRONMENT "XDG_RUNTIME_DIR=${xdg}")
add_test(NAME app_screenshotWithOverlays COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:meshlit> --screenshot ${CMAKE_CURRENT_BINARY_DIR}/app-ov.png --size 160x120 --show wireframe,vertex-normals,face-normals,lights,suspects ${PROJECT_SOURCE_DIR}/data/scenes/spotlight.json)
add_test(NAME app_unknownOverlay COMMAND ${expect} 2 "unknown overlay 'sparkles'" $<TARGET_FILE:meshlit> --show sparkles --screenshot ${CMAKE_CURRENT_BINARY_DIR}/x.png)
set_tests_properties(app_screenshotWithOverlays app_unknownOverlay PROPERTIES LABELS app ENVIRONMENT "XDG_RUNTIME_DIR=${xdg}")
add_test(NAME app_orientAndSamplesFlags COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" ${expect} 0 "" $<TARGET_FILE:meshlit> --screenshot ${CMAKE_CURRENT_BINARY_DIR}/app-orient.png --size 160x120 --orient --samples 4 ${td}/fix_cube_inconsistent_winding.obj)
add_test(NAME app_badSamples COMMAND ${expect} 2 "--samples: expected 0 or 4, got '2'" $<TARGET_FILE:meshlit> --samples 2 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/x.png)
add_test(NAME app_grabWindowWithADiagnostic COMMAND sh -c "rm -f ${out}/app-window.png && xvfb-run -a -s '-screen 0 1280x1024x24' $<TARGET_FILE:meshlit> --grab-window ${out}/app-window.png --diagnostic 'flipped edges' ${td}/fix_cube_inconsistent_winding.obj && test -s ${out}/app-window.png")
add_test(NAME app_unknownDiagnostic COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" ${expect} 2 "--diagnostic: no kind 'holes'" $<TARGET_FILE:meshlit> --diagnostic holes --grab-window ${CMAKE_CURRENT_BINARY_DIR}/x.png ${td}/fix_cube_inconsistent_winding.obj)
add_test(NAME app_diagnosticNeedsAMesh COMMAND ${expect} 2 "--diagnostic needs a MESH or SCENE" $<TARGET_FILE:meshlit> --diagnostic "boundary loops" --screenshot ${CMAKE_CURRENT_BINARY_DIR}/x.png)
set_tests_properties(app_grabWindowWithADiagnostic app_unknownDiagnostic app_diagnosticNeedsAMesh PROPERTIES LABELS app ENVIRONMENT "XDG_RUNTIME_DIR=${xdg}")
set_tests_properties(app_orientAndSamplesFlags app_badSamples PROPERTIES LABELS app ENVIRONMENT "XDG_RUNTIME_DIR=${xdg}")
add_test(NAME app_noDisplay COMMAND ${expect} 4 "no X display" env -u DISPLAY -u QT_QPA_PLATFORM $<TARGET_FILE:meshlit> data.obj)
set_tests_properties(app_noDisplay PROPERTIES LABELS app)

# The accuracy study, quick: every stage runs and writes its outputs, the CSV in its columns,
# the report with its robustness tables and its 'which setting when' table.
add_test(NAME study_quick COMMAND sh -c "rm -rf ${out}/study && env -u DISPLAY $<TARGET_FILE:meshlit-study> --quick --out ${out}/study --report ${out}/study/accuracy.md && test -s ${out}/study/study.csv && test -s ${out}/study/pareto-images.png && test -s ${out}/study/heat-tight-highlight-gouraud.png && grep -q 'In plain words' ${out}/study/accuracy.md && grep -q '4 samples' ${out}/study/accuracy.md && head -1 ${out}/study/study.csv | grep -qx 'study,shading,highlight,face,weighting,precision,crease,samples,implementation,subject,faces,metric,value,ms' && grep -q '^robustness,,,cross,,float,,,naive,non-planar quad at 1e+30,' ${out}/study/study.csv && grep -q '^image tight highlight,phong,phong,newell,' ${out}/study/study.csv && grep -q '^## What robustness costs' ${out}/study/accuracy.md && grep -q '^| non-planar quad at 1e-200 |' ${out}/study/accuracy.md && grep -q '^## Which setting when' ${out}/study/accuracy.md && grep -q '^| tight highlights |' ${out}/study/accuracy.md")
set_tests_properties(study_quick PROPERTIES LABELS "cli;osmesa" TIMEOUT 120)

# docs/bad-input.md is generated from tests/data/ by the commands themselves: it must not drift.
add_test(NAME catalogue_isCurrent COMMAND sh -c "${PROJECT_SOURCE_DIR}/scripts/bad_input_catalogue.sh ${CMAKE_BINARY_DIR} > ${out}/bad-input.md && diff -u ${PROJECT_SOURCE_DIR}/docs/bad-input.md ${out}/bad-input.md")
set_tests_properties(catalogue_isCurrent PROPERTIES LABELS cli)
add_test(NAME info_vtpNotXmlOneLine COMMAND ${expect} 3 "VTK could not read it" $<TARGET_FILE:meshlit-info> ${td}/bad_not_xml.vtp)
set_tests_properties(info_vtpNotXmlOneLine PROPERTIES LABELS cli)

# The camera from the command line (issue 9): what a user types, the exit codes, and the
# reported bug itself: a scene's view_angle changes the picture.
set(cube ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj)
add_test(NAME shot_viewAngleChangesThePicture COMMAND sh -c "\
  for a in 10 35; do printf '{\"camera\": {\"position\": [0, 0, 5], \"view_angle\": %s}}' $a > ${out}/va$a.json && \
  env -u DISPLAY ${shot} ${cube} --scene ${out}/va$a.json --size 64x48 -o ${out}/va$a.png || exit 1; done; \
  ! cmp -s ${out}/va10.png ${out}/va35.png")
add_test(NAME shot_zUpFramedFromTheFront COMMAND ${expect} 0 "" env -u DISPLAY ${shot} ${cube}
  --scene ${td}/ok_view_up_z.json --size 64x48 -o ${out}/zup.png)
add_test(NAME shot_everyViewAndUpFlag COMMAND sh -c "\
  for v in front back left right top bottom iso; do for u in +X -Y +Z 1,2,3; do \
  env -u DISPLAY ${shot} ${cube} --up $u --view $v --azimuth 20 --elevation -30 --zoom 1.5 --size 32x24 -o ${out}/v.png || exit 1; \
  done; done")
add_test(NAME shot_badUpAxis COMMAND ${expect} 2 "--up: expected" ${shot} ${cube} --up +W -o ${out}/x.png)
add_test(NAME shot_zeroUpVector COMMAND ${expect} 2 "--up: expected" ${shot} ${cube} --up 0,0,0 -o ${out}/x.png)
add_test(NAME shot_badView COMMAND ${expect} 2 "--view" ${shot} ${cube} --view side -o ${out}/x.png)
add_test(NAME shot_zoomNotPositive COMMAND ${expect} 2 "--zoom: expected a number > 0" ${shot} ${cube} --zoom -1 -o ${out}/x.png)
add_test(NAME shot_elevationNotFinite COMMAND ${expect} 2 "--elevation: expected a finite" ${shot} ${cube} --elevation inf -o ${out}/x.png)
add_test(NAME shot_cameraErrorNamesTheScene COMMAND ${expect} 3 "bad_view_up_framed.json:camera.view_up: view_up is parallel" ${shot} ${cube}
  --scene ${td}/bad_view_up_framed.json -o ${out}/x.png)
# -o names the format: .jpg writes a JPEG (its first bytes FF D8 FF), anything else is refused.
add_test(NAME shot_jpegOutput COMMAND sh -c "rm -f ${out}/cube.jpg && env -u DISPLAY ${shot} ${cube} --size 64x48 -o ${out}/cube.jpg && test \"$(od -An -tx1 -N3 ${out}/cube.jpg | tr -d ' ')\" = ffd8ff")
add_test(NAME shot_pngIsPng COMMAND sh -c "env -u DISPLAY ${shot} ${cube} --size 64x48 -o ${out}/cube.PNG && test \"$(od -An -c -j1 -N3 ${out}/cube.PNG | tr -d ' ')\" = PNG")
add_test(NAME shot_otherImageExtensionRefused COMMAND ${expect} 2 "must end in .png, .jpg or .jpeg" ${shot} ${cube} -o ${out}/x.bmp)
set_tests_properties(shot_viewAngleChangesThePicture shot_zUpFramedFromTheFront shot_everyViewAndUpFlag
  shot_badUpAxis shot_zeroUpVector shot_badView shot_zoomNotPositive shot_elevationNotFinite
  shot_cameraErrorNamesTheScene shot_jpegOutput shot_pngIsPng shot_otherImageExtensionRefused PROPERTIES LABELS "cli;osmesa")
add_test(NAME app_badZoom COMMAND ${expect} 2 "--zoom: expected a number" $<TARGET_FILE:meshlit> --zoom 2x ${cube})
add_test(NAME app_badUp COMMAND ${expect} 2 "--up: expected" $<TARGET_FILE:meshlit> --up Q ${cube})
add_test(NAME app_screenshotWithCameraFlags COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:meshlit>
  --screenshot ${CMAKE_CURRENT_BINARY_DIR}/app-top.png --size 160x120 --up +Z --view top --zoom 1.2 ${PROJECT_SOURCE_DIR}/data/meshes/quadtorus.obj)
set_tests_properties(app_badZoom app_badUp app_screenshotWithCameraFlags PROPERTIES LABELS app ENVIRONMENT "XDG_RUNTIME_DIR=${xdg}")

# Numbers on the command line are read whole (issue 10).
add_test(NAME shot_sizeOverflowingInt COMMAND ${expect} 2 "--size: expected WxH" ${shot} ${cube} --size 4294967360x48 -o ${out}/x.png)
add_test(NAME shot_sizeWithSpaces COMMAND ${expect} 2 "--size: expected WxH" ${shot} ${cube} --size " 64x 48" -o ${out}/x.png)
add_test(NAME shot_creaseNotANumber COMMAND ${expect} 2 "--crease" ${shot} ${cube} --crease nan -o ${out}/x.png)
add_test(NAME normals_creaseNotANumber COMMAND ${expect} 2 "--crease" $<TARGET_FILE:meshlit-normals> ${cube} --crease nan -o ${out}/x.obj)
add_test(NAME app_sizeOverflowingInt COMMAND ${expect} 2 "--size: expected WxH" $<TARGET_FILE:meshlit> --size 4294967360x48 ${cube})
set_tests_properties(shot_sizeOverflowingInt shot_sizeWithSpaces shot_creaseNotANumber normals_creaseNotANumber
  app_sizeOverflowingInt PROPERTIES LABELS cli)

# Outputs (issue 10, docs/reliability.md "Outputs"): a device, FIFO or directory is refused,
# a symlink written through, a failed write keeps the old file and leaves nothing, and a
# writer killed mid-write leaves nothing. Each case runs in a fresh folder of its own.
set(gen $<TARGET_FILE:meshlit-gen>)
set(normals $<TARGET_FILE:meshlit-normals>)
set(killer ${CMAKE_CURRENT_SOURCE_DIR}/kill_during_write.sh)
function(output_test name labels script)
  set(dir ${out}/outputs/${name})
  add_test(NAME ${name} COMMAND sh -c "rm -rf ${dir} && mkdir -p ${dir} && cd ${dir} && ${script}")
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT 120)
endfunction()
# Only the names given are in the folder (nothing partial, no temporary).
set(only "test \"$(ls -A | tr '\\n' ' ')\" =")
output_test(out_genDevFullRefused cli "${expect} 1 '/dev/full: is a character device, not a regular file' ${gen} torus -o /dev/full && test -c /dev/full")
output_test(out_normalsDevFullRefused cli "${expect} 1 '/dev/full: is a character device' ${normals} ${cube} -o /dev/full && test -c /dev/full")
output_test(out_genLinkToDevFullRefused cli "ln -s /dev/full full.om && ${expect} 1 'full.om: is a character device' ${gen} torus -o full.om && test -c /dev/full && test -L full.om && ${only} 'full.om '")
output_test(out_genFifoRefused cli "mkfifo f.obj && timeout 60 ${expect} 1 'f.obj: is a FIFO, not a regular file' ${gen} torus -o f.obj && test -p f.obj && ${only} 'f.obj '")
output_test(out_normalsDirectoryRefused cli "mkdir d.ply && ${expect} 1 'd.ply: is a directory, not a regular file' ${normals} ${cube} -o d.ply && test -d d.ply && ${only} 'd.ply '")
output_test(out_genFolderIsAFile cli "echo x > f && ${expect} 1 'f/x.obj: cannot create: Not a directory' ${gen} torus -o f/x.obj && ${only} 'f '")
output_test(out_genSymlinkWrittenThrough cli "mkdir t && echo old > t/target.obj && ln -s t/target.obj link.obj && ${gen} torus -o link.obj && test -L link.obj && test \"$(readlink link.obj)\" = t/target.obj && head -n 1 t/target.obj | grep -q 'written by meshlit' && cd t && ${only} 'target.obj '")
# Every format, on a real filesystem whose writes fail (a file size limit: EFBIG, no
# privileges needed): exit 1 with one line, the old file kept, nothing else left.
foreach(ext obj ply off stl om)
  output_test(out_genWriteFailsKeepsOld_${ext} cli "echo good > x.${ext} && (ulimit -f 2; trap '' XFSZ; ${expect} 1 'x.${ext}: cannot write: File too large' ${gen} torus --resolution 100 -o x.${ext}) && test \"$(cat x.${ext})\" = good && ${only} 'x.${ext} '")
endforeach()
# A legal 249-character name, new and replaced, unnamed and hidden-name temporaries.
string(REPEAT n 245 long)
output_test(out_genLongestNames cli "for t in 0 1; do for k in 1 2; do MESHLIT_NO_TMPFILE=$t ${gen} cube -o ${long}.obj || exit 1; done; done && ${only} '${long}.obj '")
# Killed mid-write (a 100 MB OBJ): SIGKILL and SIGTERM on the unnamed file, SIGTERM and
# SIGINT on the hidden temporary (which a handler removes), leave nothing.
output_test(out_genKilledLeavesNothing cli "${killer} KILL open k ok.obj ${gen} torus --resolution 1000 -o k/ok.obj && ${killer} TERM open k ok.obj ${gen} torus --resolution 1000 -o k/ok.obj")
output_test(out_genTerminatedLeavesNoTemporary cli "${killer} TERM open k ok.obj env MESHLIT_NO_TMPFILE=1 ${gen} torus --resolution 1000 -o k/ok.obj && ${killer} INT open k ok.obj env MESHLIT_NO_TMPFILE=1 ${gen} torus --resolution 1000 -o k/ok.obj")

# Hostile files (issue 10): 200 seeded byte-mutants of one valid file per format the user can
# open, through meshlit-info (meshes) and meshlit-shot (scenes). Only exit 0 or 3 is allowed:
# a crash, an abort, a sanitizer report, exit 1 or a 10 s timeout fails, and the mutant is kept
# in build/tests/mutants/failed/. In the sanitizer build (.ci/run) the same test runs under ASan.
set(mutate ${CMAKE_CURRENT_SOURCE_DIR}/mutant_smoke.sh ${PROJECT_SOURCE_DIR}/scripts/mutants.py)
# MESHLIT_MUTANTS a file: 200 by default; .ci/run's sanitizer pass takes 100, where each
# launch costs about three times as much.
set(MESHLIT_MUTANTS 200 CACHE STRING "byte-mutants of each file in the mutants_* tests")
add_test(NAME mutants_everyMeshFormat COMMAND ${mutate} ${out}/mutants-mesh ${MESHLIT_MUTANTS} 1 --files
  ${PROJECT_SOURCE_DIR}/data/meshes/cube.obj ${td}/ok_cube.off ${td}/ok_cube_ascii.ply ${td}/ok_cube_binary_le.ply
  ${td}/ok_cube_binary_be_float.ply ${td}/ok_cube_ascii.stl ${td}/ok_cube_binary.stl ${td}/ok_polys.vtp ${td}/ok_cube_binary.vtp
  ${td}/ok_strip.vtk ${td}/ok_cube_binary.vtk ${td}/ok_cube.om ${td}/ok_cube_attributes.om
  -- $<TARGET_FILE:meshlit-info> {})
add_test(NAME mutants_scene COMMAND ${mutate} ${out}/mutants-scene ${MESHLIT_MUTANTS} 2 --files ${scenes}/spotlight.json
  -- env -u DISPLAY ${shot} ${cube} --scene {} --size 32x24 -o ${out}/mutant.png)
set_tests_properties(mutants_everyMeshFormat mutants_scene PROPERTIES LABELS cli TIMEOUT 900)
# Control bytes a file holds are written as \xNN in the message, never sent to the terminal.
add_test(NAME info_controlBytesEscaped COMMAND sh -c "$<TARGET_FILE:meshlit-info> ${td}/bad_escape_sequence.obj 2>&1 >/dev/null | grep -q 'found .\\\\x1b\\[2J' && ! ($<TARGET_FILE:meshlit-info> ${td}/bad_escape_sequence.obj 2>&1 | grep -q \"$(printf '\\033')\")")
set_tests_properties(info_controlBytesEscaped PROPERTIES LABELS cli)
# A real full disk: a 64 KiB tmpfs, where mounting is allowed (root); elsewhere it reports
# itself skipped (exit 77), label "root".
add_test(NAME out_fullDisk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.sh ${expect} ${gen} ${shot} ${cube})
set_tests_properties(out_fullDisk PROPERTIES LABELS "cli;root" SKIP_RETURN_CODE 77 TIMEOUT 120)

# Inspection measures (issue 11, docs/inspection.md), on the file as a user gives it.
set(info $<TARGET_FILE:meshlit-info>)
add_test(NAME info_genus2Measures COMMAND sh -c "${info} --json ${td}/ok_genus2.obj | grep '\"area\":50.0,' | grep '\"volume\":13.0,' | grep '\"euler_characteristic\":-2,' | grep '\"components\":1,' | grep '\"boundary_loops\":0,' | grep -q '\"genus\":2,' && ${info} ${td}/ok_genus2.obj | grep -q '^genus  *2$'")
add_test(NAME info_teapotComponents COMMAND sh -c "${info} --json --components ${PROJECT_SOURCE_DIR}/data/meshes/teapot.obj | grep '\"components\":4,' | grep '\"boundary_loops\":6,' | grep '\"volume\":null' | grep '\"genus\":null' | grep -q '\"component_list\":\\[{\"area\":38.18' && ${info} --components ${PROJECT_SOURCE_DIR}/data/meshes/teapot.obj | grep -q '^  3  720  288  1  6.607'")
add_test(NAME info_heightfieldOpen COMMAND sh -c "${info} --json ${PROJECT_SOURCE_DIR}/data/meshes/heightfield.obj | grep '\"components\":1,' | grep '\"boundary_loops\":1,' | grep '\"euler_characteristic\":1,' | grep -q '\"volume\":null'")
set_tests_properties(info_genus2Measures info_teapotComponents info_heightfieldOpen PROPERTIES LABELS cli)

# Hostile .om files (issue 10): meshlit reads .om itself (meshio/om_format.cpp). OpenMesh 9.0
# ran out of memory (bad_alloc, exit 1) on a header count beyond the file, wrote after free on a
# next halfedge out of range, and looped on a face cycle that never closes.
add_test(NAME info_omAsOpenMeshWritesIt COMMAND ${expect} 0 "" $<TARGET_FILE:meshlit-info> ${td}/ok_cube.om)
add_test(NAME info_omVertexCountBeyondTheFile COMMAND ${expect} 3 "bad_om_huge_vertex_count.om:header: declares 2147483647 vertices" $<TARGET_FILE:meshlit-info> ${td}/bad_om_huge_vertex_count.om)
add_test(NAME info_omNextHalfedgeOutOfRange COMMAND ${expect} 3 "bad_om_next_range.om:halfedge 5: its next halfedge 99" $<TARGET_FILE:meshlit-info> ${td}/bad_om_next_range.om)
add_test(NAME info_omFaceCycleNeverCloses COMMAND ${expect} 3 "bad_om_open_cycle.om:face 0: its halfedge cycle does not close" $<TARGET_FILE:meshlit-info> ${td}/bad_om_open_cycle.om)
set_tests_properties(info_omAsOpenMeshWritesIt info_omVertexCountBeyondTheFile info_omNextHalfedgeOutOfRange
  info_omFaceCycleNeverCloses PROPERTIES LABELS cli TIMEOUT 20)

# Images, shaders, the study's files and the app's saves go through the same writer
# (issue 10): refused outputs, written-through links, failed writes, kills; one line, exit 1.
set(teapot ${PROJECT_SOURCE_DIR}/data/meshes/teapot.obj)
output_test(out_shotLinkToDevFullRefused "cli;osmesa" "ln -s /dev/full full.png && ${expect} 1 'full.png: is a character device, not a regular file' ${shot} ${cube} --size 32x24 -o full.png && test -c /dev/full && test -L full.png && ${only} 'full.png '")
output_test(out_shotFifoRefused "cli;osmesa" "mkfifo f.png && timeout 60 ${expect} 1 'f.png: is a FIFO, not a regular file' ${shot} ${cube} --size 32x24 -o f.png && test -p f.png && ${only} 'f.png '")
output_test(out_shotDirectoryRefused "cli;osmesa" "mkdir d.jpg && ${expect} 1 'd.jpg: is a directory, not a regular file' ${shot} ${cube} --size 32x24 -o d.jpg && ${only} 'd.jpg '")
output_test(out_shotTurntableFrameRefused "cli;osmesa" "mkdir t-0001.png && ${expect} 1 't-0001.png: is a directory' ${shot} ${cube} --size 32x24 --turntable 2 -o t.png && ${only} 't-0001.png '")
# A turned frame refused (the turned mesh past 1e18) after others were written left them behind
# (a hunt): every frame's scene is checked before the first is written.
output_test(out_shotTurntableRefusedFrameLeavesNothing "cli;osmesa" "printf '{\"transform\":[{\"translate\":[9e17,0,0]},{\"scale\":[1,1,9e17]}]}' > s.json && ${expect} 3 'the transformed mesh reaches 1.8e+18' ${shot} --scene s.json ${cube} --size 32x24 --turntable 4 -o t.png && ${only} 's.json '")
output_test(out_shotMissingFolder "cli;osmesa" "${expect} 1 'nope/x.png: cannot create: No such file or directory' ${shot} ${cube} --size 32x24 -o nope/x.png && ${only} ''")
output_test(out_shotFolderIsAFile "cli;osmesa" "echo x > f && ${expect} 1 'f/x.png: cannot create: Not a directory' ${shot} ${cube} --size 32x24 -o f/x.png && ${only} 'f '")
output_test(out_shotSymlinkWrittenThrough "cli;osmesa" "mkdir t && echo old > t/target.png && ln -s t/target.png link.png && ${shot} ${cube} --size 32x24 -o link.png && test -L link.png && test \"$(od -An -c -j1 -N3 t/target.png | tr -d ' ')\" = PNG && cd t && ${only} 'target.png '")
foreach(ext png jpg)
  output_test(out_shotWriteFailsKeepsOld_${ext} "cli;osmesa" "echo good > x.${ext} && (ulimit -f 1; trap '' XFSZ; ${expect} 1 'x.${ext}: cannot write: File too large' ${shot} ${teapot} --size 200x150 -o x.${ext}) && test \"$(cat x.${ext})\" = good && ${only} 'x.${ext} '")
endforeach()
output_test(out_shotLongestNames "cli;osmesa" "for t in 0 1; do for k in 1 2; do MESHLIT_NO_TMPFILE=$t ${shot} ${cube} --size 32x24 -o ${long}.png || exit 1; done; done && ${only} '${long}.png '")
# Killed at moments spread over a 2000x2000 render and its PNG: SIGKILL (unnamed file) and
# SIGTERM (hidden temporary); nothing partial, whenever the signal lands.
output_test(out_shotKilledLeavesNothing "cli;osmesa" "for w in 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8; do ${killer} KILL $w k big.png ${shot} ${teapot} --size 2000x2000 -o k/big.png && ${killer} TERM $w k big.png env MESHLIT_NO_TMPFILE=1 ${shot} ${teapot} --size 2000x2000 -o k/big.png || exit 1; done")
# --dump-shaders: DIR is created if missing; one that cannot be, or a file in it that cannot
# be written, is exit 1 with one line and no image.
output_test(out_shotDumpShadersWritten "cli;osmesa" "${shot} ${cube} --size 32x24 --dump-shaders new/sh -o x.png && test -s new/sh/vertex.glsl && test -s new/sh/fragment.glsl && cd new/sh && ${only} 'fragment.glsl vertex.glsl '")
output_test(out_shotDumpShadersFlatHasGeometry "cli;osmesa" "${shot} ${cube} --size 32x24 --shading flat --dump-shaders sh -o x.png && grep -q gl_PrimitiveIDIn sh/geometry.glsl && cd sh && ${only} 'fragment.glsl geometry.glsl vertex.glsl '")
# The shader folder and the image at one path: refused before any work (it had made the
# folder, then refused the image as a directory and left the folder).
output_test(out_shotDumpShadersAtTheImagePath "cli;osmesa" "mkdir img && ${expect} 2 'img/x.png is the output image' ${shot} ${cube} --size 32x24 --dump-shaders img/x.png -o img/x.png && ${only} 'img ' && test -z \"$(ls -A img)\"")
output_test(out_shotDumpShadersFolderIsAFile "cli;osmesa" "echo x > f && ${expect} 1 'f/sh: cannot create the folder: Not a directory' ${shot} ${cube} --size 32x24 --dump-shaders f/sh -o x.png && ${only} 'f '")
# A legal 16384x16384 image needs some 12 GiB: under a 2 GB address-space limit (ulimit -v) it
# is refused with the one line of the memory check, not a VTK allocation error and bad_alloc.
# Label addresslimit: a sanitizer's shadow memory does not fit such a limit (.ci/run skips it).
output_test(out_shotImageBeyondTheAddressSpaceLimit "cli;osmesa;addresslimit" "(ulimit -v 2000000; ${expect} 4 'MiB are available' ${shot} ${cube} --size 16384x16384 -o x.png) && ${only} ''")
output_test(out_shotDumpShadersUnwritable "cli;osmesa" "mkdir sh && (ulimit -f 1; trap '' XFSZ; ${expect} 1 'sh/vertex.glsl: cannot write: File too large' ${shot} ${cube} --size 32x24 --dump-shaders sh -o x.png) && ${only} 'sh ' && test -z \"$(ls -A sh)\"")
output_test(out_studyFolderIsAFile "cli;osmesa" "echo x > f && ${expect} 1 'f/s: cannot create the folder: Not a directory' env -u DISPLAY $<TARGET_FILE:meshlit-study> --quick --out f/s && ${only} 'f '")
add_test(NAME app_screenshotUnwritable COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" ${expect} 1 "nope/x.png: cannot create: No such file or directory"
  $<TARGET_FILE:meshlit> --screenshot ${out}/nope/x.png --size 64x48 ${cube})
set_tests_properties(app_screenshotUnwritable PROPERTIES LABELS app TIMEOUT 60 ENVIRONMENT "XDG_RUNTIME_DIR=${xdg}")
# --orient (docs/inspection.md): the box wound inconsistently reads back as the file's 8
# vertices with no copy, closed, consistent, volume +8; meshlit-normals --orient writes a mesh
# that reads back the same without --orient; meshlit-shot --orient renders it.
add_test(NAME info_orientInconsistentCube COMMAND sh -c "${info} --orient --json ${td}/fix_cube_inconsistent_winding.obj | grep '\"vertices\":8,' | grep '\"vertices_duplicated\":0' | grep '\"faces_flipped\":2,' | grep '\"closed\":true,' | grep '\"winding_consistent\":true' | grep -q '\"volume\":8.0,'")
add_test(NAME normals_orientWritesConsistentMesh COMMAND sh -c "$<TARGET_FILE:meshlit-normals> --orient ${td}/fix_cube_inconsistent_winding.obj -o ${out}/oriented.obj && ${info} --json ${out}/oriented.obj | grep '\"vertices\":8,' | grep '\"faces_split_off\":0,' | grep '\"closed\":true,' | grep '\"flipped_edges\":0,' | grep -q '\"volume\":8.0,'")
add_test(NAME shot_orient COMMAND ${expect} 0 "" env -u DISPLAY ${shot} --orient ${td}/fix_cube_inconsistent_winding.obj --size 64x48 -o ${out}/oriented.png)
set_tests_properties(info_orientInconsistentCube normals_orientWritesConsistentMesh PROPERTIES LABELS cli)
set_tests_properties(shot_orient PROPERTIES LABELS "cli;osmesa")
# Hostile VTK files (issue 10), checked before VTK 9.1 reads them (meshio/vtk_check_legacy.cpp, vtk_check_vtp.cpp): it
# segfaulted on these, ran out of memory, or took truncated data with exit 0.
foreach(f bad_vtk_lowercase_ascii_truncated bad_vtk_points_overflow bad_vtk_negative_size bad_vtk_short_normals
    bad_vtk_binary_truncated_polygons bad_vtk_binary_cell_too_big bad_vtk_binary_huge_count
    bad_vtk_metadata_information_count)
  add_test(NAME info_${f}Refused COMMAND ${expect} 3 "${f}.vtk:line " $<TARGET_FILE:meshlit-info> ${td}/${f}.vtk)
  set_tests_properties(info_${f}Refused PROPERTIES LABELS cli TIMEOUT 20)
endforeach()
foreach(f bad_vtp_short_base64 bad_vtp_huge_point_count bad_vtp_offset_beyond_connectivity
    bad_vtp_nested_too_deep bad_vtp_fielddata_huge bad_vtp_fielddata_huge_components)
  add_test(NAME info_${f}Refused COMMAND ${expect} 3 "${f}.vtp:line " $<TARGET_FILE:meshlit-info> ${td}/${f}.vtp)
  set_tests_properties(info_${f}Refused PROPERTIES LABELS cli TIMEOUT 20)
endforeach()
add_test(NAME info_vtkChecked_okLayouts COMMAND sh -c "for f in ok_cube_binary.vtk ok_quad_v5_metadata.vtk ok_vtk9_metadata.vtk ok_vtk9_metadata_v51.vtk ok_cube_binary.vtp ok_cube_appended.vtp; do $<TARGET_FILE:meshlit-info> ${td}/$f >/dev/null || exit 1; done")
set_tests_properties(info_vtkChecked_okLayouts PROPERTIES LABELS cli)
# The image memory estimate is not below meshlit-shot's measured peak (docs/reliability.md).
# Not in the sanitizer build: ASan's redzones and quarantine are its memory, not meshlit's.
if(NOT MESHLIT_SANITIZE)
  add_test(NAME shot_imageMemoryEstimateCoversThePeak COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/image_memory_test.py ${shot} ${cube})
  set_tests_properties(shot_imageMemoryEstimateCoversThePeak PROPERTIES LABELS "cli;osmesa" TIMEOUT 120)
endif()

# Inputs that are not regular files (issue 10): exit 3 and one line naming the file and what it
# is, never a hang (opening a FIFO used to wait for a writer forever: the TIMEOUT is that check).
# Each runs in its own folder of the build dir, where it makes its FIFOs and links.
function(input_test name labels script)
  set(dir ${out}/inputs/${name})
  add_test(NAME ${name} COMMAND sh -c "rm -rf ${dir} && mkdir -p ${dir} && cd ${dir} && ${script}")
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT 20)
endfunction()
input_test(in_infoFifoEveryFormat cli "for e in obj off ply stl om vtp vtk; do mkfifo f.$e && ${expect} 3 \"f.$e: is not a regular file (a FIFO)\" ${info} f.$e || exit 1; done")
input_test(in_infoDirectory cli "mkdir d.obj d.om d.vtp && for d in d.obj d.om d.vtp; do ${expect} 3 \"$d: is a directory\" ${info} $d || exit 1; done")
input_test(in_infoDevZeroThroughALink cli "ln -s /dev/zero z.stl && ${expect} 3 'z.stl: is not a regular file (a character device)' ${info} z.stl")
input_test(in_infoLinkToAFileIsFollowed cli "ln -s ${cube} c.obj && ${expect} 0 '' ${info} c.obj")
input_test(in_shotSceneFifo "cli;osmesa" "mkfifo s.json && ${expect} 3 's.json: is not a regular file (a FIFO)' ${shot} ${cube} --scene s.json -o x.png && ! test -e x.png")
input_test(in_shotSceneDevZero "cli;osmesa" "${expect} 3 '/dev/zero: is not a regular file (a character device)' ${shot} ${cube} --scene /dev/zero -o x.png")
input_test(in_shotSceneDirectory "cli;osmesa" "mkdir s.json && ${expect} 3 's.json: is a directory' ${shot} ${cube} --scene s.json -o x.png")
input_test(in_shotMtlFifo "cli;osmesa" "printf 'mtllib m.mtl\\nv 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n' > t.obj && mkfifo m.mtl && ${expect} 3 'm.mtl: is not a regular file (a FIFO)' ${shot} --mtl t.obj -o x.png")
# Without --mtl the material library is not opened at all: the same FIFO is no error.
# A library that is there but no file (a hunt: the error named "." alone) is the OBJ's error.
input_test(in_shotMtlDirectoryIsTheObjsError "cli;osmesa" "printf 'mtllib .\\nv 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n' > t.obj && ${expect} 3 't.obj:mtllib: material library .: is a directory' ${shot} --mtl t.obj -o x.png")
input_test(in_shotMtlFifoIgnoredWithoutMtl "cli;osmesa" "printf 'mtllib m.mtl\\nv 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n' > t.obj && mkfifo m.mtl && ${expect} 0 '' ${shot} t.obj -o x.png")
input_test(in_shotSceneOver16MiB "cli;osmesa" "head -c 17825792 /dev/zero | tr '\\0' ' ' > big.json && ${expect} 3 'big.json: is 17825792 bytes, more than the 16 MiB meshlit reads for this kind of file' ${shot} ${cube} --scene big.json -o x.png")
input_test(in_appFifo app "mkfifo f.obj && xvfb-run -a -s '-screen 0 1280x1024x24' ${expect} 3 'f.obj: is not a regular file (a FIFO)' $<TARGET_FILE:meshlit> --screenshot x.png f.obj")
set_tests_properties(in_appFifo PROPERTIES ENVIRONMENT "XDG_RUNTIME_DIR=${xdg}" TIMEOUT 60)

# meshlit-shot --batch, --shard and --jobs (docs/performance.md, "Batch rendering"): the images
# are the single calls', byte for byte; a failing item is reported and the rest written; the
# shards and the workers give the same files; one shader program serves items of one plan.
# Each case runs in a fresh folder of its own (tests/batch_test.sh says what each checks).
set(batch_data ${td}/batch)
set(batch_test ${CMAKE_CURRENT_SOURCE_DIR}/batch_test.sh)
output_test(batch_imagesAreTheSingleCalls "cli;osmesa" "${batch_test} ${shot} ${batch_data} matches")
output_test(batch_imagesAreTheSingleCallsWithFlags "cli;osmesa" "${batch_test} ${shot} ${batch_data} matches --size 80x60 --shading flat --view iso --zoom 1.3 --show wireframe,boundary --background 1,1,1 --orient")
output_test(batch_failingItemsReportedRestWritten "cli;osmesa" "${batch_test} ${shot} ${batch_data} failures")
output_test(batch_shardsMakeTheWholeSet "cli;osmesa" "${batch_test} ${shot} ${batch_data} shards")
output_test(batch_jobsGiveTheSameFiles "cli;osmesa" "${batch_test} ${shot} ${batch_data} jobs")
output_test(batch_oneProgramForOnePlan "cli;osmesa" "${batch_test} ${shot} ${batch_data} programs")
output_test(batch_crOnlyListIsOnePathALine "cli;osmesa" "${batch_test} ${shot} ${batch_data} crLines")
output_test(batch_unwritableOutputFailsThatItem "cli;osmesa" "${batch_test} ${shot} ${batch_data} unwritable")
# Usage: exit 2 and one line.
set(blist ${batch_data}/same-scene.txt)
add_test(NAME batch_shardZero COMMAND ${expect} 2 "--shard: expected K/N with 1 <= K <= N" ${shot} --batch ${blist} -o ${out}/b --shard 0/2)
add_test(NAME batch_shardPastN COMMAND ${expect} 2 "--shard: expected K/N with 1 <= K <= N" ${shot} --batch ${blist} -o ${out}/b --shard 3/2)
add_test(NAME batch_shardNotNumbers COMMAND ${expect} 2 "got '1/two'" ${shot} --batch ${blist} -o ${out}/b --shard 1/two)
add_test(NAME batch_shardWithoutBatch COMMAND ${expect} 2 "--shard requires --batch" ${shot} ${cube} -o ${out}/x.png --shard 1/2)
add_test(NAME batch_jobsZero COMMAND ${expect} 2 "--jobs" ${shot} --batch ${blist} -o ${out}/b --jobs 0)
add_test(NAME batch_jobsWithShard COMMAND ${expect} 2 "--jobs excludes --shard" ${shot} --batch ${blist} -o ${out}/b --jobs 2 --shard 1/2)
add_test(NAME batch_meshAndBatch COMMAND ${expect} 2 "excludes" ${shot} ${cube} --batch ${blist} -o ${out}/b)
set_tests_properties(batch_shardZero batch_shardPastN batch_shardNotNumbers batch_shardWithoutBatch batch_jobsZero
  batch_jobsWithShard batch_meshAndBatch PROPERTIES LABELS cli)
# A LIST that cannot be used: exit 3, one line naming it (and the line); nothing rendered.
output_test(batch_listMissing cli "${expect} 3 'nolist.txt: cannot open: No such file' ${shot} --batch nolist.txt -o out && ${only} ''")
output_test(batch_listIsADirectory cli "mkdir l && ${expect} 3 'l: is a directory' ${shot} --batch l -o out && ${only} 'l '")
output_test(batch_listLineNotUtf8 cli "printf '${cube}\\n\\377x.obj\\n' > l.txt && ${expect} 3 'l.txt:line 2: is not valid UTF-8' ${shot} --batch l.txt -o out && ${only} 'l.txt '")
output_test(batch_listLineTooLong cli "printf '%05000d\\n' 0 > l.txt && ${expect} 3 'l.txt:line 1: is 5000 bytes long, more than the 4096' ${shot} --batch l.txt -o out && ${only} 'l.txt '")
# A byte order mark is not part of the first path; 20000 lines of one name are named in well
# under a second (the search for a free name no longer starts from -2 each time: 27 s before).
output_test(batch_listByteOrderMark "cli;osmesa" "printf '\\357\\273\\277${cube}\\n' > l.txt && ${shot} --batch l.txt -o out --size 32x24 2>/dev/null && ${only} 'l.txt out ' && test -s out/cube.png")
output_test(batch_manyRepeatedNames cli "yes ${cube} | head -n 20000 > l.txt && timeout 10 ${shot} --batch l.txt -o out --size 8x8 --shard 1/100000 2>/dev/null && test -s out/cube.png")
add_test(NAME batch_turntableRefused COMMAND ${expect} 2 "--turntable and --orbit render one mesh, not a --batch" ${shot} --batch ${blist} -o ${out}/b --turntable 3)
add_test(NAME batch_reportFdNotForUsers COMMAND ${expect} 2 "requires --shard" ${shot} --batch ${blist} -o ${out}/b --jobs 2 --report-fd 5)
set_tests_properties(batch_turntableRefused batch_reportFdNotForUsers PROPERTIES LABELS cli)
# -o DIR is made with its parents; one that cannot be is exit 1.
output_test(batch_outputFolderMade "cli;osmesa" "${shot} --batch ${blist} -o a/b/c --size 32x24 2>/dev/null && test -s a/b/c/cube.png && test -s a/b/c/icosphere.png")
output_test(batch_outputFolderIsAFile cli "echo x > f && ${expect} 1 'f: cannot create the folder: Not a directory' ${shot} --batch ${blist} -o f && ${only} 'f '")
output_test(batch_outputFolderUnder_aFile cli "echo x > f && ${expect} 1 'f/d: cannot create the folder: Not a directory' ${shot} --batch ${blist} -o f/d && ${only} 'f '")
# The benchmark runs (a short list).
add_test(NAME bench_batchQuick COMMAND env -u DISPLAY $<TARGET_FILE:meshlit-bench> batch --items 6 --size 64x48 --dir ${out})
set_tests_properties(bench_batchQuick PROPERTIES LABELS "cli;osmesa" PASS_REGULAR_EXPRESSION "images identical to the single calls': 6 of 6")
# --turntable: each frame fitted as the mesh turns, with or without the scene's own range.
add_test(NAME shot_turntableFramesAreEachFitted COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/turntable_clipping_test.py ${shot} ${cube} ${out}/turntable)
set_tests_properties(shot_turntableFramesAreEachFitted PROPERTIES LABELS "cli;osmesa")
