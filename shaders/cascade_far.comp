#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-far` (P14): two cones traced along the same direction from nearby points take
// ever more similar samples further out, so the far part of every cone is traced once per
// voxel and direction and stored: from `cascades.far_split` voxels of the level to the end.
// rgb = radiance gathered by the far part (sky included where it escapes), a = its opacity.
#include "shared/cascade_types.h"
// The counting variant (shared/fetch_count.glsl) counts every 3D sample.
#define FETCH_COUNT_BINDING 3
#include "shared/fetch_count.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) uniform sampler3D precombined;
layout(set = 0, binding = 2, rgba16f) uniform writeonly image3D out_far;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"
#include "shared/cone_trace.glsl"

ConeFetch cone_fetch(int what, ConeRay ray, ConeStep at) {  // CONE_FETCH_PRECOMBINED only
    vec4 s = COUNTED(textureLod(precombined, cascade_uvw(ray.direction_index, CASCADE_DIRECTIONS, at.level, at.coord), 0.0));
    ConeFetch f = cone_fetch_occlusion(s.a);
    f.radiance = s.rgb;
    return f;
}

void trace_far() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID.xy, int(gl_GlobalInvocationID.z) % r);
    int dir = int(gl_GlobalInvocationID.z) / r;
    if (any(greaterThanEqual(v.xy, ivec2(r))) || dir >= CASCADE_DIRECTIONS) return;
    float split = cascade.cone.z * level_voxel(l);
    vec3 origin = voxel_centre(l, v);
    ConeResult far = cone_march(cone_ray(origin, cascade.directions[dir].xyz, dir, cascade.cone.x, l, split, cascade.cone.w),
                                CONE_FETCH_PRECOMBINED);
    if (far.escaped) far.radiance += (1.0 - far.opacity) * cascade.sky_radiance.rgb;
    imageStore(out_far, cascade_texel(dir, l, v), vec4(far.radiance, far.opacity));
}

void main() {
    trace_far();
    fetch_count_flush();
}
