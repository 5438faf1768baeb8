# Unit tests of the scene module (CPU only): built-in scenes, paths, validation and loaders.
include(GoogleTest)
add_executable(scene_tests
  path_test.cpp
  validate_test.cpp
  demo_scene_test.cpp
  cornell_scene_test.cpp
  load_scene_test.cpp
  load_obj_test.cpp
  load_gltf_test.cpp
  load_json_test.cpp
  particles_test.cpp
)
target_compile_options(scene_tests PRIVATE ${CS_WARNINGS})
target_compile_definitions(scene_tests PRIVATE CONESCOPE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
target_link_libraries(scene_tests PRIVATE cs_scene GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(scene_tests)
