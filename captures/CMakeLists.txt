# captures/: the capture file (SQLite; FORMAT.md has the schema), its reader and writer, and
# the embedded-scene codec. CPU only: it knows core's scene model and snapshots, no Vulkan,
# so the fuzz target (fuzz/) builds it alone with clang. capture_file.h is the public API;
# capture_codec.h (value encodings, JSON columns) is shared by the writer and reader only.
find_package(SQLite3 REQUIRED)
add_library(cs_captures STATIC
  sqlite_db.cpp
  scene_codec.cpp
  capture_codec.cpp
  capture_file.cpp
  capture_reader.cpp
  capture_writer.cpp
)
target_include_directories(cs_captures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(cs_captures PRIVATE ${CS_WARNINGS})
target_link_libraries(cs_captures PUBLIC cs_scene SQLite::SQLite3 glm::glm PRIVATE nlohmann_json::nlohmann_json)
