// load_scene: picks a built-in scene or a loader by file extension.
#include "core/scene/scene.h"
#include "core/scene/probe_scenes.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace cs {

namespace {

constexpr const char* kAccepted =
    "accepted: 'demo', 'cornell', 'cornell-mirror', 'probe:NAME' (e.g. probe:area-light), or a file ending in .obj, "
    ".gltf, .glb or .json";

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace

bool is_builtin_scene_name(const std::string& name) {
    return name == "demo" || name == "cornell" || name == "cornell-mirror";
}

Result<Scene> make_builtin_scene(const std::string& name) {
    if (name == "demo") return make_demo_scene();
    if (name == "cornell") return make_cornell_scene();
    if (name == "cornell-mirror") return make_cornell_mirror_scene();
    return make_error("'" + name + "' is not a built-in scene (built-in: 'demo', 'cornell', 'cornell-mirror')");
}

Result<Scene> load_scene(const std::string& name_or_path) {
    if (is_builtin_scene_name(name_or_path)) return make_builtin_scene(name_or_path);
    if (is_probe_scene_name(name_or_path)) {
        auto probe = make_probe_scene(name_or_path);
        if (!probe) return probe.error();
        return std::move(probe->scene);
    }
    if (name_or_path.empty()) return make_error(std::string("empty scene name; ") + kAccepted);

    const std::string ext = lower_extension(name_or_path);
    if (ext != ".obj" && ext != ".gltf" && ext != ".glb" && ext != ".json") {
        if (ext.empty()) {
            return make_error(name_or_path + ": not a built-in scene and has no file extension; " +
                              kAccepted);
        }
        return make_error(name_or_path + ": unknown scene file type '" + ext + "'; " + kAccepted);
    }
    std::error_code ec;
    const auto status = std::filesystem::status(name_or_path, ec);
    if (ec || !std::filesystem::exists(status)) return make_error(name_or_path + ": no such file");
    if (std::filesystem::is_directory(status)) return make_error(name_or_path + ": is a directory");

    if (ext == ".obj") return load_obj_scene(name_or_path);
    if (ext == ".json") return load_json_scene(name_or_path);
    return load_gltf_scene(name_or_path);
}

}  // namespace cs
