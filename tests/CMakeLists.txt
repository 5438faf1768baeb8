include(GoogleTest)

add_subdirectory(scene)

# GPU tests: run on whatever device Context picks (lavapipe here) with validation on; any
# validation error fails the test (tests/gpu/gpu_test.h).
add_executable(gpu_tests
  gpu/struct_layout_test.cpp
  gpu/pass_graph_test.cpp
  gpu/gbuffer_test.cpp
  gpu/shader_compiler_test.cpp
  gpu/cascades_test.cpp
  gpu/specular_test.cpp
  gpu/subsurface_test.cpp
  gpu/screen_trace_test.cpp
  gpu/cone_footprint_test.cpp
  gpu/screen_occlusion_test.cpp
  gpu/roofline_test.cpp
  gpu/particles_test.cpp
)
target_compile_options(gpu_tests PRIVATE ${CS_WARNINGS})
target_include_directories(gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gpu_tests PRIVATE cs_core cs_views cs_captures GTest::gtest_main)
vtk_module_autoinit(TARGETS gpu_tests MODULES ${VTK_LIBRARIES})
gtest_discover_tests(gpu_tests PROPERTIES LABELS gpu TIMEOUT 300)

add_executable(unit_tests
  unit/params_test.cpp
  unit/timing_test.cpp
  unit/cli_values_test.cpp
  unit/cascade_config_test.cpp
  unit/vtk_xml_test.cpp
  unit/capture_file_test.cpp
  unit/camera_path_test.cpp
  unit/shader_watcher_test.cpp
  unit/barrier_plan_test.cpp
  unit/progress_line_test.cpp
  unit/sh_visibility_test.cpp
  unit/sh_cascade_test.cpp
  unit/dynamic_bake_test.cpp
  unit/particle_probe_test.cpp
)
target_compile_options(unit_tests PRIVATE ${CS_WARNINGS})
target_link_libraries(unit_tests PRIVATE cs_workbench GTest::gtest_main)
# The committed captures of the previous layouts (capture_file_test's old-version cases).
target_compile_definitions(unit_tests PRIVATE CONESCOPE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                              CONESCOPE_SAMPLES="${CMAKE_SOURCE_DIR}/captures/samples")
gtest_discover_tests(unit_tests PROPERTIES LABELS unit)

# The workbench's views without rendering (no X server needed): VTK data built from snapshots,
# and the CPU cone re-evaluation the cone view draws.
add_executable(views_tests views/views_test.cpp views/sh_lobe_view_test.cpp views/distance_field_view_test.cpp)
target_compile_options(views_tests PRIVATE ${CS_WARNINGS})
target_link_libraries(views_tests PRIVATE cs_views GTest::gtest_main)
vtk_module_autoinit(TARGETS views_tests MODULES ${VTK_LIBRARIES})
gtest_discover_tests(views_tests PROPERTIES LABELS views)

# The views rendered: under xvfb-run (Debian's VTK needs an X server), skipped without it.
add_executable(views_render_tests views/views_render_test.cpp)
target_compile_options(views_render_tests PRIVATE ${CS_WARNINGS})
target_link_libraries(views_render_tests PRIVATE cs_views GTest::gtest_main)
vtk_module_autoinit(TARGETS views_render_tests MODULES ${VTK_LIBRARIES})
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME views_render_tests COMMAND ${XVFB_RUN} -a $<TARGET_FILE:views_render_tests>)
  set_tests_properties(views_render_tests PROPERTIES LABELS views TIMEOUT 120)
  if(CONESCOPE_SANITIZE)
    # Mesa's GL driver, opened by VTK's X render window and closed at exit, leaves two 56-byte
    # callocs that LeakSanitizer can only attribute to an unknown module (no suppression can
    # name it); the leak check is off for this test alone, ASan's other checks still run.
    set_tests_properties(views_render_tests PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:exitcode=86")
  endif()
else()
  message(STATUS "xvfb-run not found: views_render_tests are built but not run (install package xvfb)")
endif()

# CLI tests drive the real executable.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v cli_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>;CONESCOPE_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;CONESCOPE_SPIRV_BUILD_DIR=${CONESCOPE_SPIRV_DIR}"
  LABELS cli TIMEOUT 600)

# `conescope bench`'s roofline, achieved/roofline and profiling overhead (issue 13), small.
add_test(NAME bench_cli_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v bench_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(bench_cli_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>;CONESCOPE_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;CONESCOPE_SPIRV_BUILD_DIR=${CONESCOPE_SPIRV_DIR}"
  LABELS cli TIMEOUT 600)

add_test(NAME capture_cli_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v capture_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(capture_cli_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>;CONESCOPE_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;CONESCOPE_SAMPLES=${CMAKE_SOURCE_DIR}/captures/samples"
  LABELS cli TIMEOUT 900)

# The committed sample captures (captures/samples/), replayed with --check and validation on:
# any changed output fails. After an intended change: make update-capture-references.
file(GLOB CAPTURE_SAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/captures/samples/*.capture)
foreach(sample ${CAPTURE_SAMPLES})
  get_filename_component(sample_name ${sample} NAME_WE)
  add_test(NAME capture_sample_${sample_name} COMMAND conescope replay ${sample} --check --validate)
  set_tests_properties(capture_sample_${sample_name} PROPERTIES LABELS "capture;gpu" TIMEOUT 600)
endforeach()

# The capture reader under libFuzzer (clang, ASan, UBSan), briefly: any crash fails the test.
add_test(NAME capture_fuzz
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_capture_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/capture-fuzz 20)
set_tests_properties(capture_fuzz PROPERTIES LABELS fuzz TIMEOUT 900)

# GUI tests: scripted `conescope gui` runs under xvfb-run (screenshot and layout checks), and its
# refusals. They share the machine's 2 cores with the other tests, hence RUN_SERIAL.
add_test(NAME gui_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v gui_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/gui)
set_tests_properties(gui_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>"
  LABELS gui TIMEOUT 600)
# The SH lobe view's tab: one scripted run (about 20 s).
add_test(NAME gui_lobes_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v lobes_gui_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/gui)
set_tests_properties(gui_lobes_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>"
  LABELS gui TIMEOUT 300)
add_test(NAME gui_capture_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v capture_gui_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/gui)
set_tests_properties(gui_capture_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>;CONESCOPE_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;CONESCOPE_SAMPLES=${CMAKE_SOURCE_DIR}/captures/samples"
  LABELS gui TIMEOUT 600)

# The reference path tracer (Embree, CPU only): against exact answers, determinism, error figures;
# the courtyard probe's regions.
add_executable(reference_tests reference/reference_test.cpp reference/probe_regions_test.cpp)
target_compile_options(reference_tests PRIVATE ${CS_WARNINGS})
target_link_libraries(reference_tests PRIVATE cs_reference GTest::gtest_main)
gtest_discover_tests(reference_tests PROPERTIES LABELS reference TIMEOUT 300)

# `conescope reference` and `quality`: files, figures against the exact answers, bad input, and
# the recorded baseline (docs/quality-baseline.json).
add_test(NAME quality_cli_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v quality_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(quality_cli_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>;CONESCOPE_QUALITY_BASELINE=${CMAKE_SOURCE_DIR}/docs/quality-baseline.json"
  LABELS cli TIMEOUT 900)

# Issue 12's light against the exact answers (quality_test.LightAgainstTheExactAnswers, six
# 40-frame quality runs): its own entry, so it runs beside the rest (make test-sanitize skips it).
add_test(NAME quality_light_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v quality_test.LightAgainstTheExactAnswers
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(quality_light_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>;CONESCOPE_QUALITY_BASELINE=${CMAKE_SOURCE_DIR}/docs/quality-baseline.json;CONESCOPE_QUALITY_LIGHT=1"
  LABELS cli TIMEOUT 900)

# The longest tests start first (ctest -j orders by COST; a clean clone has no timing history),
# so they overlap the many short ones instead of running alone at the end. Seconds seen here.
set_tests_properties(capture_cli_tests PROPERTIES COST 190)
set_tests_properties(capture_fuzz PROPERTIES COST 190)
set_tests_properties(quality_cli_tests PROPERTIES COST 250)
set_tests_properties(quality_light_tests PROPERTIES COST 300)
set_tests_properties(gui_tests PROPERTIES COST 130)
set_tests_properties(cli_tests PROPERTIES COST 95)

# core/'s floors: what the passes share (render/, graph/, vk/) and the passes themselves
# (passes/, cascades/) never include the renderer that composes them (frame/).
add_test(NAME core_include_direction
  COMMAND sh -c "if grep -rn '#include \"core/frame/' core/render core/graph core/vk core/passes core/cascades; then echo 'a lower floor of core/ includes core/frame/ (above it)'; exit 1; fi"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
