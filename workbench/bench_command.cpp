#include "workbench/bench_command.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <numeric>

#include "core/frame/renderer.h"
#include "core/output/image_writer.h"
#include "core/cascades/cascade_config.h"
#include "core/cascades/cascades.h"
#include "core/passes/particles.h"
#include "core/passes/roofline.h"
#include "core/passes/screen_occlusion.h"
#include "core/passes/specular.h"
#include "core/passes/subsurface.h"
#include "core/snapshot.h"
#include "workbench/progress_line.h"

#include <chrono>
#include <cmath>

namespace cs {

namespace {

struct Variant {
    std::string name;
    std::unique_ptr<ParamRegistry> params;
    std::unique_ptr<Renderer> renderer;
    std::vector<double> cascade_ms;  // per measured frame
};

double cascade_update_ms(const FrameRecord& r, const PassGraph& graph) {
    double ms = 0.0;
    for (const auto& e : r.events)
        if (graph.passes()[e.pass].group == BudgetGroup::CascadeUpdate) ms += (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6;
    return ms;
}

}  // namespace

int bench_cascades_command(const BenchOptions& o) {
    if (int code = refuse_existing_file(o.json, "--json", o.session.force, "bench")) return code;
    if (o.session.frames < 40) {
        std::fprintf(stderr, "conescope bench: --frames %d: need at least 40 (8 warm-up frames and whole 32-frame "
                             "ctz cycles)\n", o.session.frames);
        return 2;
    }
    Session session;
    if (int code = open_session(o.session, "bench", session)) return code;
    if (int code = require_cascades(session, "bench", "nothing to measure")) return code;
    Context& ctx = *session.ctx;
    const int count = session.params.get_int("cascades.count");
    // ctz repeats every 2^(count-1) frames: measure whole cycles after a warm-up in which every
    // level is voxelized once (the camera stands still, so no level moves afterwards).
    const int cycle = 1 << (count - 1);
    const int warmup = std::max(cycle, 8);
    const int measured = std::max(cycle, (o.session.frames - warmup) / cycle * cycle);

    std::vector<Variant> variants;
    for (const char* schedule : {"ctz", "all"}) {
        Variant v;
        v.name = schedule;
        v.params = std::make_unique<ParamRegistry>();
        Renderer::declare_params(*v.params);
        for (const auto& name : session.params.names()) (void)v.params->set(name, session.params.value_text(name));
        (void)v.params->set("cascades.schedule", schedule);
        v.renderer = std::make_unique<Renderer>(ctx, session.scene, *v.params, session.size.width, session.size.height);
        variants.push_back(std::move(v));
    }
    std::printf("bench: %d warm-up + %d measured frames per variant, interleaved\n", warmup, measured);
    ProgressLine progress("bench", "frame", warmup + measured);
    for (int f = 0; f < warmup + measured; ++f) {
        for (auto& v : variants) {
            v.renderer->render_frame(f * kFrameSeconds);
            v.renderer->finish();  // one variant at a time on the device: no overlap between them
        }
        progress.update(f + 1);
    }
    for (auto& v : variants) {
        const PassGraph& graph = v.renderer->graph();
        for (const auto& r : graph.frame_records())
            if (r.frame >= uint64_t(warmup)) v.cascade_ms.push_back(cascade_update_ms(r, graph));
    }
    auto mean = [](const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size()); };
    const double ctz_mean = mean(variants[0].cascade_ms), all_mean = mean(variants[1].cascade_ms);

    nlohmann::ordered_json j;
    j["schema"] = "conescope-bench-cascades/1";
    j["device"] = {{"name", ctx.info().name}, {"type", ctx.info().type}, {"driver", ctx.info().driver}};
    j["scene"] = session.scene.name;
    j["warmup_frames"] = warmup;
    j["measured_frames"] = measured;
    std::printf("\n%-10s %22s %14s %12s %10s\n", "schedule", "cascade ms/frame (mean)", "median", "max", "ratio");
    for (auto& v : variants) {
        const double m = mean(v.cascade_ms);
        std::vector<double> sorted = v.cascade_ms;
        std::sort(sorted.begin(), sorted.end());
        const double median = sorted[sorted.size() / 2], max = sorted.back();
        std::printf("%-10s %22.3f %14.3f %12.3f %9.2fx\n", v.name.c_str(), m, median, max, m / ctz_mean);
        nlohmann::ordered_json passes = nlohmann::ordered_json::array();
        const PassGraph& graph = v.renderer->graph();
        for (uint32_t i = 0; i < graph.passes().size(); ++i)
            passes.push_back({{"name", graph.passes()[i].name}, {"median_ms", graph.gpu_ms(i).stats().median}});
        j["variants"].push_back({{"schedule", v.name},
                                 {"cascade_update_mean_ms", m},
                                 {"cascade_update_median_ms", median},
                                 {"cascade_update_max_ms", max},
                                 {"ratio_to_ctz", m / ctz_mean},
                                 {"passes", passes}});
    }
    const double ratio = all_mean / ctz_mean;
    j["all_over_ctz"] = ratio;
    j["target_ratio"] = 4.0;
    j["target_met"] = ratio >= 4.0;
    std::printf("\nall / ctz = %.2fx (target >= 4x: %s)\n", ratio, ratio >= 4.0 ? "met" : "MISSED");
    std::printf("\nper pass, ctz, median GPU ms over all frames (incl. warm-up):\n");
    const PassGraph& graph = variants[0].renderer->graph();
    for (uint32_t i = 0; i < graph.passes().size(); ++i)
        if (graph.gpu_ms(i).size())
            std::printf("  %-22s %10.3f\n", graph.passes()[i].name.c_str(), graph.gpu_ms(i).stats().median);
    if (!o.json.empty()) {
        if (auto s = write_text_file(o.json, j.dump(2) + "\n"); !s) {
            std::fprintf(stderr, "conescope bench: %s\n", s.error().message.c_str());
            return 2;
        }
        std::printf("\nwrote %s\n", o.json.c_str());
    }
    if (ctx.validation_error_count() > 0) return 1;
    return 0;
}

}  // namespace cs

namespace cs {

namespace {

// A variant's live switches set on a renderer's parameters for as long as this lives, then put
// back to what the flags set (not to the defaults).
class VariantSwitches {
public:
    VariantSwitches(ParamRegistry& params, const std::vector<std::pair<std::string, std::string>>& switches)
        : params_(params) {
        for (const auto& [name, value] : switches) {
            restore_.emplace_back(name, params_.value_text(name));
            (void)params_.set(name, value);
        }
    }
    ~VariantSwitches() {
        for (const auto& [name, value] : restore_) (void)params_.set(name, value);
    }
    VariantSwitches(const VariantSwitches&) = delete;
    VariantSwitches& operator=(const VariantSwitches&) = delete;

private:
    ParamRegistry& params_;
    std::vector<std::pair<std::string, std::string>> restore_;
};

struct TraceVariant {
    std::string name;
    std::vector<std::pair<std::string, std::string>> params;  // live switches on its renderer
    int renderer;  // 0: trace.scale from the flags (4), 1: full resolution, 2: schedule all
    std::vector<BudgetGroup> groups;  // the passes it affects
    std::vector<double> ms;           // per measured frame, the passes it affects
    std::vector<double> trace_ms;     // per measured frame, the screen-trace group alone
    std::vector<double> combine_ms;   // per measured frame, the upscale-combine group alone
    std::vector<double> screen_trace_pass_ms;  // per measured frame, the pass `screen-trace` alone
    std::vector<double> diffuse_ms;  // per measured frame, the P17 passes (kDiffusePasses) summed
    // Per measured frame, the occlusion passes (P19-P21) by name, and their sum; a pass that
    // did not run in a frame adds no entry for it.
    std::map<std::string, std::vector<double>> occlusion_ms;
    std::vector<double> occlusion_sum_ms;
    std::vector<double> specular_ms;  // per measured frame, the pass `specular` (P24; the cascades are paused)
    std::vector<double> subsurface_ms;  // per measured frame, the pass `subsurface` (P23; 0 where it did not run)
    std::map<std::string, std::vector<double>> particle_ms;  // per measured frame, P22's passes by name
    ImageSnapshot image;
};

// P22's passes, in frame order: particle-volume (cascade-update), particle-light, particle-bin
// and particles (upscale-combine).
const char* const kParticlePasses[] = {"particle-volume", "particle-light", "particle-bin", "particles"};

// The diffuse trace's own passes (P17, P18, P25), in frame order: what trace.scale changes. The
// 1/4-resolution target is measured on them: the screen-trace and upscale-combine groups also
// hold P22's and P23's passes, which run alike at either resolution (and the occlusion, off in
// the variants the target compares), so the groups' ratio dilutes the trace's by whatever
// those cost.
const char* const kDiffusePasses[] = {"screen-trace", "fail-reset", "upscale", "fail-args",
                                      "fail-trace", "fail-count-readback", "combine"};

// The occlusion passes (P19-P21, group upscale-combine), in frame order.
const char* const kOcclusionPasses[] = {"ssdo", "capsule-occlusion", "dynamic-occlusion"};
// The memory ledger's names for what ScreenOcclusion makes at set-up, sized by the G-buffer.
const char* const kOcclusionImages[] = {"occlusion-array", "ssdo-visibility", "ssdo-curvature", "ssdo-thickness"};

double group_ms(const FrameRecord& r, const PassGraph& graph, const std::vector<BudgetGroup>& groups) {
    double ms = 0.0;
    for (const auto& e : r.events)
        for (BudgetGroup g : groups)
            if (graph.passes()[e.pass].group == g) ms += (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6;
    return ms;
}

// Relative RMSE of linear rgb, over all pixels or over those `mask` marks.
double relative_rmse(const ImageSnapshot& a, const ImageSnapshot& b, const std::vector<uint8_t>* mask = nullptr) {
    double num = 0, den = 0;
    for (size_t p = 0; p < size_t(a.width) * a.height; ++p) {
        if (mask && !(*mask)[p]) continue;
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels[p * 4 + size_t(c)], y = b.pixels[p * 4 + size_t(c)];
            num += (x - y) * (x - y);
            den += y * y;
        }
    }
    return den > 0 ? std::sqrt(num / den) : 0.0;
}

// GPU ms of the pass `name` in one frame (its runs summed); 0 where it did not run.
double pass_ms(const FrameRecord& r, const PassGraph& graph, const std::string& name) {
    double ms = 0.0;
    for (const auto& e : r.events)
        if (graph.passes()[e.pass].name == name) ms += (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6;
    return ms;
}

// The largest absolute difference between two images' channels (0: identical).
double max_abs_difference(const ImageSnapshot& a, const ImageSnapshot& b) {
    if (a.pixels.size() != b.pixels.size()) return INFINITY;
    double d = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) d = std::max(d, double(std::abs(a.pixels[i] - b.pixels[i])));
    return d;
}

std::string fmt_ms(double ms) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f ms", ms);
    return buf;
}

// Adds this frame's GPU ms of each occlusion pass that ran to `v`, and their sum.
void record_occlusion_passes(const FrameRecord& r, const PassGraph& graph, TraceVariant& v) {
    std::map<std::string, double> ms;
    for (const auto& e : r.events) {
        const std::string& name = graph.passes()[e.pass].name;
        for (const char* o : kOcclusionPasses)
            if (name == o) ms[name] += (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6;
    }
    double sum = 0.0;
    for (const auto& [name, x] : ms) {
        v.occlusion_ms[name].push_back(x);
        sum += x;
    }
    v.occlusion_sum_ms.push_back(sum);
}

// Pixels within 2 pixels of a view-depth discontinuity above 5%: where upscaling halos show.
std::vector<uint8_t> depth_edge_mask(Renderer& r) {
    const ImageSnapshot depth = snapshot_image(r.gbuffer().depth);
    const gpu::FrameConstants c = r.frame_constants(0.0, 0);
    const int w = int(depth.width), h = int(depth.height);
    std::vector<float> z(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(w, h) * 2.0f - 1.0f;
            const glm::vec4 p = c.inv_view_proj * glm::vec4(ndc, depth.at(uint32_t(x), uint32_t(y), 0), 1.0f);
            z[size_t(y) * w + x] = glm::length(glm::vec3(p) / p.w - r.camera().eye);
        }
    std::vector<uint8_t> mask(z.size(), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx) {
                    const int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
                    const float a = z[size_t(y) * w + x], b = z[size_t(ny) * w + nx];
                    if (std::abs(a - b) > 0.05f * std::min(a, b)) mask[size_t(y) * w + x] = 1;
                }
    return mask;
}

}  // namespace

int bench_trace_command(const BenchOptions& o) {
    if (int code = refuse_existing_file(o.json, "--json", o.session.force, "bench")) return code;
    if (o.session.frames < 1 || o.session.frames > 1000) {
        std::fprintf(stderr, "conescope bench: --frames %d: expected 1 to 1000 measured frames\n", o.session.frames);
        return 2;
    }
    Session session;
    if (int code = open_session(o.session, "bench", session)) return code;
    if (int code = require_cascades(session, "bench", "nothing to trace")) return code;
    Context& ctx = *session.ctx;
    const int count = session.params.get_int("cascades.count");
    const int warmup = std::max(1 << (count - 1), 8) * 2;  // two ctz cycles: every level lit twice

    // The device's roofline first, on a device with nothing else of ours on it.
    const Roofline roofline =
        measure_roofline(ctx, cascade_config_from(session.params), RooflineSettings::read(session.params));
    std::printf("bench: roofline: %.1f M trilinear samples/s (roofline-sample, %s, %llu samples a run, counted %llu), "
                "%.2f GB/s (roofline-bandwidth, %.0f MiB copied); medians of %d runs after a warm-up\n",
                roofline.samples_per_s * 1e-6, roofline.volume.c_str(),
                (unsigned long long)roofline.samples_dispatched, (unsigned long long)roofline.samples_per_run,
                roofline.bytes_per_s * 1e-9, double(roofline.bytes_per_run / 2) / (1024.0 * 1024.0), roofline.repeats);

    // Three renderers: the optimized resolution, full resolution, and the `all` schedule.
    std::vector<std::unique_ptr<ParamRegistry>> params;
    std::vector<std::unique_ptr<Renderer>> renderers;
    // The occlusion images of renderer 0 alone (every renderer has its own, of the same size):
    // what the memory ledger gained while it was made.
    std::map<std::string, uint64_t> occlusion_bytes;
    for (int i = 0; i < 3; ++i) {
        const std::map<std::string, uint64_t> before = ctx.memory().snapshot();
        auto p = std::make_unique<ParamRegistry>();
        Renderer::declare_params(*p);
        for (const auto& name : session.params.names()) (void)p->set(name, session.params.value_text(name));
        if (i == 1) (void)p->set("trace.scale", "1");
        if (i == 2) (void)p->set("cascades.schedule", "all");
        (void)p->set("view.shading", "preview-direct");  // warm-up lights the cascades only
        renderers.push_back(std::make_unique<Renderer>(ctx, session.scene, *p, session.size.width, session.size.height));
        params.push_back(std::move(p));
        if (i == 0) {
            const std::map<std::string, uint64_t> after = ctx.memory().snapshot();
            for (const char* name : kOcclusionImages) {
                const auto a = after.find(name), b = before.find(name);
                occlusion_bytes[name] = (a == after.end() ? 0 : a->second) - (b == before.end() ? 0 : b->second);
            }
        }
    }
    const std::vector<BudgetGroup> screen = {BudgetGroup::ScreenTrace, BudgetGroup::UpscaleCombine};
    // The trace's variants compare the trace alone, with the cones' occlusion (P19-P21) off even
    // where the scene turns it on (demo does); the `occlusion` variant is `optimized` with it on.
    using Switches = std::vector<std::pair<std::string, std::string>>;
    auto occlusion_off = [](Switches s) {
        for (const char* name : {"ssdo.enabled", "capsules.occlusion", "dynamic.occlusion"}) s.push_back({name, "false"});
        return s;
    };
    std::vector<TraceVariant> variants = {
        {"optimized", occlusion_off({}), 0, screen, {}, {}},
        {"no-precombined", occlusion_off({{"trace.precombined", "false"}}), 0, screen, {}, {}},
        {"no-near-far", occlusion_off({{"trace.near_far", "false"}}), 0, screen, {}, {}},
        {"full-resolution", occlusion_off({}), 1, screen, {}, {}},
        {"occlusion", {{"ssdo.enabled", "true"}, {"capsules.occlusion", "true"}, {"dynamic.occlusion", "true"}}, 0,
         screen, {}, {}},
        // Last: every variant's image error is against it.
        {"reference", occlusion_off({{"trace.precombined", "false"}, {"trace.near_far", "false"}}), 1, screen, {}, {}},
    };
    const size_t occlusion_variant = variants.size() - 2;

    std::printf("bench: warming the cascades up for %d frames (ctz) and %d (all)\n", warmup, 1 << (count - 1));
    std::fflush(stdout);
    // Both ctz renderers see the same frames, so their cascades are bit-identical; the `all`
    // renderer converges to the same state of a static scene.
    {
        const int all_frames = 1 << (count - 1);
        ProgressLine progress("bench: warm-up", "frame", 2 * warmup + all_frames);
        for (int f = 0; f < warmup; ++f) {
            for (int i = 0; i < 2; ++i) renderers[size_t(i)]->render_frame(f * kFrameSeconds);
            progress.update(2 * (f + 1));
        }
        for (int f = 0; f < all_frames; ++f) {
            renderers[2]->render_frame(f * kFrameSeconds);
            progress.update(2 * warmup + f + 1);
        }
    }
    for (int i = 0; i < 3; ++i) {
        renderers[size_t(i)]->finish();
        (void)params[size_t(i)]->set("cascades.paused", "true");
        (void)params[size_t(i)]->set("view.shading", "cone-traced");
    }

    // Measured frames: the cascades are paused, so every variant traces the same cascade state;
    // variants interleave frame by frame, one at a time on the device.
    const double t = (warmup - 1) * kFrameSeconds;
    // One unmeasured frame per variant first: lavapipe compiles a pipeline at its first dispatch.
    ProgressLine measuring("bench: measured", "frame", o.session.frames + 1);
    for (int f = -1; f < o.session.frames; ++f) {
        for (auto& v : variants) {
            const VariantSwitches switches(*params[size_t(v.renderer)], v.params);
            Renderer& r = *renderers[size_t(v.renderer)];
            r.render_frame(t);
            r.finish();
            if (f >= 0) {
                const FrameRecord& record = r.graph().frame_records().back();
                v.ms.push_back(group_ms(record, r.graph(), v.groups));
                v.trace_ms.push_back(group_ms(record, r.graph(), {BudgetGroup::ScreenTrace}));
                v.combine_ms.push_back(group_ms(record, r.graph(), {BudgetGroup::UpscaleCombine}));
                v.screen_trace_pass_ms.push_back(pass_ms(record, r.graph(), "screen-trace"));
                double diffuse = 0.0;
                for (const char* name : kDiffusePasses) diffuse += pass_ms(record, r.graph(), name);
                v.diffuse_ms.push_back(diffuse);
                record_occlusion_passes(record, r.graph(), v);
                v.specular_ms.push_back(pass_ms(record, r.graph(), "specular"));
                v.subsurface_ms.push_back(pass_ms(record, r.graph(), "subsurface"));
                for (const char* name : kParticlePasses) v.particle_ms[name].push_back(pass_ms(record, r.graph(), name));
            }
            if (f + 1 == o.session.frames) v.image = snapshot_image(r.radiance());
        }
        measuring.update(f + 2);
    }
    // The screen trace's exact sample count: one frame of `optimized` with the counting variant,
    // outside the timed frames (same paused cascades, same switches); its image must be the
    // timed frames' own.
    uint64_t trace_samples = 0;
    double trace_counting_difference = 0.0;
    {
        TraceVariant& v = variants[0];
        const VariantSwitches switches(*params[size_t(v.renderer)], v.params);
        Renderer& r = *renderers[size_t(v.renderer)];
        r.set_fetch_counting(true);
        const uint64_t before = r.read_fetch_counts()["screen-trace"];
        r.render_frame(t);
        r.finish();
        trace_samples = r.read_fetch_counts()["screen-trace"] - before;
        r.set_fetch_counting(false);
        trace_counting_difference = max_abs_difference(snapshot_image(r.radiance()), v.image);
    }

    // The schedule: the amortized cascade update of ctz against all, over one ctz cycle.
    const int cycle = 1 << (count - 1);
    std::vector<double> cascade_ms[2];
    std::vector<double> jump_flood_ms[2];
    // Per frame of the `all` renderer (every level updated every frame, the same work each frame
    // of this static scene): the cascade passes put against the roofline.
    const char* const kCascadeRooflinePasses[] = {"cascade-light", "cascade-far"};
    std::map<std::string, std::vector<double>> all_pass_ms;
    for (int i : {0, 2}) {
        (void)params[size_t(i)]->set("cascades.paused", "false");
        (void)params[size_t(i)]->set("view.shading", "preview-direct");
    }
    for (int f = 0; f < cycle; ++f)
        for (int k = 0; k < 2; ++k) {
            Renderer& r = *renderers[k == 0 ? 0 : 2];
            r.render_frame((warmup + f) * kFrameSeconds);
            r.finish();
            cascade_ms[k].push_back(group_ms(r.graph().frame_records().back(), r.graph(), {BudgetGroup::CascadeUpdate}));
            // P24's distance fields (group specular; the specular pass itself is off in these
            // preview-shaded frames), per frame of each schedule.
            jump_flood_ms[k].push_back(group_ms(r.graph().frame_records().back(), r.graph(), {BudgetGroup::Specular}));
            if (k == 1)
                for (const char* name : kCascadeRooflinePasses)
                    all_pass_ms[name].push_back(pass_ms(r.graph().frame_records().back(), r.graph(), name));
        }
    // Their exact sample counts: one more `all` frame with the counting variants, not timed.
    std::map<std::string, uint64_t> cascade_samples;
    {
        Renderer& r = *renderers[2];
        r.set_fetch_counting(true);
        const std::map<std::string, uint64_t> before = r.read_fetch_counts();
        r.render_frame((warmup + cycle) * kFrameSeconds);
        r.finish();
        const std::map<std::string, uint64_t> after = r.read_fetch_counts();
        r.set_fetch_counting(false);
        for (const char* name : kCascadeRooflinePasses) cascade_samples[name] = after.at(name) - before.at(name);
    }
    (void)params[2]->set("cascades.paused", "true");
    (void)params[2]->set("view.shading", "cone-traced");
    renderers[2]->render_frame(t);
    renderers[2]->finish();
    const ImageSnapshot schedule_all_image = snapshot_image(renderers[2]->radiance());

    // Profiling overhead (issue 13): the GI frame with the graph's per-pass timestamps and debug
    // labels on against off, interleaved in pairs (on-off, off-on, ...) on the `all` renderer,
    // unpaused, cone-traced, occlusion off: every frame updates every level and traces every
    // pixel, the same work each frame (static camera, same scene time). Profiling off leaves no
    // timestamps, so both are timed alike by CPU wall time around render_frame() + finish():
    // recording, submit, the device's work, the fence wait, and (on) the timestamp read-back.
    const int overhead_pairs = std::max(3, o.session.frames);
    std::vector<double> overhead_on_ms, overhead_off_ms, overhead_ratios;
    {
        Renderer& r = *renderers[2];
        (void)params[2]->set("cascades.paused", "false");
        for (const char* name : {"ssdo.enabled", "capsules.occlusion", "dynamic.occlusion"}) (void)params[2]->set(name, "false");
        auto timed_frame = [&](bool profiling) {
            r.graph().set_profiling(profiling);
            const auto start = std::chrono::steady_clock::now();
            r.render_frame(t);
            r.finish();
            return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        };
        (void)timed_frame(false);  // unmeasured: the first unpaused cone-traced frame of this renderer
        ProgressLine progress("bench: profiling on/off", "frame", 2 * overhead_pairs);
        for (int k = 0; k < overhead_pairs; ++k) {
            const bool on_first = k % 2 == 0;
            const double first = timed_frame(on_first), second = timed_frame(!on_first);
            const double on = on_first ? first : second, off = on_first ? second : first;
            overhead_on_ms.push_back(on);
            overhead_off_ms.push_back(off);
            overhead_ratios.push_back(on / off);
            progress.update(2 * (k + 1));
        }
        r.graph().set_profiling(true);
    }

    const ImageSnapshot& reference = variants.back().image;
    const std::vector<uint8_t> edges = depth_edge_mask(*renderers[1]);
    auto median = [](std::vector<double> x) {
        std::sort(x.begin(), x.end());
        return x[x.size() / 2];
    };
    auto mean = [](const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size()); };
    const double optimized_ms = median(variants[0].ms);

    nlohmann::ordered_json j;
    j["schema"] = "conescope-bench/5";
    j["device"] = {{"name", ctx.info().name}, {"type", ctx.info().type}, {"driver", ctx.info().driver}};
    j["scene"] = session.scene.name;
    j["size"] = {{"width", session.size.width}, {"height", session.size.height}};
    j["measured_frames"] = o.session.frames;
    j["metric"] = "relative RMSE of linear radiance against the reference (all optimizations off)";
    std::printf("\n%-16s %-34s %12s %10s %12s %12s %12s\n", "variant", "passes measured", "median ms", "speed",
                "trace ms", "rel. RMSE", "edge RMSE");
    for (auto& v : variants) {
        const double ms = median(v.ms), trace = median(v.trace_ms);
        const double err = relative_rmse(v.image, reference), edge_err = relative_rmse(v.image, reference, &edges);
        std::printf("%-16s %-34s %12.3f %9.2fx %12.3f %11.4f%% %11.4f%%\n", v.name.c_str(),
                    "screen-trace + upscale-combine", ms, ms / optimized_ms, trace, err * 100, edge_err * 100);
        j["variants"].push_back({{"name", v.name},
                                 {"passes", "screen-trace + upscale-combine"},
                                 {"median_ms", ms},
                                 {"screen_trace_median_ms", trace},
                                 {"upscale_combine_median_ms", median(v.combine_ms)},
                                 {"diffuse_passes_median_ms", median(v.diffuse_ms)},
                                 {"ratio_to_optimized", ms / optimized_ms},
                                 {"relative_rmse", err},
                                 {"edge_relative_rmse", edge_err}});
    }
    const double ctz = mean(cascade_ms[0]), all = mean(cascade_ms[1]);
    const double schedule_err = relative_rmse(schedule_all_image, reference);
    std::printf("%-16s %-34s %12.3f %9.2fx %11.4f%%\n", "schedule-all", "cascade-update (mean over a cycle)", all,
                all / ctz, schedule_err * 100);
    std::printf("%-16s %-34s %12.3f\n", "(ctz)", "cascade-update (mean over a cycle)", ctz);
    j["variants"].push_back({{"name", "schedule-all"},
                             {"passes", "cascade-update, mean over one ctz cycle"},
                             {"mean_ms", all},
                             {"ctz_mean_ms", ctz},
                             {"ratio_to_optimized", all / ctz},
                             {"relative_rmse", schedule_err}});

    struct Target {
        const char* what;
        double speed, speed_target, error, error_target;
    };
    const Target targets[] = {
        // P13 and P18 are measured on the screen trace alone, the resolution on everything it changes.
        {"pre-combined directions vs 3-face blend", median(variants[1].trace_ms) / median(variants[0].trace_ms), 2.5,
         relative_rmse(variants[0].image, variants[1].image), 0.01},
        {"near/far split vs full-length cones", median(variants[2].trace_ms) / median(variants[0].trace_ms), 1.5,
         relative_rmse(variants[0].image, variants[2].image), 0.02},
        {"1/4 trace + upscale vs full resolution", median(variants[3].diffuse_ms) / median(variants[0].diffuse_ms), 8.0,
         relative_rmse(variants[0].image, variants[3].image), 0.05},
    };
    const double resolution_groups_speed = median(variants[3].ms) / optimized_ms;
    std::printf("\ntargets (speed of the optimized path; image error of it against what it replaces):\n");
    for (const auto& tg : targets) {
        const bool met = tg.speed >= tg.speed_target && tg.error <= tg.error_target;
        std::printf("  %-42s %6.2fx (>= %.1fx)  %7.3f%% (<= %.0f%%)  %s\n", tg.what, tg.speed, tg.speed_target,
                    tg.error * 100, tg.error_target * 100, met ? "met" : "MISSED");
        j["targets"].push_back({{"what", tg.what},
                                {"speed", tg.speed},
                                {"speed_target", tg.speed_target},
                                {"relative_rmse", tg.error},
                                {"error_target", tg.error_target},
                                {"met", met}});
    }
    std::string diffuse_names;
    for (const char* name : kDiffusePasses) diffuse_names += std::string(diffuse_names.empty() ? "" : " + ") + name;
    std::printf("  (1/4 trace + upscale is measured on the diffuse passes: %s;\n"
                "   on the whole two groups, which also hold P22's and P23's passes: %.2fx)\n",
                diffuse_names.c_str(), resolution_groups_speed);
    j["targets"].back()["passes"] = diffuse_names;
    j["targets"].back()["groups_speed"] = resolution_groups_speed;

    // P19-P21: the occlusion passes' cost, and the upscale-combine group's share of the GI frame
    // beside the talk's (2.5 of 12 ms). The GI frame is every budget group with passes: the
    // cascade update (ctz, mean over one cycle, measured above on the same renderer), plus the
    // screen trace and upscale-combine of the variant's measured frames (the specular group's
    // share is reported in its own section below).
    {
        const TraceVariant& on = variants[occlusion_variant];
        const TraceVariant& off = variants[0];
        const double talk_share = budget_group_share(BudgetGroup::UpscaleCombine);
        const double budget = budget_group_ms(BudgetGroup::UpscaleCombine);
        auto share = [&](const TraceVariant& v) {
            const double combine = median(v.combine_ms), gi = ctz + median(v.ms);
            return std::pair{combine, gi > 0 ? combine / gi : 0.0};
        };
        const auto [on_combine, on_share] = share(on);
        const auto [off_combine, off_share] = share(off);
        const double on_gi = ctz + median(on.ms), off_gi = ctz + median(off.ms);
        const double occlusion_sum = median(on.occlusion_sum_ms);
        const double on_over_off = median(on.ms) / optimized_ms;
        const bool share_met = on_share <= talk_share;
        // The same against the per-pixel work alone (screen-trace + upscale-combine, 2.5 of the
        // talk's 5.5 ms), where the cascade update, which does not scale with pixels, is left out.
        const double talk_pixel_share =
            budget / (budget_group_ms(BudgetGroup::ScreenTrace) + budget);
        const double on_pixel_share = median(on.ms) > 0 ? on_combine / median(on.ms) : 0.0;
        const double off_pixel_share = median(off.ms) > 0 ? off_combine / median(off.ms) : 0.0;
        std::printf("\nocclusion (P19-P21: ssdo.enabled capsules.occlusion dynamic.occlusion), median GPU ms over "
                    "%d frames, on against off (`optimized`):\n", o.session.frames);
        std::printf("  %-44s %12s %12s\n", "", "on", "off");
        nlohmann::ordered_json passes = nlohmann::ordered_json::array();
        for (const char* name : kOcclusionPasses) {
            const auto it = on.occlusion_ms.find(name);
            if (it == on.occlusion_ms.end()) {
                std::printf("  %-44s %12s\n", name, "did not run");
                passes.push_back({{"name", name}, {"median_ms", nullptr}, {"share_of_gi", nullptr}});
            } else {
                const double ms = median(it->second);
                std::printf("  %-44s %12.3f %12s  %5.1f %% of the GI frame\n", name, ms, "-", 100 * ms / on_gi);
                passes.push_back({{"name", name}, {"median_ms", ms}, {"share_of_gi", ms / on_gi}});
            }
        }
        std::printf("  %-44s %12.3f %12.3f  %5.1f %% of the GI frame\n", "the three, summed per frame", occlusion_sum,
                    median(off.occlusion_sum_ms), 100 * occlusion_sum / on_gi);
        std::printf("  %-44s %12.3f %12.3f\n", (std::string("upscale-combine group (talk's budget ") + fmt_ms(budget) + ")").c_str(), on_combine, off_combine);
        std::printf("  %-44s %12.3f %12.3f\n", "screen-trace group", median(on.trace_ms), median(off.trace_ms));
        std::printf("  %-44s %12.3f %12.3f\n", "cascade-update (ctz, mean over one cycle)", ctz, ctz);
        std::printf("  %-44s %12.3f %12.3f\n", "GI frame (3 groups; specular below)", on_gi, off_gi);
        std::printf("  %-44s %11.1f%% %11.1f%%  talk: %.0f %%: %s\n", "upscale-combine share of the GI frame",
                    100 * on_share, 100 * off_share, 100 * talk_share, share_met ? "met (at or under)" : "MISSED (over)");
        std::printf("  %-44s %11.1f%% %11.1f%%  talk: %.0f %%\n", "upscale-combine share of the per-pixel work",
                    100 * on_pixel_share, 100 * off_pixel_share, 100 * talk_pixel_share);
        std::printf("  %-44s %11.1fx %11.1fx  (device ms against the talk's PS4 ms)\n",
                    "upscale-combine against its 2.5 ms budget", on_combine / budget, off_combine / budget);
        std::printf("  %-44s %11.2fx\n", "on / off, screen-trace + upscale-combine", on_over_off);
        const double change = relative_rmse(on.image, off.image);
        std::printf("  %-44s %11.2f%%\n", "image change, rel. RMSE of on against off", change * 100);
        std::printf("  memory (ledger, one renderer's):");
        uint64_t occlusion_total = 0;
        for (const char* name : kOcclusionImages) {
            std::printf(" %s %.2f MiB%s", name, double(occlusion_bytes[name]) / (1024.0 * 1024.0),
                        name == std::end(kOcclusionImages)[-1] ? "" : ",");
            occlusion_total += occlusion_bytes[name];
        }
        ScreenOcclusion& so = *renderers[0]->screen_occlusion();
        std::printf("; array %ux%u x %u layers (1/%u of %ux%u per axis)\n", so.occlusion().desc().width,
                    so.occlusion().desc().height, ScreenOcclusion::kLayers, so.scale(), session.size.width,
                    session.size.height);
        nlohmann::ordered_json memory = nlohmann::ordered_json::object();
        for (const char* name : kOcclusionImages) memory[name] = occlusion_bytes[name];
        memory["total_bytes"] = occlusion_total;
        memory["array"] = {{"width", so.occlusion().desc().width},
                           {"height", so.occlusion().desc().height},
                           {"layers", ScreenOcclusion::kLayers},
                           {"scale", so.scale()}};
        nlohmann::ordered_json params_on = nlohmann::ordered_json::object();
        for (const auto& [name, value] : on.params) params_on[name] = value;
        j["occlusion"] = {
            {"variant", on.name},
            {"params", params_on},
            {"gi_frame", "cascade-update (ctz, mean over one cycle) + screen-trace + upscale-combine (medians over "
                         "the measured frames); the specular group is left out here (its own section)"},
            {"passes", passes},
            {"occlusion_median_ms", occlusion_sum},
            {"upscale_combine_median_ms", on_combine},
            {"screen_trace_median_ms", median(on.trace_ms)},
            {"cascade_update_mean_ms", ctz},
            {"gi_frame_ms", on_gi},
            {"upscale_combine_share", on_share},
            {"occlusion_share", on_gi > 0 ? occlusion_sum / on_gi : 0.0},
            {"talk_share", talk_share},
            {"budget_ms", budget},
            {"share_met", share_met},
            {"per_pixel_share", on_pixel_share},
            {"talk_per_pixel_share", talk_pixel_share},
            {"off", {{"variant", off.name},
                     {"upscale_combine_median_ms", off_combine},
                     {"screen_trace_median_ms", median(off.trace_ms)},
                     {"gi_frame_ms", off_gi},
                     {"upscale_combine_share", off_share},
                     {"per_pixel_share", off_pixel_share}}},
            {"on_over_off", on_over_off},
            {"relative_rmse_to_off", change},
            {"memory", memory},
            {"dynamic_bake_ms", so.dynamic_bake_ms()}};
    }

    // P24 (issue 15): the specular group's cost and share of the GI frame against the talk's
    // 3.5 of 12 ms, the jump flood per level, and the specular textures' memory.
    {
        const TraceVariant& v = variants[0];  // `optimized`
        const double march = median(v.specular_ms);
        // The jump flood runs for each level that updates: the `all` frames update every level.
        const double flood_all = mean(jump_flood_ms[1]), flood_ctz = mean(jump_flood_ms[0]);
        const double flood_per_level = flood_all / double(count);
        const double group = march + flood_ctz;
        const double gi = ctz + median(v.ms) + group;
        const double share = gi > 0 ? group / gi : 0.0, talk = budget_group_share(BudgetGroup::Specular);
        const double per_pixel = median(v.ms) + march > 0 ? march / (median(v.ms) + march) : 0.0;
        const double talk_per_pixel = budget_group_ms(BudgetGroup::Specular) /
                                      (budget_group_ms(BudgetGroup::Specular) + budget_group_ms(BudgetGroup::ScreenTrace) +
                                       budget_group_ms(BudgetGroup::UpscaleCombine));
        std::printf("\nspecular (P24), `optimized`, median GPU ms over %d frames (the march) and means over one ctz "
                    "cycle (the jump flood):\n", o.session.frames);
        std::printf("  %-44s %12.3f\n", "specular (the march)", march);
        std::printf("  %-44s %12.3f  (all levels a frame: %.3f, %d levels)\n", "jump flood per level (seed+steps+distance)",
                    flood_per_level, flood_all, count);
        std::printf("  %-44s %12.3f\n", "jump flood per ctz frame", flood_ctz);
        std::printf("  %-44s %11.1f%%  talk: %.0f %%\n", "specular share of the GI frame", share * 100, talk * 100);
        std::printf("  %-44s %11.1f%%  talk: %.0f %% (3.5 of 9 ms)\n", "march share of the per-pixel work", per_pixel * 100,
                    talk_per_pixel * 100);
        // One renderer's (the optimized one's) images, by their own sizes: the `all` schedule's
        // renderer holds a jump-flood scratch tile per level, the others one (max_levels_per_frame).
        Renderer& r0 = *renderers[0];
        CascadeTextures& ct = r0.cascades()->textures();
        SpecularImages& si = *r0.specular_images();
        const std::pair<const char*, const Image*> cascade_side_images[] = {
            {"cascade-sh", &ct.sh}, {"cascade-distance", &ct.distance}, {"cascade-jfa-seeds", &ct.jfa_seeds},
            {"specular-split-sum", &si.split_sum_table}};
        const std::pair<const char*, const Image*> per_pixel_images[] = {
            {"specular-radiance", &si.radiance}, {"specular-march", &si.march}, {"gbuffer-material", &r0.gbuffer().material}};
        nlohmann::ordered_json memory = nlohmann::ordered_json::object();
        double cascade_side = 0.0, per_pixel_bytes = 0.0;
        for (const auto& [name, image] : cascade_side_images) {
            memory[name] = double(image->byte_size());
            cascade_side += double(image->byte_size());
        }
        for (const auto& [name, image] : per_pixel_images) {
            memory[name] = double(image->byte_size());
            per_pixel_bytes += double(image->byte_size());
        }
        const double pixels = double(session.size.width) * session.size.height;
        const double at_1080p = cascade_side + per_pixel_bytes * (1920.0 * 1080.0) / pixels;
        std::printf("  memory (one renderer): cascade side %.1f MiB, per pixel %.1f MiB at %ux%u, %.1f MiB at 1920x1080 "
                    "(per-pixel images scaled by the pixel count)\n",
                    cascade_side / 1048576.0, per_pixel_bytes / 1048576.0, session.size.width, session.size.height,
                    at_1080p / 1048576.0);
        memory["cascade_side_bytes"] = cascade_side;
        memory["per_pixel_bytes"] = per_pixel_bytes;
        memory["at_1920x1080_bytes"] = at_1080p;
        j["specular"] = {{"variant", v.name},
                         {"march_median_ms", march},
                         {"jump_flood_per_level_ms", flood_per_level},
                         {"jump_flood_all_levels_ms", flood_all},
                         {"jump_flood_ctz_frame_ms", flood_ctz},
                         {"group_ms", group},
                         {"gi_frame", "cascade-update (ctz, mean over one cycle) + screen-trace + upscale-combine "
                                      "(medians) + specular (the march's median + the jump flood's ctz mean)"},
                         {"gi_frame_ms", gi},
                         {"share", share},
                         {"talk_share", talk},
                         {"per_pixel_share", per_pixel},
                         {"talk_per_pixel_share", talk_per_pixel},
                         {"memory", memory}};
    }

    // P23 (issue 16): the subsurface pass's cost and its share of the GI frame (the specular
    // section's) and of the upscale-combine group it belongs to. It runs only for a scene with a
    // translucent material (the demo's lamp heads); elsewhere it reads 0.
    {
        const TraceVariant& v = variants[0];  // `optimized`
        const double ms = median(v.subsurface_ms);
        const double flood_ctz = mean(jump_flood_ms[0]);
        const double gi = ctz + median(v.ms) + median(v.specular_ms) + flood_ctz;
        const double combine = median(v.combine_ms);
        const SubsurfacePass* pass = renderers[size_t(v.renderer)]->subsurface();
        const bool ran = pass && pass->runs();
        std::printf("\nsubsurface (P23), `optimized`, median GPU ms over %d frames:\n", o.session.frames);
        std::printf("  %-44s %12.3f%s\n", "subsurface (the back-light march)", ms,
                    ran ? "" : "  (did not run: no translucent material, or subsurface.enabled=false)");
        std::printf("  %-44s %11.2f%%\n", "subsurface share of the GI frame", gi > 0 ? 100.0 * ms / gi : 0.0);
        std::printf("  %-44s %11.1f%%\n", "subsurface share of upscale-combine", combine > 0 ? 100.0 * ms / combine : 0.0);
        j["subsurface"] = {{"variant", v.name},
                           {"ran", ran},
                           {"median_ms", ms},
                           {"gi_frame_ms", gi},
                           {"share", gi > 0 ? ms / gi : 0.0},
                           {"upscale_combine_median_ms", combine},
                           {"upscale_combine_share", combine > 0 ? ms / combine : 0.0}};
    }

    // P22 (issue 16): the particle passes of `optimized`'s measured frames and their share of the
    // GI frame (which holds them: particle-volume in the cascade update, the other two in
    // upscale-combine); then their cost against the particle count, each count a renderer of the
    // scene with its emitters replaced by one that keeps exactly N alive (rate N / 4 s, life 4 s,
    // a 3 m ball over the camera's target), measured at a time when it is full: the binned draw
    // (particle-bin + particles) and, in the same renderer, frame for frame alternating, the
    // brute-force draw (particles.binning=false: particles alone; the two images are the same bit
    // for bit, which the gpu tests assert, not this: consecutive frames' GI may differ).
    {
        const TraceVariant& v = variants[0];
        const double gi = ctz + median(v.ms) + median(v.specular_ms) + mean(jump_flood_ms[0]);
        double sum = 0.0;
        nlohmann::ordered_json passes = nlohmann::ordered_json::object();
        std::printf("\nparticles (P22), `optimized`, median GPU ms over %d frames (%u particles of the scene):\n",
                    o.session.frames, renderers[0]->particles().count());
        for (const char* name : kParticlePasses) {
            const double ms = median(v.particle_ms.at(name));
            sum += ms;
            passes[name] = ms;
            std::printf("  %-44s %12.3f  %5.1f%% of the GI frame\n", name, ms, gi > 0 ? 100.0 * ms / gi : 0.0);
        }
        std::printf("  %-44s %12.3f  %5.1f%% of the GI frame (%.1f ms)\n", "particles, all passes", sum,
                    gi > 0 ? 100.0 * sum / gi : 0.0, gi);
        struct Row {
            uint32_t count;
            std::map<std::string, double> ms;  // the binned frames' passes
            double brute_draw_ms = 0.0;        // `particles` with particles.binning=false
            ParticleBinStats bins;
        };
        std::vector<Row> rows;
        const double full_at = 5.0;  // seconds: past one lifetime, so exactly N are alive
        for (uint32_t n : {100u, 1000u, 10000u}) {
            Scene scene = session.scene;
            ParticleEmitter e;
            e.name = "bench";
            e.position = scene.camera.target + glm::vec3(0.0f, 2.0f, 0.0f);
            e.radius = 3.0f;
            e.rate_per_s = float(n) / 4.0f;
            e.lifetime_s = 4.0f;
            e.velocity = glm::vec3(0.0f, 0.3f, 0.0f);
            e.spread_mps = 0.3f;
            e.size_start_m = 0.3f;
            e.size_end_m = 0.8f;
            e.opacity = 0.3f;
            scene.particles = {e};
            ParamRegistry p;
            Renderer::declare_params(p);
            for (const auto& name : session.params.names()) (void)p.set(name, session.params.value_text(name));
            Renderer r(ctx, scene, p, session.size.width, session.size.height);
            std::map<std::string, std::vector<double>> ms;
            std::vector<double> brute_ms;
            Row row{0, {}};
            const int frames = std::max(2, std::min(o.session.frames, 4));
            for (int f = -2; f < frames; ++f) {  // two unmeasured frames: pipeline compiles, first light
                for (const bool binning : {true, false}) {
                    (void)p.set("particles.binning", binning ? "true" : "false");
                    r.render_frame(full_at);
                    r.finish();
                    if (binning && f + 1 == frames) row.bins = r.particles().read_bin_stats();
                    if (f < 0) continue;
                    const FrameRecord& record = r.graph().frame_records().back();
                    if (binning)
                        for (const char* name : kParticlePasses) ms[name].push_back(pass_ms(record, r.graph(), name));
                    else
                        brute_ms.push_back(pass_ms(record, r.graph(), "particles"));
                }
            }
            row.count = r.particles().count();
            for (const char* name : kParticlePasses) row.ms[name] = median(ms[name]);
            row.brute_draw_ms = median(brute_ms);
            rows.push_back(row);
        }
        std::printf("\nparticles (P22) against the particle count, median GPU ms (a renderer per count; binned "
                    "draw = particle-bin + particles, brute = particles.binning=false):\n");
        std::printf("  %10s %16s %16s %13s %10s %11s %11s %7s %10s %9s\n", "particles", "particle-volume",
                    "particle-light", "particle-bin", "particles", "binned draw", "brute draw", "ratio", "total",
                    "overflow");
        nlohmann::ordered_json table = nlohmann::ordered_json::array();
        for (const Row& row : rows) {
            double total = 0.0;
            for (const auto& [name, ms] : row.ms) total += ms;
            const double binned = row.ms.at("particle-bin") + row.ms.at("particles");
            const double ratio = binned > 0.0 ? row.brute_draw_ms / binned : 0.0;
            std::printf("  %10u %16.3f %16.3f %13.3f %10.3f %11.3f %11.3f %6.2fx %10.3f %4u/%-4u\n", row.count,
                        row.ms.at("particle-volume"), row.ms.at("particle-light"), row.ms.at("particle-bin"),
                        row.ms.at("particles"), binned, row.brute_draw_ms, ratio, total, row.bins.overflowed,
                        row.bins.tiles);
            // "count", not "particles": that is a pass's name, whose ms the loop below adds.
            nlohmann::ordered_json entry = {{"count", row.count}};
            for (const auto& [name, ms] : row.ms) entry[name] = ms;
            entry["total_ms"] = total;
            entry["binned_draw_ms"] = binned;
            entry["brute_draw_ms"] = row.brute_draw_ms;
            entry["brute_over_binned"] = ratio;
            entry["bins"] = {{"tiles", row.bins.tiles},
                             {"capacity", row.bins.capacity},
                             {"overflowed", row.bins.overflowed},
                             {"empty", row.bins.empty},
                             {"max_touching", row.bins.max_touching},
                             {"listed", row.bins.listed}};
            table.push_back(entry);
        }
        j["particles"] = {{"variant", v.name},
                          {"scene_particles", renderers[0]->particles().count()},
                          {"passes_median_ms", passes},
                          {"total_ms", sum},
                          {"gi_frame_ms", gi},
                          {"share", gi > 0 ? sum / gi : 0.0},
                          {"against_count", table}};
    }

    // Issue 13: the device's roofline, and each pass's achieved rate against it: samples it
    // takes (counted exactly by its counting variant in a frame of its own) over its median GPU
    // time in the timed frames.
    {
        std::printf("\nroofline (%s, medians of %d runs after a warm-up):\n", ctx.info().name.c_str(), roofline.repeats);
        std::printf("  %-20s %14.1f M trilinear samples/s  (%s volume, %llu samples a run in %.3f ms; "
                    "counted %llu)\n", "roofline-sample", roofline.samples_per_s * 1e-6, roofline.volume.c_str(),
                    (unsigned long long)roofline.samples_dispatched, roofline.sample_ms_median,
                    (unsigned long long)roofline.samples_per_run);
        std::printf("  %-20s %14.2f GB/s  (%llu bytes read + written a run in %.3f ms)\n", "roofline-bandwidth",
                    roofline.bytes_per_s * 1e-9, (unsigned long long)roofline.bytes_per_run, roofline.copy_ms_median);
        j["roofline"] = {{"sample_pass", "roofline-sample"},
                         {"volume", roofline.volume},
                         {"samples_dispatched", roofline.samples_dispatched},
                         {"samples_counted", roofline.samples_per_run},
                         {"sample_ms", roofline.sample_ms},
                         {"sample_ms_median", roofline.sample_ms_median},
                         {"samples_per_s", roofline.samples_per_s},
                         {"bandwidth_pass", "roofline-bandwidth"},
                         {"bytes_per_run", roofline.bytes_per_run},
                         {"copy_ms", roofline.copy_ms},
                         {"copy_ms_median", roofline.copy_ms_median},
                         {"bytes_per_s", roofline.bytes_per_s},
                         {"repeats", roofline.repeats}};
        struct Achieved {
            std::string pass, variant, frames;
            uint64_t samples;
            double ms;
        };
        std::vector<Achieved> achieved = {
            {"screen-trace", variants[0].name, "paused cascades, median over the measured frames", trace_samples,
             median(variants[0].screen_trace_pass_ms)}};
        for (const char* name : kCascadeRooflinePasses)
            achieved.push_back({name, "schedule-all", "every level each frame, median over one ctz cycle's frames",
                                cascade_samples[name], median(all_pass_ms[name])});
        std::printf("\nachieved / roofline (3D samples per frame counted by each pass's counting variant in one "
                    "untimed frame; over its median GPU ms):\n");
        std::printf("  %-16s %-16s %14s %12s %14s %10s\n", "pass", "variant", "samples/frame", "GPU ms", "M samples/s",
                    "fraction");
        double trace_fraction = 0.0;
        for (const Achieved& a : achieved) {
            const double rate = a.ms > 0 ? double(a.samples) / (a.ms * 1e-3) : 0.0;
            const double fraction = roofline.samples_per_s > 0 ? rate / roofline.samples_per_s : 0.0;
            if (a.pass == "screen-trace") trace_fraction = fraction;
            std::printf("  %-16s %-16s %14llu %12.3f %14.1f %9.1f%%\n", a.pass.c_str(), a.variant.c_str(),
                        (unsigned long long)a.samples, a.ms, rate * 1e-6, fraction * 100);
            nlohmann::ordered_json e = {{"pass", a.pass},
                                        {"variant", a.variant},
                                        {"frames", a.frames},
                                        {"samples_per_frame", a.samples},
                                        {"count", "exact: the pass's counting variant (shaders/shared/fetch_count.glsl), "
                                                  "one frame outside the timed ones"},
                                        {"median_ms", a.ms},
                                        {"samples_per_s", rate},
                                        {"fraction_of_roofline", fraction}};
            if (a.pass == "screen-trace") e["counting_image_max_difference"] = trace_counting_difference;
            j["achieved"].push_back(e);
        }
        std::printf("  screen-trace's counting frame against its timed frames: largest channel difference %g%s\n",
                    trace_counting_difference, trace_counting_difference == 0.0 ? " (identical)" : "");
        std::printf("  screen-trace at %.1f %% of the roofline: %s 2/3 (66.7 %%)\n", trace_fraction * 100,
                    trace_fraction >= 2.0 / 3.0 ? "reaches" : "below");
    }
    {
        const double on = median(overhead_on_ms), off = median(overhead_off_ms), ratio = median(overhead_ratios);
        const bool met = ratio <= 1.02;
        std::printf("\nprofiling overhead (per-pass timestamps + debug labels on against off; `all` renderer, every "
                    "level + trace each frame; CPU wall ms of record + submit + wait, %d interleaved pairs):\n",
                    overhead_pairs);
        std::printf("  on %.1f ms, off %.1f ms (medians); on / off %.4f (median of the pairs' ratios), target <= 1.02: %s\n",
                    on, off, ratio, met ? "met" : "MISSED");
        j["profiling_overhead"] = {
            {"frame", "schedule all (every level updated), cone-traced, occlusion off, static camera and scene time"},
            {"timing", "CPU wall time of render_frame() + finish(): recording, submit, device work, fence wait and "
                       "(profiling on) the timestamp read-back"},
            {"pairs", overhead_pairs},
            {"on_ms", overhead_on_ms},
            {"off_ms", overhead_off_ms},
            {"on_median_ms", on},
            {"off_median_ms", off},
            {"on_over_off", ratio},
            {"target", 1.02},
            {"met", met}};
    }
    if (!o.json.empty()) {
        if (auto s = write_text_file(o.json, j.dump(2) + "\n"); !s) {
            std::fprintf(stderr, "conescope bench: %s\n", s.error().message.c_str());
            return 2;
        }
        std::printf("\nwrote %s\n", o.json.c_str());
    }
    return ctx.validation_error_count() > 0 ? 1 : 0;
}

}  // namespace cs
