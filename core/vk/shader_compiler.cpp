#include "core/vk/shader_compiler.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <spirv-tools/libspirv.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>

namespace cs {

namespace fs = std::filesystem;

std::string shader_source_dir() {
    if (const char* env = std::getenv("CONESCOPE_SHADER_DIR")) return env;
    return CONESCOPE_SHADER_DIR;
}

std::string spirv_dir() {
    if (const char* env = std::getenv("CONESCOPE_SPIRV_DIR")) return env;
    return CONESCOPE_SPIRV_DIR;
}

namespace {

Result<std::string> read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(path + ": cannot open shader file");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Resolves #include "x" relative to the including file, then to the shader root.
class Includer : public glslang::TShader::Includer {
public:
    IncludeResult* includeLocal(const char* header, const char* includer, size_t depth) override {
        fs::path local = fs::path(includer).parent_path() / header;
        if (auto* r = try_open(local)) return r;
        return includeSystem(header, includer, depth);
    }
    IncludeResult* includeSystem(const char* header, const char*, size_t) override {
        return try_open(fs::path(shader_source_dir()) / header);
    }
    void releaseInclude(IncludeResult* result) override {
        if (!result) return;
        delete static_cast<std::string*>(result->userData);
        delete result;
    }

private:
    IncludeResult* try_open(const fs::path& path) {
        auto text = read_text(path.string());
        if (!text) return nullptr;
        auto* content = new std::string(std::move(*text));
        return new IncludeResult(path.string(), content->data(), content->size(), content);
    }
};

// glslang reports "ERROR: <file>:<line>: <message>"; restate as "<file>:<line>: error: ...".
std::string format_log(const std::string& log) {
    static const std::regex line_re(R"(^(ERROR|WARNING): (.+?):(\d+): (.*)$)");
    std::istringstream in(log);
    std::string line, out;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_match(line, m, line_re)) {
            out += m[2].str() + ":" + m[3].str() + ": " + (m[1] == "ERROR" ? "error: " : "warning: ") + m[4].str() + "\n";
        } else if (!line.empty() && line.find("compilation errors") == std::string::npos) {
            out += line + "\n";
        }
    }
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
}

}  // namespace

namespace {
std::mutex overrides_mutex;
std::map<std::string, Spirv> overrides;
}  // namespace

void set_spirv_override(const std::string& shader_file, Spirv code) {
    std::lock_guard lock(overrides_mutex);
    overrides[shader_file] = std::move(code);
}

void clear_spirv_overrides() {
    std::lock_guard lock(overrides_mutex);
    overrides.clear();
}

Result<Spirv> load_spirv(const std::string& shader_file) {
    {
        std::lock_guard lock(overrides_mutex);
        if (auto it = overrides.find(shader_file); it != overrides.end()) return it->second;
    }
    const std::string path = spirv_dir() + "/" + shader_file + ".spv";
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return make_error(path + ": compiled shader not found (was the project built? run `make build`)");
    const auto size = size_t(in.tellg());
    if (size == 0 || size % 4 != 0) return make_error(path + ": not a SPIR-V file (size " + std::to_string(size) + ")");
    Spirv code(size / 4);
    in.seekg(0);
    in.read(reinterpret_cast<char*>(code.data()), std::streamsize(size));
    if (code[0] != 0x07230203u) return make_error(path + ": not a SPIR-V file (bad magic number)");
    return code;
}

std::vector<std::string> project_shader_files() {
    std::vector<std::string> files;
    const std::string list = CONESCOPE_SHADER_FILES;  // comma-separated, from CMake
    size_t start = 0;
    while (start <= list.size()) {
        const size_t end = std::min(list.find(',', start), list.size());
        if (end > start) files.push_back(list.substr(start, end - start));
        start = end + 1;
    }
    return files;
}

Status check_project_shaders() {
    spvtools::SpirvTools tools(SPV_ENV_VULKAN_1_3);
    for (const std::string& file : project_shader_files()) {
        auto code = load_spirv(file);
        if (!code) return code.error();
        std::string first_message;
        tools.SetMessageConsumer([&](spv_message_level_t, const char*, const spv_position_t& at, const char* message) {
            if (!first_message.empty()) return;
            // The message may quote the damaged bytes: keep it printable.
            for (const char* c = message; *c; ++c) {
                const unsigned char u = static_cast<unsigned char>(*c);
                if (u >= 0x20 && u < 0x7f) {
                    first_message += *c;
                } else {
                    char hex[8];
                    std::snprintf(hex, sizeof hex, "\\x%02x", u);
                    first_message += hex;
                }
            }
            first_message += " (word " + std::to_string(at.index) + ")";
        });
        if (!tools.Validate(code->data(), code->size()))
            return make_error(spirv_dir() + "/" + file + ".spv: invalid SPIR-V: " + first_message +
                              "; rebuild the shaders (`make build`)");
    }
    return ok_status();
}

Result<Spirv> compile_glsl_source(const std::string& source, const std::string& virtual_path) {
    static std::once_flag init_once;
    std::call_once(init_once, [] { glslang::InitializeProcess(); });

    const std::string ext = fs::path(virtual_path).extension().string();
    EShLanguage stage;
    if (ext == ".vert") stage = EShLangVertex;
    else if (ext == ".frag") stage = EShLangFragment;
    else if (ext == ".comp") stage = EShLangCompute;
    else return make_error(virtual_path + ": unknown shader stage '" + ext + "' (expected .vert, .frag or .comp)");

    glslang::TShader shader(stage);
    const char* text = source.c_str();
    const char* name = virtual_path.c_str();
    shader.setStringsWithLengthsAndNames(&text, nullptr, &name, 1);
    shader.setEnvInput(glslang::EShSourceGlsl, stage, glslang::EShClientVulkan, 100);
    shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
    shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
    Includer includer;
    const auto messages = EShMessages(EShMsgSpvRules | EShMsgVulkanRules);
    if (!shader.parse(GetDefaultResources(), 460, false, messages, includer))
        return make_error(format_log(shader.getInfoLog()));
    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(messages)) return make_error(virtual_path + ": link error: " + format_log(program.getInfoLog()));
    Spirv spirv;
    glslang::SpvOptions options;
    glslang::GlslangToSpv(*program.getIntermediate(stage), spirv, &options);
    return spirv;
}

Result<Spirv> compile_glsl_file(const std::string& path) {
    fs::path full = path;
    if (!full.is_absolute() && !fs::exists(full)) full = fs::path(shader_source_dir()) / path;
    auto text = read_text(full.string());
    if (!text) return text.error();
    return compile_glsl_source(*text, full.string());
}

}  // namespace cs
