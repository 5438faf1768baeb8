// Structs of the voxel cascades (Phase A, P1-P16), shared by GLSL and C++.
//
// Packing (P3): every attribute and light texture holds all levels and faces of one quantity in
// one 3D texture of (6 R) x (C R) x R texels: x = face * R + i, y = level * R + j, z = k, where
// (i, j, k) is the voxel's index inside its level (0 .. R-1, from the level's min corner) and
// R the resolution. The pre-combined and far-cone textures (P13, P14) use direction instead of
// face: (16 R) x (C R) x R, x = direction * R + i.
// Faces (P2): 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z. A face value describes the voxel as seen from
// that side: e.g. the light a +X face stores leaves the voxel towards +X.
// The occlusion texture holds per face, in r, the fraction of rays along the face's axis that
// cross a surface in the voxel (1 for a solid, P8) and, in g, the part of that which is a surface
// the face shows (its `shown` coverage: 0 for the inner sides of a solid, whose light is black).
// The light textures (Input, Direct, Bounce, Bounce-Bounce) hold in rgb radiance premultiplied
// by the shown coverage and in a that coverage, so filtering (trilinear, P12's propagation,
// P13's pre-combine, scrolling) mixes light and coverage alike, and a cone divides one by the
// other to get the shown surfaces' radiance back (seen_through_faces()).
#ifndef CONESCOPE_SHADERS_SHARED_CASCADE_TYPES_H
#define CONESCOPE_SHADERS_SHARED_CASCADE_TYPES_H

#include "prelude.h"

#define CASCADE_MAX_LEVELS 8
#define CASCADE_DIRECTIONS 16
#define CASCADE_FACES 6

CS_GPU_BEGIN

struct CascadeLevel {
    vec4 origin_voxel;  // xyz: world position (m) of the level's min corner; w: voxel size (m)
    ivec4 min_index;    // xyz: the min corner in whole voxels of this level (origin / voxel size); w: 1 once filled
};

struct CascadeConstants {
    CascadeLevel levels[CASCADE_MAX_LEVELS];    // placement after this frame's updates
    CascadeLevel previous[CASCADE_MAX_LEVELS];  // placement of the data before this frame (scrolling reads it)
    vec4 directions[CASCADE_DIRECTIONS];      // P15: xyz unit cone axis; w: cone solid angle (sr)
    uvec4 info;          // x: level count, y: resolution R, z: level recorded now (push constant overrides), w: frame
    vec4 cone;           // x: tan(half aperture) of the 16 cones, y: trace bias (voxels), z: near/far split (voxels), w: max distance (m)
    vec4 bounce;         // x: P11 boost scale (10), y: P11 boost limit (0.5), z: 1 / log2(cascades.ratio) (level lookup), w: 1 = bounce.infinite
    vec4 sun_direction;  // xyz: towards the sun; w: 1 if the sun is on
    vec4 sun_irradiance; // rgb: W/m^2 at normal incidence; w: tan of the sun's angular radius (the sun cones' aperture)
    vec4 sky_radiance;   // rgb
};

// Per-dispatch push constants of the cascade compute passes.
struct CascadePush {
    // x: level being updated; y: axis (solid fill), parity (jump flood) or unused; z: the level's
    // tile (y block) in the per-update scratch volumes (the `*_next` light, the jump-flood seeds),
    // which hold only as many levels as a frame updates (max_levels_per_frame: 0 for one level a
    // frame, x for all); w: unused
    ivec4 level;
};

// Push constants of the voxelization draws (P7): one per mesh, level and axis.
struct VoxelizePush {
    mat4 model;        // object -> world (static meshes: identity)
    ivec4 level_axis;  // x: level; y: projection axis 0 X, 1 Y, 2 Z; zw: unused
};

CS_GPU_END

CS_GPU_ASSERT_SIZE(CascadeLevel, 32);
CS_GPU_ASSERT_SIZE(CascadeConstants, 2 * 32 * 8 + 16 * 16 + 6 * 16);
CS_GPU_ASSERT_OFFSET(CascadeConstants, previous, 256);
CS_GPU_ASSERT_OFFSET(CascadeConstants, directions, 512);
CS_GPU_ASSERT_OFFSET(CascadeConstants, info, 768);
CS_GPU_ASSERT_OFFSET(CascadeConstants, sky_radiance, 848);
CS_GPU_ASSERT_SIZE(CascadePush, 16);
CS_GPU_ASSERT_SIZE(VoxelizePush, 80);

#endif
