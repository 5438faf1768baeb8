// Pass capsule-occlusion (P20; shaders/capsule_occlusion.comp): every character capsule within
// capsules.range of its radii of a texel's surface point occludes each of the 16 cones by its
// sphere nearest the cone's axis; the open fractions multiply into the occlusion array. Its
// cost grows with array texels x capsules (the range test is the only cull; a per-tile list
// would bound it by the capsules near each tile).
#include "core/passes/screen_occlusion.h"

#include "core/cascades/cascades.h"

namespace cs {

void ScreenOcclusion::make_capsule_occlusion() {
    capsule_bindings_.uniform(0, frame_constants_.slots)
        .uniform(1, cascades_.constants_ring())
        .sampled_image(2, gbuffer_.depth, nearest_)
        .sampled_image(3, gbuffer_.normal, nearest_)
        .storage_image(4, occlusion_, ImageAccess::StorageReadWrite)
        .uniform(5, capsules_);
    capsule_ = create_pass_pipeline(ctx_, "capsule-occlusion", "capsule_occlusion.comp", capsule_bindings_,
                                    sizeof(gpu::OcclusionPush));
}

PassDesc ScreenOcclusion::capsule_occlusion_pass(std::function<bool()> enabled) {
    PassDesc desc{"capsule-occlusion", BudgetGroup::UpscaleCombine, "P20", PassKind::Compute, capsule_bindings_};
    desc.record = [this](PassContext& pc) {
        const gpu::OcclusionPush p = push();
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, capsule_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, capsule_.layout.layout);
        vkCmdPushConstants(pc.cmd, capsule_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
        vkCmdDispatch(pc.cmd, group_count(p.size.x, 8), group_count(p.size.y, 8), 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
