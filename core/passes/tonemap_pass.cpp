#include "core/passes/tonemap_pass.h"

#include "core/check.h"
#include "core/params.h"

namespace cs {

namespace {

const FloatParam kExposure{"tonemap.exposure", 1.0, 0.0, 1e6, "linear multiplier on radiance before the tone curve",
                           Liveness::Live};
// The order of the choices is the TONEMAP_* ids' (shaders/shared/tone_curve.h).
const ChoiceParam kOperator{"tonemap.operator", "aces", {"aces", "reinhard", "clamp"},
                            "tone curve: ACES fit (Narkowicz), Reinhard x/(1+x), or clamp to [0,1]", Liveness::Live};
static_assert(TONEMAP_ACES == 0 && TONEMAP_REINHARD == 1 && TONEMAP_CLAMP == 2, "kOperator's choices follow the ids");

}  // namespace

void TonemapPass::declare_params(ParamRegistry& params) {
    kExposure.declare(params);
    kOperator.declare(params);
}

TonemapSettings TonemapSettings::read(const ParamRegistry& params) {
    return {kExposure.read(params), uint32_t(kOperator.read(params))};
}

TonemapPass::TonemapPass(Context& ctx, FrameConstantsRing& constants, Image& radiance, Image& ldr)
    : ldr_(ldr) {
    sampler_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    bindings_.uniform(0, constants.slots).sampled_image(1, radiance, sampler_).storage_image(2, ldr, ImageAccess::StorageWrite);
    pipeline_ = create_pass_pipeline(ctx, "tonemap", "tonemap.comp", bindings_, 0);
}

void TonemapPass::add_to(PassGraph& graph) {
    PassDesc desc;
    desc.name = "tonemap";
    desc.group = BudgetGroup::Other;
    desc.kind = PassKind::Compute;
    desc.bindings = bindings_;
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdDispatch(pc.cmd, group_count(ldr_.desc().width, 8), group_count(ldr_.desc().height, 8), 1);
    };
    graph.add_pass(std::move(desc));
}

}  // namespace cs
