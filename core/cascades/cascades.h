// The voxel cascades (Phase A, P1-P16): their textures, the per-level placement and update
// bookkeeping, and the passes of the `cascade-update` budget group:
//   cascade-scroll -> cascade-scroll-commit ->
//   [cascade-voxelize-clear -> cascade-voxelize -> cascade-solid-fill -> cascade-resolve] per level ->
//   cascade-light -> cascade-light-commit -> [cascade-propagate] per level step ->
//   cascade-precombine -> cascade-far -> cascade-sh ->
//   cascade-jfa-seed -> [cascade-jfa-step] per jump-flood step -> cascade-distance (group specular)
// Each frame the schedule (P5) picks the levels to update; every pass then works on those.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <memory>
#include <vector>

#include "core/cascades/cascade_config.h"
#include "core/render/frame_resources.h"
#include "core/render/particle_volume.h"
#include "core/render/scene_gpu.h"
#include "core/graph/fetch_counter.h"
#include "core/graph/pass_graph.h"
#include "core/vk/pipeline.h"
#include "shaders/shared/cascade_types.h"

namespace cs {

struct CascadeComputePass;

// Every 3D texture of the cascades. Attribute and light textures: (6R) x (CR) x R RGBA16F (occlusion
// RG16F, albedo RGBA8),
// packed as in cascade_types.h; pre-combined and far: (16R) x (CR) x R.
struct CascadeTextures {
    Image albedo, normal, occlusion;                  // P4 attributes (occlusion in .r)
    // P9 light, as of the last step. Input (the faces' own emission) is written by
    // cascade-resolve with the other attributes: it changes only when a level is voxelized.
    Image input, direct, bounce, bounce_bounce;
    // This step's results (P10: no feedback): (6R) x (N R) x R with N the levels a frame updates
    // (max_levels_per_frame), level l in tile scratch_tile(l).
    Image direct_next, bounce_next, bounce_bounce_next;
    Image precombined;                                // P13: rgb Bounce-Bounce, a occlusion, per direction
    Image far;                                        // P14: rgb far-cone radiance, a far-cone opacity
    // P24 (issue 15). sh: (4R) x (CR) x R, the L1 SH of each voxel's outgoing light
    // (shaders/shared/sh_cascade.glsl). distance: R x (CR) x R, r the geometry and g the light
    // distance field in voxels of the level; jfa_seeds: (4R) x (N R) x R r32ui, jump-flood
    // scratch of the updated levels (shaders/shared/jump_flood.glsl), tiled as the *_next light.
    Image sh, distance, jfa_seeds;
    Image voxel_accum, voxel_winding;                 // voxelization scratch (r32i)

    // The textures a user inspects (export, views), with stable names.
    std::vector<std::pair<std::string, Image*>> inspectable();
};

struct CascadeLevelState {
    glm::ivec3 min_index{0};  // placement of the level's data, in whole voxels of the level
    bool filled = false;      // has been voxelized and lit at least once
};

class Cascades {
public:
    // `particle_volume`: P22's occlusion volume, which the light pass's sun cones read (it must
    // outlive the cascades).
    Cascades(Context& ctx, const CascadeConfig& config, SceneGpu& scene, const Scene& scene_desc,
             FrameConstantsRing& frame_constants, ParticleVolume& particle_volume);
    ~Cascades();

    // Adds the cascade-update passes to the graph (in pipeline order).
    void add_passes(PassGraph& graph);
    // Before recording frame `frame`: picks the levels to update (P5), moves them to the camera
    // (P6), and writes the slot's constants.
    void prepare_frame(uint32_t slot, uint64_t frame, const glm::vec3& camera);

    const CascadeConfig& config() const { return config_; }
    // Live: the debug switch `cascades.debug_freeze_light` (the other parameters need a new renderer).
    void set_debug_freeze_light(bool freeze) { config_.debug_freeze_light = freeze; }
    // Live: `cascades.paused` skips every cascade pass and leaves the cascades as they are.
    void set_paused(bool paused) { paused_ = paused; }
    CascadeTextures& textures() { return textures_; }
    // The scene's point lights and emitters, which the light pass and the screen trace shadow.
    SceneGpu& scene_gpu() { return scene_; }
    const std::vector<int>& updated_levels() const { return updated_; }
    const std::vector<CascadeLevelState>& levels() const { return levels_; }
    // The constants of the most recent frame (placement of every level's data).
    const gpu::CascadeConstants& constants() const { return constants_cpu_; }
    using ConstantsRing = Buffer[kFramesInFlight];
    const ConstantsRing& constants_ring() const { return constants_; }
    ParticleVolume& particle_volume() { return particle_volume_; }

    // Pass names in frame order.
    static const std::vector<std::string>& pass_names();

    // Issue 13's exact fetch counts: while on, cascade-light and cascade-far record their
    // counting variants (shaders/shared/fetch_count.glsl: the same work and results, plus one
    // atomic add per invocation), which add every 3D texture sample they take to a counter.
    // Leave it off for timed frames.
    void set_fetch_counting(bool on) { count_fetches_ = on; }
    // 3D samples counted so far, by pass name (cumulative: take differences). Waits for the device.
    std::map<std::string, uint64_t> read_fetch_counts();

private:
    struct Pipelines;
    // Each pass's binding table and pipeline, and its PassDesc: in the file named like its
    // shader (cascade_light.cpp: make_light, light_pass).
    void make_scroll();
    void make_voxelize();
    void make_solid_fill();
    void make_resolve();
    void make_light();
    void make_light_fill();
    void make_propagate();
    void make_precombine();
    void make_far();
    void make_sh();
    void make_jfa_seed();
    void make_jfa_step();
    void make_distance();
    PassDesc scroll_pass();
    PassDesc voxelize_clear_pass();
    PassDesc voxelize_pass();
    PassDesc solid_fill_pass();
    PassDesc resolve_pass();
    PassDesc light_pass();
    PassDesc light_fill_pass();
    PassDesc propagate_pass();
    PassDesc precombine_pass();
    PassDesc far_pass();
    PassDesc sh_pass();
    PassDesc jfa_seed_pass();
    PassDesc jfa_step_pass();
    PassDesc distance_pass();
    void record_voxelize(PassContext& pc);

    // What several passes share (cascades.cpp).
    // Copies each level of `levels` from its tile of the `*_next` scratch to its place in the
    // current light textures.
    void record_commit(PassContext& pc, const std::vector<int>& levels);
    // Copies the `*_next` light tiles of `levels` back to the current textures.
    void add_commit_pass(PassGraph& graph, const char* name, const char* stages, const std::vector<int>& levels,
                         std::function<bool()> enabled);
    // A compute pass that dispatches once for each level of `levels` (by default the levels
    // updated this frame).
    PassDesc per_level_pass(const char* name, const char* stages, const CascadeComputePass& pass,
                            uint32_t groups_z_per_level, std::function<bool()> enabled,
                            const std::vector<int>* levels = nullptr);
    // `push_y`: the push constants' level.y (a pass's second parameter), the same for every level.
    void record_per_level(PassContext& pc, const ComputePipeline& pipeline, const std::vector<int>& levels,
                          uint32_t groups_z_per_level, int push_y = 0);
    // The tile (y block) of level `level` in the per-update scratch volumes, the `*_next` light
    // and the jump-flood seeds (CascadePush.level.z).
    int scratch_tile(int level) const { return scratch_tiles_ == 1 ? 0 : level; }
    void record_level_dispatch(PassContext& pc, const ComputePipeline& pipeline, int level, glm::uvec3 groups);

    Context& ctx_;
    CascadeConfig config_;
    SceneGpu& scene_;
    const Scene& scene_desc_;
    FrameConstantsRing& frame_constants_;
    ParticleVolume& particle_volume_;
    CascadeTextures textures_;
    Buffer constants_[kFramesInFlight];
    gpu::CascadeConstants constants_cpu_{};
    std::unique_ptr<Pipelines> pipelines_;
    UniqueHandle<VkSampler> linear_;
    std::vector<CascadeLevelState> levels_;
    std::vector<int> updated_, scrolled_, voxelized_;
    // Levels whose light changes this frame: the updated ones and those propagation rewrites.
    std::vector<int> relit_;
    int propagate_from_ = 0;  // the finest level cascade-propagate reads this frame
    int scratch_tiles_ = 1;  // levels the per-update scratch volumes hold (max_levels_per_frame)
    bool paused_ = false;
    bool count_fetches_ = false;
    FetchCounter light_fetches_, far_fetches_;
};

}  // namespace cs
