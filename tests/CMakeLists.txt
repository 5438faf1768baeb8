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
  gpu/screen_trace_test.cpp
  gpu/cone_footprint_test.cpp
)
target_compile_options(gpu_tests PRIVATE ${CS_WARNINGS})
target_include_directories(gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gpu_tests PRIVATE cs_core cs_views GTest::gtest_main)
vtk_module_autoinit(TARGETS gpu_tests MODULES ${VTK_LIBRARIES})
gtest_discover_tests(gpu_tests PROPERTIES LABELS gpu TIMEOUT 300)

add_executable(unit_tests
  unit/params_test.cpp
  unit/timing_test.cpp
  unit/cli_values_test.cpp
  unit/cascade_config_test.cpp
  unit/vtk_xml_test.cpp
  unit/shader_watcher_test.cpp
)
target_compile_options(unit_tests PRIVATE ${CS_WARNINGS})
target_link_libraries(unit_tests PRIVATE cs_workbench GTest::gtest_main)
gtest_discover_tests(unit_tests PROPERTIES LABELS unit)

# The workbench's views without rendering (no X server needed): VTK data built from snapshots,
# and the CPU cone re-evaluation the cone view draws.
add_executable(views_tests views/views_test.cpp)
target_compile_options(views_tests PRIVATE ${CS_WARNINGS})
target_link_libraries(views_tests PRIVATE cs_views GTest::gtest_main)
vtk_module_autoinit(TARGETS views_tests MODULES ${VTK_LIBRARIES})
gtest_discover_tests(views_tests PROPERTIES LABELS views)

# CLI tests drive the real executable.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v cli_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>;CONESCOPE_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data"
  LABELS cli TIMEOUT 600)

# GUI tests: scripted `conescope gui` runs under xvfb-run (screenshot and layout checks), and its
# refusals. They share the machine's 2 cores with the other tests, hence RUN_SERIAL.
add_test(NAME gui_tests
  COMMAND ${Python3_EXECUTABLE} -m unittest -v gui_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/gui)
set_tests_properties(gui_tests PROPERTIES
  ENVIRONMENT "CONESCOPE=$<TARGET_FILE:conescope>"
  LABELS gui TIMEOUT 600)
