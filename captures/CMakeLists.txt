# captures/: the capture file (SQLite; FORMAT.md has the schema), its reader and writer, and
# the embedded-scene codec. CPU only: it knows core's scene model and snapshots, no Vulkan,
# so the fuzz target (fuzz/) builds it alone with clang.
find_package(SQLite3 REQUIRED)
add_library(cs_captures STATIC
  sqlite_db.cpp
  scene_codec.cpp
  capture_file.cpp
)
target_include_directories(cs_captures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(cs_captures PRIVATE ${CS_WARNINGS})
target_link_libraries(cs_captures PUBLIC cs_scene SQLite::SQLite3 glm::glm PRIVATE nlohmann_json::nlohmann_json)
