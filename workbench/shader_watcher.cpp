#include "workbench/shader_watcher.h"

#include <algorithm>

#include "core/vk/shader_compiler.h"

namespace cs {

namespace fs = std::filesystem;

namespace {

bool is_stage_file(const std::string& relative) {
    const std::string ext = fs::path(relative).extension().string();
    return relative.find('/') == std::string::npos && (ext == ".comp" || ext == ".vert" || ext == ".frag");
}

}  // namespace

ShaderWatcher::ShaderWatcher(std::string dir) : dir_(std::move(dir)) { stamps_ = scan(); }

std::map<std::string, fs::file_time_type> ShaderWatcher::scan() const {
    std::map<std::string, fs::file_time_type> stamps;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir_, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        const std::string relative = fs::relative(it->path(), dir_, ec).generic_string();
        const std::string ext = it->path().extension().string();
        if (ext == ".txt" || relative.rfind(".", 0) == 0) continue;  // CMakeLists, editor temporaries
        stamps[relative] = it->last_write_time(ec);
    }
    return stamps;
}

std::optional<ShaderWatcher::Reload> ShaderWatcher::poll() {
    auto now = scan();
    if (now == stamps_) return std::nullopt;
    bool shared_changed = false;
    std::vector<std::string> stages;
    for (const auto& [file, stamp] : now) {
        auto old = stamps_.find(file);
        if (old != stamps_.end() && old->second == stamp) continue;
        if (is_stage_file(file)) stages.push_back(file);
        else shared_changed = true;
    }
    stamps_ = std::move(now);
    for (const std::string& f : failed_)
        if (std::find(stages.begin(), stages.end(), f) == stages.end()) stages.push_back(f);
    if (shared_changed) {
        stages.clear();
        for (const auto& [file, stamp] : stamps_)
            if (is_stage_file(file)) stages.push_back(file);
    }
    Reload reload;
    std::vector<std::pair<std::string, Spirv>> compiled;
    for (const std::string& file : stages) {
        auto code = compile_glsl_file((fs::path(dir_) / file).string());
        if (!code) {
            reload.error = code.error().message;
            failed_ = stages;
            return reload;  // all or nothing: the running pipelines stay as they are
        }
        compiled.emplace_back(file, std::move(code).value());
    }
    failed_.clear();
    for (auto& [file, code] : compiled) {
        if (auto before = load_spirv(file)) reload.previous.emplace_back(file, std::move(before).value());
        set_spirv_override(file, std::move(code));
        reload.compiled.push_back(file);
    }
    return reload;
}

}  // namespace cs
