// Pass cascade-solid-fill (P8; shaders/cascade_solid_fill.comp): for the level of this run of
// the voxelize chain, a prefix sum of the winding counts along each column gives the winding
// number at each voxel centre (solid where > 0).
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_solid_fill() {
    CascadeComputePass& pass = pipelines_->solid_fill;
    pass.bindings.uniform(0, constants_).storage_image(1, textures_.voxel_winding, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_solid_fill.comp", pass);
}

PassDesc Cascades::solid_fill_pass() {
    const CascadeComputePass& pass = pipelines_->solid_fill;
    PassDesc desc{"cascade-solid-fill", BudgetGroup::CascadeUpdate, "P8", PassKind::Compute, pass.bindings};
    const uint32_t r = uint32_t(config_.resolution);
    desc.record = [this, &pass, r](PassContext& pc) {
        record_level_dispatch(pc, pass.pipeline, voxelized_[pc.iteration],
                              {group_count(4 * r, 8), group_count(4 * r, 8), 3});
    };
    return desc;
}

}  // namespace cs
