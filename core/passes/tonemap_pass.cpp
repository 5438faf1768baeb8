#include "core/passes/tonemap_pass.h"

#include "core/check.h"
#include "core/params.h"

namespace cs {

void TonemapPass::declare_params(ParamRegistry& params) {
    params.declare_float("tonemap.exposure", 1.0, 0.0, 1e6, "linear multiplier on radiance before the tone curve");
    params.declare_choice("tonemap.operator", "aces", {"aces", "reinhard", "clamp"},
                          "tone curve: ACES fit (Narkowicz), Reinhard x/(1+x), or clamp to [0,1]");
}

uint32_t TonemapPass::operator_id(const ParamRegistry& params) {
    const std::string& op = params.get_choice("tonemap.operator");
    if (op == "reinhard") return TONEMAP_REINHARD;
    if (op == "clamp") return TONEMAP_CLAMP;
    return TONEMAP_ACES;
}

TonemapPass::TonemapPass(Context& ctx, FrameConstantsRing& constants, Image& radiance, Image& ldr)
    : ctx_(ctx), constants_(constants), radiance_(radiance), ldr_(ldr) {
    auto code = load_spirv("tonemap.comp");
    CS_CHECK(code.ok(), code.ok() ? "" : code.error().message.c_str());
    pipeline_ = create_compute_pipeline(
        ctx, "tonemap", *code,
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE});
    sampler_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
}

void TonemapPass::add_to(PassGraph& graph) {
    PassDesc desc;
    desc.name = "tonemap";
    desc.group = BudgetGroup::Other;
    desc.kind = PassKind::Compute;
    desc.images = {{&radiance_, ImageAccess::Sampled}, {&ldr_, ImageAccess::StorageWrite}};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        DescriptorPush()
            .uniform(constants_.at(pc.slot))
            .sampled_image(radiance_, sampler_)
            .storage_image(ldr_)
            .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdDispatch(pc.cmd, group_count(ldr_.desc().width, 8), group_count(ldr_.desc().height, 8), 1);
    };
    graph.add_pass(std::move(desc));
}

}  // namespace cs
