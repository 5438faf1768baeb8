#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `ssdo` (P19): screen-space directional occlusion as 2-band SH. Per texel of the occlusion
// array (the G-buffer sample at its footprint's centre), ssdo.samples directions over the
// hemisphere, in pairs opposite in azimuth (so an open plane's bent normal is its normal
// exactly), each marched 4 steps out to ssdo.radius against the depth buffer: a step behind the
// visible surface (by less than the radius) is occluded. The visible directions project onto
// SH; the SH becomes a visibility cap (sh_visibility.glsl), and its overlap with each of the 16
// trace cones, relative to the open hemisphere's, goes into layer i of the array.
// P25's curvature metric (ssdo-curvature): the larger of the SSDO's occluded fraction of the
// hemisphere and the normals' turn to the 4 neighbours one texel away (1 - cos), 1 across a
// depth step of over 5 % or at the sky; 0 on an open plane.
// P23's screen-space thickness (ssdo-thickness, with ssdo.thickness): see surface_thickness.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/common.glsl"
#include "shared/sh_visibility.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D out_sh;
layout(set = 0, binding = 5, r8) uniform writeonly image2DArray out_occlusion;
layout(set = 0, binding = 6, r8) uniform writeonly image2D out_curvature;
layout(set = 0, binding = 7, r32f) uniform writeonly image2D out_thickness;
layout(push_constant) uniform Push { OcclusionPush push; };

const int SSDO_STEPS = 4;
const int THICKNESS_AZIMUTHS = 8;
const int THICKNESS_STEPS = 6;
const int THICKNESS_BISECTIONS = 4;
// The thickness directions dip this far below the tangent plane (sin 15 degrees, cos 15 degrees),
// so on a surface with nothing beside it every sample stays under the surface.
const float THICKNESS_DIP_SIN = 0.258819;
const float THICKNESS_DIP_COS = 0.965926;

// Interleaved gradient noise (Jimenez 2014): a per-pixel rotation of the direction set.
float pixel_noise(ivec2 p) { return fract(52.9829189 * fract(0.06711056 * float(p.x) + 0.00583715 * float(p.y))); }

// 1 when the segment from p along d out to `radius` stays in front of the depth buffer. Step s
// of SSDO_STEPS lies at (s + jitter) / (SSDO_STEPS - 1 + jitter) of the radius, jitter in
// (0, 1]: the last step at the radius itself, so the SSDO sees as far as ssdo.radius says, and
// the ones before it jittered per pixel and direction.
float direction_open(vec3 p, vec3 d, float radius, float jitter) {
    vec2 size = vec2(frame.frame_info.xy);
    for (int s = 0; s < SSDO_STEPS; ++s) {
        vec3 q = p + d * (radius * (float(s) + jitter) / (float(SSDO_STEPS - 1) + jitter));
        vec4 clip = frame.view_proj * vec4(q, 1.0);
        if (clip.w <= 0.0) return 1.0;
        vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
        if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, vec2(1.0)))) return 1.0;  // off screen: unknown, open
        ivec2 pixel = ivec2(uv * size);
        float depth = texelFetch(gbuffer_depth, pixel, 0).r;
        if (depth >= 1.0) continue;  // sky
        vec3 seen = reconstruct_world_position(pixel, size, depth, frame.inv_view_proj);
        float behind = length(q - frame.camera_position.xyz) - length(seen - frame.camera_position.xyz);
        if (behind > 0.02 * radius && behind < radius) return 0.0;
    }
    return 1.0;
}

// True when the camera sees the point q: it is in front of the depth buffer (by at least `slack`)
// or against the sky, so it lies outside every object. Off screen or behind the camera it is
// unknown, and counted as not seen (the thickness then stays thick).
bool seen_by_camera(vec3 q, float slack) {
    vec2 size = vec2(frame.frame_info.xy);
    vec4 clip = frame.view_proj * vec4(q, 1.0);
    if (clip.w <= 0.0) return false;
    vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, vec2(1.0)))) return false;
    ivec2 pixel = ivec2(uv * size);
    float depth = texelFetch(gbuffer_depth, pixel, 0).r;
    if (depth >= 1.0) return true;  // sky
    vec3 seen = reconstruct_world_position(pixel, size, depth, frame.inv_view_proj);
    return length(q - frame.camera_position.xyz) < length(seen - frame.camera_position.xyz) - slack;
}

// P23's screen-space thickness, metres: twice the distance from p to the nearest way out of its
// object that the depth buffer shows. THICKNESS_AZIMUTHS directions around the normal, each
// dipping 15 degrees under the tangent plane, are marched from just under the surface out to
// ssdo.radius; the first sample the camera sees (seen_by_camera) has left the object, and
// THICKNESS_BISECTIONS halvings place that exit. Twice the smallest exit's tangential distance
// is the object's width there (a pole's diameter at its centre line, less towards its
// silhouette); no exit within the radius gives 2 ssdo.radius, "thick". One depth layer cannot
// see through a sheet seen face on, so such a sheet reads thick.
float surface_thickness(vec3 p, vec3 n, vec3 t, vec3 b, float radius, float noise) {
    float inset = 0.02 * radius;
    vec3 origin = p - n * inset;
    float nearest = radius;
    for (int k = 0; k < THICKNESS_AZIMUTHS; ++k) {
        float a = 2.0 * PI * (float(k) + noise) / float(THICKNESS_AZIMUTHS);
        vec3 d = (t * cos(a) + b * sin(a)) * THICKNESS_DIP_COS - n * THICKNESS_DIP_SIN;
        float inside = 0.0;  // the farthest distance known to be inside
        for (int s = 1; s <= THICKNESS_STEPS; ++s) {
            if (inside * THICKNESS_DIP_COS >= nearest) break;  // cannot beat the nearest exit
            float at = radius * float(s) / float(THICKNESS_STEPS);
            if (seen_by_camera(origin + d * at, 0.5 * inset)) {
                float outside = at;
                for (int h = 0; h < THICKNESS_BISECTIONS; ++h) {
                    float mid = 0.5 * (inside + outside);
                    if (seen_by_camera(origin + d * mid, 0.5 * inset)) outside = mid; else inside = mid;
                }
                nearest = min(nearest, 0.5 * (inside + outside) * THICKNESS_DIP_COS);
                break;
            }
            inside = at;
        }
    }
    return 2.0 * nearest;
}

float curvature_metric(ivec2 full, int step, vec3 n, vec3 p, float occluded) {
    ivec2 size = ivec2(frame.frame_info.xy);
    float distance = length(p - frame.camera_position.xyz);
    float k = occluded;
    const ivec2 offsets[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
    for (int j = 0; j < 4; ++j) {
        ivec2 o = clamp(full + offsets[j] * step, ivec2(0), size - 1);
        vec4 nn = texelFetch(gbuffer_normal, o, 0);
        if (nn.w == 0.0) return 1.0;  // a silhouette against the sky
        vec3 po = reconstruct_world_position(o, vec2(size), texelFetch(gbuffer_depth, o, 0).r, frame.inv_view_proj);
        if (abs(length(po - frame.camera_position.xyz) - distance) > 0.05 * distance) return 1.0;  // a depth step
        k = max(k, 1.0 - dot(n, normalize(nn.xyz)));
    }
    return clamp(k, 0.0, 1.0);
}

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(q), push.size.xy))) return;
    int scale = int(push.size.z);
    ivec2 full = min(q * scale + scale / 2, ivec2(frame.frame_info.xy) - 1);
    vec4 normal = texelFetch(gbuffer_normal, full, 0);
    if (normal.w == 0.0) {
        imageStore(out_sh, q, vec4(0.0));
        imageStore(out_curvature, q, vec4(1.0));
        imageStore(out_thickness, q, vec4(0.0));  // no surface
        for (int i = 0; i < CASCADE_DIRECTIONS; ++i) imageStore(out_occlusion, ivec3(q, i), vec4(1.0));
        return;
    }
    vec3 n = normalize(normal.xyz);
    vec3 p = reconstruct_world_position(full, vec2(frame.frame_info.xy), texelFetch(gbuffer_depth, full, 0).r,
                                        frame.inv_view_proj);
    float radius = push.params.x;
    vec4 sh = sh2_cap(n, 0.0);  // open hemisphere
    vec3 t = normalize(abs(n.y) < 0.9 ? cross(n, vec3(0, 1, 0)) : cross(n, vec3(1, 0, 0)));
    vec3 b = cross(n, t);
    float noise = pixel_noise(full);
    if ((push.size.w & OCCLUSION_SSDO) != 0u) {
        int pairs = max(int(push.params.y) / 2, 1);
        vec3 origin = p + n * (0.02 * radius);
        sh = vec4(0.0);
        for (int j = 0; j < pairs; ++j) {
            float cos_t = 1.0 - (float(j) + 0.5) / float(pairs);  // even in solid angle
            float sin_t = sqrt(max(1.0 - cos_t * cos_t, 0.0));
            float phi = 2.0 * PI * noise + 2.39996323 * float(j);  // golden angle between rings
            for (int side = 0; side < 2; ++side) {
                float a = phi + PI * float(side);
                vec3 d = t * (cos(a) * sin_t) + b * (sin(a) * sin_t) + n * cos_t;
                sh += direction_open(origin, d, radius, 1.0 - fract(noise + 0.618 * float(j))) * sh2_basis(d);
            }
        }
        sh *= 2.0 * PI / float(2 * pairs);  // each direction stands for 2 pi / N sr
    }
    VisibilityCap cap = sh2_visibility_cap(sh, n);
    float cos_cone = inversesqrt(1.0 + cascade.cone.x * cascade.cone.x);
    // The SSDO occludes the cones only with ssdo.enabled; gathered for P25's metric alone, it
    // leaves them open.
    float strength = (push.size.w & OCCLUSION_SSDO_CONES) != 0u ? push.params.z : 0.0;
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        float v = cone_visibility_from_cap(cap, n, cascade.directions[i].xyz, cos_cone);
        imageStore(out_occlusion, ivec3(q, i), vec4(mix(1.0, v, strength)));
    }
    imageStore(out_sh, q, sh);
    float thickness = 2.0 * radius;
    if ((push.size.w & OCCLUSION_THICKNESS) != 0u) thickness = surface_thickness(p, n, t, b, radius, noise);
    imageStore(out_thickness, q, vec4(thickness));
    float occluded = 1.0 - clamp(sh2_visible_solid_angle(sh) / (2.0 * PI), 0.0, 1.0);
    imageStore(out_curvature, q, vec4(curvature_metric(full, scale, n, p, occluded)));
}
