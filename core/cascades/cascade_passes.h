// Private to core/cascades: what the cascade-update passes share. Each pass lives in the file
// named like its shader (cascade_light.cpp beside shaders/cascade_light.comp): its binding
// table, its pipeline, and the PassDesc it adds; Cascades (cascades.cpp) keeps the volumes,
// their placement and the schedule, and adds the passes in pipeline order.
#pragma once

#include <string>

#include "core/cascades/cascades.h"
#include "core/graph/binding_table.h"

namespace cs {

// A level's region of a shared volume: read-write, never a whole-image write (which would
// discard the other levels).
inline constexpr ImageAccess kLevelRegion = ImageAccess::StorageReadWrite;
inline constexpr ImageAccess kLevelRead = ImageAccess::StorageRead;

struct CascadeComputePass {
    BindingTable bindings;
    ComputePipeline pipeline;
    // The counting variant (shaders/shared/fetch_count.glsl), for passes whose shader has one;
    // recorded instead of `pipeline` while Cascades::set_fetch_counting is on.
    ComputePipeline counting;
};

struct Cascades::Pipelines {
    CascadeComputePass scroll, solid_fill, resolve, light, light_fill, propagate, precombine, far, sh, jfa_seed,
        jfa_step, distance;
    BindingTable voxelize_bindings;
    PipelineLayout voxelize_layout;
    UniqueHandle<VkPipeline> voxelize;
};

// The compute pipeline of `shader_file` (pass name: the file name in kebab case), checked
// against `pass.bindings`, with the cascade passes' push constants (the level).
// With `counting_variant`, also its fetch-counting variant (COUNT_FETCHES = 1).
void make_cascade_pipeline(Context& ctx, const std::string& shader_file, CascadeComputePass& pass,
                           bool counting_variant = false);

// Runs of cascade-jfa-step at resolution R: jfa_step_count() of shaders/shared/jump_flood.glsl.
int jfa_step_runs(int resolution);

}  // namespace cs
