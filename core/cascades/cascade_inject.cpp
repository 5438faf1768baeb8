// Pass cascade-inject (P9; shaders/cascade_inject.comp): Input Light of each updated level,
// emission plus point-light radiance per face.
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_inject() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->inject;
    pass.bindings.uniform(0, constants_)
        .uniform(1, frame_constants_.slots)
        .storage_buffer(2, scene_.lights(), BufferAccess::StorageRead)
        .storage_image(3, t.albedo, kLevelRead)
        .storage_image(4, t.emission, kLevelRead)
        .storage_image(5, t.input, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_inject.comp", pass);
}

PassDesc Cascades::inject_pass() {
    return per_level_pass("cascade-inject", "P9", pipelines_->inject, uint32_t(config_.resolution) / 4,
                          [this] { return !paused_; });
}

}  // namespace cs
