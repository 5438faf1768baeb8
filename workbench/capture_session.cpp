#include "workbench/capture_session.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "captures/scene_codec.h"
#include "core/cascades/cascades.h"
#include "core/scene/probe_scenes.h"
#include "workbench/session.h"

#ifndef CONESCOPE_VERSION
#define CONESCOPE_VERSION "unknown"
#endif

namespace cs {

using nlohmann::ordered_json;

const char* conescope_version() { return CONESCOPE_VERSION; }

std::string capture_scene_source(const std::string& scene) {
    if (is_builtin_scene_name(scene)) return "builtin:" + scene;
    return is_probe_scene_name(scene) ? scene : std::filesystem::absolute(scene).string();
}

CaptureHeader make_capture_header(const Context& ctx, const Scene& scene, const std::string& scene_source, bool embed,
                                  const ParamRegistry& params, uint32_t width, uint32_t height, uint32_t frames_planned,
                                  const std::string& camera_path, double tolerance) {
    CaptureHeader header;
    header.conescope_version = conescope_version();
    header.created_utc = utc_now_iso8601();
    const DeviceInfo& d = ctx.info();
    header.device_name = d.name, header.device_type = d.type, header.driver = d.driver, header.api_version = d.api_version;
    header.width = width, header.height = height;
    header.frame_seconds = kFrameSeconds;
    header.frames_planned = frames_planned;
    header.camera_path = camera_path;
    header.tolerance = tolerance;
    header.scene_name = scene.name;
    header.scene_source = scene_source;
    std::vector<uint8_t> blob = encode_scene(scene);
    header.scene_hash = fnv1a_hex(blob);
    if (embed) header.scene_blob = std::move(blob);
    for (const auto& name : params.names()) header.params[name] = params.value_text(name);
    return header;
}

std::map<std::string, std::string> param_differences(const ParamRegistry& before, const ParamRegistry& after) {
    std::map<std::string, std::string> changes;
    for (const auto& name : after.names())
        if (!before.has(name) || before.value_text(name) != after.value_text(name)) changes[name] = after.value_text(name);
    return changes;
}

Result<bool> apply_param_changes(ParamRegistry& params, const CaptureFrame& inputs) {
    bool rebuild = false;
    for (const auto& [name, value] : inputs.param_changes) {
        const std::string before = params.has(name) ? params.value_text(name) : "";
        if (auto s = params.set(name, value); !s)
            return make_error("frame " + std::to_string(inputs.frame) + ": " + s.error().message);
        if (!params.spec(name).live && params.value_text(name) != before) rebuild = true;
    }
    return rebuild;
}

Result<RenderedFrame> render_frame_for_capture(Renderer& renderer, uint32_t renderer_first_frame, const CaptureFrame& inputs,
                                               bool hash_pass_outputs) {
    const uint32_t local_frame = inputs.frame - renderer_first_frame;
    renderer.camera() = inputs.camera;
    const auto start = std::chrono::steady_clock::now();
    renderer.render_frame(inputs.t_seconds);
    renderer.finish();
    RenderedFrame out;
    CaptureFrame& f = out.frame;
    f.frame = inputs.frame;
    f.t_seconds = inputs.t_seconds;
    f.camera = inputs.camera;
    f.param_changes = inputs.param_changes;
    f.cpu_frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    const Scene& scene = renderer.scene();
    for (const auto& c : scene.capsules) {
        glm::vec3 a, b;
        c.endpoints_at(inputs.t_seconds, a, b);
        f.objects.push_back({c.name, "capsule", {a.x, a.y, a.z, b.x, b.y, b.z}});
    }
    for (const auto& m : scene.meshes) {
        if (!m.dynamic) continue;
        const glm::mat4 t = m.path.transform_at(inputs.t_seconds);
        std::vector<float> values(&t[0][0], &t[0][0] + 16);
        f.objects.push_back({m.name, "mesh", std::move(values)});
    }
    const auto& levels = renderer.cascade_levels_per_frame();
    if (local_frame < levels.size()) f.cascade_levels = levels[local_frame];
    const auto& fails = renderer.fail_counts_per_frame();
    if (local_frame < fails.size()) f.fail_pixels = fails[local_frame];

    const PassGraph& graph = renderer.graph();
    if (graph.frame_records().empty() || graph.frame_records().back().frame != local_frame)
        return make_error("frame " + std::to_string(inputs.frame) + ": its GPU timings did not arrive");
    for (const PassEvent& e : graph.frame_records().back().events)
        f.timings.push_back({graph.passes()[e.pass].name, std::max(0.0, (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6),
                             (e.cpu_end_ns - e.cpu_begin_ns) * 1e-6});

    auto add_output = [&](const std::string& name, ImageSnapshot image) {
        f.outputs.push_back({name, image.width, image.height, image.channels, image_hash(image)});
        image.name = name;
        out.images.emplace(name, std::move(image));
    };
    add_output("final", snapshot_image(renderer.radiance()));
    add_output("final-ldr", snapshot_image(renderer.ldr()));
    if (hash_pass_outputs) {
        std::map<Image*, ImageSnapshot> read;  // an image several passes write is read back once
        for (const auto& [pass, image] : pass_output_images(renderer.graph())) {
            auto it = read.find(image);
            if (it == read.end()) it = read.emplace(image, snapshot_image(*image)).first;
            add_output("pass/" + pass + "/" + image->name(), it->second);
        }
    }
    std::sort(f.outputs.begin(), f.outputs.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return out;
}

Result<std::vector<CaptureVolume>> cascade_volumes(Renderer& renderer, const std::vector<std::string>& names) {
    std::vector<CaptureVolume> volumes;
    Cascades* cascades = renderer.cascades();
    if (!cascades || names.empty()) return volumes;
    const auto& constants = cascades->constants();
    ordered_json levels = ordered_json::array();
    for (int l = 0; l < cascades->config().count; ++l) {
        const glm::vec4 ov = constants.levels[l].origin_voxel;
        levels.push_back({{"level", l},
                          {"origin", {ov.x, ov.y, ov.z}},
                          {"voxel_size", ov.w},
                          {"resolution", cascades->config().resolution},
                          {"filled", cascades->levels()[size_t(l)].filled}});
    }
    const bool all = std::find(names.begin(), names.end(), "all") != names.end();
    for (auto& [name, image] : cascades->textures().inspectable()) {
        if (!all && std::find(names.begin(), names.end(), name) == names.end()) continue;
        volumes.push_back({name, snapshot_volume(*image), levels.dump()});
    }
    return volumes;
}

std::vector<std::string> cascade_texture_names(Renderer& renderer) {
    std::vector<std::string> names;
    if (renderer.cascades())
        for (auto& [name, image] : renderer.cascades()->textures().inspectable()) names.push_back(name);
    return names;
}

}  // namespace cs
