#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `cascade-light` (P9, P10, P11, P16): one step of light transport inside the cascades.
// From every surface voxel of the level, 16 cones (the P15 directions, covering the sphere)
// march through the cascades, each sample seeing the 3 faces it faces, and return several
// results from one trace (P10): the Input Light they gather (plus the sky where they escape),
// the Direct Light and the Bounce Light of the previous step. One narrow cone each towards the
// sun, every point light and every emitter cluster gives their shadowed irradiance
// (direct_light.glsl; point lights are lit here, not injected, so walls shadow them; where the
// emissive surfaces are lights, E[input] and the voxel's own emission are left out). Per face f, with irradiance
// E = pi * sum_i w_i L_i / sum_i w_i, w_i = max(0, d_i . f):
//   direct       = albedo / pi * (E_sun + E_points + E_emitters + E[input + sky])
//   bounce       = albedo / pi * E[direct]            (first bounce)
//   second       = albedo / pi * E[bounce]            (second bounce)
//   boost        = min(scale * max(second - bounce, 0), limit * second)   (P11)
//   bounce-bounce= input + direct + bounce + second + boost              (bounce.infinite off: the talk)
//   bounce-bounce= input + albedo / pi * (E_sun + E_points + E_emitters + E[sky + bounce-bounce])
//                                                                        (bounce.infinite on)
// With bounce.infinite, Bounce-Bounce is a radiosity iteration across steps: each update of
// the level adds one more bounce, converging to all of them (docs/pipeline-decisions.md).
// Stored premultiplied by the face's shown coverage, which alpha holds (cascade_types.h). Everything read is last
// step's (the `*_current` textures); results go to `*_next` and are copied back afterwards, so
// a step never reads its own output (P10: no feedback).
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
// The counting variant (shared/fetch_count.glsl) counts every 3D sample.
#define FETCH_COUNT_BINDING 15
#include "shared/fetch_count.glsl"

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
layout(set = 0, binding = 10) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 11) readonly buffer Lights { GpuPointLight lights[]; };
layout(set = 0, binding = 12) readonly buffer EmitterClusters { uvec4 emitter_header; GpuEmitterCluster emitter_clusters[]; };
layout(set = 0, binding = 13) readonly buffer EmitterTriangles { GpuEmitterTriangle emitter_triangles[]; };
layout(set = 0, binding = 14) uniform sampler3D tex_bounce_bounce;
layout(push_constant) uniform Push { CascadePush push; };

#include "shared/cascade.glsl"

const float PI = 3.14159265358979;

#include "shared/cone_trace.glsl"
// P22: the particles' occlusion volume shadows the voxels' sun cone (16: constants, 17: texture).
#define PARTICLE_VOLUME_BINDING 16
#include "shared/particle_volume.glsl"
#include "shared/direct_light.glsl"

// What the light pass's cones sample per step (cone_trace.glsl's cone_march): the 3 faces seen,
// of occlusion alone (the sun) or also of the lights the step gathers (P10).
bool gathers_bounce_bounce() { return cascade.bounce.w > 0.5; }

ConeFetch cone_fetch(int what, ConeRay ray, ConeStep at) {
    // Each light goes through seen_through_faces() with the same occlusion; the returned
    // opacity is the same for all.
    vec4 si[3], sd[3], sb[3], sbb[3];
    vec3 occlusion;
    for (int a = 0; a < 3; ++a) {
        vec3 uvw = cascade_uvw(ray.faces[a], 6, at.level, at.coord);
        occlusion[a] = COUNTED(textureLod(tex_occlusion, uvw, 0.0)).r;
        bool light = what == CONE_FETCH_LIGHT;
        si[a] = light ? COUNTED(textureLod(tex_input, uvw, 0.0)) : vec4(0.0);
        sd[a] = light ? COUNTED(textureLod(tex_direct, uvw, 0.0)) : vec4(0.0);
        sb[a] = light ? COUNTED(textureLod(tex_bounce, uvw, 0.0)) : vec4(0.0);
        sbb[a] = light && gathers_bounce_bounce() ? COUNTED(textureLod(tex_bounce_bounce, uvw, 0.0)) : vec4(0.0);
    }
    vec4 input_seen = seen_through_faces(ray.direction, ray.face_weights, si[0], si[1], si[2], occlusion);
    ConeFetch f = cone_fetch_occlusion(input_seen.a);
    if (what == CONE_FETCH_LIGHT) {
        f.radiance = input_seen.rgb;
        f.radiance1 = seen_through_faces(ray.direction, ray.face_weights, sd[0], sd[1], sd[2], occlusion).rgb;
        f.radiance2 = seen_through_faces(ray.direction, ray.face_weights, sb[0], sb[1], sb[2], occlusion).rgb;
        if (gathers_bounce_bounce())
            f.radiance3 = seen_through_faces(ray.direction, ray.face_weights, sbb[0], sbb[1], sbb[2], occlusion).rgb;
    }
    return f;
}

// Where a cone along `d` from the surface voxel at `p` starts: half a voxel off the voxel's
// surfaces that face d, weighted by how much they face it; off their mean normal
// (`mean_offset`) when none does. A voxel that holds a wall one voxel thick shows its two sides
// on opposite faces and their mean normal is 0: from its centre, the sun cone of the sunlit side
// started inside the wall and the wall let 0.4 of the sun through (a level-1 wall 0.8 m thick
// beside a sunlit floor, issue 12).
vec3 cone_origin(vec3 p, vec3 d, vec3 lit_normal[6], bool shows[6], vec3 mean_offset, float voxel) {
    vec3 towards = vec3(0.0);
    for (int f = 0; f < 6; ++f)
        if (shows[f]) towards += max(dot(lit_normal[f], d), 0.0) * lit_normal[f];
    return p + (length(towards) > 1e-3 ? normalize(towards) * 0.5 * voxel : mean_offset);
}

void light_voxel() {
    int r = cascade_resolution();
    int l = push.level.x;
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(r)))) return;
    vec3 c = vec3(v) + 0.5;
    float surface = COUNTED(textureLod(tex_normal, cascade_uvw(0, 6, l, c), 0.0)).w;
    // Only surface voxels gather light; the first inner layer takes its surface neighbour's
    // (cascade-light-fill, after this pass), the rest stays dark.
    if (surface < 1.0) {
        for (int f = 0; f < 6; ++f) {
            ivec3 t = cascade_texel(f, push.level.z, v);  // the level's tile of the *_next scratch
            imageStore(out_direct, t, vec4(0.0));
            imageStore(out_bounce, t, vec4(0.0));
            imageStore(out_bounce_bounce, t, vec4(0.0));
        }
        return;
    }
    vec3 p = voxel_centre(l, v);
    float voxel = level_voxel(l);
    // Each face is lit as the surface it shows (a Lambertian surface's radiance is the same in
    // every direction): with that surface's normal, or, where no surface faces it, its own
    // direction (its albedo is black then). Lighting a face with its own direction would take
    // a tilted surface's irradiance over the wrong hemisphere: on the white furnace's sphere a
    // face 60 degrees off its surface's normal got half the light it should (furnace probe,
    // issue 12).
    vec3 lit_normal[6];
    bool shows[6];
    vec3 normal_sum = vec3(0.0);
    for (int f = 0; f < 6; ++f) {
        vec3 n = COUNTED(textureLod(tex_normal, cascade_uvw(f, 6, l, c), 0.0)).xyz;
        shows[f] = dot(n, n) > 0.25;
        lit_normal[f] = shows[f] ? normalize(n) : face_dir(f);
        if (shows[f]) normal_sum += lit_normal[f];
    }
    // Cones start one voxel out so a voxel does not shadow itself, from a point half a voxel off
    // its surface (as the screen trace's trace.bias, P25), so a cone that leaves at a grazing
    // angle does not run along its own surface's voxels: off the surfaces that face the cone's
    // way (cone_origin), so a voxel that holds both sides of a thin wall starts its cones on the
    // side they leave from, not at the wall's centre where the wall itself shadowed them.
    float start = cascade.cone.y * voxel;
    vec3 mean_offset = (length(normal_sum) > 1e-3 ? normalize(normal_sum) : vec3(0.0)) * 0.5 * voxel;

    // Input Light gathered (plus the sky through what is left of a cone that escapes), Direct
    // and Bounce Light of the previous step; with bounce.infinite, also the previous step's
    // Bounce-Bounce (plus the sky): everything the surfaces around send, every bounce (their
    // Bounce-Bounce holds their own emission where emitters are not lights, so Input is not
    // added to it again).
    vec3 gathered_input[CASCADE_DIRECTIONS];
    vec3 gathered_direct[CASCADE_DIRECTIONS];
    vec3 gathered_bounce[CASCADE_DIRECTIONS];
    vec3 gathered_all[CASCADE_DIRECTIONS];
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        vec3 origin = cone_origin(p, cascade.directions[i].xyz, lit_normal, shows, mean_offset, voxel);
        ConeResult cone = cone_march(cone_ray(origin, cascade.directions[i].xyz, i, cascade.cone.x, l, start, cascade.cone.w),
                                     CONE_FETCH_LIGHT);
        // Emitters that are lights come in below, each through its own cone: their voxels' Input
        // is not gathered too.
        vec3 sky = cone.escaped ? cone.transmittance * cascade.sky_radiance.rgb : vec3(0.0);
        gathered_input[i] = (emitters_are_lights() ? vec3(0.0) : cone.radiance) + sky;
        gathered_direct[i] = cone.radiance1;
        gathered_bounce[i] = cone.radiance2;
        gathered_all[i] = cone.radiance3 + sky;
    }
    // The sun and the point lights, each through one narrow cone (direct_light.glsl). A point
    // light closer than half a voxel is taken at half a voxel (it lights the voxel, not a point).
    float sun = sun_visibility(cone_origin(p, cascade.sun_direction.xyz, lit_normal, shows, mean_offset, voxel), l, start);
    vec3 e_lights[6];
    for (int f = 0; f < 6; ++f) e_lights[f] = cascade.sun_irradiance.rgb * sun * max(dot(lit_normal[f], cascade.sun_direction.xyz), 0.0);
    for (uint i = 0u; i < point_light_count(); ++i) {
        vec3 to_light = lights[i].position_radius.xyz - p;
        vec3 origin = cone_origin(p, length(to_light) > 1e-6 ? normalize(to_light) : vec3(0.0), lit_normal, shows, mean_offset, voxel);
        PointLightSeen light = point_light_seen(i, p, origin, l, start, 0.5 * voxel);
        for (int f = 0; f < 6; ++f) e_lights[f] += light.irradiance * max(dot(lit_normal[f], light.direction), 0.0);
    }
    // Emitters: nothing from a triangle that passes through the voxel (its own emitter).
    for (uint i = 0u; i < emitter_cluster_count(); ++i) {
        vec3 unshadowed[6];
        float brightest = 0.0;
        for (int f = 0; f < 6; ++f) {
            unshadowed[f] = emitter_irradiance(i, p, lit_normal[f], 0.87 * voxel);
            brightest = max(brightest, max(unshadowed[f].r, max(unshadowed[f].g, unshadowed[f].b)));
        }
        if (brightest <= 0.0) continue;
        vec3 to_cluster = emitter_clusters[i].centre_radius.xyz - p;
        vec3 origin = cone_origin(p, length(to_cluster) > 1e-6 ? normalize(to_cluster) : vec3(0.0), lit_normal, shows, mean_offset, voxel);
        float visibility = emitter_visibility(i, origin, l, start);
        for (int f = 0; f < 6; ++f) e_lights[f] += visibility * unshadowed[f];
    }

    for (int f = 0; f < 6; ++f) {
        vec3 n = lit_normal[f];
        ivec3 t = cascade_texel(f, push.level.z, v);  // the level's tile of the *_next scratch
        vec3 uvw = cascade_uvw(f, 6, l, c);
        vec3 albedo = COUNTED(textureLod(tex_albedo, uvw, 0.0)).rgb;
        // The light textures hold radiance premultiplied by the face's shown coverage (the
        // surface in the voxel is what shines), and that coverage in alpha, as Input does; so
        // the filtering of a surface voxel with the empty air beside it keeps the surface's
        // radiance (cone_march), and a solid's inner sides add no black (seen_through_faces).
        float coverage = COUNTED(textureLod(tex_occlusion, uvw, 0.0)).g;
        // A surface another surface faces across the face into the next voxel is buried (boxes
        // that touch: a wall's foot on the floor slab) or sits in a gap the level cannot
        // resolve; the cones start a voxel out, past that surface, so they would light it from
        // beyond: it sends out only what the facing surface leaves uncovered. At the level's
        // edge there is no next voxel to ask (the clamped read would be this voxel's own).
        ivec3 next = v + ivec3(face_dir(f));
        bool has_next = all(greaterThanEqual(next, ivec3(0))) && all(lessThan(next, ivec3(r)));
        float facing = shows[f] && has_next
            ? COUNTED(textureLod(tex_occlusion, cascade_uvw(f ^ 1, 6, l, vec3(next) + 0.5), 0.0)).g : 0.0;
        float open_fraction = 1.0 - clamp(facing, 0.0, 1.0);
        // Its own emission, unless emitters are lights (then the pixel adds it directly).
        vec3 own_input = emitters_are_lights() ? vec3(0.0) : COUNTED(textureLod(tex_input, uvw, 0.0)).rgb;
        vec3 e_input = vec3(0.0), e_direct = vec3(0.0), e_bounce = vec3(0.0), e_all = vec3(0.0);
        float wsum = 0.0;
        for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
            float w = max(dot(cascade.directions[i].xyz, n), 0.0);
            wsum += w;
            e_input += w * gathered_input[i];
            e_direct += w * gathered_direct[i];
            e_bounce += w * gathered_bounce[i];
            e_all += w * gathered_all[i];
        }
        float norm = wsum > 0.0 ? PI / wsum : 0.0;
        vec3 direct = albedo / PI * (e_lights[f] + e_input * norm);
        vec3 bounce = albedo / PI * (e_direct * norm);
        vec3 second = albedo / PI * (e_bounce * norm);
        vec3 every_bounce;
        if (gathers_bounce_bounce()) {
            every_bounce = albedo / PI * (e_lights[f] + e_all * norm);
        } else {
            vec3 boost = min(cascade.bounce.x * max(second - bounce, vec3(0.0)), cascade.bounce.y * second);
            every_bounce = direct + bounce + second + boost;
        }
        imageStore(out_direct, t, vec4(open_fraction * coverage * direct, coverage));
        imageStore(out_bounce, t, vec4(open_fraction * coverage * bounce, coverage));
        imageStore(out_bounce_bounce, t, vec4(own_input + open_fraction * coverage * every_bounce, coverage));
    }
}

void main() {
    light_voxel();
    fetch_count_flush();
}
