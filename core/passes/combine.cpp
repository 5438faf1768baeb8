// Pass combine (P17, P23, P24; shaders/combine.comp): radiance = albedo / pi * irradiance + emission,
// and where the specular pass ran, its reflected light, with the diffuse reduced by what the
// specular lobe reflects; where the subsurface pass ran, the light through translucent
// surfaces; sky where there is no geometry.
#include "core/passes/screen_diffuse.h"
#include "core/passes/specular.h"

namespace cs {

void ScreenDiffuse::make_combine() {
    combine_bindings_.uniform(0, frame_constants_.slots)
        .sampled_image(1, gbuffer_.normal, nearest_)
        .sampled_image(2, gbuffer_.albedo, nearest_)
        .sampled_image(3, gbuffer_.emission, nearest_)
        .sampled_image(4, irradiance(), nearest_)
        .storage_image(5, radiance_, ImageAccess::StorageWrite)
        .sampled_image(6, specular_.radiance, nearest_)
        .sampled_image(7, specular_.split_sum_table, linear_)
        .sampled_image(8, subsurface_, nearest_)
        .sampled_image(9, gbuffer_.depth, nearest_)
        .sampled_image(10, gbuffer_.material, nearest_);
    combine_ = create_pass_pipeline(ctx_, "combine", "combine.comp", combine_bindings_, sizeof(gpu::CombinePush));
}

PassDesc ScreenDiffuse::combine_pass(std::function<bool()> enabled) {
    PassDesc desc{"combine", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, combine_bindings_};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, combine_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, combine_.layout.layout);
        gpu::CombinePush push{glm::uvec4(specular_on_ ? 1u : 0u, specular_.scale, subsurface_on_ ? 1u : 0u, 0u)};
        vkCmdPushConstants(pc.cmd, combine_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(radiance_.desc().width, 8), group_count(radiance_.desc().height, 8), 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
