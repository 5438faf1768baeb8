// Phase B, per-pixel diffuse lighting by cone tracing the cascades (P17, P18, P25), as four
// passes after the G-buffer:
//   screen-trace (group screen-trace): 16 cones per low-resolution pixel (1/trace.scale per axis)
//   upscale      (upscale-combine):    depth/normal-aware upscale; fail cases to an append buffer
//   fail-trace   (upscale-combine):    their own cone traces via vkCmdDispatchIndirect
//   combine      (upscale-combine):    albedo / pi * irradiance + emission
// Reference variants, each a parameter: trace.precombined=false (3-face blend per step),
// trace.near_far=false (full-length cones), trace.scale=1 (full resolution, no upscale).
#pragma once

#include <memory>
#include <vector>

#include "core/frame/frame_resources.h"
#include "core/graph/pass_graph.h"
#include "core/vk/pipeline.h"

namespace cs {

class Cascades;
class ParamRegistry;

class ScreenDiffuse {
public:
    static void declare_params(ParamRegistry& params);

    // trace.scale is read here (it sizes the images); the other trace parameters are live.
    ScreenDiffuse(Context& ctx, const ParamRegistry& params, Cascades& cascades, GBuffer& gbuffer,
                  FrameConstantsRing& frame_constants, Image& radiance);
    ~ScreenDiffuse();

    // `enabled` says, each frame, whether the cone-traced shading is the one shown.
    void add_passes(PassGraph& graph, std::function<bool()> enabled);

    // Fail-case pixels of the frame that last used `slot` (valid once its fence has signalled).
    uint32_t fail_count(uint32_t slot) const;

    uint32_t scale() const { return scale_; }
    Image& low_irradiance() { return low_; }
    Image& irradiance() { return scale_ == 1 ? low_ : full_; }
    Image& fail_mask() { return fail_mask_; }

private:
    gpu::TracePush trace_push(uint32_t width, uint32_t height) const;
    // The light texture the cones gather: Bounce-Bounce, or Direct / Bounce (trace.debug_light).
    Image& gathered_light();

    Context& ctx_;
    const ParamRegistry& params_;
    Cascades& cascades_;
    GBuffer& gbuffer_;
    FrameConstantsRing& frame_constants_;
    Image& radiance_;
    uint32_t scale_;
    Image low_, full_, fail_mask_;
    Buffer fails_, args_;
    Buffer fail_count_readback_[kFramesInFlight];
    ComputePipeline trace_, upscale_, fail_args_, fail_trace_, combine_;
    UniqueHandle<VkSampler> nearest_, linear_;
};

}  // namespace cs
