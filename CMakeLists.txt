# ConeScope: cascaded voxel cone tracing GI workbench (see README.md).
# Every dependency comes from a Debian 12 package; .ci/install-deps installs them.
cmake_minimum_required(VERSION 3.25)
# C as well as C++: VTK's package config (later, views/) fails on MPI without it.
project(ConeScope VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Project code is warning-free at -Wall -Wextra; CONESCOPE_WERROR turns that into a gate (CI).
option(CONESCOPE_WERROR "Treat warnings in project code as errors" OFF)
# -Wno-missing-field-initializers: Vulkan's `VkFooInfo info{VK_STRUCTURE_TYPE_FOO_INFO};` idiom
# value-initialises every other member on purpose; -Wextra would flag each one.
set(CS_WARNINGS -Wall -Wextra -Wno-missing-field-initializers)
if(CONESCOPE_WERROR)
  list(APPEND CS_WARNINGS -Werror)
endif()

# AddressSanitizer and UBSan for the whole build (`make test-sanitize` configures build-sanitize/
# with it). vptr is left out: it needs RTTI, and Debian's glslang is built without. Any UBSan
# finding aborts (no recover), as an ASan one does, so a finding fails the test that hit it.
option(CONESCOPE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(CONESCOPE_SANITIZE)
  # -Wno-maybe-uninitialized: with ASan, GCC 12 warns about libstdc++'s own <regex> (GCC bug
  # 105616, a false positive), which -Werror would make fatal.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)  # before glslang: its config needs Threads::Threads
find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
# find_package(OpenImageIO) is broken on stock Debian 12; pkg-config is not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
# The reference path tracer (core/reference/) and the dynamic meshes' visibility bake (P21,
# core/passes/dynamic_occlusion_bake.cpp): Embree 3 (Debian 12's libembree-dev is 3.13).
find_package(embree 3 REQUIRED)
# Shader reflection (core/vk/shader_reflection.cpp): SPIRV-Cross's C API, Debian's
# libspirv-cross-c-shared-dev.
find_package(spirv_cross_c_shared REQUIRED)

# The workbench GUI (views/, workbench/gui/): GLFW window, OpenGL 3 Dear ImGui, VTK views.
# Without COMPONENTS find_package(VTK) looks for Qt and fails on Debian 12.
find_package(glfw3 3.3 CONFIG REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui>=1.86)
# Debian ships the ImGui backends as sources only; they are compiled from there (workbench/).
set(IMGUI_BACKENDS_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH "Dear ImGui backend sources")
if(NOT EXISTS ${IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp OR NOT EXISTS ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
  # Slim images drop /usr/share/doc (dpkg path-exclude): the package is there, its sources not.
  message(FATAL_ERROR "Dear ImGui backend sources not found in ${IMGUI_BACKENDS_DIR} (imgui_impl_glfw.cpp, "
    "imgui_impl_opengl3.cpp). Reinstall libimgui-dev where dpkg keeps /usr/share/doc, or pass "
    "-DIMGUI_BACKENDS_DIR=<folder with the 1.86 backend sources>.")
endif()
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor FiltersCore FiltersSources FiltersGeneral FiltersHybrid ImagingCore
  RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType RenderingVolume
  RenderingVolumeOpenGL2 InteractionStyle)

include(cmake/Shaders.cmake)

add_subdirectory(shaders)
add_subdirectory(core)
add_subdirectory(views)
add_subdirectory(captures)
add_subdirectory(workbench)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
