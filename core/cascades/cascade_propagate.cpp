// Pass cascade-propagate (P12; shaders/cascade_propagate.comp): filters Direct, Bounce and
// Bounce-Bounce up the chain, one finer-to-coarser step a run; each coarse voxel inside the
// finer level takes 8 trilinear samples of it, composited per face along its axis.
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_propagate() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->propagate;
    // Reads the finer level's light (sampled) where it writes the coarser one's: GENERAL layout.
    pass.bindings.uniform(0, constants_)
        .sampled_image(1, t.direct, linear_)
        .sampled_image(2, t.bounce, linear_)
        .sampled_image(3, t.bounce_bounce, linear_)
        .storage_image(4, t.direct, kLevelRegion)
        .storage_image(5, t.bounce, kLevelRegion)
        .storage_image(6, t.bounce_bounce, kLevelRegion)
        .sampled_image(7, t.occlusion, linear_);
    make_cascade_pipeline(ctx_, "cascade_propagate.comp", pass);
}

PassDesc Cascades::propagate_pass() {
    const CascadeComputePass& pass = pipelines_->propagate;
    PassDesc desc{"cascade-propagate", BudgetGroup::CascadeUpdate, "P12", PassKind::Compute, pass.bindings};
    const uint32_t r = uint32_t(config_.resolution);
    desc.record = [this, &pass, r](PassContext& pc) {
        const int fine = propagate_from_ + int(pc.iteration);
        if (!levels_[size_t(fine)].filled || !levels_[size_t(fine + 1)].filled) return;
        record_level_dispatch(pc, pass.pipeline, fine, {r / 4, r / 4, r / 4});
    };
    desc.enabled = [this] { return config_.count > 1 && !paused_ && !config_.debug_freeze_light; };
    return desc;
}

}  // namespace cs
