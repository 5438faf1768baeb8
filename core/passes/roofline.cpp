// measure_roofline(): the two micro-passes of core/passes/roofline.h, each in a graph of its
// own, warmed up, timed roofline.repeats times, median taken.
#include "core/passes/roofline.h"

#include <algorithm>

#include "core/cascades/cascade_config.h"
#include "core/params.h"

namespace cs {

namespace {

const IntParam kRepeats{"roofline.repeats", 5, 1, 100,
                        "timed runs of each roofline micro-pass (after one warm-up); the median is taken"};
const IntParam kSamplesPerInvocation{"roofline.samples_per_invocation", 64, 1, 4096,
                                     "trilinear samples each invocation of roofline-sample takes"};
const IntParam kInvocations{"roofline.invocations", 262144, 64, 1 << 24,
                            "invocations of roofline-sample (rounded up to groups of 64)"};
const IntParam kBandwidthMib{"roofline.bandwidth_mib", 64, 1, 1024,
                             "MiB of each of roofline-bandwidth's two buffers (copied one into the other)"};

// Runs the graph's one pass 1 + repeats times, one frame each, and returns the timed runs' GPU ms.
std::vector<double> time_runs(PassGraph& graph, int repeats) {
    for (int i = 0; i < 1 + repeats; ++i) {
        graph.begin_frame();
        graph.execute();
        graph.wait_idle();
    }
    std::vector<double> ms;
    for (const FrameRecord& r : graph.frame_records())
        if (r.frame >= 1)
            for (const PassEvent& e : r.events) ms.push_back((e.gpu_end_ns - e.gpu_begin_ns) * 1e-6);
    return ms;
}

double median_ms_of(std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x.empty() ? 0.0 : x.size() % 2 ? x[x.size() / 2] : 0.5 * (x[x.size() / 2 - 1] + x[x.size() / 2]);
}

}  // namespace

void RooflineSettings::declare_params(ParamRegistry& params) {
    kRepeats.declare(params);
    kSamplesPerInvocation.declare(params);
    kInvocations.declare(params);
    kBandwidthMib.declare(params);
}

RooflineSettings RooflineSettings::read(const ParamRegistry& params) {
    return {kRepeats.read(params), kSamplesPerInvocation.read(params), kInvocations.read(params),
            kBandwidthMib.read(params)};
}

Roofline measure_roofline(Context& ctx, const CascadeConfig& config, const RooflineSettings& s) {
    const uint32_t r = uint32_t(config.resolution), c = uint32_t(config.count);
    const uint32_t width = 6 * r, height = c * r, depth = r;  // the light textures' size (cascades.h)
    const uint32_t invocations = (uint32_t(s.invocations) + 63) / 64 * 64;
    Roofline out;
    out.repeats = s.repeats;
    out.volume = "RGBA16F " + std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(depth);
    {
        // The count, from the counting variant in a run of its own (not timed).
        PassGraph graph(ctx, 1);
        RooflineSamplePass counting(ctx, width, height, depth, invocations, uint32_t(s.samples_per_invocation), true);
        counting.add_to(graph);
        graph.begin_frame();
        graph.execute();
        graph.wait_idle();
        out.samples_per_run = counting.counter().read();
        out.samples_dispatched = counting.dispatched_samples();
    }
    {
        PassGraph graph(ctx, 1);
        RooflineSamplePass pass(ctx, width, height, depth, invocations, uint32_t(s.samples_per_invocation), false);
        pass.add_to(graph);
        out.sample_ms = time_runs(graph, s.repeats);
    }
    {
        PassGraph graph(ctx, 1);
        RooflineBandwidthPass pass(ctx, uint64_t(s.bandwidth_mib) << 20);
        pass.add_to(graph);
        out.bytes_per_run = pass.bytes_moved();
        out.copy_ms = time_runs(graph, s.repeats);
    }
    out.sample_ms_median = median_ms_of(out.sample_ms);
    out.copy_ms_median = median_ms_of(out.copy_ms);
    out.samples_per_s = out.sample_ms_median > 0 ? double(out.samples_per_run) / (out.sample_ms_median * 1e-3) : 0.0;
    out.bytes_per_s = out.copy_ms_median > 0 ? double(out.bytes_per_run) / (out.copy_ms_median * 1e-3) : 0.0;
    return out;
}

}  // namespace cs
