// The 16 cones' occlusion at one pixel, factor by factor (P19 SSDO x P20 capsules x P21 dynamic
// objects), for the workbench's SH lobe view and its table. The passes store only the product
// (the 16-deep occlusion array); this re-evaluates each factor on the CPU at the array texel
// the pixel reads, with shaders/shared/sh_visibility.glsl's own functions (through
// sh_visibility_cpp.h), and keeps the array's value beside them:
//   - SSDO: from the pass's own SH read back at the texel (ssdo-visibility): the same cap and
//     cap-cone overlap the shader computed from it, so only the SH's half-float storage differs.
//   - capsules and dynamic objects: the shaders' per-texel rule, shared with them through
//     sh_visibility.glsl (capsule_occludes_at and capsule_cone_open; dynamic_grid_sample,
//     dynamic_occluder_cap and dynamic_cone_open), with the capsules and the objects' transforms
//     at the frame's time; only the loops over them and the grid's trilinear filter are C++.
// Chosen over reading the array back with each factor switched off, which would need the
// frame rendered three more times (and the cascades re-updated each time on this device): the
// re-evaluation costs microseconds, and the array beside it shows any drift (the R8 array is
// quantised to 1/255; see `product()` against `array`).
//
// Pixels are full-resolution render pixels, top-left origin; positions world space, metres.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "core/passes/dynamic_occlusion_bake.h"
#include "core/passes/screen_occlusion.h"
#include "core/snapshot.h"
#include "shaders/shared/cascade_types.h"

namespace cs {

struct ConeOcclusionFactors {
    float ssdo = 1.0f, capsule = 1.0f, dynamic = 1.0f;  // each 0 closed .. 1 open
    float array = 1.0f;  // what the pass left in the occlusion array (the GPU's product), 1 when not applied
    float product() const { return ssdo * capsule * dynamic; }
};

// A dynamic object as the frame placed it: its baked grid and its world -> object transform.
struct DynamicObjectAt {
    const DynamicVisibilityGrid* grid = nullptr;
    glm::mat4 world_to_object{1.0f};
};

// A capsule as the frame placed it: the two sphere centres, world, and the radius (m).
struct CapsuleAt {
    glm::vec3 a{0.0f}, b{0.0f};
    float radius = 0.0f;
};

// What the re-evaluation needs of one frame (CPU snapshots and the frame's placements).
struct OcclusionFrame {
    const ImageSnapshot* depth = nullptr;      // full resolution, 1 channel
    const ImageSnapshot* normal = nullptr;     // full resolution, xyz + w = 1 where geometry
    const ImageSnapshot* ssdo_sh = nullptr;    // the array's resolution, 4 channels (ssdo-visibility)
    const ImageSnapshot* occlusion = nullptr;  // the array, 16 channels (snapshot_image_layers); null: not read
    glm::mat4 inv_view_proj{1.0f};
    uint32_t scale = 2;                        // full-resolution pixels per array texel
    ScreenOcclusionSettings settings;
    std::vector<CapsuleAt> capsules;
    std::vector<DynamicObjectAt> objects;
    std::array<glm::vec3, CASCADE_DIRECTIONS> directions{};
    float cos_cone = 0.875f;                   // the trace cones' half aperture, cosine
};

struct PixelOcclusion {
    bool hit = false;                 // false: sky (or outside the image)
    uint32_t x = 0, y = 0;            // the pixel asked for
    uint32_t texel_x = 0, texel_y = 0;    // the array texel it reads (pixel / scale)
    uint32_t sample_x = 0, sample_y = 0;  // the G-buffer pixel that texel was computed at
    glm::vec3 position{0.0f}, normal{0.0f};  // at the sample
    glm::vec4 ssdo_sh{0.0f};          // (Y00, Y1-1, Y10, Y11), as the pass stored it (or the open hemisphere)
    bool ssdo_pass_ran = false;       // false: the SH is not this frame's; the open hemisphere stands in
    glm::vec3 cap_axis{0.0f};         // the SH's visibility cap: axis (bent normal) and cosine of half-angle
    float cap_cos_half = 1.0f;
    bool array_applied = false;       // some factor is on (ScreenOcclusionSettings::any)
    ScreenOcclusionSettings settings;
    int capsules_near = 0;            // capsules within capsules.range of the sample (touching it)
    int objects_near = 0;             // dynamic objects whose grid holds the sample and occlude above its horizon
    int nearest_object = -1;          // index into OcclusionFrame::objects: of the grids holding the sample the one whose centre is nearest, else the nearest centre (-1 none)
    std::array<glm::vec3, CASCADE_DIRECTIONS> directions{};
    float cos_cone = 0.875f;
    std::array<ConeOcclusionFactors, CASCADE_DIRECTIONS> cones{};
};

// Re-evaluates pixel (x, y)'s factors (see the top of this file). A pixel outside the image or on
// the sky gives hit = false.
PixelOcclusion pick_pixel_occlusion(const OcclusionFrame& frame, uint32_t x, uint32_t y);

// The baked grid's SH at continuous texel coordinate t (0.5 = the first texel's centre, as the
// pass's sampler sees it), trilinear between texel centres and clamped to the grid.
glm::vec4 sample_visibility_grid(const DynamicVisibilityGrid& grid, const glm::vec3& t);

}  // namespace cs
