// SPIR-V for the passes: loaded from the files glslangValidator wrote at build time, or
// compiled at run time by the glslang library (hot reload, tests), with the same include root
// (shaders/) so both give the same program. Compile errors name the file and line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"

namespace cs {

using Spirv = std::vector<uint32_t>;

// Directory of the GLSL sources (shaders/) and of the build's SPIR-V, overridable with the
// environment variables CONESCOPE_SHADER_DIR / CONESCOPE_SPIRV_DIR.
std::string shader_source_dir();
std::string spirv_dir();

// Loads "<spirv_dir>/<file>.spv", e.g. load_spirv("tonemap.comp"), unless hot reload has
// replaced that shader (set_spirv_override): then the replacement.
Result<Spirv> load_spirv(const std::string& shader_file);

// Every shader the project builds (shaders/CMakeLists.txt), e.g. "tonemap.comp".
std::vector<std::string> project_shader_files();
// Loads every project shader as load_spirv would and validates it for Vulkan 1.3 (the rules of
// spirv-val, SPIRV-Tools): the first that is missing, not SPIR-V or invalid SPIR-V is an error
// naming its file. Commands call it before they make a renderer, whose passes would abort.
Status check_project_shaders();

// Hot reload: from now on load_spirv(shader_file) gives `code` (pipelines made afterwards use
// it; existing pipelines are untouched). Thread-safe.
void set_spirv_override(const std::string& shader_file, Spirv code);
void clear_spirv_overrides();

// Compiles a GLSL file (stage from its extension: .vert .frag .comp) for Vulkan 1.3.
// `path` may be relative to shader_source_dir(). Errors read "<file>:<line>: <message>".
Result<Spirv> compile_glsl_file(const std::string& path);

// Compiles GLSL text; `virtual_path` names it in errors and sets the stage by its extension.
Result<Spirv> compile_glsl_source(const std::string& source, const std::string& virtual_path);

}  // namespace cs
