// Per-pixel diffuse irradiance by cone tracing the cascades (P17, P18, P25), shared by the
// low-resolution trace and the fail-case traces. The including shader declares `cascade`,
// `frame` and the samplers `precombined`, `far_cones`, `tex_bounce_bounce`, `tex_occlusion`.
#ifndef CONESCOPE_SHADERS_SHARED_SCREEN_TRACE_GLSL
#define CONESCOPE_SHADERS_SHARED_SCREEN_TRACE_GLSL

#include "fetch_count.glsl"
#include "cone_trace.glsl"
#include "direct_light.glsl"
#include "occlusion_apply.glsl"
#include "sh_visibility.glsl"

const float SCREEN_PI = 3.14159265358979;

// What the screen trace's cones sample per step (cone_trace.glsl's cone_march calls it).
ConeFetch cone_fetch(int what, ConeRay ray, ConeStep at) {
    if (what == CONE_FETCH_PRECOMBINED) {
        vec4 s = COUNTED(textureLod(precombined, cascade_uvw(ray.direction_index, CASCADE_DIRECTIONS, at.level, at.coord), 0.0));
        ConeFetch f = cone_fetch_occlusion(s.a);
        f.radiance = s.rgb;
        return f;
    }
    // CONE_FETCH_FACES, CONE_FETCH_TRANSMITTANCE: the 3 faces the cone sees.
    vec4 s[3];
    vec3 occlusion;
    for (int a = 0; a < 3; ++a) {
        vec3 uvw = cascade_uvw(ray.faces[a], 6, at.level, at.coord);
        s[a] = what == CONE_FETCH_FACES ? COUNTED(textureLod(tex_bounce_bounce, uvw, 0.0)) : vec4(0.0);
        occlusion[a] = COUNTED(textureLod(tex_occlusion, uvw, 0.0)).r;
    }
    vec4 seen = seen_through_faces(ray.direction, ray.face_weights, s[0], s[1], s[2], occlusion);
    ConeFetch f = cone_fetch_occlusion(seen.a);
    f.radiance = seen.rgb;
    return f;
}

// Radiance arriving at `origin` along direction `dir` through a cone starting in level l.
vec3 cone_radiance(vec3 origin, int dir, int l, uint flags, float split_voxels) {
    float tan_half = cascade.cone.x;
    float end = cascade.cone.w;
    // The first sample one voxel out: nearer, the cone would sample its own surface's voxel.
    float start = level_voxel(l);
    if ((flags & TRACE_LIGHTS_ONLY) != 0u) {
        // trace.debug_light=lights: the sky alone, through what the cone's occlusion lets
        // through (with the lights' cones, the direct irradiance E_1 as the path tracer has it).
        ConeResult sky = cone_march(cone_ray(origin, cascade.directions[dir].xyz, dir, tan_half, l, start, end),
                                    CONE_FETCH_TRANSMITTANCE);
        return sky.escaped ? sky.transmittance * cascade.sky_radiance.rgb : vec3(0.0);
    }
    if ((flags & TRACE_NEAR_FAR) != 0u) {
        // P18: the near part from the pre-combined texture, the far part interpolated from the
        // far-cone texture (P14) at the cone's origin, behind what the near part let through.
        float split = split_voxels * level_voxel(l);
        ConeRay ray = cone_ray(origin, cascade.directions[dir].xyz, dir, tan_half, l, start, split);
        ConeResult near = (flags & TRACE_PRECOMBINED) != 0u ? cone_march(ray, CONE_FETCH_PRECOMBINED)
                                                            : cone_march(ray, CONE_FETCH_FACES);
        if (near.escaped) return near.radiance + (1.0 - near.opacity) * cascade.sky_radiance.rgb;
        vec4 far = COUNTED(textureLod(far_cones, cascade_uvw(dir, CASCADE_DIRECTIONS, l, level_coord(l, origin)), 0.0));
        return near.radiance + (1.0 - near.opacity) * far.rgb;
    }
    ConeRay ray = cone_ray(origin, cascade.directions[dir].xyz, dir, tan_half, l, start, end);
    ConeResult full = (flags & TRACE_PRECOMBINED) != 0u ? cone_march(ray, CONE_FETCH_PRECOMBINED)
                                                        : cone_march(ray, CONE_FETCH_FACES);
    if (full.escaped && (flags & TRACE_BOUNCE_ONLY) == 0u)
        full.radiance += (1.0 - full.opacity) * cascade.sky_radiance.rgb;
    return full.radiance;
}

// What a pixel's cones and lights gather, kept apart so that the occlusion array can weight each
// cone (occlusion_apply.glsl).
struct PixelLight {
    vec3 total;   // irradiance: the 16 cones (bounce light and sky) and the direct lights
    vec3 direct;  // the sun, the point lights and the emitters alone
    float cone[CASCADE_DIRECTIONS];  // per cone: w_i x luminance of its radiance; 0 below the horizon
};

PixelLight mix_light(PixelLight a, PixelLight b, float t) {
    PixelLight m;
    m.total = mix(a.total, b.total, t);
    m.direct = mix(a.direct, b.direct, t);
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) m.cone[i] = mix(a.cone[i], b.cone[i], t);
    return m;
}

// Irradiance at surface point p with normal n from the 16 cones starting in level l, each
// weighted by the cosine to the normal: E = pi * sum w_i L_i / sum w_i, plus the sun.
PixelLight irradiance_from_level(vec3 p, vec3 n, int l, uint flags, float bias_voxels, float split_voxels) {
    // P25: cones start off the surface so a voxel does not shadow its own surface.
    vec3 origin = p + n * bias_voxels * level_voxel(l);
    PixelLight gathered;
    vec3 sum = vec3(0.0);
    float wsum = 0.0;
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        gathered.cone[i] = 0.0;
        float w = max(dot(cascade.directions[i].xyz, n), 0.0);
        if (w <= 0.0) continue;
        vec3 radiance = cone_radiance(origin, i, l, flags, split_voxels);
        sum += w * radiance;
        wsum += w;
        gathered.cone[i] = w * cone_luminance(radiance);
    }
    // total adds the lights one by one onto the cones' irradiance, in the order it always has
    // (so the image is bit for bit what it was before the split); direct sums them alone.
    vec3 e = wsum > 0.0 ? SCREEN_PI * sum / wsum : vec3(0.0);
    vec3 direct = vec3(0.0);
    gathered.total = e;
    gathered.direct = direct;
    if ((flags & TRACE_BOUNCE_ONLY) != 0u) return gathered;
    // The sun, the point lights and the emitters, each through one narrow cone (direct_light.glsl).
    float ndl = dot(n, cascade.sun_direction.xyz);
    if (ndl > 0.0) {
        vec3 sun = cascade.sun_irradiance.rgb * sun_visibility(origin, l, level_voxel(l)) * ndl;
        e += sun;
        direct += sun;
    }
    for (uint i = 0u; i < point_light_count(); ++i) {
        PointLightSeen light = point_light_seen(i, p, origin, l, level_voxel(l), 0.0);
        vec3 point = light.irradiance * max(dot(n, light.direction), 0.0);
        e += point;
        direct += point;
    }
    for (uint i = 0u; i < emitter_cluster_count(); ++i) {
        vec3 unshadowed = emitter_irradiance(i, p, n, 1e-4);
        if (max(unshadowed.r, max(unshadowed.g, unshadowed.b)) > 0.0) {
            vec3 emitted = unshadowed * emitter_visibility(i, origin, l, level_voxel(l));
            e += emitted;
            direct += emitted;
        }
    }
    gathered.total = e;
    gathered.direct = direct;
    return gathered;
}

// P25: the cones' start bias (voxels) at full-resolution pixel `pixel`: trace.bias, raised
// towards ssdo.bias_flat where the SSDO's curvature metric says the surface is flat (below
// ssdo.curvature_full), so the subtle self-shadowing of planes and smooth curves goes, while
// creases and occluded corners keep the low bias and their contact occlusion.
float pixel_bias_voxels(ivec2 pixel) {
    float bias = push.params.x;
    if (push.occlusion.z == 0u) return bias;
    float k = texelFetch(ssdo_curvature, pixel / int(push.occlusion.y), 0).r;
    return curvature_bias_voxels(bias, push.bias.x, push.bias.y, k);
}

// P17: the starting cascade is the finest level holding p with room for the near part; within
// two voxels of that level's border the result blends into the next level, so the switch
// between levels leaves no seam.
PixelLight pixel_light(vec3 p, vec3 n, uint flags, float bias_voxels, float split_voxels) {
    int count = cascade_count();
    int l = 0;
    float margin = 2.0;
    while (l < count - 1 && !(cascade.levels[l].min_index.w != 0 && inside_level(l, p, margin))) ++l;
    PixelLight e = irradiance_from_level(p, n, l, flags, bias_voxels, split_voxels);
    if (l + 1 < count && cascade.levels[l + 1].min_index.w != 0) {
        vec3 c = level_coord(l, p);
        float r = float(cascade_resolution());
        float border = min(min(min(c.x, c.y), c.z), min(min(r - c.x, r - c.y), r - c.z));
        float blend = clamp((2.0 * margin - border) / margin, 0.0, 1.0);
        if (blend > 0.0) e = mix_light(e, irradiance_from_level(p, n, l + 1, flags, bias_voxels, split_voxels), blend);
    }
    return e;
}

#endif
