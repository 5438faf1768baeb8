// Pass cascade-jfa-step (P24; shaders/cascade_jfa_step.comp): one jump-flood step of both fields
// of each level that updated, repeated jfa_step_count(R) times (R/2, ..., 1, then 1 again); run
// i reads parity i % 2 of cascade-jfa-seeds and writes the other, with a barrier between runs.
#include "core/cascades/cascade_passes.h"

namespace cs {

namespace glsl_jfa {
using namespace cs::glsl;
#include "shaders/shared/jump_flood.glsl"
}  // namespace glsl_jfa

int jfa_step_runs(int resolution) { return glsl_jfa::jfa_step_count(resolution); }

void Cascades::make_jfa_step() {
    CascadeComputePass& pass = pipelines_->jfa_step;
    pass.bindings.uniform(0, constants_).storage_image(1, textures_.jfa_seeds, kLevelRegion);
    make_cascade_pipeline(ctx_, "cascade_jfa_step.comp", pass);
}

PassDesc Cascades::jfa_step_pass() {
    const CascadeComputePass& pass = pipelines_->jfa_step;
    PassDesc desc{"cascade-jfa-step", BudgetGroup::Specular, "P24", PassKind::Compute, pass.bindings};
    const uint32_t r = uint32_t(config_.resolution);
    desc.record = [this, &pass, r](PassContext& pc) {
        record_per_level(pc, pass.pipeline, updated_, r / 4, int(pc.iteration));
    };
    desc.enabled = [this] { return !paused_; };
    return desc;
}

}  // namespace cs
