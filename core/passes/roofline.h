// The device's roofline (issue 13): two micro-passes that measure what the device can do at
// most, so each GI pass's achieved rate can be put against it.
//   roofline-sample     trilinear 3D samples per second, from a volume of the cascades' light
//                       textures' format and size (RGBA16F, 6R x CR x R: cascades.h)
//   roofline-bandwidth  bytes per second of a streaming buffer copy far larger than the caches
// measure_roofline() runs each in a graph of its own: one warm-up run (lavapipe compiles a
// pipeline at its first dispatch), then roofline.repeats timed runs, one pass per frame (the
// graph's timestamps; on lavapipe a pass's time includes its barriers), and takes the median.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/graph/binding_table.h"
#include "core/graph/fetch_counter.h"
#include "core/graph/pass_graph.h"
#include "core/vk/pipeline.h"

namespace cs {

class ParamRegistry;
struct CascadeConfig;

// roofline.* parameters, read once when the micro-passes are made.
struct RooflineSettings {
    int repeats = 5;                  // roofline.repeats: timed runs per micro-pass (median taken)
    int samples_per_invocation = 64;  // roofline.samples_per_invocation
    int invocations = 262144;         // roofline.invocations (rounded up to whole groups of 64)
    int bandwidth_mib = 64;           // roofline.bandwidth_mib: size of each of the two copy buffers
    static void declare_params(ParamRegistry& params);
    static RooflineSettings read(const ParamRegistry& params);
};

// Pass `roofline-sample` (shaders/roofline_sample.comp): `invocations` x `samples_per_invocation`
// trilinear samples of a width x height x depth RGBA16F volume. With `count` the pipeline is
// the shader's counting variant and adds every sample it takes to counter() (fetch_count.glsl):
// the tests check that count against dispatched_samples().
class RooflineSamplePass {
public:
    RooflineSamplePass(Context& ctx, uint32_t width, uint32_t height, uint32_t depth, uint32_t invocations,
                       uint32_t samples_per_invocation, bool count);
    void add_to(PassGraph& graph);
    uint64_t dispatched_samples() const { return uint64_t(invocations_) * samples_per_invocation_; }
    FetchCounter& counter() { return counter_; }
    const Image& volume() const { return volume_; }

private:
    uint32_t invocations_, samples_per_invocation_;
    Image volume_;
    Buffer sink_;
    FetchCounter counter_;
    UniqueHandle<VkSampler> linear_;
    BindingTable bindings_;
    ComputePipeline pipeline_;
};

// Pass `roofline-bandwidth` (shaders/roofline_bandwidth.comp): copies one `bytes` buffer into
// another; it moves 2 x bytes (read + write) a run.
class RooflineBandwidthPass {
public:
    RooflineBandwidthPass(Context& ctx, uint64_t bytes);
    void add_to(PassGraph& graph);
    uint64_t bytes_moved() const { return 2 * bytes_; }

private:
    uint64_t bytes_;
    Buffer source_, destination_;
    BindingTable bindings_;
    ComputePipeline pipeline_;
};

struct Roofline {
    std::string volume;            // e.g. "RGBA16F 192x192x32" (the cascades' light textures)
    uint64_t samples_per_run = 0;  // counted by the counting variant, in a run of its own
    uint64_t samples_dispatched = 0;  // invocations x samples per invocation: what it should count
    std::vector<double> sample_ms; // the timed runs, in order
    double sample_ms_median = 0.0;
    double samples_per_s = 0.0;    // samples_per_run / median
    uint64_t bytes_per_run = 0;    // read + written
    std::vector<double> copy_ms;
    double copy_ms_median = 0.0;
    double bytes_per_s = 0.0;
    int repeats = 0;
};

// Makes both micro-passes for the cascades of `config` and measures them (see the top). Takes
// (at the defaults, on lavapipe with 2 cores) about a second.
Roofline measure_roofline(Context& ctx, const CascadeConfig& config, const RooflineSettings& settings);

}  // namespace cs
