#include "core/passes/preview_direct_pass.h"

#include "core/check.h"

namespace cs {

PreviewDirectPass::PreviewDirectPass(Context& ctx, SceneGpu& scene, GBuffer& gbuffer, FrameConstantsRing& constants,
                                     Image& radiance)
    : ctx_(ctx), scene_(scene), gbuffer_(gbuffer), constants_(constants), radiance_(radiance) {
    auto code = load_spirv("preview_direct.comp");
    CS_CHECK(code.ok(), code.ok() ? "" : code.error().message.c_str());
    const auto sampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    pipeline_ = create_compute_pipeline(ctx, "preview-direct", *code,
                                        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, sampled,
                                         sampled, sampled, sampled, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE});
    sampler_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
}

void PreviewDirectPass::add_to(PassGraph& graph, std::function<bool()> enabled) {
    PassDesc desc;
    desc.name = "preview-direct";
    desc.group = BudgetGroup::Other;
    desc.kind = PassKind::Compute;
    desc.images = {{&gbuffer_.depth, ImageAccess::Sampled},
                   {&gbuffer_.normal, ImageAccess::Sampled},
                   {&gbuffer_.albedo, ImageAccess::Sampled},
                   {&gbuffer_.emission, ImageAccess::Sampled},
                   {&radiance_, ImageAccess::StorageWrite}};
    desc.buffers = {{&scene_.lights(), BufferAccess::StorageRead}};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        DescriptorPush()
            .uniform(constants_.at(pc.slot))
            .storage(scene_.lights())
            .sampled_image(gbuffer_.depth, sampler_)
            .sampled_image(gbuffer_.normal, sampler_)
            .sampled_image(gbuffer_.albedo, sampler_)
            .sampled_image(gbuffer_.emission, sampler_)
            .storage_image(radiance_)
            .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdDispatch(pc.cmd, group_count(radiance_.desc().width, 8), group_count(radiance_.desc().height, 8), 1);
    };
    desc.enabled = std::move(enabled);
    graph.add_pass(std::move(desc));
}

}  // namespace cs
