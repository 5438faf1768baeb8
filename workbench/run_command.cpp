#include "workbench/run_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/cascades/cascade_export.h"
#include "workbench/progress_line.h"
#include "core/cascades/cascades.h"
#include "core/frame/renderer.h"
#include "core/output/image_writer.h"
#include "core/output/timings_report.h"
#include "core/passes/screen_diffuse.h"
#include "core/passes/screen_occlusion.h"

namespace cs {

namespace fs = std::filesystem;

namespace {

// Every 2D image each pass that ran writes, as DIR/passes/<pass>/<image>.exr (.png for display images).
// 3D cascade textures are exported with `conescope export cascades` instead.
Status dump_pass_outputs(PassGraph& graph, const std::string& dir, std::vector<std::string>& written) {
    for (const auto& [pass, image] : pass_output_images(graph)) {
        const fs::path pass_dir = fs::path(dir) / "passes" / pass;
        std::error_code ec;
        fs::create_directories(pass_dir, ec);
        if (ec) return make_error(pass_dir.string() + ": cannot create directory (" + ec.message() + ")");
        ImageSnapshot snap = snapshot_image(*image);
        const std::string base = (pass_dir / image->name()).string();
        const std::string file = base + (snap.srgb_encoded ? ".png" : ".exr");
        if (auto s = snap.srgb_encoded ? write_png(file, snap) : write_exr(file, snap); !s) return s.error();
        written.push_back(file);
    }
    return ok_status();
}

RunInfo run_info(const Session& session, const Renderer& renderer, int frames, bool validate) {
    RunInfo info;
    info.device = session.ctx->info();
    info.scene = session.scene.name;
    info.width = session.size.width;
    info.height = session.size.height;
    info.frames = uint64_t(frames);
    info.validation = validate;
    info.validation_errors = session.ctx->validation_error_count();
    for (const auto& name : session.params.names()) info.params[name] = session.params.value_text(name);
    info.cascade_levels_per_frame = renderer.cascade_levels_per_frame();
    info.fail_pixels_per_frame = renderer.fail_counts_per_frame();
    if (const ScreenDiffuse* sd = renderer.screen_diffuse(); sd && sd->scale() > 1) info.fail_list_capacity = sd->fail_capacity();
    info.dynamic_bake.resolution = uint32_t(session.params.get_int("dynamic.bake_resolution"));
    info.dynamic_bake.rays = uint32_t(session.params.get_int("dynamic.bake_rays"));
    if (const ScreenOcclusion* occlusion = renderer.screen_occlusion()) {
        info.dynamic_bake.baked = true;
        info.dynamic_bake.total_ms = occlusion->dynamic_bake_ms();
        for (const DynamicVisibilityGrid& g : occlusion->dynamic_grids())
            info.dynamic_bake.grids.push_back({g.mesh_name, g.bake_ms, g.interior_texels});
    }
    return info;
}

// The process's resident set in MiB (Linux /proc; -1 where it cannot be read).
double resident_mib() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // "VmRSS:  1234 kB"
    }
    return -1.0;
}

int write_failed(const char* command, const Status& s) {
    std::fprintf(stderr, "conescope %s: %s\n", command, s.error().message.c_str());
    return 2;
}

int finish(const char* command, Context& ctx, const std::vector<std::string>& written) {
    std::printf("\nwrote:\n");
    for (const auto& w : written) std::printf("  %s\n", w.c_str());
    if (ctx.validation_error_count() > 0) {
        std::fprintf(stderr, "conescope %s: %u Vulkan validation error(s), printed above\n", command,
                     ctx.validation_error_count());
        return 1;
    }
    return 0;
}

}  // namespace

int run_command(const RunOptions& o) {
    Session session;
    if (int code = open_session(o.session, "run", session)) return code;
    Context& ctx = *session.ctx;
    const std::string& out = o.session.out;
    std::vector<std::string> written;
    {
        Renderer renderer(ctx, session.scene, session.params, session.size.width, session.size.height);
        const auto start = std::chrono::steady_clock::now();
        // --progress N: a plain line with the memory every N frames (the soak tests read it);
        // otherwise the one progress line.
        ProgressLine progress("run", "frame", o.session.frames,
                              o.progress_every > 0 ? ProgressLine::Mode::Off : ProgressLine::Mode::Auto);
        for (int f = 0; f < o.session.frames; ++f) {
            renderer.render_frame(f * kFrameSeconds);
            progress.update(f + 1);
            if (o.progress_every > 0 && ((f + 1) % o.progress_every == 0 || f + 1 == o.session.frames)) {
                const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                std::fprintf(stderr, "run: frame %d/%d, %.1f s, rss %.1f MiB\n", f + 1, o.session.frames, s, resident_mib());
            }
        }
        renderer.finish();

        if (auto s = write_exr(out + "/final.exr", snapshot_image(renderer.radiance())); !s) return write_failed("run", s);
        written.push_back(out + "/final.exr");
        if (auto s = write_png(out + "/final.png", snapshot_image(renderer.ldr())); !s) return write_failed("run", s);
        written.push_back(out + "/final.png");
        if (o.dump_passes)
            if (auto s = dump_pass_outputs(renderer.graph(), out, written); !s) return write_failed("run", s);

        const RunInfo info = run_info(session, renderer, o.session.frames, o.session.validate);
        const std::string timings = timings_json(info, renderer.graph(), ctx.memory()).dump(2) + "\n";
        if (auto s = write_text_file(out + "/timings.json", timings); !s) return write_failed("run", s);
        written.push_back(out + "/timings.json");
        if (auto s = write_text_file(out + "/trace.json", trace_json(renderer.graph()).dump() + "\n"); !s)
            return write_failed("run", s);
        written.push_back(out + "/trace.json");
        std::printf("\n%s", timings_table(info, renderer.graph(), ctx.memory()).c_str());
    }
    return finish("run", ctx, written);
}

int export_cascades_command(const ExportOptions& o) {
    static const std::vector<std::string> known = {"albedo", "normal", "occlusion", "input",
                                                   "direct", "bounce", "bounce-bounce", "precombined", "far", "sh", "distance"};
    for (const auto& name : o.only) {
        if (std::find(known.begin(), known.end(), name) == known.end()) {
            std::string list;
            for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
            std::fprintf(stderr, "conescope export: --only %s: unknown texture (known: %s)\n", name.c_str(), list.c_str());
            return 2;
        }
    }
    Session session;
    if (int code = open_session(o.session, "export", session)) return code;
    if (int code = require_cascades(session, "export", "no cascades to export")) return code;
    Context& ctx = *session.ctx;
    std::vector<std::string> written;
    {
        Renderer renderer(ctx, session.scene, session.params, session.size.width, session.size.height);
        ProgressLine progress("export", "frame", o.session.frames);
        for (int f = 0; f < o.session.frames; ++f) {
            renderer.render_frame(f * kFrameSeconds);
            progress.update(f + 1);
        }
        renderer.finish();
        const double last_time = (o.session.frames - 1) * kFrameSeconds;
        if (auto s = export_cascades(*renderer.cascades(), session.scene, last_time, o.session.out, o.only, written); !s)
            return write_failed("export", s);
        const RunInfo info = run_info(session, renderer, o.session.frames, o.session.validate);
        std::printf("\n%s", timings_table(info, renderer.graph(), ctx.memory()).c_str());
    }
    return finish("export", ctx, written);
}

}  // namespace cs
