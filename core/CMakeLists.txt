# core/: no window, no ImGui, no VTK. The scene model, Vulkan device and resources, shader
# compiling, the pass graph, the GI passes, CPU snapshots and output writers.
add_subdirectory(scene)

add_library(cs_core STATIC
  params.cpp
  cascades/cascade_config.cpp
  cascades/cascades.cpp
  cascades/cascade_scroll.cpp
  cascades/cascade_voxelize.cpp
  cascades/cascade_solid_fill.cpp
  cascades/cascade_resolve.cpp
  cascades/cascade_light.cpp
  cascades/cascade_light_fill.cpp
  cascades/cascade_propagate.cpp
  cascades/cascade_precombine.cpp
  cascades/cascade_far.cpp
  cascades/cascade_sh.cpp
  cascades/cascade_jfa_seed.cpp
  cascades/cascade_jfa_step.cpp
  cascades/cascade_distance.cpp
  cascades/cascade_export.cpp
  cascades/cone_footprint.cpp
  vk/context.cpp
  vk/resources.cpp
  vk/shader_compiler.cpp
  vk/shader_reflection.cpp
  vk/pipeline.cpp
  graph/pass_graph.cpp
  graph/barrier_plan.cpp
  graph/binding_table.cpp
  graph/timing.cpp
  graph/fetch_counter.cpp
  passes/gbuffer_pass.cpp
  passes/preview_direct_pass.cpp
  passes/tonemap_pass.cpp
  passes/screen_diffuse.cpp
  passes/screen_trace.cpp
  passes/specular.cpp
  passes/specular_lut.cpp
  passes/specular_probe.cpp
  passes/subsurface_probe.cpp
  passes/particle_probe.cpp
  passes/subsurface.cpp
  passes/upscale.cpp
  passes/fail_args.cpp
  passes/fail_trace.cpp
  passes/combine.cpp
  passes/particles.cpp
  passes/screen_occlusion.cpp
  passes/ssdo.cpp
  passes/capsule_occlusion.cpp
  passes/dynamic_occlusion.cpp
  passes/dynamic_occlusion_bake.cpp
  passes/occlusion_factors.cpp
  passes/roofline_sample.cpp
  passes/roofline_bandwidth.cpp
  passes/roofline.cpp
  frame/renderer.cpp
  render/scene_gpu.cpp
  render/mesh_pipeline.cpp
  output/image_writer.cpp
  output/vtk_xml.cpp
  snapshot.cpp
  output/timings_report.cpp
)
target_include_directories(cs_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
target_compile_options(cs_core PRIVATE ${CS_WARNINGS})
# The shader list as one comma-separated string (a ";" list would split the definition).
string(REPLACE ";" "," CONESCOPE_SHADER_FILES "${CONESCOPE_SHADER_SOURCES}")
target_compile_definitions(cs_core PUBLIC
  CONESCOPE_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders"
  CONESCOPE_SPIRV_DIR="${CONESCOPE_SPIRV_DIR}"
  CONESCOPE_SHADER_FILES="${CONESCOPE_SHADER_FILES}")
target_link_libraries(cs_core PUBLIC cs_scene Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
  PRIVATE embree spirv-cross-c-shared glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits PkgConfig::OIIO Threads::Threads)
add_dependencies(cs_core cs_shaders)

# The reference path tracer on Embree: CPU only, beside the passes (it touches none of them).
add_library(cs_reference STATIC
  reference/reference_scene.cpp
  reference/path_tracer.cpp
  reference/image_error.cpp
  reference/probe_regions.cpp
)
target_compile_options(cs_reference PRIVATE ${CS_WARNINGS})
target_link_libraries(cs_reference PUBLIC cs_core embree PRIVATE Threads::Threads)
