// Pass ssdo (P19, P25; shaders/ssdo.comp): SSDO as 2-band SH per texel of the occlusion array,
// turned into a visibility cap and intersected with each of the 16 trace cones; and P25's
// curvature metric; and P23's screen-space thickness (ssdo.thickness). It runs whenever any occlusion or the curvature bias is on, and writes open
// cones (1) when ssdo.enabled is false, so the passes after it only multiply.
#include "core/passes/screen_occlusion.h"

#include "core/cascades/cascades.h"

namespace cs {

void ScreenOcclusion::make_ssdo() {
    ssdo_bindings_.uniform(0, frame_constants_.slots)
        .uniform(1, cascades_.constants_ring())
        .sampled_image(2, gbuffer_.depth, nearest_)
        .sampled_image(3, gbuffer_.normal, nearest_)
        .storage_image(4, ssdo_sh_, ImageAccess::StorageWrite)
        .storage_image(5, occlusion_, ImageAccess::StorageWrite)
        .storage_image(6, curvature_, ImageAccess::StorageWrite)
        .storage_image(7, thickness_, ImageAccess::StorageWrite);
    ssdo_ = create_pass_pipeline(ctx_, "ssdo", "ssdo.comp", ssdo_bindings_, sizeof(gpu::OcclusionPush));
}

PassDesc ScreenOcclusion::ssdo_pass(std::function<bool()> enabled) {
    PassDesc desc{"ssdo", BudgetGroup::UpscaleCombine, "P19", PassKind::Compute, ssdo_bindings_};
    desc.record = [this](PassContext& pc) {
        const gpu::OcclusionPush p = push();
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, ssdo_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, ssdo_.layout.layout);
        vkCmdPushConstants(pc.cmd, ssdo_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
        vkCmdDispatch(pc.cmd, group_count(p.size.x, 8), group_count(p.size.y, 8), 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
