// Pass screen-trace (P17, P18, P25; shaders/screen_trace.comp): 16 cones per low-resolution
// pixel, a sun cone and a cone per point light, into screen-trace-irradiance. Its bindings 0-7 and 10-12 are shared with the
// fail trace (shaders/shared/screen_bindings.glsl).
#include "core/passes/screen_diffuse.h"

#include "core/cascades/cascades.h"
#include "core/passes/screen_occlusion.h"

namespace cs {

BindingTable ScreenDiffuse::screen_bindings() {
    CascadeTextures& t = cascades_.textures();
    BindingTable table;
    // Direct and Bounce are read only by the trace.debug_light views; candidates of binding 6,
    // so the graph orders whichever the frame binds.
    table.uniform(0, frame_constants_.slots)
        .uniform(1, cascades_.constants_ring())
        .sampled_image(2, gbuffer_.depth, nearest_)
        .sampled_image(3, gbuffer_.normal, nearest_)
        .sampled_image(4, t.precombined, linear_)
        .sampled_image(5, t.far, linear_)
        .sampled_image_of(6, {&t.bounce_bounce, &t.direct, &t.bounce}, [this] { return gathered_light(); }, linear_)
        .sampled_image(7, t.occlusion, linear_)
        .storage_buffer(10, cascades_.scene_gpu().lights(), BufferAccess::StorageRead)
        .storage_buffer(11, cascades_.scene_gpu().emitter_clusters(), BufferAccess::StorageRead)
        .storage_buffer(12, cascades_.scene_gpu().emitter_triangles(), BufferAccess::StorageRead)
        .sampled_image(13, occlusion_.occlusion(), nearest_)
        .sampled_image(16, occlusion_.curvature(), nearest_);
    cascades_.particle_volume().bind(table, 22);  // P22: the smoke's shadow on the pixels' sun cone
    return table;
}

ScreenDiffuse::~ScreenDiffuse() = default;

gpu::TracePush ScreenDiffuse::trace_push(uint32_t width, uint32_t height) const {
    uint32_t flags = 0;
    // The pre-combined and far-cone textures hold Bounce-Bounce only: a debug light takes the
    // 3-face path over the whole cone, which reads the light texture bound in their place.
    using Light = ScreenTraceSettings::Light;
    const bool debug_light = settings_.light == Light::Direct || settings_.light == Light::Bounce;
    if (settings_.precombined && !debug_light) flags |= TRACE_PRECOMBINED;
    if (settings_.near_far && !debug_light) flags |= TRACE_NEAR_FAR;
    if (debug_light) flags |= TRACE_BOUNCE_ONLY;
    if (settings_.light == Light::Lights) flags |= TRACE_LIGHTS_ONLY;
    gpu::TracePush p;
    p.size = glm::uvec4(width, height, scale_, flags);
    p.params = glm::vec4(settings_.bias_voxels, cascades_.config().far_split_voxels, settings_.upscale_depth_tolerance,
                         settings_.upscale_normal_tolerance);
    const ScreenOcclusionSettings& o = occlusion_.settings();
    p.occlusion = glm::uvec4(o.any() ? 1u : 0u, occlusion_.scale(), o.curvature_bias ? 1u : 0u, 0u);
    p.bias = glm::vec4(o.bias_flat_voxels, o.curvature_full, 0.0f, 0.0f);
    return p;
}

void ScreenDiffuse::make_screen_trace() {
    trace_fetches_ = FetchCounter(ctx_, "screen-trace-fetch-count");
    trace_bindings_ = screen_bindings()
                          .storage_image(8, low_, ImageAccess::StorageWrite)
                          .storage_image(14, low_direct_, ImageAccess::StorageWrite)
                          .storage_image(15, low_cone_weights_, ImageAccess::StorageWrite)
                          .storage_buffer(20, trace_fetches_.buffer(), BufferAccess::StorageReadWrite);
    trace_ = create_pass_pipeline(ctx_, "screen-trace", "screen_trace.comp", trace_bindings_, sizeof(gpu::TracePush));
    trace_counting_ = create_pass_pipeline(ctx_, "screen-trace", "screen_trace.comp", trace_bindings_,
                                           sizeof(gpu::TracePush), {1u});
}

PassDesc ScreenDiffuse::screen_trace_pass(std::function<bool()> enabled) {
    PassDesc desc{"screen-trace", BudgetGroup::ScreenTrace, "P17 P18 P25", PassKind::Compute, trace_bindings_};
    desc.record = [this](PassContext& pc) {
        const gpu::TracePush push = trace_push(low_.desc().width, low_.desc().height);
        const ComputePipeline& pipeline = count_fetches_ ? trace_counting_ : trace_;
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout.layout);
        vkCmdPushConstants(pc.cmd, pipeline.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(push.size.x, 8), group_count(push.size.y, 8), 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
