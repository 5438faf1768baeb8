# Every GLSL program of the project, compiled to SPIR-V at build time (cmake/Shaders.cmake).
set(CONESCOPE_SPIRV_DIR "${CMAKE_BINARY_DIR}/spirv" CACHE INTERNAL "")
# The list is also handed to core (CONESCOPE_SHADER_FILES), which checks every compiled file
# before a renderer is made, so a missing or damaged one is an error naming it, not an abort.
set(CONESCOPE_SHADER_SOURCES
  gbuffer.vert
  gbuffer.frag
  preview_direct.comp
  tonemap.comp
  layout_probe.comp
  cascade_voxelize.vert
  cascade_voxelize.frag
  cascade_solid_fill.comp
  cascade_resolve.comp
  cascade_light.comp
  cascade_light_fill.comp
  cascade_propagate.comp
  cascade_precombine.comp
  cascade_far.comp
  cascade_scroll.comp
  cascade_sh.comp
  cascade_jfa_seed.comp
  cascade_jfa_step.comp
  cascade_distance.comp
  ssdo.comp
  capsule_occlusion.comp
  dynamic_occlusion.comp
  screen_trace.comp
  upscale.comp
  fail_args.comp
  fail_trace.comp
  specular.comp
  subsurface.comp
  combine.comp
  particle_volume.comp
  particle_light.comp
  particle_bin.comp
  particles.comp
  roofline_sample.comp
  roofline_bandwidth.comp
)
set(CONESCOPE_SHADER_SOURCES "${CONESCOPE_SHADER_SOURCES}" CACHE INTERNAL "")
cs_compile_shaders(TARGET cs_shaders OUTPUT_DIR "${CONESCOPE_SPIRV_DIR}" SOURCES ${CONESCOPE_SHADER_SOURCES})
