// Pass `tonemap` (group `other`): final linear radiance -> exposure (`tonemap.exposure`) ->
// tone curve (`tonemap.operator`: aces | reinhard | clamp) -> sRGB-encoded RGBA8.
#pragma once

#include "core/render/frame_resources.h"
#include "core/graph/binding_table.h"
#include "core/vk/pipeline.h"

namespace cs {

class ParamRegistry;

// The live tone-mapping parameters, read once a frame into FrameConstants::tonemap.
struct TonemapSettings {
    float exposure = 1.0f;
    uint32_t operator_id = 0;  // TONEMAP_ACES, TONEMAP_REINHARD or TONEMAP_CLAMP
    static TonemapSettings read(const ParamRegistry& params);
};

class TonemapPass {
public:
    static void declare_params(ParamRegistry& params);

    TonemapPass(Context& ctx, FrameConstantsRing& constants, Image& radiance, Image& ldr);
    void add_to(PassGraph& graph);

private:
    Image& ldr_;
    UniqueHandle<VkSampler> sampler_;
    BindingTable bindings_;
    ComputePipeline pipeline_;
};

}  // namespace cs
