#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-propagate` (P12): filters the finer level's light up into the next level. Each
// voxel of level l+1 that lies wholly inside level l takes level l's light at the 8 points of a
// 2x2x2 grid inside it (trilinear fetches, so any cascades.ratio works), for the Direct, Bounce
// and Bounce-Bounce textures. The light is premultiplied by occlusion (cascade_types.h), so per
// face f the two points of each column along f's axis are composited front to back as a cone
// looking at face f sees them (front + (1 - front occlusion) * back), and the 4 columns are
// averaged: a one-voxel emitter keeps its power in every level instead of halving per level.
// The shown coverage in alpha (cascade_types.h) is composited alike, so the coarse voxel's
// light over its coverage is still the radiance of the surfaces its columns meet first.
// The finer level's answer replaces the coarse one.
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) uniform sampler3D fine_direct;  // same images as below, GENERAL layout
layout(set = 0, binding = 2) uniform sampler3D fine_bounce;
layout(set = 0, binding = 3) uniform sampler3D fine_bounce_bounce;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image3D out_direct;
layout(set = 0, binding = 5, rgba16f) uniform writeonly image3D out_bounce;
layout(set = 0, binding = 6, rgba16f) uniform writeonly image3D out_bounce_bounce;
layout(set = 0, binding = 7) uniform sampler3D fine_occlusion;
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
        int axis = f / 2;
        int front = (f % 2 == 0) ? 1 : 0;  // the half of the column on face f's side
        vec4 d = vec4(0.0), b = vec4(0.0), bb = vec4(0.0);
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
                vec3 uvw[2];
                for (int k = 0; k < 2; ++k) {
                    vec3 g;  // grid index: k along the axis, (i, j) across it
                    g[axis] = float(k == 0 ? front : 1 - front);
                    g[(axis + 1) % 3] = float(i);
                    g[(axis + 2) % 3] = float(j);
                    uvw[k] = cascade_uvw(f, 6, fine, level_coord(fine, lo + (g + 0.5) * 0.5 * s));
                }
                float through = 1.0 - textureLod(fine_occlusion, uvw[0], 0.0).r;
                d += textureLod(fine_direct, uvw[0], 0.0) + through * textureLod(fine_direct, uvw[1], 0.0);
                b += textureLod(fine_bounce, uvw[0], 0.0) + through * textureLod(fine_bounce, uvw[1], 0.0);
                bb += textureLod(fine_bounce_bounce, uvw[0], 0.0) + through * textureLod(fine_bounce_bounce, uvw[1], 0.0);
            }
        ivec3 t = cascade_texel(f, coarse, v);
        imageStore(out_direct, t, d / 4.0);
        imageStore(out_bounce, t, b / 4.0);
        imageStore(out_bounce_bounce, t, bb / 4.0);
    }
}
