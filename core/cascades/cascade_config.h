// Configuration of the voxel cascades (P1, P5, P15): their parameters, the update schedule,
// each level's world placement and the 16 cone directions.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <string>
#include <vector>

#include "core/params.h"

namespace cs {

inline constexpr int kCascadeDirections = 16;
inline constexpr int kCascadeFaces = 6;

struct CascadeConfig {
    int count = 6;            // cascades.count
    int resolution = 32;      // cascades.resolution (voxels per axis per level)
    float voxel_size = 0.4f;  // cascades.voxel_size: level 0's voxel edge, metres
    float ratio = 2.0f;       // cascades.ratio: voxel size growth per level
    std::string schedule = "ctz";  // cascades.schedule: ctz | round-robin | all
    float boost_scale = 10.0f;     // bounce.boost_scale (P11)
    float boost_limit = 0.5f;      // bounce.boost_limit (P11)
    bool infinite_bounces = true;  // bounce.infinite: Bounce-Bounce gathers last step's Bounce-Bounce instead of P11
    float far_split_voxels = 4.0f; // cascades.far_split: where the far-cone texture (P14) starts, in voxels of the level
    float centre_ahead = 0.0f;     // cascades.centre_ahead: metres along the view direction the levels are centred
    bool debug_freeze_light = false;  // cascades.debug_freeze_light: DEBUG, skip light transport (inspect scrolling)

    float level_voxel_size(int level) const;
    float level_extent(int level) const { return level_voxel_size(level) * float(resolution); }
};

void declare_cascade_params(ParamRegistry& params);
CascadeConfig cascade_config_from(const ParamRegistry& params);
// The live cascade parameters (cascades.paused, cascades.debug_freeze_light), read once a frame.
struct CascadeLiveSettings {
    bool paused = false;
    bool freeze_light = false;
    static CascadeLiveSettings read(const ParamRegistry& params);
};

// P5: the levels updated on frame `frame` (counted from 0). `ctz`: one level a frame,
// level = ctz(frame | ~((1 << (count - 1)) - 1)), so levels 0 .. count-1 update on 1/2, 1/4, ...
// of frames and the last two levels equally often; `round-robin`: frame % count; `all`: every level.
std::vector<int> levels_for_frame(const std::string& schedule, uint64_t frame, int count);
// The most levels `levels_for_frame` returns for one frame: the tiles the per-update scratch
// volumes hold (the `*_next` light, the jump-flood seeds; issue 13: one level's 1.5 MiB a light
// texture at R 32 instead of all six).
int max_levels_per_frame(const std::string& schedule, int count);

// P1, P6(1): the min corner, in whole voxels of `level`, of a level centred on `camera`.
glm::ivec3 level_min_index(const CascadeConfig& config, int level, const glm::vec3& camera);

// P1: the point the levels are centred on: the eye, as in the talk, moved `centre_ahead` metres
// along the view direction (docs/pipeline-decisions.md, "Cascades centred ahead of the eye").
glm::vec3 cascade_centre(const CascadeConfig& config, const glm::vec3& eye, const glm::vec3& view_direction);

// P15: the 16 cones' half aperture, as its cosine: 16 caps of 2 pi (1 - 0.875) sr each cover the
// 4 pi of the sphere once.
inline constexpr float kConeCosHalf = 0.875f;

// P15: 16 unit vectors forming a spherical 5-design: the average over them of any polynomial
// of degree <= 5 equals its average over the sphere.
const std::array<glm::vec3, kCascadeDirections>& cascade_directions();

// The name of slot `slot` of a cascade texture with `slots` slots across x: a face (+x ... -z)
// of the 6-face textures, a direction (dir-00 ... dir-15) of the pre-combined and far ones, an
// SH coefficient (Y00, Y1-1 (y), Y10 (z), Y11 (x)) of the SH cascades, `voxel` for the one-slot
// distance fields.
std::string cascade_slot_name(int slots, int slot);

// Unit normal of face f: 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z.
glm::vec3 face_direction(int face);

}  // namespace cs
