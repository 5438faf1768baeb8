#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `specular` (P24, group specular): the reflected light per pixel (at 1/specular.scale of
// the width and height), by marching the cascades' distance fields along the reflected view
// direction and reading the SH cascades where the march meets a surface ("ray march through
// these distance fields; sample from SH cascades to accumulate radiance").
//   - One cone along the mirror direction below specular.glossy_below roughness; above it,
//     specular.cones cones along GGX half vectors (fixed Hammersley points), averaged by n.l
//     ("multiple SH cones"); above specular.roughness_cutoff no march: the lobe is wide enough
//     that the diffuse irradiance / pi stands in for the radiance it gathers.
//   - The march: sphere tracing with the smaller of the geometry and light distances (so a
//     small emitter is never stepped over), less the cone's radius at that distance (cone-safe
//     for rough lobes); each step samples the finest level that holds the footprint
//     (level_for_footprint), so the march hops to the next coarser level at a level's bounds.
//     Within specular.hit_threshold voxels (plus the radius) of a seed, the SH there is looked
//     up along the ray (sh_cascade_seen): a surface shown towards the ray covers the part of the
//     cone within reach of it, with its radiance, a surface seen from behind or edge-on is
//     passed (march_cone). What gets through to where the cone leaves the top level or reaches
//     the cones' end sees the sky; a cone that runs out of steps ends there, dark beyond.
//   - The sun and the point lights add their GGX highlights, shadowed through the geometry
//     distance field by a cone as wide as the light (field_visibility); the emitters come in
//     through the SH cascades.
// Writes: specular: rgb the reflected radiance (lobe albedo times what the march gathered, plus
// the highlights; combine takes from the diffuse what the lobe reflects, specular_surface.glsl);
// march: r steps taken (all cones), g the first cone's hit distance (m; -1 sky, -2 out of
// steps), b cones marched, a 1 where geometry has a specular lobe.
// The probe texel (push.probe.xy, the picked pixel) also writes its first cone's march, step by
// step, into the probe buffer (GpuMarchProbe): what the distance tab draws as spheres. It is the
// GPU's own march, not a restatement; the other texels pay one compare a step.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/common.glsl"
#include "shared/added_radiance.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 4) uniform sampler2D gbuffer_albedo;
layout(set = 0, binding = 5) uniform sampler2D gbuffer_material;
layout(set = 0, binding = 6) uniform sampler3D tex_sh;
layout(set = 0, binding = 7) uniform sampler3D tex_distance;
layout(set = 0, binding = 9) uniform sampler2D diffuse_irradiance;
layout(set = 0, binding = 10) readonly buffer Lights { GpuPointLight lights[]; };
layout(set = 0, binding = 13) uniform sampler2D split_sum_table;
layout(set = 0, binding = 14, r11f_g11f_b10f) uniform writeonly image2D out_specular;  // kAddedRadianceFormat
layout(set = 0, binding = 16, rgba16f) uniform writeonly image2D out_march;
layout(set = 0, binding = 17) writeonly buffer Probe { GpuMarchProbe probe; };
layout(push_constant) uniform Push { SpecularPush push; };

#include "shared/cascade.glsl"
#include "shared/sh_cascade.glsl"
#include "shared/specular_brdf.glsl"
#include "shared/specular_surface.glsl"


ShVoxel sh_sample(int l, vec3 p) {
    vec3 c = level_coord(l, p);
    ShVoxel s;
    s.c0 = textureLod(tex_sh, cascade_uvw(0, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c1 = textureLod(tex_sh, cascade_uvw(1, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c2 = textureLod(tex_sh, cascade_uvw(2, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c3 = textureLod(tex_sh, cascade_uvw(3, SH_CASCADE_SLOTS, l, c), 0.0);
    return s;
}

struct March {
    vec3 radiance;
    float hit_distance;  // m; -1: the sky; -2: out of steps
    int steps;
};

// Marches one cone from `origin` along unit `d`; hits nearer than `t_min` are its own surface's.
// A surface shown towards the cone covers the part of its cross-section that lies within the
// hit threshold of it: all of it once the axis is that near, none when it is a radius further.
// Covered parts composite front to back (a rough lobe's wide cone sees a small bright surface in
// part, not all or nothing); the march ends once less than 2 % gets through, and what gets
// through the whole march sees the sky. After a part-covering step the next is a cone radius
// on, so a surface is counted about once per radius the cone travels alongside it.
void probe_step(int index, vec3 p, float distance_m, int l, float t, float radius, uint action) {
    if (index >= SPECULAR_PROBE_STEPS) return;
    probe.steps[index].point = vec4(p, distance_m);
    probe.steps[index].info = vec4(float(l), t, radius, float(action));
}

void probe_end(March m, uint end, float transmittance, bool record) {
    if (!record) return;
    probe.header.x = uint(min(m.steps, SPECULAR_PROBE_STEPS));
    probe.header.z = end;
    probe.direction.w = m.hit_distance;
    probe.radiance = vec4(m.radiance, transmittance);
}

// `record`: this is the probe texel's recorded cone (each step goes into the probe buffer).
March march_cone(vec3 origin, vec3 d, float tan_half, float t_min, bool record) {
    if (record) {
        probe.origin = vec4(origin, tan_half);
        probe.direction.xyz = d;
    }
    March m;
    m.steps = 0;
    m.radiance = vec3(0.0);
    m.hit_distance = -2.0;
    float transmittance = 1.0;
    float v0 = level_voxel(0);
    int max_steps = int(push.march.x);
    float threshold = push.march.y;
    float t = 0.0;
    while (m.steps < max_steps) {
        vec3 p = origin + d * t;
        float diameter = max(2.0 * t * tan_half, v0);
        int l = t > cascade.cone.w ? -1 : level_for_footprint(p, diameter, 0);
        if (l < 0) {
            m.radiance += transmittance * cascade.sky_radiance.rgb;
            if (m.hit_distance == -2.0) m.hit_distance = -1.0;
            probe_end(m, SPECULAR_END_SKY, transmittance, record);
            return m;
        }
        ++m.steps;
        float voxel = level_voxel(l);
        vec2 fields = textureLod(tex_distance, cascade_uvw(0, 1, l, level_coord(l, p)), 0.0).rg;
        // Distances are between voxel centres: the nearest seed voxel's surface may be up to
        // half a diagonal (0.87 voxel) nearer; one voxel keeps the step safe.
        float safe = (min(fields.r, fields.g) - 1.0) * voxel;
        float radius = 0.5 * diameter;
        float reach = threshold * voxel;
        float read_m = min(fields.r, fields.g) * voxel;
        if (safe < reach + radius && t >= t_min) {
            vec4 seen = sh_cascade_seen(sh_sample(l, p), d);
            if (seen.a > 0.0) {
                if (record) probe_step(m.steps - 1, p, read_m, l, t, radius, SPECULAR_STEP_COVER);
                float cover = clamp(1.0 - (safe - reach) / radius, 0.0, 1.0);
                m.radiance += transmittance * cover * seen.rgb;
                transmittance *= 1.0 - cover;
                if (m.hit_distance < 0.0) m.hit_distance = t;
                if (transmittance < 0.02) {
                    probe_end(m, SPECULAR_END_COVERED, transmittance, record);
                    return m;
                }
                t += max(radius, 0.5 * voxel);
                continue;
            }
            if (record) probe_step(m.steps - 1, p, read_m, l, t, radius, SPECULAR_STEP_PASS);
            t += 0.5 * voxel;  // a surface seen from behind or edge-on: pass it
            continue;
        }
        if (record) probe_step(m.steps - 1, p, read_m, l, t, radius, SPECULAR_STEP_ADVANCE);
        t += max(safe - radius, 0.5 * voxel);
    }
    probe_end(m, SPECULAR_END_STEPS, transmittance, record);
    return m;
}

// What of a light along unit `d` reaches `origin` (0..1), through the geometry distance field: a
// cone as wide as the light, each surface covering the part of it within reach of the surface
// (march_cone's rule, without the SH: any surface blocks), composited; from t_min to t_max.
// The field takes long steps through empty space, where the diffuse's shadow cones
// (direct_light.glsl) take half-voxel steps of three faces each: measured on demo at 320x180,
// the highlights cost 42 of the pass's 65 ms through those cones.
float field_visibility(vec3 origin, vec3 d, float tan_half, float t_min, float t_max) {
    float transmittance = 1.0;
    float v0 = level_voxel(0);
    float threshold = push.march.y;
    float t = t_min;
    for (int steps = 0; steps < int(push.march.x) && t < t_max; ++steps) {
        vec3 p = origin + d * t;
        float diameter = max(2.0 * t * tan_half, v0);
        int l = level_for_footprint(p, diameter, 0);
        if (l < 0) break;  // left the top level: the light's way is open
        float voxel = level_voxel(l);
        float field = textureLod(tex_distance, cascade_uvw(0, 1, l, level_coord(l, p)), 0.0).r;
        // Steps keep the march's safe bound (a seed voxel's surface may be 0.87 voxel nearer
        // than its centre); blocking takes the nearest surface as half a voxel off its centre,
        // which is exact along an axis: the safe bound would shadow everything within a voxel
        // and a quarter of a surface, fattening shadows at the coarse levels.
        float safe = (field - 1.0) * voxel;
        float near = (field - 0.5) * voxel;
        float radius = 0.5 * diameter;
        float reach = threshold * voxel;
        if (near < reach + radius) {
            transmittance *= 1.0 - clamp(1.0 - (near - reach) / radius, 0.0, 1.0);
            if (transmittance < 0.02) return 0.0;
            t += max(radius, 0.5 * voxel);
        } else {
            t += max(safe - radius, 0.5 * voxel);
        }
    }
    return transmittance;
}

// Hits nearer than this along d are the pixel's own surface's.
float own_surface_distance(vec3 n, vec3 d) { return min(1.5 * level_voxel(0) / max(dot(n, d), 0.05), 8.0 * level_voxel(0)); }

// A frame around n: (t, b, n).
void basis_around(vec3 n, out vec3 t, out vec3 b) {
    vec3 up = abs(n.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    t = normalize(cross(up, n));
    b = cross(n, t);
}

float radical_inverse(uint i) { return float(bitfieldReverse(i)) * 2.3283064365386963e-10; }

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(q), push.size.xy))) return;
    ivec2 full = specular_texel_pixel(q, int(push.size.z));
    SpecularSurface surface = specular_surface(full);
    bool probed = all(equal(q, push.probe.xy));
    if (probed) {
        probe.header = uvec4(0u, uint(push.probe.z), SPECULAR_END_NO_LOBE, 0u);
        probe.direction.w = -1.0;
    }
    if (!surface.lobe) {
        imageStore(out_specular, q, vec4(0.0));
        if (push.bias.y != 0.0) imageStore(out_march, q, vec4(0.0, -1.0, 0.0, 0.0));
        return;
    }
    vec3 n = surface.n, p = surface.p, v = surface.v, f0 = surface.f0;
    float n_dot_v = surface.n_dot_v;
    float roughness = surface.material.r;
    float alpha = specular_alpha(roughness);
    vec3 lobe_albedo = surface.lobe_albedo;

    float v0 = level_voxel(0);
    vec3 origin = p + n * push.bias.x * v0;
    vec3 gathered = vec3(0.0);
    int steps = 0, cones = 0;
    float first_hit = -1.0;
    if (roughness > push.march.z) {
        // Beyond the cutoff: the lobe is nearly the cosine lobe, whose mean radiance is E / pi.
        ivec2 dsize = textureSize(diffuse_irradiance, 0);
        gathered = texelFetch(diffuse_irradiance, min(full * dsize / ivec2(frame.frame_info.xy), dsize - 1), 0).rgb / PI;
        if (probed) probe.header.z = SPECULAR_END_CUTOFF;
    } else if (roughness < push.march.w) {
        vec3 r = reflect(-v, n);
        float t_min = min(1.5 * v0 / max(dot(n, r), 0.05), 8.0 * v0);
        March m = march_cone(origin, r, specular_cone_tan(roughness), t_min, probed);
        gathered = m.radiance;
        steps = m.steps;
        first_hit = m.hit_distance;
        cones = 1;
    } else {
        vec3 t, b;
        basis_around(n, t, b);
        int count = int(push.size.w);
        float weight_sum = 0.0;
        float tan_half = specular_cone_tan(roughness) / sqrt(float(count));
        for (int i = 0; i < count; ++i) {
            vec3 h_local = ggx_half_vector((float(i) + 0.5) / float(count), radical_inverse(uint(i) + 1u), alpha);
            vec3 h = normalize(t * h_local.x + b * h_local.y + n * h_local.z);
            vec3 l = reflect(-v, h);
            float n_dot_l = dot(n, l);
            if (n_dot_l <= 0.0) continue;
            float t_min = min(1.5 * v0 / max(n_dot_l, 0.05), 8.0 * v0);
            March m = march_cone(origin, l, tan_half, t_min, probed && cones == 0);
            gathered += n_dot_l * m.radiance;
            weight_sum += n_dot_l;
            steps += m.steps;
            if (cones == 0) first_hit = m.hit_distance;
            ++cones;
        }
        gathered = weight_sum > 0.0 ? gathered / weight_sum : vec3(0.0);
        if (probed && cones == 0) probe.header.z = SPECULAR_END_NO_CONE;
    }
    vec3 reflected = lobe_albedo * gathered;

    // The highlights of the sun and the point lights (GGX), shadowed through the geometry
    // distance field by a cone as wide as the light.
    float highlight_alpha = specular_alpha(max(roughness, SPECULAR_MIN_HIGHLIGHT_ROUGHNESS));
    if (cascade.sun_direction.w > 0.0) {
        vec3 l = cascade.sun_direction.xyz;
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            vec3 h = normalize(v + l);
            float brdf = ggx_distribution(max(dot(n, h), 0.0), highlight_alpha) *
                         smith_visibility(n_dot_v, n_dot_l, highlight_alpha);
            float visible = field_visibility(origin, l, cascade.sun_irradiance.w, own_surface_distance(n, l), cascade.cone.w);
            vec3 e = cascade.sun_irradiance.rgb * n_dot_l * visible;
            reflected += fresnel_schlick(f0, max(dot(v, h), 0.0)) * brdf * e;
        }
    }
    for (uint i = 0u; i < frame.frame_info.z; ++i) {
        vec3 to_light = lights[i].position_radius.xyz - p;
        float d = length(to_light);
        if (d < 1e-6) continue;
        vec3 l = to_light / d;
        float n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0) continue;
        // I / d^2, d at least the light's radius and half a voxel (as point_light_seen).
        float radius = max(lights[i].position_radius.w, 0.5 * v0);
        float visible = field_visibility(origin, l, lights[i].position_radius.w / d, own_surface_distance(n, l),
                                         d - radius - v0);
        vec3 irradiance = lights[i].intensity.rgb / max(d * d, radius * radius) * visible;
        vec3 h = normalize(v + l);
        float brdf = ggx_distribution(max(dot(n, h), 0.0), highlight_alpha) *
                     smith_visibility(n_dot_v, n_dot_l, highlight_alpha);
        reflected += fresnel_schlick(f0, max(dot(v, h), 0.0)) * brdf * irradiance * n_dot_l;
    }

    imageStore(out_specular, q, added_radiance_texel(reflected));
    if (push.bias.y != 0.0) imageStore(out_march, q, vec4(float(steps), first_hit, float(cones), 1.0));
    if (probed) probe.header.w = uint(cones);
}
