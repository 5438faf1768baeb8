// Addressing and sampling of the voxel cascades (layout in cascade_types.h). The including
// shader declares `cascade` (a CascadeConstants uniform) before including this file.
// Also compiled as C++ (the cone view's CPU march, core/cascades/cone_footprint.cpp, includes it
// inside a struct whose member `cascade` stands for the uniform), so it keeps to what GLSL and
// C++ with prelude.h's aliases both read: float literals with an f, no swizzles, CS_OUT for
// out parameters, no global constants.
#ifndef CONESCOPE_SHADERS_SHARED_CASCADE_GLSL
#define CONESCOPE_SHADERS_SHARED_CASCADE_GLSL

#define FACE_PX 0
#define FACE_NX 1
#define FACE_PY 2
#define FACE_NY 3
#define FACE_PZ 4
#define FACE_NZ 5

int cascade_resolution() { return int(cascade.info.y); }
int cascade_count() { return int(cascade.info.x); }
float level_voxel(int l) { return cascade.levels[l].origin_voxel.w; }
vec3 level_origin(int l) { return vec3(cascade.levels[l].origin_voxel); }

vec3 face_dir(int f) {
    vec3 d = vec3(0.0f);
    d[f / 2] = (f % 2 == 0) ? 1.0f : -1.0f;
    return d;
}

// Continuous voxel coordinates of world point p in level l: voxel (i,j,k) spans [i, i+1).
vec3 level_coord(int l, vec3 p) { return (p - level_origin(l)) / level_voxel(l); }

// True when p is at least `margin` voxels inside level l's box.
bool inside_level(int l, vec3 p, float margin) {
    vec3 c = level_coord(l, p);
    float r = float(cascade_resolution());
    return all(greaterThanEqual(c, vec3(margin))) && all(lessThanEqual(c, vec3(r - margin)));
}

// World centre of voxel v of level l.
vec3 voxel_centre(int l, ivec3 v) { return level_origin(l) + (vec3(v) + 0.5f) * level_voxel(l); }

// Texel of voxel v, face (or direction) `slot` in a texture with `slots` slots across x.
ivec3 cascade_texel(int slot, int l, ivec3 v) {
    int r = cascade_resolution();
    return ivec3(slot * r + v.x, l * r + v.y, v.z);
}

// Normalised texture coordinate of continuous voxel coordinate c in slot `slot` of level l,
// clamped half a texel inside the R^3 tile so filtering never bleeds between tiles (P3).
vec3 cascade_uvw(int slot, int slots, int l, vec3 c) {
    float r = float(cascade_resolution());
    vec3 cc = clamp(c, vec3(0.5f), vec3(r - 0.5f));
    return vec3((float(slot) * r + cc.x) / (float(slots) * r), (float(l) * r + cc.y) / (float(cascade_count()) * r),
                cc.z / r);
}

// The three faces a cone along d sees (those facing -d) and their weights, which sum to 1 so
// diagonal directions are not brighter than axial ones (P13).
void faces_seen(vec3 d, CS_OUT(ivec3) faces, CS_OUT(vec3) weights) {
    faces = ivec3(d.x > 0.0f ? FACE_NX : FACE_PX, d.y > 0.0f ? FACE_NY : FACE_PY, d.z > 0.0f ? FACE_NZ : FACE_PZ);
    vec3 a = abs(d);
    weights = a / max(a.x + a.y + a.z, 1e-8f);
}

// What a cone along d sees of a voxel through the 3 faces it sees (faces_seen: `weights`), from
// each face's light sample s0, s1, s2 in face order x, y, z (rgb radiance premultiplied by the
// shown coverage, a that coverage; cascade_types.h) and the faces' occlusions.
// Radiance: the face blend of P13 over the surfaces shown, so the light of the surfaces the cone
// meets. A face that is opaque but shows no surface (the inner side of a solid's surface voxel,
// P8) adds nothing to it: blended as black over its occlusion, it diluted the surface beside
// it, so a cone meeting a sunlit floor slab at 45 degrees saw half the floor's radiance and one
// at a grazing angle almost none (issue 12: a floor slab beside a wall, and the courtyard).
// Where the shown coverage is 0 (only inner faces in reach) the sample adds no light.
// Occlusion: a face's occlusion is the fraction of rays along its axis that cross
// a surface in the voxel, and a ray travelling a voxel along d moves |d_a| of a voxel along axis
// a, so it crosses surfaces at the rate sum_a |d_a| occlusion_a per voxel of length (what
// cone_march accumulates). A roof opaque to vertical rays is so to a diagonal cone too (rate
// |d_y| per voxel, for the 1 / |d_y| voxels it takes to cross it), where a blend of occlusions
// by |d_a| / sum |d| let up to 1 - 1 / sqrt 3 through: the leak into covered spaces. Returns
// (radiance * rate, rate), the premultiplied form the march divides back.
// The inner faces count for nothing, not for black: no floor under the shown coverage. Issue 12
// kept one (the shown coverage taken as at least half the blended occlusion) while light that
// reached a sealed room's voxels showed at full strength without it; since buried surfaces carry
// no light (cascade_light.comp) the floor is gone. Measured (courtyard 96x54 sunlit / shadowed
// floor / covered walls, leak through 2-voxel walls, 64x36): floor 0.5: 0.926 / 0.719 / 0.625,
// 0.77 %; none: 0.951 / 0.815 / 1.078, 2.5 %; none with buried surfaces dark: 0.938 / 0.778 /
// 0.819, 0.84 % with voxels half the footprint, 0.959 / 0.831 / 0.902, 0.06 % with a quarter
// (below; docs/pipeline-decisions.md).
vec4 seen_through_faces(vec3 d, vec3 weights, vec4 s0, vec4 s1, vec4 s2, vec3 occlusion) {
    float shown = weights.x * s0.w + weights.y * s1.w + weights.z * s2.w;
    vec3 premultiplied = weights.x * vec3(s0) + weights.y * vec3(s1) + weights.z * vec3(s2);
    float rate = abs(d.x) * occlusion.x + abs(d.y) * occlusion.y + abs(d.z) * occlusion.z;
    vec3 radiance = shown > 1e-4f ? premultiplied / shown : vec3(0.0f);
    return vec4(radiance * rate, rate);
}

// A cone samples the level whose voxels are an eighth to a quarter of its footprint's diameter,
// not a half to the whole of it: a trilinear sample reaches a voxel to each side, so one of voxels
// as wide as the footprint sees twice the cone's width, and with the 16 cones' aperture (the
// footprint is 1.1 x the distance) back to the cone's own start. Measured on probe:courtyard
// (issue 12): the court's floor in shadow got 0.19 of the path tracer's light with voxels of
// the footprint's size and 0.42 with half of it; the 2-voxel sealed box leaked 1.3 % and 0.15 %;
// an open floor under the sky 0.987 and 0.997. A quarter (issue 12's sixth pass) keeps a room's
// cones in the levels that resolve its walls: a level-3 voxel of a 4 m room holds a wall's
// outer face, so a cone inside saw the outside; with the shown-coverage floor gone (above) the
// sealed box (2-voxel walls) leaked 0.84 % of pixel irradiance with a half and 0.06 % with a
// quarter, its one-voxel walls 2.0 % and 0.36 % of voxel radiance (CascadesTest), and the
// courtyard's regions were 0.938 / 0.778 / 0.819 and 0.959 / 0.831 / 0.902. The cost: a wide
// cone steps one of these voxels, so twice the steps of a half: the GI frame on demo at 320x180
// went from 630 to 739 ms (median of 32 frames, llvmpipe), nearly all of it cascade-light.
#define CONE_FOOTPRINT_IN_VOXELS 4.0f

// Level for a cone footprint of diameter `diameter` at p: the finest level >= min_level whose
// voxels are at most diameter / CONE_FOOTPRINT_IN_VOXELS and that contains p (one voxel of
// margin), or -1 once the cone has left the top level (P16: clamped to the top cascade, then
// the cone ends).
int level_for_footprint(vec3 p, float diameter, int min_level) {
    int l = max(min_level,
                int(floor(log2(max(diameter / (CONE_FOOTPRINT_IN_VOXELS * level_voxel(0)), 1.0f)) * cascade.bounce.z)));
    l = min(l, cascade_count() - 1);  // P16: a footprint wider than the top level's voxels samples the top level
    for (; l < cascade_count(); ++l)
        if (cascade.levels[l].min_index.w != 0 && inside_level(l, p, 1.0f)) return l;
    return -1;
}

#endif
