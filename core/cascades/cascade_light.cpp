// Pass cascade-light (P9, P10, P11, P16; shaders/cascade_light.comp): from every surface voxel
// of each updated level, 16 cones and a cone to the sun and to each point light; Direct, Bounce and Bounce-Bounce Light of
// this step into the *_next textures (no feedback within a step; cascade-light-commit copies
// them back).
#include "core/cascades/cascade_passes.h"

namespace cs {

void Cascades::make_light() {
    auto& t = textures_;
    CascadeComputePass& pass = pipelines_->light;
    pass.bindings.uniform(0, constants_)
        .sampled_image(1, t.occlusion, linear_)
        .sampled_image(2, t.input, linear_)
        .sampled_image(3, t.direct, linear_)
        .sampled_image(4, t.bounce, linear_)
        .sampled_image(5, t.albedo, linear_)
        .sampled_image(6, t.normal, linear_)
        .storage_image(7, t.direct_next, kLevelRegion)
        .storage_image(8, t.bounce_next, kLevelRegion)
        .storage_image(9, t.bounce_bounce_next, kLevelRegion)
        .uniform(10, frame_constants_.slots)
        .storage_buffer(11, scene_.lights(), BufferAccess::StorageRead)
        .storage_buffer(12, scene_.emitter_clusters(), BufferAccess::StorageRead)
        .storage_buffer(13, scene_.emitter_triangles(), BufferAccess::StorageRead)
        .sampled_image(14, t.bounce_bounce, linear_)
        .storage_buffer(15, light_fetches_.buffer(), BufferAccess::StorageReadWrite);
    particle_volume_.bind(pass.bindings, 16);  // P22: the smoke's shadow on the voxels' sun cones
    make_cascade_pipeline(ctx_, "cascade_light.comp", pass, true);
}

PassDesc Cascades::light_pass() {
    return per_level_pass("cascade-light", "P9 P10 P11 P16", pipelines_->light, uint32_t(config_.resolution) / 4,
                          [this] { return !paused_ && !config_.debug_freeze_light; });
}

}  // namespace cs
