#include "workbench/reference_command.h"

#include <CLI/CLI.hpp>
#include <embree3/rtcore_config.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/output/image_writer.h"
#include "workbench/cli_values.h"
#include "workbench/output_dir.h"
#include "workbench/session.h"

namespace cs {

namespace fs = std::filesystem;

void add_reference_flags(CLI::App& app, ReferenceOptions& o) {
    app.add_option("--scene", o.scene, "demo, cornell, cornell-mirror, probe:NAME, or a .obj/.gltf/.glb/.json scene file")
        ->capture_default_str();
    app.add_option("--size", o.size, "image size WIDTHxHEIGHT")->capture_default_str();
    app.add_option("--spp", o.spp, "samples per pixel (1 to 1000000)")->capture_default_str();
    app.add_option("--max-bounces", o.max_bounces, "indirect bounces at most (0: direct light only; Russian roulette from 3)")
        ->capture_default_str();
    app.add_option("--time", o.time_seconds, "scene time in seconds (where moving meshes and capsules are)")
        ->capture_default_str();
    app.add_option("--seed", o.seed, "random seed; the same seed gives the same image bit for bit")->capture_default_str();
    app.add_option("--threads", o.threads, "worker threads (0: one per hardware thread)")->capture_default_str();
    app.add_option("--eye", o.eye, "camera position X,Y,Z in metres (overrides the scene's)");
    app.add_option("--target", o.target, "camera target X,Y,Z in metres");
    app.add_option("--fov", o.fov_deg, "vertical field of view in degrees");
    app.add_option("--out", o.out, "output directory")->capture_default_str();
    app.add_flag("--force", o.force, "write into an --out directory that holds other files");
}

Status check_reference_flags(int spp, int max_bounces, double time_seconds, int threads) {
    if (spp < 1 || spp > 1000000) return make_error("--spp " + std::to_string(spp) + ": expected 1 to 1000000 samples per pixel");
    if (max_bounces < 0 || max_bounces > 1000)
        return make_error("--max-bounces " + std::to_string(max_bounces) + ": expected 0 (direct light only) to 1000");
    if (!std::isfinite(time_seconds) || time_seconds < 0.0)
        return make_error("--time " + std::to_string(time_seconds) + ": expected a finite number of seconds >= 0");
    if (threads < 0 || threads > 1024) return make_error("--threads " + std::to_string(threads) + ": expected 0 (all) to 1024");
    return ok_status();
}

Result<ReferenceStats> render_reference_with_progress(
    const Scene& scene, const ReferenceSettings& settings, ReferenceAccumulator& out, const std::string& command,
    const std::function<void(const ReferenceAccumulator&, const ReferenceStats&)>& on_pass) {
    auto built = ReferenceScene::build(scene, settings.time_seconds);
    if (!built) return built.error();
    const ReferenceScene& rs = **built;
    std::printf("reference: Embree %d.%d.%d, %zu triangles (%zu emissive), %zu point lights; %ux%u at %u spp, at most %d bounces\n",
                RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, rs.triangle_count(), rs.emissive_triangles().size(),
                scene.point_lights.size(), settings.width, settings.height, settings.spp, settings.max_bounces);
    std::fflush(stdout);
    const bool terminal = isatty(fileno(stdout)) != 0;
    ReferenceRenderer renderer(rs, settings);
    auto progress = [&](const ReferenceProgress& p) {
        std::printf("%sreference (%s): %.0f%% (%u of %u spp done), %.1f s, about %.0f s left%s", terminal ? "\r" : "",
                    command.c_str(), 100.0 * p.fraction, p.spp_done, p.spp_target, p.seconds, p.seconds_left,
                    terminal ? "   " : "\n");
        std::fflush(stdout);
    };
    auto pass = [&](const ReferenceAccumulator& images, const ReferenceStats& stats) {
        std::printf("%sreference (%s): %u spp after %.1f s, %.2f M rays/s%s\n", terminal ? "\r" : "", command.c_str(), stats.spp,
                    stats.seconds, stats.rays_per_second() * 1e-6, terminal ? "          " : "");
        std::fflush(stdout);
        if (on_pass) on_pass(images, stats);
    };
    // Progress lines every second on a terminal; every 5 s into a log.
    return renderer.render(out, pass, progress, terminal ? 1.0 : 5.0);
}

nlohmann::ordered_json reference_stats_json(const ReferenceSettings& settings, const ReferenceStats& stats,
                                            const ReferenceAccumulator& images) {
    nlohmann::ordered_json j;
    j["renderer"] = "Embree " + std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
                    std::to_string(RTC_VERSION_PATCH) + " path tracer, next-event estimation";
    j["spp"] = stats.spp;
    j["max_bounces"] = settings.max_bounces;
    j["russian_roulette_from"] = settings.russian_roulette_from;
    j["seed"] = settings.seed;
    j["time_s"] = settings.time_seconds;
    j["threads"] = stats.threads;
    j["rays"] = {{"camera", stats.camera_rays}, {"bounce", stats.bounce_rays}, {"shadow", stats.shadow_rays},
                 {"total", stats.rays()}};
    j["rays_per_second"] = stats.rays_per_second();
    j["seconds"] = stats.seconds;
    nlohmann::ordered_json stages = nlohmann::ordered_json::array();
    for (const auto& info : reference_stages()) {
        const ImageSnapshot mean = images.mean(info.stage), se = images.standard_error(info.stage);
        double sum[3] = {0, 0, 0}, se2 = 0.0;
        size_t n = 0;
        for (size_t p = 0; p < size_t(mean.width) * mean.height; ++p) {
            if (info.irradiance && mean.pixels[4 * p + 3] < 1.0f) continue;  // irradiance: surfaces only
            for (int c = 0; c < 3; ++c) sum[c] += mean.pixels[4 * p + c];
            se2 += double(se.pixels[4 * p]) * se.pixels[4 * p] + double(se.pixels[4 * p + 1]) * se.pixels[4 * p + 1] +
                   double(se.pixels[4 * p + 2]) * se.pixels[4 * p + 2];
            ++n;
        }
        const double d = n ? double(n) : 1.0;
        stages.push_back({{"name", info.name},
                          {"kind", info.irradiance ? "irradiance" : "radiance"},
                          {"description", info.description},
                          {"pixels", n},
                          {"mean_rgb", {sum[0] / d, sum[1] / d, sum[2] / d}},
                          {"rms_standard_error", std::sqrt(se2 / (3.0 * d))}});
    }
    j["stages"] = stages;
    return j;
}

namespace {

Status write_reference_files(const std::string& out, const ReferenceAccumulator& images, bool all_stages,
                             std::vector<std::string>& written) {
    written.clear();
    auto write = [&](const std::string& path, const ImageSnapshot& image, bool png) -> Status {
        if (auto s = png ? write_png(path, image) : write_exr(path, image); !s) return s;
        written.push_back(path);
        return ok_status();
    };
    const ImageSnapshot final_mean = images.mean(ReferenceStage::Final);
    if (auto s = write(out + "/reference.exr", final_mean, false); !s) return s;
    if (auto s = write(out + "/reference-stderr.exr", images.standard_error(ReferenceStage::Final), false); !s) return s;
    if (auto s = write(out + "/reference.png", final_mean, true); !s) return s;
    if (!all_stages) return ok_status();
    std::error_code ec;
    fs::create_directories(out + "/stages", ec);
    if (ec) return make_error(out + "/stages: cannot create directory (" + ec.message() + ")");
    for (const auto& info : reference_stages()) {
        if (info.stage == ReferenceStage::Final) continue;
        const std::string base = out + "/stages/" + info.name;
        if (auto s = write(base + ".exr", images.mean(info.stage), false); !s) return s;
        if (auto s = write(base + "-stderr.exr", images.standard_error(info.stage), false); !s) return s;
    }
    return ok_status();
}

}  // namespace

int reference_command(const ReferenceOptions& o) {
    auto bad_input = [](const std::string& message) {
        std::fprintf(stderr, "conescope reference: %s\n", message.c_str());
        return 2;
    };
    auto size = parse_size("--size", o.size);
    if (!size) return bad_input(size.error().message);
    if (auto s = check_reference_flags(o.spp, o.max_bounces, o.time_seconds, o.threads); !s) return bad_input(s.error().message);
    Scene scene;
    if (auto s = load_scene_with_camera(o.scene, o.eye, o.target, o.fov_deg, scene); !s) return bad_input(s.error().message);
    if (auto s = prepare_output_dir(o.out, "--out", o.force); !s) return bad_input(s.error().message);

    ReferenceSettings settings;
    settings.width = size->width;
    settings.height = size->height;
    settings.spp = uint32_t(o.spp);
    settings.max_bounces = o.max_bounces;
    settings.time_seconds = o.time_seconds;
    settings.seed = o.seed;
    settings.threads = unsigned(o.threads);
    settings.camera = scene.camera;

    ReferenceAccumulator images(settings.width, settings.height);
    std::vector<std::string> written;
    Status write_status = ok_status();
    auto json_text = [&](const ReferenceStats& stats) {
        nlohmann::ordered_json j;
        j["schema"] = "conescope-reference/1";
        j["scene"] = scene.name;
        j["size"] = {{"width", settings.width}, {"height", settings.height}};
        const Camera& c = settings.camera;
        j["camera"] = {{"eye", {c.eye.x, c.eye.y, c.eye.z}}, {"target", {c.target.x, c.target.y, c.target.z}},
                       {"fov_y_deg", c.fov_y_deg}};
        j["complete"] = stats.spp >= settings.spp;
        j["reference"] = reference_stats_json(settings, stats, images);
        return j.dump(2) + "\n";
    };
    // After each doubling of spp: the final image, its standard error and reference.json, so a
    // viewer that reloads sees the image converge; the per-stage images once at the end.
    auto on_pass = [&](const ReferenceAccumulator& acc, const ReferenceStats& stats) {
        if (!write_status) return;
        const bool last = stats.spp >= settings.spp;
        write_status = write_reference_files(o.out, acc, last, written);
        if (write_status) write_status = write_text_file(o.out + "/reference.json", json_text(stats));
        if (write_status) written.push_back(o.out + "/reference.json");
    };
    auto stats = render_reference_with_progress(scene, settings, images, "reference", on_pass);
    if (!stats) {
        std::fprintf(stderr, "conescope reference: %s\n", stats.error().message.c_str());
        return 1;
    }
    if (!write_status) return bad_input(write_status.error().message);
    std::printf("reference: %u spp in %.1f s: %.1f M rays (%.2f M rays/s on %u threads)\n", stats->spp, stats->seconds,
                double(stats->rays()) * 1e-6, stats->rays_per_second() * 1e-6, stats->threads);
    std::printf("\nwrote:\n");
    for (const auto& w : written) std::printf("  %s\n", w.c_str());
    return 0;
}

}  // namespace cs
