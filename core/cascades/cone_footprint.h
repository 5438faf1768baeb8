// Cone footprints on the CPU: where the 16 diffuse cones of one pixel sample the cascades (P17,
// P18, P25), for the workbench's cone view and its tests. Each cone is marched by the GPU's own
// code: shaders/shared/cone_trace.glsl's cone_march and cascade.glsl's level lookup, compiled
// here as C++ (start offset, steps, level choice, compositing, end of the cone), on a
// snapshot of the placement; values come from CPU snapshots of the pre-combined and far-cone
// textures, sampled trilinearly as the GPU does. What this file still mirrors by hand is
// screen_trace.glsl's per-pixel frame around the march (start level, bias, near/far split), which
// tests/views/views_test.cpp pins; tests/gpu/cone_footprint_test.cpp checks the whole against
// the screen-trace pass.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <vector>

#include "core/snapshot.h"
#include "shaders/shared/cascade_types.h"

namespace cs {

// Where each level lies and how the cones step, as of one frame (from gpu::CascadeConstants).
struct CascadePlacement {
    int count = 0;
    int resolution = 0;
    std::array<glm::vec3, CASCADE_MAX_LEVELS> origin{};  // world min corner of each level, m
    std::array<float, CASCADE_MAX_LEVELS> voxel{};       // voxel edge of each level, m
    std::array<bool, CASCADE_MAX_LEVELS> filled{};
    std::array<glm::vec3, CASCADE_DIRECTIONS> directions{};
    float tan_half = 0.0f;        // tan of the cones' half aperture
    float split_voxels = 4.0f;    // near/far split, in voxels of the start level
    float max_distance_m = 0.0f;  // cones end here
    float inv_log2_ratio = 1.0f;  // 1 / log2(cascades.ratio)

    static CascadePlacement from(const gpu::CascadeConstants& constants);
    // The constants the shared march reads (levels, directions, cone, level lookup), back from
    // this placement; what it does not read is 0.
    gpu::CascadeConstants constants() const;
    glm::vec3 level_min(int l) const { return origin[size_t(l)]; }
    glm::vec3 level_max(int l) const { return origin[size_t(l)] + voxel[size_t(l)] * float(resolution); }
};

// How the screen trace runs (the trace.* parameters that change where cones sample).
struct ConeTraceSettings {
    float bias_voxels = 0.5f;  // trace.bias
    bool near_far = true;      // trace.near_far
};

struct ConeSample {
    glm::vec3 position{0.0f};  // world, m
    float distance = 0.0f;     // along the cone from its origin, m
    float diameter = 0.0f;     // footprint the level was chosen for, m
    int level = 0;             // level sampled
    bool far = false;          // beyond the near/far split: the far-cone texture (P14) stands for it
    glm::vec4 value{0.0f};     // pre-combined sample: rgb radiance, a occlusion (0 without a snapshot)
};

struct ConeFootprint {
    int direction = 0;
    glm::vec3 axis{0.0f};
    float tan_half = 0.0f;
    float weight = 0.0f;          // cosine weight max(dot(axis, n), 0); 0: the cone is not traced
    float split_distance = 0.0f;  // where the near part ends (m); = the cone's end without near/far
    float end_distance = 0.0f;    // the last sample's distance
    std::vector<ConeSample> samples;  // in order, near samples first
    glm::vec3 radiance{0.0f};     // what the cone brings in (near + transmitted far or sky)
    float occlusion = 0.0f;       // 1 - transmittance of the near part
    bool escaped = false;         // left the top cascade: the sky shows through
};

struct PixelCones {
    bool hit = false;            // false: sky pixel, no cones
    uint32_t x = 0, y = 0;       // the picked pixel, full resolution
    glm::vec3 position{0.0f};    // surface point, world
    glm::vec3 normal{0.0f};
    int start_level = -1;        // P17's starting cascade
    glm::vec3 origin{0.0f};      // cones start here: position + normal * bias voxels (P25)
    std::array<ConeFootprint, CASCADE_DIRECTIONS> cones{};
    float weight_sum = 0.0f;
};

// P17: the finest filled level holding p with `margin_voxels` of room (2 in the screen trace);
// the top level when none does; -1 when no level is filled.
int start_level_for(const CascadePlacement& placement, const glm::vec3& p, float margin_voxels = 2.0f);

// World position of pixel (x, y) with Vulkan depth `depth`, as reconstruct_world_position does.
glm::vec3 world_position_of_pixel(const glm::mat4& inv_view_proj, uint32_t x, uint32_t y, uint32_t width,
                                  uint32_t height, float depth);

// The 16 cones of a surface point. `precombined` / `far` may be null (positions only).
PixelCones trace_cones(const CascadePlacement& placement, const ConeTraceSettings& settings, const glm::vec3& position,
                       const glm::vec3& normal, const VolumeSnapshot* precombined, const VolumeSnapshot* far,
                       const glm::vec3& sky_radiance);

// Picks pixel (x, y) of the G-buffer snapshots (depth: 1 channel; normal: xyz + w=1 where
// geometry) and traces its cones. A pixel outside the image or without geometry gives hit=false.
PixelCones pick_pixel_cones(const CascadePlacement& placement, const ConeTraceSettings& settings,
                            const ImageSnapshot& depth, const ImageSnapshot& normal, const glm::mat4& inv_view_proj,
                            uint32_t x, uint32_t y, const VolumeSnapshot* precombined, const VolumeSnapshot* far,
                            const glm::vec3& sky_radiance);

// Trilinear sample of slot `slot` (face or direction) of level `level` at continuous voxel
// coordinate c, clamped half a texel inside the tile as cascade_uvw() does.
glm::vec4 sample_cascade(const VolumeSnapshot& texture, int resolution, int slot, int level, const glm::vec3& c);

}  // namespace cs
