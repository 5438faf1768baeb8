#include "workbench/run_command.h"

#include <cstdio>
#include <filesystem>

#include "core/frame/renderer.h"
#include "core/output/image_writer.h"
#include "core/output/timings_report.h"
#include "core/params.h"
#include "core/scene/scene.h"
#include "core/vk/context.h"
#include "workbench/cli_values.h"
#include "workbench/output_dir.h"

namespace cs {

namespace fs = std::filesystem;

namespace {

int bad_input(const std::string& message) {
    std::fprintf(stderr, "conescope run: %s\n", message.c_str());
    return 2;
}

bool writes(ImageAccess a) {
    return a == ImageAccess::StorageWrite || a == ImageAccess::StorageReadWrite || a == ImageAccess::ColorAttachment ||
           a == ImageAccess::DepthAttachment || a == ImageAccess::TransferDst;
}

// Every image each pass writes, as DIR/passes/<pass>/<image>.exr (and .png for display images).
Status dump_pass_outputs(PassGraph& graph, const std::string& dir, std::vector<std::string>& written) {
    for (const auto& pass : graph.passes()) {
        const fs::path pass_dir = fs::path(dir) / "passes" / pass.name;
        std::error_code ec;
        fs::create_directories(pass_dir, ec);
        if (ec) return make_error(pass_dir.string() + ": cannot create directory (" + ec.message() + ")");
        for (const auto& use : pass.images) {
            if (!writes(use.access)) continue;
            ImageSnapshot snap = snapshot_image(*use.image);
            const std::string base = (pass_dir / use.image->name()).string();
            if (snap.srgb_encoded) {
                if (auto s = write_png(base + ".png", snap); !s) return s.error();
                written.push_back(base + ".png");
            } else {
                if (auto s = write_exr(base + ".exr", snap); !s) return s.error();
                written.push_back(base + ".exr");
            }
        }
    }
    return ok_status();
}

}  // namespace

int run_command(const RunOptions& o) {
    // Everything a user can get wrong is checked before the device starts.
    if (o.frames < 1 || o.frames > 100000) return bad_input("--frames " + std::to_string(o.frames) + ": expected 1 to 100000");
    auto size = parse_size("--size", o.size);
    if (!size) return bad_input(size.error().message);
    if (o.fov_deg && !(*o.fov_deg > 0.0 && *o.fov_deg < 180.0))
        return bad_input("--fov " + std::to_string(*o.fov_deg) + ": expected degrees between 0 and 180");
    auto loaded = load_scene(o.scene);
    if (!loaded) return bad_input(loaded.error().message);
    Scene scene = std::move(loaded).value();
    if (o.eye) {
        auto v = parse_vec3("--eye", *o.eye);
        if (!v) return bad_input(v.error().message);
        scene.camera.eye = *v;
    }
    if (o.target) {
        auto v = parse_vec3("--target", *o.target);
        if (!v) return bad_input(v.error().message);
        scene.camera.target = *v;
    }
    if (o.fov_deg) scene.camera.fov_y_deg = float(*o.fov_deg);
    if (glm::length(scene.camera.eye - scene.camera.target) < 1e-6f)
        return bad_input("--eye and --target: the camera's eye and target are the same point");

    ParamRegistry params;
    Renderer::declare_params(params);
    for (const auto& [name, value] : scene.params)
        if (auto s = params.set(name, value); !s) return bad_input(o.scene + ": params: " + s.error().message);
    for (const auto& assignment : o.sets)
        if (auto s = params.set_assignment(assignment); !s) return bad_input("--set " + s.error().message);

    if (o.device >= 0) {
        auto devices = Context::list_devices();
        if (devices && size_t(o.device) >= devices->size())
            return bad_input("--device " + std::to_string(o.device) + ": there are " +
                             std::to_string(devices->size()) + " Vulkan device(s); see `conescope devices`");
    }
    if (auto s = prepare_output_dir(o.out, "--out", o.force); !s) return bad_input(s.error().message);

    auto ctx_result = Context::create({o.device, o.validate});
    if (!ctx_result) {
        std::fprintf(stderr, "conescope run: %s\n", ctx_result.error().message.c_str());
        return 1;
    }
    Context& ctx = **ctx_result;
    std::printf("device %u: %s (%s), driver %s, Vulkan %s%s\n", ctx.info().index, ctx.info().name.c_str(),
                ctx.info().type.c_str(), ctx.info().driver.c_str(), ctx.info().api_version.c_str(),
                o.validate ? ", validation on" : "");
    std::printf("scene %s: %zu triangles, %zu capsules, %zu point lights; %d frames at %ux%u\n", scene.name.c_str(),
                scene.triangle_count(), scene.capsules.size(), scene.point_lights.size(), o.frames, size->width,
                size->height);
    std::fflush(stdout);

    std::vector<std::string> written;
    RunInfo info;
    {
        Renderer renderer(ctx, scene, params, size->width, size->height);
        for (int f = 0; f < o.frames; ++f) renderer.render_frame(f * kFrameSeconds);
        renderer.finish();

        const std::string out = o.out;
        auto fail_write = [&](const Status& s) {
            std::fprintf(stderr, "conescope run: %s\n", s.error().message.c_str());
            return 2;
        };
        ImageSnapshot radiance = snapshot_image(renderer.radiance());
        ImageSnapshot ldr = snapshot_image(renderer.ldr());
        if (auto s = write_exr(out + "/final.exr", radiance); !s) return fail_write(s);
        written.push_back(out + "/final.exr");
        if (auto s = write_png(out + "/final.png", ldr); !s) return fail_write(s);
        written.push_back(out + "/final.png");
        if (o.dump_passes)
            if (auto s = dump_pass_outputs(renderer.graph(), out, written); !s) return fail_write(s);

        info.device = ctx.info();
        info.scene = scene.name;
        info.width = size->width;
        info.height = size->height;
        info.frames = uint64_t(o.frames);
        info.validation = o.validate;
        info.validation_errors = ctx.validation_error_count();
        for (const auto& name : params.names()) info.params[name] = params.value_text(name);
        if (auto s = write_text_file(out + "/timings.json", timings_json(info, renderer.graph(), ctx.memory()).dump(2) + "\n"); !s)
            return fail_write(s);
        written.push_back(out + "/timings.json");
        if (auto s = write_text_file(out + "/trace.json", trace_json(renderer.graph()).dump() + "\n"); !s)
            return fail_write(s);
        written.push_back(out + "/trace.json");
        std::printf("\n%s", timings_table(info, renderer.graph(), ctx.memory()).c_str());
    }
    std::printf("\nwrote:\n");
    for (const auto& w : written) std::printf("  %s\n", w.c_str());
    if (ctx.validation_error_count() > 0) {
        std::fprintf(stderr, "conescope run: %u Vulkan validation error(s), printed above\n", ctx.validation_error_count());
        return 1;
    }
    return 0;
}

}  // namespace cs
