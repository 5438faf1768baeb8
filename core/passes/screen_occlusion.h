// Screen-space occlusion of the 16 trace cones (P19-P21), as passes after the G-buffer and
// before the screen trace (group upscale-combine):
//   ssdo              (P19): 2-band SH visibility per pixel from the G-buffer depth, turned into a
//                            visibility cap and intersected with each of the 16 trace cones; writes
//                            the 16-deep occlusion array (1 = open) and the SH (ssdo-visibility);
//                            and P25's curvature metric (ssdo-curvature), which raises the cones'
//                            start bias on flat surfaces (ssdo.curvature_bias); and P23's
//                            screen-space thickness (ssdo-thickness, ssdo.thickness).
//   capsule-occlusion (P20): each character capsule near a pixel occludes each cone by its sphere
//                            nearest the cone's axis (cap-cap overlap); multiplied into the array.
//   dynamic-occlusion (P21): each dynamic mesh near a pixel occludes each cone by its visibility
//                            baked at load into a 3D grid of 2-band SH in its own space
//                            (dynamic_occlusion_bake.h), sampled at its transform of the frame;
//                            multiplied into the array.
// The array is applied per cone where the cones' light reaches full resolution: the upscale, the
// fail-case traces, and the screen trace itself at trace.scale=1 (shaders/shared/screen_trace.glsl).
// The algebra is shaders/shared/sh_visibility.glsl.
#pragma once

#include <functional>
#include <vector>

#include "core/graph/binding_table.h"
#include "core/graph/pass_graph.h"
#include "core/passes/dynamic_occlusion_bake.h"
#include "core/render/frame_resources.h"
#include "core/vk/pipeline.h"
#include "shaders/shared/gpu_types.h"

namespace cs {

class Cascades;
class ParamRegistry;
struct Scene;

// The live occlusion parameters, read once a frame.
struct ScreenOcclusionSettings {
    bool ssdo = false;
    float ssdo_radius_m = 0.5f;
    int ssdo_samples = 12;
    float ssdo_strength = 1.0f;
    bool thickness = false;  // P23: the screen-space thickness is measured
    bool capsules = false;
    float capsule_range = 6.0f;  // capsule radii
    // P25: the cones' start bias raised towards bias_flat_voxels where the curvature metric is
    // below curvature_full.
    bool curvature_bias = false;
    float bias_flat_voxels = 1.5f;
    float curvature_full = 0.25f;
    bool dynamic = false;          // P21
    float dynamic_strength = 1.0f; // 0..1
    static ScreenOcclusionSettings read(const ParamRegistry& params);
    // True when any factor can differ from 1, i.e. the array is applied.
    bool any() const { return ssdo || capsules || dynamic; }
    // True when the ssdo pass runs: for the array, P25's curvature metric or P23's thickness.
    bool ssdo_pass_runs() const { return any() || curvature_bias || thickness; }
};

class ScreenOcclusion {
public:
    static constexpr uint32_t kLayers = 16;  // one per trace direction (P15)
    // The capsules one frame's block holds (shaders/capsule_occlusion.comp's CAPSULE_BLOCK);
    // with more in the scene, the nearest the camera occlude.
    static constexpr size_t kMaxCapsules = 64;
    // The dynamic meshes one frame's block holds (shaders/dynamic_occlusion.comp's DYNAMIC_BLOCK);
    // with more baked, the nearest the camera occlude.
    static constexpr size_t kMaxDynamicObjects = 16;
    static void declare_params(ParamRegistry& params);

    // ssdo.half_resolution and dynamic.bake_* are read here (they size the images); the rest
    // are live. Every dynamic mesh's visibility grid is baked here (throws SetupError when a
    // bake fails).
    ScreenOcclusion(Context& ctx, const ParamRegistry& params, const Scene& scene, Cascades& cascades,
                    GBuffer& gbuffer, FrameConstantsRing& frame_constants);
    ~ScreenOcclusion();

    // `enabled` says, each frame, whether the cone-traced shading is the one shown.
    void add_passes(PassGraph& graph, std::function<bool()> enabled);
    // This frame's live parameters and the capsules at its time, written to `slot`'s buffer.
    void prepare_frame(uint32_t slot, double t_seconds, glm::vec3 camera, const ScreenOcclusionSettings& settings);

    const ScreenOcclusionSettings& settings() const { return settings_; }
    // Full-resolution pixels per texel of the array (1 or 2).
    uint32_t scale() const { return scale_; }
    Image& occlusion() { return occlusion_; }         // R8 2D array, 16 layers, 1 = open
    Image& ssdo_visibility() { return ssdo_sh_; }     // RGBA16F: the SSDO's 2-band SH (Y00, Y1-1, Y10, Y11)
    Image& curvature() { return curvature_; }         // R8: P25's curvature metric, 0 flat .. 1 creased or occluded
    // R32F: P23's screen-space thickness, metres, 0 .. 2 ssdo.radius (2 ssdo.radius: thick, or not
    // measured with ssdo.thickness off); 0 without geometry.
    Image& thickness() { return thickness_; }
    // P21: one baked grid per dynamic mesh with triangles, in scene order, and their atlas
    // (RGBA16F 3D: the grids stacked along z, grid g's slab from z = g * resolution).
    const std::vector<DynamicVisibilityGrid>& dynamic_grids() const { return dynamic_grids_; }
    Image& dynamic_visibility_atlas() { return dynamic_atlas_; }
    // The scene mesh (index into Scene::meshes) each grid was baked from, in grid order.
    const std::vector<size_t>& dynamic_meshes() const { return dynamic_meshes_; }
    double dynamic_bake_ms() const { return dynamic_bake_ms_; }
    // The dynamic objects the latest prepare_frame put in the block.
    uint32_t dynamic_object_count() const { return dynamic_count_; }

private:
    gpu::OcclusionPush push() const;
    void make_ssdo();
    void make_capsule_occlusion();
    void make_dynamic_occlusion(const DynamicBakeSettings& bake);
    void write_dynamic_objects(uint32_t slot, double t_seconds, glm::vec3 camera);
    PassDesc ssdo_pass(std::function<bool()> enabled);
    PassDesc capsule_occlusion_pass(std::function<bool()> enabled);
    PassDesc dynamic_occlusion_pass(std::function<bool()> enabled);

    Context& ctx_;
    const Scene& scene_;
    Cascades& cascades_;
    GBuffer& gbuffer_;
    FrameConstantsRing& frame_constants_;
    uint32_t scale_;
    ScreenOcclusionSettings settings_;
    Image occlusion_, ssdo_sh_, curvature_, thickness_;
    Buffer capsules_[kFramesInFlight];
    uint32_t capsule_count_ = 0;
    std::vector<DynamicVisibilityGrid> dynamic_grids_;
    std::vector<size_t> dynamic_meshes_;  // the scene mesh of each grid
    double dynamic_bake_ms_ = 0.0;
    Image dynamic_atlas_;
    Buffer dynamic_objects_[kFramesInFlight];
    uint32_t dynamic_count_ = 0;
    UniqueHandle<VkSampler> nearest_, linear_;
    BindingTable ssdo_bindings_, capsule_bindings_, dynamic_bindings_;
    ComputePipeline ssdo_, capsule_, dynamic_;
};

}  // namespace cs
