#include "workbench/session.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include "core/frame/renderer.h"
#include "core/vk/shader_compiler.h"
#include "workbench/output_dir.h"

namespace cs {

void add_session_flags(CLI::App& app, SessionOptions& o) {
    app.add_option("--scene", o.scene, "demo, cornell, cornell-mirror, probe:NAME (analytic probe scenes), or a .obj/.gltf/.glb/.json scene file")->capture_default_str();
    app.add_option("--frames", o.frames, "frames to render (30 Hz scene time)")->capture_default_str();
    app.add_option("--size", o.size, "image size WIDTHxHEIGHT")->capture_default_str();
    app.add_option("--eye", o.eye, "camera position X,Y,Z in metres (overrides the scene's)");
    app.add_option("--target", o.target, "camera target X,Y,Z in metres");
    app.add_option("--fov", o.fov_deg, "vertical field of view in degrees");
    app.add_option("--set", o.sets, "set a pipeline parameter, name=value (see `conescope params`)");
    if (!o.out.empty()) app.add_option("--out", o.out, "output directory")->capture_default_str();
    app.add_option("--device", o.device, "Vulkan device index (see `conescope devices`); default: a GPU if any");
    app.add_flag("--validate", o.validate, "enable VK_LAYER_KHRONOS_validation; errors make the command exit 1");
    app.add_flag("--force", o.force, "write over existing output: an output directory that holds other files, or an existing capture file");
}

int refuse_existing_file(const std::string& path, const std::string& flag, bool force, const std::string& command) {
    if (path.empty() || force || !std::filesystem::exists(path)) return 0;
    std::fprintf(stderr, "conescope %s: %s %s: file exists; pass --force to overwrite it\n", command.c_str(), flag.c_str(),
                 path.c_str());
    return 2;
}

int require_cascades(const Session& session, const std::string& command, const std::string& what_for) {
    if (session.params.get_bool("cascades.enabled")) return 0;
    std::fprintf(stderr, "conescope %s: --set cascades.enabled=false leaves %s\n", command.c_str(), what_for.c_str());
    return 2;
}

Status load_scene_with_camera(const std::string& name, const std::optional<std::string>& eye,
                              const std::optional<std::string>& target, std::optional<double> fov_deg, Scene& scene) {
    if (fov_deg && !(*fov_deg > 0.0 && *fov_deg < 180.0))
        return make_error("--fov " + std::to_string(*fov_deg) + ": expected degrees between 0 and 180");
    auto loaded = load_scene(name);
    if (!loaded) return loaded.error();
    scene = std::move(loaded).value();
    Camera& camera = scene.camera;
    if (eye) {
        auto v = parse_vec3("--eye", *eye);
        if (!v) return v.error();
        camera.eye = *v;
    }
    if (target) {
        auto v = parse_vec3("--target", *target);
        if (!v) return v.error();
        camera.target = *v;
    }
    if (fov_deg) camera.fov_y_deg = float(*fov_deg);
    if (glm::length(camera.eye - camera.target) < 1e-6f)
        return make_error("--eye and --target: the camera's eye and target are the same point");
    return ok_status();
}

int open_session(const SessionOptions& o, const std::string& command, Session& session) {
    auto bad_input = [&](const std::string& message) {
        std::fprintf(stderr, "conescope %s: %s\n", command.c_str(), message.c_str());
        return 2;
    };
    if (o.frames < 1 || o.frames > 100000) return bad_input("--frames " + std::to_string(o.frames) + ": expected 1 to 100000");
    auto size = parse_size("--size", o.size);
    if (!size) return bad_input(size.error().message);
    session.size = *size;
    if (auto s = load_scene_with_camera(o.scene, o.eye, o.target, o.fov_deg, session.scene); !s)
        return bad_input(s.error().message);

    Renderer::declare_params(session.params);
    if (o.declare_more_params) o.declare_more_params(session.params);
    for (const auto& [name, value] : session.scene.params)
        if (auto s = session.params.set(name, value); !s) return bad_input(o.scene + ": params: " + s.error().message);
    for (const auto& assignment : o.sets)
        if (auto s = session.params.set_assignment(assignment); !s) return bad_input("--set " + s.error().message);

    if (o.device >= 0) {
        auto devices = Context::list_devices();
        if (devices && size_t(o.device) >= devices->size())
            return bad_input("--device " + std::to_string(o.device) + ": there are " +
                             std::to_string(devices->size()) + " Vulkan device(s); see `conescope devices`");
    }
    if (!o.out.empty())
        if (auto s = prepare_output_dir(o.out, "--out", o.force); !s) return bad_input(s.error().message);

    auto ctx = Context::create({o.device, o.validate});
    if (!ctx) {
        std::fprintf(stderr, "conescope %s: %s\n", command.c_str(), ctx.error().message.c_str());
        return 1;
    }
    session.ctx = std::move(ctx).value();
    // Every pass loads its SPIR-V when the renderer is made; a missing or damaged file would
    // abort there, so it is checked here, with the file named.
    if (auto s = check_project_shaders(); !s) {
        std::fprintf(stderr, "conescope %s: %s\n", command.c_str(), s.error().message.c_str());
        return 1;
    }
    const DeviceInfo& d = session.ctx->info();
    std::printf("device %u: %s (%s), driver %s, Vulkan %s%s\n", d.index, d.name.c_str(), d.type.c_str(),
                d.driver.c_str(), d.api_version.c_str(), o.validate ? ", validation on" : "");
    const std::string frames = o.frame_count_used ? std::to_string(o.frames) + " frames at " : "rendering at ";
    std::printf("scene %s: %zu triangles, %zu capsules, %zu point lights; %s%ux%u\n", session.scene.name.c_str(),
                session.scene.triangle_count(), session.scene.capsules.size(), session.scene.point_lights.size(),
                frames.c_str(), size->width, size->height);
    std::fflush(stdout);
    return 0;
}

}  // namespace cs
