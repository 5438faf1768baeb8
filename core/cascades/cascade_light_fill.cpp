// Pass cascade-light-fill (P8, P10; shaders/cascade_light_fill.comp): the first inner layer of
// each updated level takes its surface neighbour's light, in the `*_next` textures before
// cascade-light-commit copies them back.
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_light_fill() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->light_fill;
    pass.bindings.uniform(0, constants_)
        .storage_image(1, t.normal, kLevelRead)
        .storage_image(2, t.occlusion, kLevelRead)
        .storage_image(3, t.direct_next, kLevelRegion)
        .storage_image(4, t.bounce_next, kLevelRegion)
        .storage_image(5, t.bounce_bounce_next, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_light_fill.comp", pass);
}

PassDesc Cascades::light_fill_pass() {
    return per_level_pass("cascade-light-fill", "P8 P10", pipelines_->light_fill, uint32_t(config_.resolution) / 4,
                          [this] { return !paused_ && !config_.debug_freeze_light; });
}

}  // namespace cs
