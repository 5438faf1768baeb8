#include "workbench/quality_command.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <tuple>

#include "core/frame/renderer.h"
#include "core/output/image_writer.h"
#include "core/passes/screen_diffuse.h"
#include "core/reference/image_error.h"
#include "core/reference/path_tracer.h"
#include "core/reference/probe_regions.h"
#include "core/scene/probe_scenes.h"
#include "workbench/progress_line.h"
#include "workbench/reference_command.h"

namespace cs {

using nlohmann::ordered_json;

namespace {

// A ConeScope view and the reference stage it is measured against.
struct StagePair {
    const char* view;        // the GUI's viewport view
    ReferenceStage reference;
    const char* conescope;   // what ConeScope computes for the view
};

const StagePair kStagePairs[] = {
    {"final", ReferenceStage::Final, "combine: albedo / pi * cone-traced irradiance + emission"},
    {"direct", ReferenceStage::Direct, "view.shading=preview-direct: unshadowed sun, open sky and point lights"},
    {"irradiance", ReferenceStage::Irradiance, "screen trace, upscaled: sun cone + 16 cones gathering Bounce-Bounce + sky"},
    {"lights", ReferenceStage::IrradianceDirect,
     "trace.debug_light=lights: the sun, point lights and emitters through their shadow cones, the sky through the "
     "16 cones' occlusion, no bounce light"},
    {"bounce-1", ReferenceStage::IrradianceBounce1, "trace.debug_light=direct: cones gathering the Direct Light texture"},
    {"bounce-2", ReferenceStage::IrradianceBounce2, "trace.debug_light=bounce: cones gathering the Bounce Light texture"},
};

// The mean rgb of the image's centre pixels (2 x 2, or the one pixel of an odd size), where the
// camera's target and so the probe scenes' exact answer lie; with the reference, its standard error.
double centre_value(const ImageSnapshot& img, const ImageSnapshot* se, double* se_out) {
    const uint32_t x0 = (img.width - 1) / 2, x1 = img.width / 2, y0 = (img.height - 1) / 2, y1 = img.height / 2;
    double sum = 0, se2 = 0;
    int n = 0;
    for (uint32_t y = y0; y <= y1; ++y)
        for (uint32_t x = x0; x <= x1; ++x) {
            // A pixel's channels come from the same paths: their errors add, not in quadrature.
            double pixel_se = 0;
            for (uint32_t c = 0; c < 3; ++c) {
                sum += img.at(x, y, c) / 3.0;
                if (se) pixel_se += se->at(x, y, c) / 3.0;
            }
            se2 += pixel_se * pixel_se;
            ++n;
        }
    // Pixels are independent: the standard error of their mean.
    if (se_out) *se_out = std::sqrt(se2) / n;
    return sum / n;
}

double mean_luminance(const ImageSnapshot& img, const std::vector<uint8_t>& mask) {
    double sum = 0;
    size_t n = 0;
    for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
        if (mask[p]) {
            sum += luminance(img.pixels[4 * p], img.pixels[4 * p + 1], img.pixels[4 * p + 2]);
            ++n;
        }
    return n ? sum / double(n) : 0.0;
}

// The standard error of the mean luminance over the mask's pixels, from the reference's per-pixel
// standard errors: a pixel's channels come from the same paths, so their errors add (an upper
// bound, exact where the light is grey); pixels are independent, so those add in quadrature.
double mean_luminance_standard_error(const ImageSnapshot& se, const std::vector<uint8_t>& mask) {
    double se2 = 0;
    size_t n = 0;
    for (size_t p = 0; p < size_t(se.width) * se.height; ++p)
        if (mask[p]) {
            const double s = luminance(se.pixels[4 * p], se.pixels[4 * p + 1], se.pixels[4 * p + 2]);
            se2 += s * s;
            ++n;
        }
    return n ? std::sqrt(se2) / double(n) : 0.0;
}

ordered_json comparison_json(const ImageComparison& c) {
    return {{"pixels", c.pixels},
            {"mean_luminance_conescope", c.mean_luminance_test},
            {"mean_luminance_reference", c.mean_luminance_reference},
            // Undefined (null) where the reference is black: the sealed boxes (their leak says it).
            {"mean_ratio", c.mean_luminance_reference > 0 ? ordered_json(c.mean_ratio) : ordered_json(nullptr)},
            {"relative_rmse", std::isfinite(c.relative_rmse) ? ordered_json(c.relative_rmse) : ordered_json(nullptr)},
            {"exposure_scale", c.exposure_scale},
            {"matched_relative_rmse", c.matched_relative_rmse},
            {"noise_floor", c.noise_floor}};
}

}  // namespace

void add_quality_flags(CLI::App& app, QualityOptions& o) {
    o.session.frames = 64;
    o.session.size = "160x90";
    o.session.out = "out/quality";
    add_session_flags(app, o.session);
    app.add_option("--spp", o.spp, "reference samples per pixel (1 to 1000000)")->capture_default_str();
    app.add_option("--max-bounces", o.max_bounces, "reference bounces at most")->capture_default_str();
    app.add_option("--seed", o.seed, "reference random seed")->capture_default_str();
    app.add_option("--json", o.json, "also write the results as JSON to this file");
    app.add_flag("--flicker", o.flicker,
                 "also the flicker probe: a 16-degree pan over 64 frames, frame-to-frame change against the reference's");
}

namespace {

// The camera of pan frame i: the scene camera turned about +Y through its eye.
Camera pan_camera(const Camera& base, int i) {
    Camera c = base;
    const double a = glm::radians(kFlickerDegreesPerFrame * i);
    const glm::vec3 d = base.target - base.eye;
    const float ca = float(std::cos(a)), sa = float(std::sin(a));
    c.target = base.eye + glm::vec3(ca * d.x + sa * d.z, d.y, -sa * d.x + ca * d.z);
    return c;
}

// sqrt(sum |a - b|^2 / sum |b|^2) over rgb: the change from frame b to frame a.
double relative_change(const ImageSnapshot& a, const ImageSnapshot& b) {
    double num = 0, den = 0;
    for (size_t p = 0; p < size_t(a.width) * a.height; ++p)
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels[4 * p + c], y = b.pixels[4 * p + c];
            num += (x - y) * (x - y);
            den += y * y;
        }
    return den > 0 ? std::sqrt(num / den) : 0.0;
}

// The flicker probe: after the stage measurement's warm-up, a slow pan; per frame the relative
// change of ConeScope's final image and of the reference's (same poses, same scene time, a
// fixed seed so its noise pattern is the same from pose to pose) and the reference's noise.
Result<ordered_json> flicker_probe(Session& session, int warmup_frames, uint32_t spp, int max_bounces, uint64_t seed) {
    std::vector<ImageSnapshot> conescope_frames;
    const double t0 = (warmup_frames - 1) * kFrameSeconds;
    {
        Renderer renderer(*session.ctx, session.scene, session.params, session.size.width, session.size.height);
        for (int f = 0; f < warmup_frames; ++f) renderer.render_frame(f * kFrameSeconds);
        for (int i = 0; i < kFlickerFrames; ++i) {
            renderer.camera() = pan_camera(session.scene.camera, i);
            renderer.render_frame(t0 + (i + 1) * kFrameSeconds);
            renderer.finish();
            conescope_frames.push_back(snapshot_image(renderer.radiance()));
        }
    }
    auto built = ReferenceScene::build(session.scene, t0);
    if (!built) return built.error();
    std::printf("flicker: %d ConeScope frames panned; path tracing the %d poses at %u spp\n", kFlickerFrames, kFlickerFrames,
                spp);
    std::fflush(stdout);
    std::vector<ImageSnapshot> reference_frames;
    double noise2 = 0, ref2 = 0;
    for (int i = 0; i < kFlickerFrames; ++i) {
        ReferenceSettings settings;
        settings.width = session.size.width;
        settings.height = session.size.height;
        settings.spp = spp;
        settings.max_bounces = max_bounces;
        settings.seed = seed;
        settings.time_seconds = t0;
        settings.camera = pan_camera(session.scene.camera, i);
        ReferenceAccumulator acc(settings.width, settings.height);
        ReferenceRenderer(**built, settings).render(acc);
        reference_frames.push_back(acc.mean(ReferenceStage::Final));
        const ImageSnapshot se = acc.standard_error(ReferenceStage::Final);
        for (size_t p = 0; p < size_t(se.width) * se.height; ++p)
            for (int c = 0; c < 3; ++c) {
                noise2 += double(se.pixels[4 * p + c]) * se.pixels[4 * p + c];
                ref2 += double(reference_frames.back().pixels[4 * p + c]) * reference_frames.back().pixels[4 * p + c];
            }
        if ((i + 1) % 16 == 0) {
            std::printf("flicker: reference pose %d of %d\n", i + 1, kFlickerFrames);
            std::fflush(stdout);
        }
    }
    ordered_json per_frame = ordered_json::array();
    double cs_sum = 0, ref_sum = 0, cs_max = 0, excess_max = 0;
    for (int i = 1; i < kFlickerFrames; ++i) {
        const double cs = relative_change(conescope_frames[i], conescope_frames[i - 1]);
        const double ref = relative_change(reference_frames[i], reference_frames[i - 1]);
        cs_sum += cs;
        ref_sum += ref;
        cs_max = std::max(cs_max, cs);
        excess_max = std::max(excess_max, cs - ref);
        per_frame.push_back({{"frame", i}, {"conescope_change", cs}, {"reference_change", ref}});
    }
    const int n = kFlickerFrames - 1;
    ordered_json j = {{"frames", kFlickerFrames},
                      {"degrees_per_frame", kFlickerDegreesPerFrame},
                      {"reference_spp", spp},
                      {"conescope_mean_change", cs_sum / n},
                      {"reference_mean_change", ref_sum / n},
                      {"conescope_max_change", cs_max},
                      {"max_excess_change", excess_max},
                      {"reference_noise_floor", ref2 > 0 ? std::sqrt(noise2 / ref2) : 0.0},
                      {"per_frame", per_frame}};
    std::printf("flicker: frame-to-frame change over a %.0f-degree pan: ConeScope mean %.4f (max %.4f), reference %.4f "
                "(its noise %.4f); ConeScope's largest excess over the reference %.4f\n",
                kFlickerDegreesPerFrame * n, cs_sum / n, cs_max, ref_sum / n, j["reference_noise_floor"].get<double>(),
                excess_max);
    return j;
}

}  // namespace

int quality_command(const QualityOptions& o) {
    if (auto s = check_reference_flags(o.spp, o.max_bounces, 0.0, 0); !s) {
        std::fprintf(stderr, "conescope quality: %s\n", s.error().message.c_str());
        return 2;
    }
    if (int code = refuse_existing_file(o.json, "--json", o.session.force, "quality")) return code;
    Session session;
    if (int code = open_session(o.session, "quality", session)) return code;
    if (int code = require_cascades(session, "quality", "no cone-traced stages to measure")) return code;
    Context& ctx = *session.ctx;
    const std::string& out = o.session.out;
    const double t_last = (o.session.frames - 1) * kFrameSeconds;

    // ConeScope: N frames, so the schedule has filled every level, then each debug view on
    // one more frame at the same scene time (they are live parameters).
    std::map<std::string, ImageSnapshot> conescope;
    {
        Renderer renderer(ctx, session.scene, session.params, session.size.width, session.size.height);
        ProgressLine progress("quality: ConeScope", "frame", o.session.frames);
        for (int f = 0; f < o.session.frames; ++f) {
            renderer.render_frame(f * kFrameSeconds);
            progress.update(f + 1);
        }
        renderer.finish();
        std::printf("conescope: %d frames rendered\n", o.session.frames);
        if (!renderer.cone_traced()) {
            std::fprintf(stderr, "conescope quality: view.shading=%s: the final image is not cone-traced\n",
                         session.params.value_text("view.shading").c_str());
            return 2;
        }
        conescope["final"] = snapshot_image(renderer.radiance());
        conescope["irradiance"] = snapshot_image(renderer.screen_diffuse()->irradiance());
        auto one_frame = [&](const std::string& name, const std::string& value, bool irradiance) -> Status {
            const std::string param = name == "direct" ? "view.shading" : "trace.debug_light";
            const std::string before = session.params.value_text(param);
            if (auto s = session.params.set(param, value); !s) return s;
            renderer.render_frame(t_last);
            renderer.finish();
            conescope[name] = snapshot_image(irradiance ? renderer.screen_diffuse()->irradiance() : renderer.radiance());
            return session.params.set(param, before);
        };
        for (auto [name, value, irradiance] : {std::tuple{"lights", "lights", true}, std::tuple{"bounce-1", "direct", true},
                                               std::tuple{"bounce-2", "bounce", true},
                                               std::tuple{"direct", "preview-direct", false}})
            if (auto s = one_frame(name, value, irradiance); !s) {
                std::fprintf(stderr, "conescope quality: %s\n", s.error().message.c_str());
                return 1;
            }
    }

    // The reference, on the same camera and scene time.
    ReferenceSettings settings;
    settings.width = session.size.width;
    settings.height = session.size.height;
    settings.spp = uint32_t(o.spp);
    settings.max_bounces = o.max_bounces;
    settings.seed = o.seed;
    settings.time_seconds = t_last;
    settings.camera = session.scene.camera;
    ReferenceAccumulator reference(settings.width, settings.height);
    auto stats = render_reference_with_progress(session.scene, settings, reference, "quality");
    if (!stats) {
        std::fprintf(stderr, "conescope quality: %s\n", stats.error().message.c_str());
        return 1;
    }

    // Edge pixels (partly covered in the reference's footprint) are left out of every figure.
    const ImageSnapshot ref_final = reference.mean(ReferenceStage::Final);
    const std::vector<uint8_t> radiance_mask = coverage_mask(ref_final, false), surface_mask = coverage_mask(ref_final, true);
    const size_t edge_pixels = size_t(std::count(radiance_mask.begin(), radiance_mask.end(), 0));

    std::vector<std::string> written;
    auto write = [&](const std::string& path, const ImageSnapshot& img, bool png) -> bool {
        const Status s = png ? write_png(path, img) : write_exr(path, img);
        if (!s) std::fprintf(stderr, "conescope quality: %s\n", s.error().message.c_str());
        else written.push_back(path);
        return bool(s);
    };

    ordered_json j;
    j["schema"] = "conescope-quality/1";
    j["scene"] = session.scene.name;
    j["device"] = ctx.info().name;
    j["size"] = {{"width", settings.width}, {"height", settings.height}};
    j["frames"] = o.session.frames;
    j["time_s"] = t_last;
    j["edge_pixels_excluded"] = edge_pixels;
    j["reference"] = reference_stats_json(settings, *stats, reference);
    ordered_json stages = ordered_json::array();

    std::printf("\n%-11s %-20s %10s %10s %7s %9s %9s %9s\n", "stage", "reference", "ConeScope", "reference", "ratio",
                "rel.RMSE", "matched", "noise");
    for (const StagePair& pair : kStagePairs) {
        const ReferenceStageInfo& info = reference_stage_info(pair.reference);
        const ImageSnapshot& test = conescope.at(pair.view);
        const ImageSnapshot ref = reference.mean(pair.reference), se = reference.standard_error(pair.reference);
        const std::vector<uint8_t>& mask = info.irradiance ? surface_mask : radiance_mask;
        const ImageComparison c = compare_to_reference(test, ref, se, mask);
        if (c.mean_luminance_reference > 0)
            std::printf("%-11s %-20s %10.4g %10.4g %7.3f %9.3f %9.3f %9.3f\n", pair.view, info.name, c.mean_luminance_test,
                        c.mean_luminance_reference, c.mean_ratio, c.relative_rmse, c.matched_relative_rmse, c.noise_floor);
        else  // a black reference: no ratio or relative error, only what ConeScope shows
            std::printf("%-11s %-20s %10.4g %10.4g %7s %9s %9s %9s\n", pair.view, info.name, c.mean_luminance_test,
                        c.mean_luminance_reference, "-", "-", "-", "-");
        const std::string base = out + "/" + pair.view;
        const ImageSnapshot error = signed_relative_error(test, ref, mask);
        if (!write(base + "-conescope.exr", test, false) || !write(base + "-reference.exr", ref, false) ||
            !write(base + "-reference-stderr.exr", se, false) || !write(base + "-error.exr", error, false) ||
            !write(base + "-error.png", diverging_error_map(error), true))
            return 2;
        ordered_json row = {{"view", pair.view}, {"conescope", pair.conescope}, {"reference_stage", info.name},
                            {"kind", info.irradiance ? "irradiance" : "radiance"}};
        row.update(comparison_json(c));
        stages.push_back(row);
    }
    j["stages"] = stages;

    // The probe scenes' exact answer, at the image centre; the courtyard's regions.
    if (is_probe_scene_name(o.session.scene)) {
        auto probe = make_probe_scene(o.session.scene);
        if (probe) {
            const ImageSnapshot ref_se = reference.standard_error(ReferenceStage::Final);
            double se = 0;
            const double at_ref = centre_value(ref_final, &ref_se, &se);
            const double at_cs = centre_value(conescope.at("final"), nullptr, nullptr);
            const std::optional<double>& exact = probe->exact_radiance;
            ordered_json pj = {{"exact_radiance", exact ? ordered_json(*exact) : ordered_json(nullptr)},
                               {"exact_formula", probe->exact_formula},
                               {"reference_radiance", at_ref},
                               {"reference_standard_error", se},
                               {"conescope_radiance", at_cs},
                               {"conescope_ratio", exact && *exact > 0 ? ordered_json(at_cs / *exact) : ordered_json(nullptr)}};
            if (exact) {
                std::printf("\nprobe %s: exact %.4g (%s); reference %.4g +- %.2g; ConeScope %.4g", o.session.scene.c_str(),
                            *exact, probe->exact_formula.c_str(), at_ref, se, at_cs);
                if (*exact > 0) std::printf(" (%.3f of exact)", at_cs / *exact);
                std::printf("\n");
            } else {
                std::printf("\nprobe %s: no exact answer (%s); at the image centre: reference %.4g +- %.2g; ConeScope %.4g\n",
                            o.session.scene.c_str(), probe->exact_formula.c_str(), at_ref, se, at_cs);
            }
            if (probe->sealed_wall_voxels) {
                // The leak probe: the irradiance inside against what an open surface outside gets.
                const double voxel = session.params.get_float("cascades.voxel_size");
                const double wall_voxels = *probe->sealed_wall_voxels * kDefaultVoxelSizeForProbes / voxel;
                const double cs_leak = mean_luminance(conescope.at("irradiance"), surface_mask) / probe->outside_irradiance;
                const double ref_leak =
                    mean_luminance(reference.mean(ReferenceStage::Irradiance), surface_mask) / probe->outside_irradiance;
                pj["leak"] = {{"wall_thickness_m", *probe->sealed_wall_voxels * kDefaultVoxelSizeForProbes},
                              {"wall_level0_voxels", wall_voxels},
                              {"outside_irradiance", probe->outside_irradiance},
                              {"fraction_conescope", cs_leak},
                              {"fraction_reference", ref_leak}};
                std::printf("leak: walls %.2g level-0 voxels thick: ConeScope lets %.4f of the outside irradiance in, "
                            "the reference %.4f\n", wall_voxels, cs_leak, ref_leak);
            }
            if (!probe->regions.empty()) {
                // Per region of the image (classified on the reference's geometry, on its camera):
                // the final radiance's mean luminance, ConeScope against the reference.
                auto built = ReferenceScene::build(session.scene, settings.time_seconds);
                if (!built) {
                    std::fprintf(stderr, "conescope quality: %s\n", built.error().message.c_str());
                    return 1;
                }
                const ProbeRegionMask regions = classify_probe_regions(**built, settings, *probe);
                const ImageSnapshot& cs_final = conescope.at("final");
                std::printf("\nregions (final radiance, mean luminance; pixels near a region's edge left out):\n");
                std::printf("%-15s %7s %10s %10s %9s %7s %7s\n", "region", "pixels", "ConeScope", "reference", "ref.s.e.",
                            "ratio", "target");
                ordered_json rows = ordered_json::array();
                for (size_t r = 0; r < probe->regions.size(); ++r) {
                    const ProbeRegion& region = probe->regions[r];
                    std::vector<uint8_t> mask = regions.mask(r);
                    for (size_t p = 0; p < mask.size(); ++p) mask[p] = mask[p] && radiance_mask[p];
                    const size_t n = size_t(std::count(mask.begin(), mask.end(), uint8_t(1)));
                    const double cs_mean = mean_luminance(cs_final, mask), ref_mean = mean_luminance(ref_final, mask);
                    const double ref_sem = mean_luminance_standard_error(ref_se, mask);
                    const bool defined = n > 0 && ref_mean > 0;
                    auto figure = [&](double v) { return n > 0 ? ordered_json(v) : ordered_json(nullptr); };
                    rows.push_back({{"name", region.name},
                                    {"description", region.description},
                                    {"pixels", n},
                                    {"mean_luminance_conescope", figure(cs_mean)},
                                    {"mean_luminance_reference", figure(ref_mean)},
                                    {"ratio", defined ? ordered_json(cs_mean / ref_mean) : ordered_json(nullptr)},
                                    {"reference_standard_error", figure(ref_sem)},
                                    {"tolerance", region.tolerance}});
                    if (defined)
                        std::printf("%-15s %7zu %10.4g %10.4g %9.2g %7.3f %6.0f%%\n", region.name.c_str(), n, cs_mean,
                                    ref_mean, ref_sem, cs_mean / ref_mean, 100.0 * region.tolerance);
                    else
                        std::printf("%-15s %7zu %10s %10s %9s %7s %6.0f%%\n", region.name.c_str(), n, "-", "-", "-", "-",
                                    100.0 * region.tolerance);
                }
                std::printf("(target: |ratio - 1| within it, issue 12; the classification: %s/regions.png)\n", out.c_str());
                pj["regions"] = rows;
                if (!write(out + "/regions.png", probe_region_image(regions, &ref_final), true)) return 2;
            }
            j["probe"] = pj;
        }
    }

    if (o.flicker) {
        auto flicker = flicker_probe(session, o.session.frames, uint32_t(o.spp), o.max_bounces, o.seed);
        if (!flicker) {
            std::fprintf(stderr, "conescope quality: %s\n", flicker.error().message.c_str());
            return 1;
        }
        j["flicker"] = *flicker;
    }

    const std::string text = j.dump(2) + "\n";
    for (const std::string& path : {out + "/quality.json", o.json}) {
        if (path.empty()) continue;
        if (auto s = write_text_file(path, text); !s) {
            std::fprintf(stderr, "conescope quality: %s\n", s.error().message.c_str());
            return 2;
        }
        written.push_back(path);
    }
    std::printf("\n(ratio: mean luminance ConeScope / reference; rel.RMSE: sqrt(sum|c-r|^2 / sum|r|^2); matched: the same "
                "after the best exposure scale; noise: the reference's own; %zu edge pixels left out)\n", edge_pixels);
    std::printf("\nwrote:\n");
    for (const auto& w : written) std::printf("  %s\n", w.c_str());
    if (ctx.validation_error_count() > 0) {
        std::fprintf(stderr, "conescope quality: %u Vulkan validation error(s), printed above\n", ctx.validation_error_count());
        return 1;
    }
    return 0;
}

}  // namespace cs
