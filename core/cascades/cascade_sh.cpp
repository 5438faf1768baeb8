// Pass cascade-sh (P24's SH cascades; shaders/cascade_sh.comp): the L1 SH projection of each
// voxel's outgoing light (Bounce-Bounce, plus its emission where emitters are lights), for every
// level whose light changed this frame, as cascade-precombine does; the specular march reads it
// (shaders/shared/sh_cascade.glsl is the interface).
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_sh() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->sh;
    pass.bindings.uniform(0, constants_)
        .storage_image(1, t.bounce_bounce, kLevelRead)
        .storage_image(2, t.input, kLevelRead)
        .storage_image(3, t.sh, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_sh.comp", pass);
}

PassDesc Cascades::sh_pass() {
    const CascadeComputePass& pass = pipelines_->sh;
    PassDesc desc{"cascade-sh", BudgetGroup::CascadeUpdate, "P24", PassKind::Compute, pass.bindings};
    const uint32_t r = uint32_t(config_.resolution);
    desc.record = [this, &pass, r](PassContext& pc) {
        record_per_level(pc, pass.pipeline, relit_, r / 4, scene_.emitter_cluster_count() > 0 ? 1 : 0);
    };
    desc.enabled = [this] { return !paused_ && !config_.debug_freeze_light; };
    return desc;
}

}  // namespace cs
