#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-propagate` (P12): filters the finer level's light up into the next level. Each
// voxel of level l+1 that lies wholly inside level l takes the mean of level l's light at the
// 8 points of a 2x2x2 grid inside it (trilinear fetches, so any cascades.ratio works), for the
// Direct, Bounce and Bounce-Bounce textures. The finer level's answer replaces the coarse one.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) uniform sampler3D fine_direct;  // same images as below, GENERAL layout
layout(set = 0, binding = 2) uniform sampler3D fine_bounce;
layout(set = 0, binding = 3) uniform sampler3D fine_bounce_bounce;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image3D out_direct;
layout(set = 0, binding = 5, rgba16f) uniform writeonly image3D out_bounce;
layout(set = 0, binding = 6, rgba16f) uniform writeonly image3D out_bounce_bounce;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

void main() {
    int r = cascade_resolution();
    int fine = push.level.x;
    int coarse = fine + 1;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r))) || coarse >= cascade_count()) return;
    float s = level_voxel(coarse);
    vec3 lo = level_origin(coarse) + vec3(v) * s;
    vec3 c_lo = level_coord(fine, lo), c_hi = level_coord(fine, lo + vec3(s));
    if (any(lessThan(c_lo, vec3(0.0))) || any(greaterThan(c_hi, vec3(float(r))))) return;  // not wholly inside
    for (int f = 0; f < 6; ++f) {
        vec3 d = vec3(0.0), b = vec3(0.0), bb = vec3(0.0);
        for (int z = 0; z < 2; ++z)
            for (int y = 0; y < 2; ++y)
                for (int x = 0; x < 2; ++x) {
                    vec3 q = lo + (vec3(x, y, z) + 0.5) * 0.5 * s;
                    vec3 uvw = cascade_uvw(f, 6, fine, level_coord(fine, q));
                    d += textureLod(fine_direct, uvw, 0.0).rgb;
                    b += textureLod(fine_bounce, uvw, 0.0).rgb;
                    bb += textureLod(fine_bounce_bounce, uvw, 0.0).rgb;
                }
        ivec3 t = cascade_texel(f, coarse, v);
        imageStore(out_direct, t, vec4(d / 8.0, 0.0));
        imageStore(out_bounce, t, vec4(b / 8.0, 0.0));
        imageStore(out_bounce_bounce, t, vec4(bb / 8.0, 0.0));
    }
}
