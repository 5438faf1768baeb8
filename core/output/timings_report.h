// What a run reports about its timings: timings.json (schema in README.md, "timings.json"),
// trace.json (Chrome trace event format: Perfetto, chrome://tracing) and the terminal table.
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

#include "core/graph/pass_graph.h"
#include "core/vk/context.h"

namespace cs {

// Set-up before the first frame: P21's bake of each dynamic mesh's visibility grid
// (ScreenOcclusion's constructor, on the CPU with Embree).
struct DynamicBakeReport {
    bool baked = false;          // false without cascades: no ScreenOcclusion, nothing baked
    double total_ms = 0.0;       // wall time of all the bakes
    uint32_t resolution = 0;     // dynamic.bake_resolution: texels per axis
    uint32_t rays = 0;           // dynamic.bake_rays: directions per texel
    struct Grid {
        std::string mesh;
        double bake_ms = 0.0;
        uint32_t interior_texels = 0;
    };
    std::vector<Grid> grids;     // one per dynamic mesh with triangles, in scene order
};

struct RunInfo {
    DeviceInfo device;
    std::string scene;
    uint32_t width = 0, height = 0;
    uint64_t frames = 0;
    bool validation = false;
    uint32_t validation_errors = 0;
    std::map<std::string, std::string> params;  // every parameter's value in this run
    std::vector<std::vector<int>> cascade_levels_per_frame;  // levels each frame updated (P5)
    std::vector<uint32_t> fail_pixels_per_frame;             // upscale fail cases (P17)
    uint32_t fail_list_capacity = 0;                         // more than this: none traced (0: no upscale)
    DynamicBakeReport dynamic_bake;                          // timings.json `setup`
};

struct GroupTiming {
    BudgetGroup group;
    double budget_ms = 0.0;
    double measured_median_ms = 0.0;  // median over frames of the group's summed pass GPU time
    double share_of_gi = 0.0;         // measured share of the GI frame (groups other than `other`)
    int pass_count = 0;
};

// Per-group totals computed from the graph's frame records.
std::vector<GroupTiming> group_timings(const PassGraph& graph);

nlohmann::ordered_json timings_json(const RunInfo& run, const PassGraph& graph, const MemoryLedger& memory);
nlohmann::ordered_json trace_json(const PassGraph& graph);
std::string timings_table(const RunInfo& run, const PassGraph& graph, const MemoryLedger& memory);

}  // namespace cs
