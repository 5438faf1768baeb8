// Pass `preview-direct` (group `other`): a PREVIEW shading, named so, for until the
// cone-traced lighting lands: unshadowed sun, open-sky and point-light irradiance times
// albedo / pi, plus emission. It knows nothing of occlusion or bounce light.
#pragma once

#include "core/frame/frame_resources.h"
#include "core/frame/scene_gpu.h"
#include "core/vk/pipeline.h"

namespace cs {

class PreviewDirectPass {
public:
    PreviewDirectPass(Context& ctx, SceneGpu& scene, GBuffer& gbuffer, FrameConstantsRing& constants, Image& radiance);
    void add_to(PassGraph& graph);

private:
    Context& ctx_;
    SceneGpu& scene_;
    GBuffer& gbuffer_;
    FrameConstantsRing& constants_;
    Image& radiance_;
    ComputePipeline pipeline_;
    UniqueHandle<VkSampler> sampler_;
};

}  // namespace cs
