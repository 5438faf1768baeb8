# The scene model and its loaders: CPU only, no Vulkan, so unit tests link it alone.
add_library(cs_scene STATIC
  scene.cpp
  demo_scene.cpp
  cornell_scene.cpp
  probe_scenes.cpp
  load_scene.cpp
  load_obj.cpp
  load_gltf.cpp
  load_json.cpp
  particles.cpp
)
# The include root is the repository root ("core/scene/scene.h"), written relative to this file
# so the library also builds from a standalone project that add_subdirectory()s it.
target_include_directories(cs_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_compile_options(cs_scene PRIVATE ${CS_WARNINGS})
target_link_libraries(cs_scene PUBLIC glm::glm
  PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
