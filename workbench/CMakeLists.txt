# workbench/: the `conescope` executable. Ties core, views/ (and later captures/) together.
add_library(cs_workbench STATIC
  cli_values.cpp
  output_dir.cpp
  run_command.cpp
  session.cpp
  bench_command.cpp
  camera_path.cpp
  capture_command_common.cpp
  capture_record_command.cpp
  capture_replay_command.cpp
  capture_compare_command.cpp
  capture_session.cpp
  shader_watcher.cpp
  reference_command.cpp
  quality_command.cpp
  progress_line.cpp
)
target_include_directories(cs_workbench PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(cs_workbench PRIVATE ${CS_WARNINGS})
target_link_libraries(cs_workbench PUBLIC cs_core cs_reference cs_captures PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(cs_workbench PRIVATE CONESCOPE_VERSION="${PROJECT_VERSION}")

# The ImGui backends, compiled from Debian's sources (not copied into the project). Their
# own code is not held to the project's warning flags.
add_library(cs_imgui_backends STATIC
  ${IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp
  ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp
)
target_include_directories(cs_imgui_backends PUBLIC /usr/include/imgui/backends)
target_link_libraries(cs_imgui_backends PUBLIC PkgConfig::IMGUI glfw OpenGL::GL ${CMAKE_DL_LIBS})
if(CONESCOPE_SANITIZE)
  # ImGui 1.86's GL loader fills `GL3WglProc ptr[53]` with 54 entry points (imgl3w's
  # load_procs, imgui_impl_opengl3_loader.h:751): the 54th lands inside the same union, so it is
  # harmless, but UBSan's bounds check aborts every GUI start. Not our code to fix (Debian's
  # sources; upstream later sized the array from the name list): no bounds check in this library.
  target_compile_options(cs_imgui_backends PRIVATE -fno-sanitize=bounds)
endif()

# The workbench GUI: `conescope gui` (workbench/gui/).
add_library(cs_gui STATIC
  gui/gui_command.cpp
  gui/gui_layout.cpp
  gui/render_worker.cpp
  gui/viewport_views.cpp
  gui/panels.cpp
  gui/views_panel.cpp
  gui/capture_panel.cpp
  gui/reference_worker.cpp
  gui/window_layout.cpp
  gui/reference_view.cpp
)
target_compile_options(cs_gui PRIVATE ${CS_WARNINGS})
target_link_libraries(cs_gui PUBLIC cs_workbench cs_views PRIVATE cs_imgui_backends CLI11::CLI11 Threads::Threads)

add_executable(conescope main.cpp)
set_target_properties(conescope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(conescope PRIVATE ${CS_WARNINGS})
target_link_libraries(conescope PRIVATE cs_workbench cs_gui CLI11::CLI11)
vtk_module_autoinit(TARGETS conescope MODULES ${VTK_LIBRARIES})
