#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-light` (P9, P10, P11, P16): one step of light transport inside the cascades.
// From every surface voxel of the level, 16 cones (the P15 directions, covering the sphere)
// march through the cascades, each sample blending the 3 faces it sees, and return several
// results from one trace (P10): the Input Light they gather (plus the sky where they escape),
// the Direct Light and the Bounce Light of the previous step. A sun cone gives the sun's
// visibility. Per face f, with irradiance E = pi * sum_i w_i L_i / sum_i w_i, w_i = max(0, d_i . f):
//   direct       = albedo / pi * (E_sun + E[input + sky])
//   bounce       = albedo / pi * E[direct]            (first bounce)
//   second       = albedo / pi * E[bounce]            (second bounce)
//   boost        = min(scale * max(second - bounce, 0), limit * second)   (P11)
//   bounce-bounce= input + direct + bounce + second + boost
// Everything read is last step's (the `*_current` textures); results go to `*_next` and are
// copied back afterwards, so a step never reads its own output (P10: no feedback).
#include "shared/cascade_types.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 1) uniform sampler3D tex_occlusion;
layout(set = 0, binding = 2) uniform sampler3D tex_input;
layout(set = 0, binding = 3) uniform sampler3D tex_direct;
layout(set = 0, binding = 4) uniform sampler3D tex_bounce;
layout(set = 0, binding = 5) uniform sampler3D tex_albedo;
layout(set = 0, binding = 6) uniform sampler3D tex_normal;
layout(set = 0, binding = 7, rgba16f) uniform writeonly image3D out_direct;
layout(set = 0, binding = 8, rgba16f) uniform writeonly image3D out_bounce;
layout(set = 0, binding = 9, rgba16f) uniform writeonly image3D out_bounce_bounce;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

const float PI = 3.14159265358979;

struct ConeResult {
    vec3 input_light;  // gathered Input Light, plus sky radiance times what is left of the cone
    vec3 direct;
    vec3 bounce;
    float transmittance;
};

ConeResult trace(vec3 origin, vec3 d, float tan_half, int start_level, float start_distance) {
    ConeResult res;
    res.input_light = vec3(0.0);
    res.direct = vec3(0.0);
    res.bounce = vec3(0.0);
    float transmittance = 1.0;
    ivec3 faces;
    vec3 weights;
    faces_seen(d, faces, weights);
    float t = start_distance;
    float max_distance = cascade.cone.w;
    bool escaped = false;
    for (int step = 0; step < 256 && transmittance > 0.01; ++step) {
        vec3 p = origin + d * t;
        float diameter = max(2.0 * t * tan_half, level_voxel(start_level));
        int l = level_for_footprint(p, diameter, start_level);
        if (l < 0 || t > max_distance) {  // P16: past the top cascade the cone ends in the sky
            escaped = true;
            break;
        }
        float voxel = level_voxel(l);
        // Half a voxel of the level sampled: where the footprint outgrows the top level (P16) a
        // longer step would jump over walls one voxel thick.
        float step_length = 0.5 * voxel;
        vec3 c = level_coord(l, p);
        float occ = 0.0;
        vec3 inp = vec3(0.0), dir = vec3(0.0), bnc = vec3(0.0);
        for (int a = 0; a < 3; ++a) {
            vec3 uvw = cascade_uvw(faces[a], 6, l, c);
            occ += weights[a] * textureLod(tex_occlusion, uvw, 0.0).r;
            inp += weights[a] * textureLod(tex_input, uvw, 0.0).rgb;
            dir += weights[a] * textureLod(tex_direct, uvw, 0.0).rgb;
            bnc += weights[a] * textureLod(tex_bounce, uvw, 0.0).rgb;
        }
        float alpha = opacity_for_half_voxel_step(occ);
        // Radiance of a partly covered voxel is the covered part's: weight it by alpha / occ.
        float k = occ > 1e-4 ? transmittance * alpha / occ : 0.0;
        res.input_light += k * inp;
        res.direct += k * dir;
        res.bounce += k * bnc;
        transmittance *= 1.0 - alpha;
        t += step_length;
    }
    if (escaped) res.input_light += transmittance * cascade.sky_radiance.rgb;
    res.transmittance = transmittance;
    return res;
}

void main() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    vec3 c = vec3(v) + 0.5;
    float surface = textureLod(tex_normal, cascade_uvw(0, 6, l, c), 0.0).w;
    if (surface < 1.0) {  // only surface voxels carry light
        for (int f = 0; f < 6; ++f) {
            ivec3 t = cascade_texel(f, l, v);
            imageStore(out_direct, t, vec4(0.0));
            imageStore(out_bounce, t, vec4(0.0));
            imageStore(out_bounce_bounce, t, vec4(0.0));
        }
        return;
    }
    vec3 p = voxel_centre(l, v);
    float voxel = level_voxel(l);
    // Cones start one voxel out so a voxel does not shadow itself.
    float start = cascade.cone.y * voxel;

    vec3 gathered_input[CASCADE_DIRECTIONS];
    vec3 gathered_direct[CASCADE_DIRECTIONS];
    vec3 gathered_bounce[CASCADE_DIRECTIONS];
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        ConeResult cone = trace(p, cascade.directions[i].xyz, cascade.cone.x, l, start);
        gathered_input[i] = cone.input_light;
        gathered_direct[i] = cone.direct;
        gathered_bounce[i] = cone.bounce;
    }
    float sun_visibility = 0.0;
    if (cascade.sun_direction.w > 0.0)
        sun_visibility = trace(p, cascade.sun_direction.xyz, 0.05, l, start).transmittance;

    for (int f = 0; f < 6; ++f) {
        vec3 n = face_dir(f);
        ivec3 t = cascade_texel(f, l, v);
        vec3 albedo = textureLod(tex_albedo, cascade_uvw(f, 6, l, c), 0.0).rgb;
        vec3 own_input = textureLod(tex_input, cascade_uvw(f, 6, l, c), 0.0).rgb;
        vec3 e_input = vec3(0.0), e_direct = vec3(0.0), e_bounce = vec3(0.0);
        float wsum = 0.0;
        for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
            float w = max(dot(cascade.directions[i].xyz, n), 0.0);
            wsum += w;
            e_input += w * gathered_input[i];
            e_direct += w * gathered_direct[i];
            e_bounce += w * gathered_bounce[i];
        }
        float norm = wsum > 0.0 ? PI / wsum : 0.0;
        vec3 e_sun = cascade.sun_irradiance.rgb * sun_visibility * max(dot(n, cascade.sun_direction.xyz), 0.0);
        vec3 direct = albedo / PI * (e_sun + e_input * norm);
        vec3 bounce = albedo / PI * (e_direct * norm);
        vec3 second = albedo / PI * (e_bounce * norm);
        vec3 boost = min(cascade.bounce.x * max(second - bounce, vec3(0.0)), cascade.bounce.y * second);
        imageStore(out_direct, t, vec4(direct, 0.0));
        imageStore(out_bounce, t, vec4(bounce, 0.0));
        imageStore(out_bounce_bounce, t, vec4(own_input + direct + bounce + second + boost, 0.0));
    }
}
