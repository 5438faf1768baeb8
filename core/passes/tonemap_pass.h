// Pass `tonemap` (group `other`): final linear radiance -> exposure (`tonemap.exposure`) ->
// tone curve (`tonemap.operator`: aces | reinhard | clamp) -> sRGB-encoded RGBA8.
#pragma once

#include "core/frame/frame_resources.h"
#include "core/vk/pipeline.h"

namespace cs {

class ParamRegistry;

class TonemapPass {
public:
    static void declare_params(ParamRegistry& params);
    // Tone-curve id for FrameConstants::tonemap.y from the parameter's value.
    static uint32_t operator_id(const ParamRegistry& params);

    TonemapPass(Context& ctx, FrameConstantsRing& constants, Image& radiance, Image& ldr);
    void add_to(PassGraph& graph);

private:
    Context& ctx_;
    FrameConstantsRing& constants_;
    Image& radiance_;
    Image& ldr_;
    ComputePipeline pipeline_;
    UniqueHandle<VkSampler> sampler_;
};

}  // namespace cs
