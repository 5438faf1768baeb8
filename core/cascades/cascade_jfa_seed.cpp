// Pass cascade-jfa-seed (P24; shaders/cascade_jfa_seed.comp): the jump-flood seeds of the
// geometry and light distance fields of each level that updated (shaders/shared/jump_flood.glsl).
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_jfa_seed() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->jfa_seed;
    pass.bindings.uniform(0, frame_constants_.slots)
        .uniform(1, constants_)
        .storage_image(2, t.occlusion, kLevelRead)
        .storage_image(3, t.input, kLevelRead)
        .storage_image(4, t.jfa_seeds, kLevelRegion)
        .storage_buffer(5, scene_.lights(), BufferAccess::StorageRead);
    make_cascade_pipeline(ctx_, "cascade_jfa_seed.comp", pass);
}

PassDesc Cascades::jfa_seed_pass() {
    PassDesc desc = per_level_pass("cascade-jfa-seed", "P24", pipelines_->jfa_seed, uint32_t(config_.resolution) / 4,
                                   [this] { return !paused_; });
    desc.group = BudgetGroup::Specular;
    return desc;
}

}  // namespace cs
