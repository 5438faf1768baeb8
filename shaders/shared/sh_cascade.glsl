// The SH cascades (P24, issue 15): per voxel of every level, the radiance its surfaces send out
// as a two-band (L1) spherical-harmonic function of the outgoing direction, per colour channel,
// with the shown coverage (cascade_types.h) as a fourth channel projected alike. Built by pass
// cascade-sh from the six face values of the light textures; read by the specular march and,
// later, by particles and the subsurface march (P22, P23), through the functions below.
// Also compiled as C++ (tests/unit/sh_cascade_test.cpp checks the projection against direct
// integration), so: float literals with an f, no swizzles, no global constants of its own.
//
// Texture (cascade-sh): (4 R) x (C R) x R RGBA16F, packed as the light textures with the SH
// coefficient k (the basis order of sh_visibility.glsl: Y00, Y1-1 (y), Y10 (z), Y11 (x)) in place
// of the face: x = k * R + i. Texel rgba = coefficient k of (premultiplied r, g, b, coverage).
//
// Projection. A voxel's face f sends its light towards the half-space around its normal n_f.
// Over directions w the faces are blended by max(0, w . n_f)^2, which sums to 1 for every w
// (an exact partition of unity over the 6 faces), so
//   P(w) = sum_f max(0, w . n_f)^2 s_f     (s_f: the face's rgba, premultiplied)
// and its L1 coefficients are sum_f s_f lobe_f with
//   lobe_f = (Y0 * 2 pi / 3, Y1 * pi / 2 * n_f)  (the zonal integrals of cos^2 over a hemisphere).
// Dividing the rgb by the coverage (both filtered and projected alike) gives back the radiance
// of the shown surfaces, as seen_through_faces() does for the face textures.
#ifndef CONESCOPE_SHADERS_SHARED_SH_CASCADE_GLSL
#define CONESCOPE_SHADERS_SHARED_SH_CASCADE_GLSL

#include "sh_visibility.glsl"

#define SH_CASCADE_SLOTS 4

// L1 coefficients of face f's blend weight max(0, w . n_f)^2 (faces as in cascade_types.h).
vec4 sh_cascade_face_lobe(int f) {
    float zonal0 = SH_Y0 * 2.0f * SHV_PI / 3.0f;
    float zonal1 = (f % 2 == 0 ? 1.0f : -1.0f) * SH_Y1 * 0.5f * SHV_PI;
    int axis = f / 2;  // 0 x, 1 y, 2 z; the basis order is (Y00, y, z, x)
    return vec4(zonal0, axis == 1 ? zonal1 : 0.0f, axis == 2 ? zonal1 : 0.0f, axis == 0 ? zonal1 : 0.0f);
}

// The four coefficients of one voxel (each an rgba: premultiplied rgb and coverage).
struct ShVoxel {
    vec4 c0, c1, c2, c3;
};

// P(w): premultiplied rgb and coverage leaving towards unit direction `towards`.
vec4 sh_cascade_eval(ShVoxel s, vec3 towards) {
    vec4 b = sh2_basis(towards);
    return s.c0 * b.x + s.c1 * b.y + s.c2 * b.z + s.c3 * b.w;
}

// What a ray travelling along unit `ray_dir` sees of the voxel (the light leaving towards
// -ray_dir): rgb the radiance of the shown surfaces, a their coverage towards the ray; a = 0
// where the voxel shows nothing that way. Shown means: the coverage towards the ray is more than
// half the mean over all directions, so a floor seen from below it, or by a ray leaving it at
// more than about 13 degrees, is not (the L1 band alone rings negative behind a face), while a
// thin wall lit on both sides (opposite faces, whose linear bands cancel) shows to every side.
vec4 sh_cascade_seen(ShVoxel s, vec3 ray_dir) {
    vec4 p = sh_cascade_eval(s, -ray_dir);
    float mean = SH_Y0 * s.c0.w;
    if (mean <= 0.01f || p.w <= 0.5f * mean) return vec4(0.0f);
    return vec4(max(p.x, 0.0f) / p.w, max(p.y, 0.0f) / p.w, max(p.z, 0.0f) / p.w, p.w);
}

#endif
