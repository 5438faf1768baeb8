// Pass cascade-far (P14; shaders/cascade_far.comp): per voxel and direction of each updated
// level, the cone traced from cascades.far_split voxels to its end.
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_far() {
    CascadeComputePass& pass = pipelines_->far;
    pass.bindings.uniform(0, constants_)
        .sampled_image(1, textures_.precombined, linear_)
        .storage_image(2, textures_.far, kLevelRegion)
        .storage_buffer(3, far_fetches_.buffer(), BufferAccess::StorageReadWrite);
    make_cascade_pipeline(ctx_, "cascade_far.comp", pass, true);
}

PassDesc Cascades::far_pass() {
    return per_level_pass("cascade-far", "P14", pipelines_->far, uint32_t(config_.resolution) * 16 / 4,
                          [this] { return !paused_ && !config_.debug_freeze_light; });
}

}  // namespace cs
