// Pass cascade-resolve (P7, P8, P9; shaders/cascade_resolve.comp): for the level of this run of
// the voxelize chain, per-face albedo and emission weighted by each surface's normal, per-axis
// coverage as occlusion; solid interiors opaque and black but for the first inner layer. The
// emission goes straight into Input Light (premultiplied by the shown coverage, as every light
// texture), which changes only when a level is voxelized: no emission texture, no inject pass.
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_resolve() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->resolve;
    pass.bindings.uniform(0, constants_)
        .storage_image(1, t.voxel_accum, kLevelRegion)
        .storage_image(2, t.voxel_winding, kLevelRegion)
        .storage_image(3, t.albedo, kLevelRegion)
        .storage_image(4, t.normal, kLevelRegion)
        .storage_image(5, t.occlusion, kLevelRegion)
        .storage_image(6, t.input, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_resolve.comp", pass);
}

PassDesc Cascades::resolve_pass() {
    const CascadeComputePass& pass = pipelines_->resolve;
    PassDesc desc{"cascade-resolve", BudgetGroup::CascadeUpdate, "P7 P8", PassKind::Compute, pass.bindings};
    const uint32_t r = uint32_t(config_.resolution);
    desc.record = [this, &pass, r](PassContext& pc) {
        record_level_dispatch(pc, pass.pipeline, voxelized_[pc.iteration], {r / 4, r / 4, r / 4});
    };
    return desc;
}

}  // namespace cs
