#include "core/output/timings_report.h"

#include <algorithm>
#include <cstdio>

namespace cs {

using json = nlohmann::ordered_json;

namespace {

json stats_json(const TimingStats& s) { return {{"min", s.min}, {"median", s.median}, {"max", s.max}}; }

std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

}  // namespace

std::vector<GroupTiming> group_timings(const PassGraph& graph) {
    std::vector<GroupTiming> groups;
    for (BudgetGroup g : kAllBudgetGroups) {
        GroupTiming t{g, budget_group_ms(g)};
        for (const auto& p : graph.passes()) t.pass_count += p.group == g;
        std::vector<double> per_frame;
        for (const auto& record : graph.frame_records()) {
            double sum = 0.0;
            for (const auto& e : record.events)
                if (graph.passes()[e.pass].group == g) sum += (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6;
            per_frame.push_back(sum);
        }
        t.measured_median_ms = median_of(per_frame);
        groups.push_back(t);
    }
    double gi_total = 0.0;
    for (const auto& t : groups)
        if (t.group != BudgetGroup::Other) gi_total += t.measured_median_ms;
    for (auto& t : groups)
        if (t.group != BudgetGroup::Other && gi_total > 0) t.share_of_gi = t.measured_median_ms / gi_total;
    return groups;
}

json timings_json(const RunInfo& run, const PassGraph& graph, const MemoryLedger& memory) {
    json j;
    j["schema"] = "conescope-timings/1";
    j["device"] = {{"index", run.device.index},
                   {"name", run.device.name},
                   {"type", run.device.type},
                   {"driver", run.device.driver},
                   {"api_version", run.device.api_version}};
    j["scene"] = run.scene;
    j["size"] = {{"width", run.width}, {"height", run.height}};
    j["frames"] = run.frames;
    j["validation"] = {{"enabled", run.validation}, {"errors", run.validation_errors}};
    j["params"] = run.params;

    // Set-up before the first frame: P21's visibility bake (null without cascades: nothing baked).
    const DynamicBakeReport& bake = run.dynamic_bake;
    json grids = json::array();
    for (const auto& g : bake.grids)
        grids.push_back({{"mesh", g.mesh}, {"bake_ms", g.bake_ms}, {"interior_texels", g.interior_texels}});
    j["setup"] = {{"dynamic_bake_ms", bake.baked ? json(bake.total_ms) : json(nullptr)},
                  {"dynamic_grids", bake.grids.size()},
                  {"dynamic_bake_resolution", bake.resolution},
                  {"dynamic_bake_rays", bake.rays},
                  {"dynamic_meshes", grids}};

    json passes = json::array();
    for (uint32_t i = 0; i < graph.passes().size(); ++i) {
        const auto& p = graph.passes()[i];
        passes.push_back({{"name", p.name},
                          {"group", budget_group_name(p.group)},
                          {"stages", p.stages},
                          {"samples", graph.gpu_ms(i).size()},
                          {"gpu_ms", stats_json(graph.gpu_ms(i).stats())},
                          {"cpu_ms", stats_json(graph.cpu_ms(i).stats())}});
    }
    j["passes"] = passes;

    json groups = json::array();
    for (const auto& g : group_timings(graph)) {
        // null, not 0, where there is nothing to report: `other` has no budget, and a group
        // whose passes are not built yet has no measurement.
        const bool gi = g.group != BudgetGroup::Other;
        const bool measured = g.pass_count > 0;
        groups.push_back({{"name", budget_group_name(g.group)},
                          {"budget_ms", gi ? json(g.budget_ms) : json(nullptr)},
                          {"measured_median_ms", measured ? json(g.measured_median_ms) : json(nullptr)},
                          {"talk_share", gi ? json(budget_group_share(g.group)) : json(nullptr)},
                          {"measured_share", gi && measured ? json(g.share_of_gi) : json(nullptr)},
                          {"passes", g.pass_count}});
    }
    j["groups"] = groups;

    std::vector<double> frame_ms;
    for (const auto& r : graph.frame_records()) {
        if (r.events.empty()) continue;
        frame_ms.push_back((r.events.back().gpu_end_ns - r.events.front().gpu_begin_ns) * 1e-6);
    }
    TimingStats fs;
    if (!frame_ms.empty()) {
        fs.min = *std::min_element(frame_ms.begin(), frame_ms.end());
        fs.max = *std::max_element(frame_ms.begin(), frame_ms.end());
        fs.median = median_of(frame_ms);
    }
    j["frame_gpu_ms"] = stats_json(fs);

    // Per frame: which cascade levels it updated and what the cascade update cost.
    json per_frame = json::array();
    for (const auto& r : graph.frame_records()) {
        double cascade_ms = 0.0, total_ms = 0.0;
        for (const auto& e : r.events) {
            const double ms = (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6;
            total_ms += ms;
            if (graph.passes()[e.pass].group == BudgetGroup::CascadeUpdate) cascade_ms += ms;
        }
        json levels = json::array();
        if (r.frame < run.cascade_levels_per_frame.size())
            for (int l : run.cascade_levels_per_frame[r.frame]) levels.push_back(l);
        const uint32_t fails = r.frame < run.fail_pixels_per_frame.size() ? run.fail_pixels_per_frame[r.frame] : 0;
        // A frame with more fail cases than the fail list holds traces none of them (upscale.comp).
        const uint32_t untraced = fails > run.fail_list_capacity ? fails : 0;
        per_frame.push_back({{"frame", r.frame}, {"cascade_levels", levels}, {"cascade_update_gpu_ms", cascade_ms},
                             {"fail_pixels", fails}, {"fail_pixels_untraced", untraced}, {"gpu_ms", total_ms}});
    }
    j["per_frame"] = per_frame;

    json resources = json::array();
    for (const auto& [name, bytes] : memory.snapshot()) resources.push_back({{"name", name}, {"bytes", bytes}});
    j["memory"] = {{"resources", resources}, {"total_bytes", memory.total()}};
    return j;
}

json trace_json(const PassGraph& graph) {
    // GPU and CPU clocks are unrelated, so the GPU track is shifted to start at the first
    // frame's submit time; within the track, GPU times are exact.
    const auto& records = graph.frame_records();
    double gpu_shift_ns = 0.0;
    if (!records.empty() && !records.front().events.empty())
        gpu_shift_ns = records.front().cpu_submit_ns - records.front().events.front().gpu_begin_ns;
    constexpr int kPid = 1, kGpuTid = 1, kCpuTid = 2;
    json events = json::array();
    events.push_back({{"name", "process_name"}, {"ph", "M"}, {"pid", kPid}, {"args", {{"name", "conescope"}}}});
    events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", kPid}, {"tid", kGpuTid}, {"args", {{"name", "GPU passes"}}}});
    events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", kPid}, {"tid", kCpuTid}, {"args", {{"name", "CPU recording"}}}});
    for (const auto& r : records) {
        for (const auto& e : r.events) {
            const auto& p = graph.passes()[e.pass];
            // run: which run of a repeated chain (the voxelize steps per level, propagation per step)
            json args = {{"frame", r.frame}, {"group", budget_group_name(p.group)}, {"run", e.iteration}};
            events.push_back({{"name", p.name}, {"cat", "gpu"}, {"ph", "X"}, {"pid", kPid}, {"tid", kGpuTid},
                              {"ts", (e.gpu_begin_ns + gpu_shift_ns) * 1e-3},
                              {"dur", (e.gpu_end_ns - e.gpu_begin_ns) * 1e-3}, {"args", args}});
            events.push_back({{"name", p.name}, {"cat", "cpu"}, {"ph", "X"}, {"pid", kPid}, {"tid", kCpuTid},
                              {"ts", e.cpu_begin_ns * 1e-3}, {"dur", (e.cpu_end_ns - e.cpu_begin_ns) * 1e-3},
                              {"args", args}});
        }
    }
    return {{"traceEvents", events}, {"displayTimeUnit", "ms"}};
}

std::string timings_table(const RunInfo& run, const PassGraph& graph, const MemoryLedger& memory) {
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "%-22s %-16s %28s %10s\n", "pass", "group", "gpu ms  median (min..max)",
                  "cpu ms");
    out += line;
    for (uint32_t i = 0; i < graph.passes().size(); ++i) {
        const auto& p = graph.passes()[i];
        const TimingStats g = graph.gpu_ms(i).stats(), c = graph.cpu_ms(i).stats();
        std::snprintf(line, sizeof line, "%-22s %-16s %10.3f (%7.3f..%7.3f) %10.3f\n", p.name.c_str(),
                      budget_group_name(p.group), g.median, g.min, g.max, c.median);
        out += line;
    }
    out += "\n";
    std::snprintf(line, sizeof line, "%-16s %10s %12s %12s %11s\n", "budget group", "budget ms", "measured ms",
                  "share of GI", "talk share");
    out += line;
    for (const auto& g : group_timings(graph)) {
        if (g.group == BudgetGroup::Other) {
            std::snprintf(line, sizeof line, "%-16s %10s %12.3f %12s %11s\n", "other", "-", g.measured_median_ms, "-", "-");
        } else if (g.pass_count == 0) {
            std::snprintf(line, sizeof line, "%-16s %10.1f %12s %12s %10.0f%%\n", budget_group_name(g.group),
                          g.budget_ms, "no passes", "-", budget_group_share(g.group) * 100);
        } else {
            std::snprintf(line, sizeof line, "%-16s %10.1f %12.3f %11.0f%% %10.0f%%%s\n", budget_group_name(g.group),
                          g.budget_ms, g.measured_median_ms, g.share_of_gi * 100, budget_group_share(g.group) * 100,
                          g.measured_median_ms > g.budget_ms ? "  OVER BUDGET" : "");
        }
        out += line;
    }
    if (run.dynamic_bake.baked && !run.dynamic_bake.grids.empty()) {
        std::snprintf(line, sizeof line, "\nset-up: dynamic-occlusion bake of %zu grid(s), %u^3 texels x %u rays: %.1f ms\n",
                      run.dynamic_bake.grids.size(), run.dynamic_bake.resolution, run.dynamic_bake.rays,
                      run.dynamic_bake.total_ms);
        out += line;
    }
    out += "\nmemory " + fmt("%.2f", double(memory.total()) / (1024.0 * 1024.0)) + " MiB in " +
           std::to_string(memory.snapshot().size()) + " resources; " + std::to_string(run.frames) + " frames at " +
           std::to_string(run.width) + "x" + std::to_string(run.height) + "\n";
    return out;
}

}  // namespace cs
