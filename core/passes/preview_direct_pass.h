// Pass `preview-direct` (group `other`): a PREVIEW shading, named so, for until the
// cone-traced lighting, and a debug view (view.shading=preview-direct) since: unshadowed sun, open-sky and point-light irradiance times
// albedo / pi, plus emission. It knows nothing of occlusion or bounce light.
#pragma once

#include "core/render/frame_resources.h"
#include "core/render/scene_gpu.h"
#include "core/graph/binding_table.h"
#include "core/vk/pipeline.h"

namespace cs {

class PreviewDirectPass {
public:
    PreviewDirectPass(Context& ctx, SceneGpu& scene, GBuffer& gbuffer, FrameConstantsRing& constants, Image& radiance);
    // `enabled`: whether the preview is the shading shown this frame (a debug view once the
    // cone-traced lighting runs).
    void add_to(PassGraph& graph, std::function<bool()> enabled);

private:
    Image& radiance_;
    UniqueHandle<VkSampler> sampler_;
    BindingTable bindings_;
    ComputePipeline pipeline_;
};

}  // namespace cs
