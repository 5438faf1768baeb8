# workbench/: the `conescope` executable. Ties core (and later views/, captures/) together.
add_library(cs_workbench STATIC
  cli_values.cpp
  output_dir.cpp
  run_command.cpp
  session.cpp
  bench_command.cpp
  camera_path.cpp
  capture_commands.cpp
  capture_session.cpp
)
target_include_directories(cs_workbench PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(cs_workbench PRIVATE ${CS_WARNINGS})
target_link_libraries(cs_workbench PUBLIC cs_core cs_captures PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(cs_workbench PRIVATE CONESCOPE_VERSION="${PROJECT_VERSION}")

add_executable(conescope main.cpp)
set_target_properties(conescope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(conescope PRIVATE ${CS_WARNINGS})
target_link_libraries(conescope PRIVATE cs_workbench CLI11::CLI11)
