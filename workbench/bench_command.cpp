#include "workbench/bench_command.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "core/frame/renderer.h"
#include "core/output/image_writer.h"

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
    if (!o.json.empty() && std::filesystem::exists(o.json) && !o.session.force) {
        std::fprintf(stderr, "conescope bench: --json %s: file exists; pass --force to overwrite it\n", o.json.c_str());
        return 2;
    }
    if (o.session.frames < 40) {
        std::fprintf(stderr, "conescope bench: --frames %d: need at least 40 (8 warm-up frames and whole 32-frame "
                             "ctz cycles)\n", o.session.frames);
        return 2;
    }
    Session session;
    if (int code = open_session(o.session, "bench", session)) return code;
    if (!session.params.get_bool("cascades.enabled")) {
        std::fprintf(stderr, "conescope bench: --set cascades.enabled=false leaves nothing to measure\n");
        return 2;
    }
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
    for (int f = 0; f < warmup + measured; ++f) {
        for (auto& v : variants) {
            v.renderer->render_frame(f / 30.0);
            v.renderer->finish();  // one variant at a time on the device: no overlap between them
        }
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
