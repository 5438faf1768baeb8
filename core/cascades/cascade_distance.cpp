// Pass cascade-distance (P24; shaders/cascade_distance.comp): the geometry and light distance
// fields of each level that updated, in voxels of the level, from the seeds the last
// jump-flood step left (its parity: the step count's).
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_distance() {
    CascadeComputePass& pass = pipelines_->distance;
    pass.bindings.uniform(0, constants_)
        .storage_image(1, textures_.jfa_seeds, kLevelRead)
        .storage_image(2, textures_.distance, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_distance.comp", pass);
}

PassDesc Cascades::distance_pass() {
    const CascadeComputePass& pass = pipelines_->distance;
    PassDesc desc{"cascade-distance", BudgetGroup::Specular, "P24", PassKind::Compute, pass.bindings};
    const uint32_t r = uint32_t(config_.resolution);
    const int parity = jfa_step_runs(config_.resolution) % 2;
    desc.record = [this, &pass, r, parity](PassContext& pc) {
        record_per_level(pc, pass.pipeline, updated_, r / 4, parity);
    };
    desc.enabled = [this] { return !paused_; };
    return desc;
}

}  // namespace cs
