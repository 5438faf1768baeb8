// Shader hot reload: watches the GLSL sources for saved changes, recompiles what a change
// affects with the run-time compiler and, only when every one compiles, hands the new SPIR-V
// to load_spirv (set_spirv_override) so pipelines made from then on use it. On a compile error
// nothing is replaced: the running pipelines stay, and the error names the file and line.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vk/shader_compiler.h"

namespace cs {

class ShaderWatcher {
public:
    // `dir`: the shader source root (shaders/); its current state is the baseline.
    explicit ShaderWatcher(std::string dir);

    struct Reload {
        std::vector<std::string> compiled;  // stage files now overridden, e.g. "tonemap.comp"
        std::string error;                  // "<file>:<line>: error: ..." when one failed; then nothing changed
        // What load_spirv gave for each compiled file before: to put back when the new code
        // compiles but a pass refuses it (its binding table disagrees; SetupError).
        std::vector<std::pair<std::string, Spirv>> previous;
    };
    // Looks at modification times; nothing when no file changed since the last poll. A change
    // to a shared header (a file that is not a .comp/.vert/.frag) recompiles every stage file.
    std::optional<Reload> poll();

private:
    std::map<std::string, std::filesystem::file_time_type> scan() const;
    std::string dir_;
    std::map<std::string, std::filesystem::file_time_type> stamps_;
    std::vector<std::string> failed_;  // stage files of a failed reload: recompiled with the next change
};

}  // namespace cs
