// Pass cascade-precombine (P13; shaders/cascade_precombine.comp): per direction, the normalised
// 3-face view of Bounce-Bounce and occlusion of each level whose light changed this frame (the
// updated levels and those propagation rewrote, so no level's copy lags its light).
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_precombine() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->precombine;
    pass.bindings.uniform(0, constants_)
        .storage_image(1, t.bounce_bounce, kLevelRead)
        .storage_image(2, t.occlusion, kLevelRead)
        .storage_image(3, t.precombined, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_precombine.comp", pass);
}

PassDesc Cascades::precombine_pass() {
    return per_level_pass("cascade-precombine", "P13", pipelines_->precombine, uint32_t(config_.resolution) * 16 / 4,
                          [this] { return !paused_ && !config_.debug_freeze_light; }, &relit_);
}

}  // namespace cs
