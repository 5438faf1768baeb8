#include "core/passes/preview_direct_pass.h"


namespace cs {

PreviewDirectPass::PreviewDirectPass(Context& ctx, SceneGpu& scene, GBuffer& gbuffer, FrameConstantsRing& constants,
                                     Image& radiance)
    : radiance_(radiance) {
    sampler_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    bindings_.uniform(0, constants.slots)
        .storage_buffer(1, scene.lights(), BufferAccess::StorageRead)
        .sampled_image(2, gbuffer.depth, sampler_)
        .sampled_image(3, gbuffer.normal, sampler_)
        .sampled_image(4, gbuffer.albedo, sampler_)
        .sampled_image(5, gbuffer.emission, sampler_)
        .storage_image(6, radiance, ImageAccess::StorageWrite)
        .storage_buffer(7, scene.emitter_clusters(), BufferAccess::StorageRead)
        .storage_buffer(8, scene.emitter_triangles(), BufferAccess::StorageRead);
    pipeline_ = create_pass_pipeline(ctx, "preview-direct", "preview_direct.comp", bindings_, 0);
}

void PreviewDirectPass::add_to(PassGraph& graph, std::function<bool()> enabled) {
    PassDesc desc;
    desc.name = "preview-direct";
    desc.group = BudgetGroup::Other;
    desc.kind = PassKind::Compute;
    desc.bindings = bindings_;
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdDispatch(pc.cmd, group_count(radiance_.desc().width, 8), group_count(radiance_.desc().height, 8), 1);
    };
    desc.enabled = std::move(enabled);
    graph.add_pass(std::move(desc));
}

}  // namespace cs
