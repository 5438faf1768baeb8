# cs_compile_shaders(TARGET <name> SOURCES <glsl files...>)
# Compiles each GLSL file to SPIR-V with glslangValidator at build time. Include dependencies
# are tracked through the depfile glslangValidator writes (--depfile), so editing a shared
# header under shaders/shared/ recompiles every shader that includes it.
function(cs_compile_shaders)
  cmake_parse_arguments(ARG "" "TARGET;OUTPUT_DIR" "SOURCES" ${ARGN})
  file(MAKE_DIRECTORY "${ARG_OUTPUT_DIR}")
  set(spirv_files)
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(source_abs "${source}" ABSOLUTE)
    get_filename_component(source_name "${source}" NAME)
    set(output "${ARG_OUTPUT_DIR}/${source_name}.spv")
    set(depfile "${ARG_OUTPUT_DIR}/${source_name}.d")
    add_custom_command(
      OUTPUT "${output}"
      COMMAND "${GLSLANG_VALIDATOR}" -V --target-env vulkan1.3 -g
              -I${CMAKE_SOURCE_DIR}/shaders
              --depfile "${depfile}"
              -o "${output}" "${source_abs}"
      DEPENDS "${source_abs}"
      DEPFILE "${depfile}"
      COMMENT "glslangValidator ${source_name}"
      VERBATIM)
    list(APPEND spirv_files "${output}")
  endforeach()
  add_custom_target(${ARG_TARGET} ALL DEPENDS ${spirv_files})
endfunction()
