// Pass cascade-inject (P9; shaders/cascade_inject.comp): Input Light of each updated level,
// the emission per face, premultiplied by the face's occlusion.
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_inject() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->inject;
    pass.bindings.uniform(0, constants_)
        .storage_image(1, t.occlusion, kLevelRead)
        .storage_image(2, t.emission, kLevelRead)
        .storage_image(3, t.input, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_inject.comp", pass);
}

PassDesc Cascades::inject_pass() {
    return per_level_pass("cascade-inject", "P9", pipelines_->inject, uint32_t(config_.resolution) / 4,
                          [this] { return !paused_; });
}

}  // namespace cs
