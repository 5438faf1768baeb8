// Pass `gbuffer` (group `other`): rasterizes every mesh instance at the frame's time into the
// G-buffer (depth, world normal, albedo, emission) through a graphics pipeline.
#pragma once

#include "core/render/frame_resources.h"
#include "core/render/scene_gpu.h"
#include "core/graph/binding_table.h"
#include "core/vk/pipeline.h"

namespace cs {

class GBufferPass {
public:
    GBufferPass(Context& ctx, SceneGpu& scene, GBuffer& gbuffer, FrameConstantsRing& constants);
    void add_to(PassGraph& graph);
    // Scene time (seconds) the next recorded frame draws; set before each frame.
    void set_time(double t_seconds) { time_s_ = t_seconds; }

private:
    void record(PassContext& pc);
    SceneGpu& scene_;
    GBuffer& gbuffer_;
    BindingTable bindings_;
    PipelineLayout layout_;
    UniqueHandle<VkPipeline> pipeline_;
    double time_s_ = 0.0;
};

}  // namespace cs
