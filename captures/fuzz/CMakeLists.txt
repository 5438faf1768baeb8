# The capture reader's libFuzzer target, a project of its own because libFuzzer needs clang
# and the rest of ConeScope builds with the system compiler. tests/fuzz/run_capture_fuzz.sh
# configures it with clang, builds it and runs it briefly on the damaged-capture corpus.
cmake_minimum_required(VERSION 3.25)
project(ConeScopeCaptureFuzz C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the capture fuzz target needs clang (libFuzzer): configure with CXX=clang++")
endif()

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)

# Everything the reader runs is instrumented (SQLite itself is the system library).
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_compile_options(${SANITIZE} -fsanitize=fuzzer-no-link)
add_link_options(-fsanitize=address,undefined)
set(CS_WARNINGS -Wall -Wextra -Wno-missing-field-initializers)

get_filename_component(CS_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
add_subdirectory(${CS_ROOT}/core/scene scene)
add_subdirectory(${CS_ROOT}/captures captures)

add_executable(capture_fuzzer fuzz_capture_reader.cpp)
target_link_libraries(capture_fuzzer PRIVATE cs_captures)
target_link_options(capture_fuzzer PRIVATE -fsanitize=fuzzer)
