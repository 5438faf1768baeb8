// Pass cascade-scroll (P6, P12; shaders/cascade_scroll.comp): when a level's snapped centre
// moves by whole voxels, its light is copied shifted into the *_next textures; slabs that
// scroll in take the next level up's light. cascade-scroll-commit copies them back.
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_scroll() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->scroll;
    pass.bindings.uniform(0, constants_)
        .sampled_image(1, t.direct, linear_)
        .sampled_image(2, t.bounce, linear_)
        .sampled_image(3, t.bounce_bounce, linear_)
        .storage_image(4, t.direct_next, kLevelRegion)
        .storage_image(5, t.bounce_next, kLevelRegion)
        .storage_image(6, t.bounce_bounce_next, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_scroll.comp", pass);
}

PassDesc Cascades::scroll_pass() {
    const CascadeComputePass& pass = pipelines_->scroll;
    PassDesc desc{"cascade-scroll", BudgetGroup::CascadeUpdate, "P6 P12", PassKind::Compute, pass.bindings};
    const uint32_t r = uint32_t(config_.resolution);
    desc.record = [this, &pass, r](PassContext& pc) { record_per_level(pc, pass.pipeline, scrolled_, r / 4); };
    desc.enabled = [this] { return !scrolled_.empty(); };
    return desc;
}

}  // namespace cs
