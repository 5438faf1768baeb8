// Pass combine (P17; shaders/combine.comp): radiance = albedo / pi * irradiance + emission;
// sky where there is no geometry.
#include "core/passes/screen_diffuse.h"

namespace cs {

void ScreenDiffuse::make_combine() {
    combine_bindings_.uniform(0, frame_constants_.slots)
        .sampled_image(1, gbuffer_.normal, nearest_)
        .sampled_image(2, gbuffer_.albedo, nearest_)
        .sampled_image(3, gbuffer_.emission, nearest_)
        .sampled_image(4, irradiance(), nearest_)
        .storage_image(5, radiance_, ImageAccess::StorageWrite);
    combine_ = create_pass_pipeline(ctx_, "combine", "combine.comp", combine_bindings_, 0);
}

PassDesc ScreenDiffuse::combine_pass(std::function<bool()> enabled) {
    PassDesc desc{"combine", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, combine_bindings_};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, combine_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, combine_.layout.layout);
        vkCmdDispatch(pc.cmd, group_count(radiance_.desc().width, 8), group_count(radiance_.desc().height, 8), 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
