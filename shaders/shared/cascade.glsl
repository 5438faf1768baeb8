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
// each face's (premultiplied radiance, occlusion) sample s0, s1, s2 in face order x, y, z.
// Radiance: the face blend of P13, premultiplied radiance over occlusion, so the light of the
// covered part. Opacity: each face's occlusion is what blocks rays along its axis, and a
// diagonal ray crosses the blockers of every axis it moves along, so the transmittances
// multiply with exponents |d_a| (optical depths add): a roof opaque only to vertical rays is
// opaque to a diagonal cone too, where a blend of occlusions would let half through (the
// leak into covered spaces). Returns (radiance * opacity, opacity): premultiplied again by the
// opacity the march composites with.
vec4 seen_through_faces(vec3 d, vec3 weights, vec4 s0, vec4 s1, vec4 s2) {
    float occlusion = weights.x * s0.w + weights.y * s1.w + weights.z * s2.w;
    vec3 premultiplied = weights.x * vec3(s0) + weights.y * vec3(s1) + weights.z * vec3(s2);
    // Clamped so pow() never sees 0^0 (an axis the cone does not move along).
    float transmittance = pow(clamp(1.0f - s0.w, 1e-4f, 1.0f), abs(d.x)) *
                          pow(clamp(1.0f - s1.w, 1e-4f, 1.0f), abs(d.y)) *
                          pow(clamp(1.0f - s2.w, 1e-4f, 1.0f), abs(d.z));
    float opacity = 1.0f - transmittance;
    vec3 radiance = occlusion > 1e-4f ? premultiplied / occlusion : vec3(0.0f);
    return vec4(radiance * opacity, opacity);
}

// Level whose voxels match a cone footprint of diameter `diameter` at p: the finest level
// >= min_level that contains p (one voxel of margin), or -1 once the cone has left the top
// level (P16: clamped to the top cascade, then the cone ends).
int level_for_footprint(vec3 p, float diameter, int min_level) {
    int l = max(min_level, int(floor(log2(max(diameter / level_voxel(0), 1.0f)) * cascade.bounce.z)));
    l = min(l, cascade_count() - 1);  // P16: a footprint wider than the top level's voxels samples the top level
    for (; l < cascade_count(); ++l)
        if (cascade.levels[l].min_index.w != 0 && inside_level(l, p, 1.0f)) return l;
    return -1;
}

// Opacity of a sample taken over half a voxel (every trace steps half a voxel of the level it
// samples) from a voxel whose opacity across its whole width is a: 1 - (1 - a)^(1/2).
float opacity_for_half_voxel_step(float a) {
    return 1.0f - sqrt(clamp(1.0f - a, 0.0f, 1.0f));
}

#endif
