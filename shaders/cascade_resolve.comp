#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-voxelize`, step 3 (P2, P4, P8): turns the accumulators into the level's
// anisotropic attribute voxels.
//  - surface voxels (crossed by some sample ray): per face the normal-weighted albedo,
//    emission and normal of the surfaces the face shows; faces no surface faces stay black, so
//    no light leaves through a wall's back;
//  - solid voxels (winding > 0 at the centre for most samples of some axis: spans between
//    surfaces): opaque; black, except the first inner layer, which takes the attributes of
//    the surface voxel next to it (P8);
//  - occlusion per face: 1 if solid, else the fraction of that axis' 16 samples that crossed
//    a surface facing the face's way in the voxel: a surface occludes what looks at its front;
//  - Input Light (P9): the emission per face, premultiplied by its shown coverage.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1, r32i) uniform readonly iimage3D accum;
layout(set = 0, binding = 2, r32i) uniform readonly iimage3D winding;
layout(set = 0, binding = 3, rgba8) uniform writeonly image3D out_albedo;  // [0, 1], 1/255 steps
layout(set = 0, binding = 4, rgba16f) uniform writeonly image3D out_normal;
layout(set = 0, binding = 5, rg16f) uniform writeonly image3D out_occlusion;
layout(set = 0, binding = 6, rgba16f) uniform writeonly image3D out_input;  // P9 Input Light
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"
#include "shared/voxel_accum.glsl"

int channel(ivec3 v, int c) { return imageLoad(accum, accum_texel(v, c)).x; }

bool is_surface(ivec3 v) {
    int crossings = 0;
    for (int f = 0; f < 6; ++f) crossings += channel(v, ACCUM_COUNT + f);
    return crossings > 0;
}

// Fraction of the 4x4 samples of axis `axis` whose winding number at voxel v's centre is > 0.
float inside_fraction(ivec3 v, int axis) {
    int r = cascade_resolution();
    ivec3 a = axis == 0 ? ivec3(v.y, v.z, v.x) : (axis == 1 ? ivec3(v.z, v.x, v.y) : v);  // (u, v, depth)
    int inside = 0;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) inside += imageLoad(winding, ivec3(a.x * 4 + x, a.y * 4 + y, axis * r + a.z)).x > 0 ? 1 : 0;
    return float(inside) / 16.0;
}

// Normal-weighted albedo (rgb; .w 1 where some surface faces f, else 0), emission and normal
// (unit; 0 where none) of face f of surface voxel v.
void face_attributes(ivec3 v, int f, out vec4 albedo, out vec3 emission, out vec3 normal) {
    int base = ACCUM_FACE + f * ACCUM_FACE_STRIDE;
    float w = float(channel(v, base)) / ACCUM_FIX;
    albedo = vec4(0.0);
    emission = vec3(0.0);
    normal = vec3(0.0);
    if (w <= 0.0) return;
    for (int c = 0; c < 3; ++c) {
        albedo[c] = float(channel(v, base + 1 + c)) / ACCUM_FIX / w;
        emission[c] = float(channel(v, base + 4 + c)) / ACCUM_FIX_EMISSION / w;
        normal[c] = float(channel(v, base + 7 + c));
    }
    normal = length(normal) > 0.0 ? normalize(normal) : vec3(0.0);
    albedo.w = 1.0;
}

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;

    bool surface = is_surface(v);
    float inside = max(inside_fraction(v, 0), max(inside_fraction(v, 1), inside_fraction(v, 2)));
    bool solid = inside >= 0.5;

    // normal.w: 1 surface voxel, 0.5 solid interior, 0 empty. normal.xyz: per face, the mean
    // normal of the surfaces that face shows (those whose normal is within 90 degrees of it),
    // which is the normal the light pass lights the face with; 0 where no surface faces it.
    float kind = surface ? 1.0 : (solid ? 0.5 : 0.0);

    for (int f = 0; f < 6; ++f) {
        vec4 albedo;
        vec3 emission, face_normal;
        face_attributes(v, f, albedo, emission, face_normal);
        if (!surface && solid) {
            // First inner layer (P8): the surface voxel on face f's side lends its face value.
            ivec3 nb = v + ivec3(face_dir(f));
            if (all(greaterThanEqual(nb, ivec3(0))) && all(lessThan(nb, ivec3(r))) && is_surface(nb))
                face_attributes(nb, f, albedo, emission, face_normal);
        }
        vec4 normal = vec4(face_normal, kind);
        float coverage = min(1.0, float(channel(v, ACCUM_COUNT + f)) / 16.0);
        float occlusion = solid ? 1.0 : coverage;
        // The part of it that is a surface the face shows (cascade_types.h): where the face
        // shows one, all of it; the inner side of a solid shows none (the first inner layer
        // shows the surface lent to it, whose light cascade-light-fill lends it too).
        float shown = dot(face_normal, face_normal) > 0.25 ? occlusion : 0.0;
        ivec3 t = cascade_texel(f, l, v);
        imageStore(out_albedo, t, albedo);
        imageStore(out_normal, t, normal);
        imageStore(out_occlusion, t, vec4(occlusion, shown, 0.0, 0.0));
        // P9 Input Light: the radiance the face emits by itself, premultiplied by its shown
        // coverage and that coverage in alpha, like every light texture (cascade_types.h). Point
        // lights are not injected: the light pass lights surface voxels by them through shadow
        // cones (docs/pipeline-decisions.md).
        imageStore(out_input, t, vec4(shown * emission, shown));
    }
}
