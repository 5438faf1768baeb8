#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `particle-light` (P22, group upscale-combine): the light at every vertex of every
// particle's tessellated billboard (PARTICLE_GRID^2 vertices), "like irradiance probes": no
// cone trace per pixel. At each vertex:
//   - the incoming radiance from 6 directions (+-x, +-y, +-z), each a short march outwards
//     through the SH cascades (sh_cascade.glsl holds the OUTGOING radiance of voxels: along d the
//     march reads what the voxels send back towards the vertex, sh_cascade_seen(voxel, d)),
//     composited front to back, the sky where the march leaves the cascades; the step doubles
//     (1/2, 1, 2, 4 ... level-0 voxels) and each sample reads the level of its footprint
//     (a 90 degree cone: 6 of them tile the sphere). Projected into L1 SH: c = 4 pi / 6 sum L_d Y(d).
//   - the sun: its irradiance through the cascades' occlusion (one cone as wide as the sun,
//     cone_trace.glsl, as the pixels' and voxels' sun cones) and the particles' occlusion volume
//     (self shadowing: the smoke between the vertex and the sun).
// Isotropic (normal-less) particle with a Henyey-Greenstein phase of g = push.phase.x: the
// radiance towards the eye is albedo * (sum_lm g^l c_lm Y_lm(v) + E_sun * vis * p_HG(sun . v)),
// v the view ray's direction (Funk-Hecke: the HG phase's band l scales by g^l). The isotropic
// irradiance the particle-lighting view shows is a quarter of the fluence, pi * SH_Y0 * c0 +
// E_sun vis / 4: pi L under a uniform sky of radiance L.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/particle_types.h"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2) uniform sampler3D tex_sh;
layout(set = 0, binding = 3) uniform sampler3D tex_occlusion;
layout(set = 0, binding = 4) readonly buffer Particles { GpuParticle particles[]; };
layout(set = 0, binding = 5) writeonly buffer VertexLight { GpuParticleVertexLight vertex_light[]; };
layout(set = 0, binding = 8) writeonly buffer Probe { GpuParticleProbe probe; };
layout(push_constant) uniform Push { ParticlePush push; };
#define PARTICLE_VOLUME_BINDING 6
#include "shared/particle_volume.glsl"

#include "shared/cascade.glsl"
#include "shared/sh_cascade.glsl"
#include "shared/cone_trace.glsl"

ConeFetch cone_fetch(int what, ConeRay ray, ConeStep at) {
    // CONE_FETCH_TRANSMITTANCE only: the occlusion of the 3 faces the cone sees.
    vec4 s = vec4(0.0);
    vec3 occlusion;
    for (int a = 0; a < 3; ++a) occlusion[a] = textureLod(tex_occlusion, cascade_uvw(ray.faces[a], 6, at.level, at.coord), 0.0).r;
    vec4 seen = seen_through_faces(ray.direction, ray.face_weights, s, s, s, occlusion);
    return cone_fetch_occlusion(seen.a);
}

ShVoxel sh_sample(int l, vec3 p) {
    vec3 c = level_coord(l, p);
    ShVoxel s;
    s.c0 = textureLod(tex_sh, cascade_uvw(0, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c1 = textureLod(tex_sh, cascade_uvw(1, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c2 = textureLod(tex_sh, cascade_uvw(2, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c3 = textureLod(tex_sh, cascade_uvw(3, SH_CASCADE_SLOTS, l, c), 0.0);
    return s;
}

// Radiance arriving at p from around unit direction d (looking along d).
vec3 incoming(vec3 p, vec3 d) {
    float v0 = level_voxel(0);
    float t = 0.5 * v0;
    float transmittance = 1.0;
    vec3 radiance = vec3(0.0);
    for (int i = 0; i < 24; ++i) {
        vec3 q = p + d * t;
        int l = t > cascade.cone.w ? -1 : level_for_footprint(q, max(t, v0), 0);
        if (l < 0) break;
        vec4 seen = sh_cascade_seen(sh_sample(l, q), d);
        float a = clamp(seen.a, 0.0, 1.0);
        radiance += transmittance * a * seen.rgb;
        transmittance *= 1.0 - a;
        if (transmittance < 0.01) return radiance;
        t += max(0.5 * t, 0.5 * level_voxel(l));
    }
    return radiance + transmittance * cascade.sky_radiance.rgb;
}

float sun_geometry_visibility(vec3 p) {
    if (cascade.sun_direction.w <= 0.0) return 0.0;
    int l = level_for_footprint(p, level_voxel(0), 0);
    if (l < 0) return 1.0;  // outside every level: nothing in the cascades shadows it
    ConeRay ray = cone_ray(p, cascade.sun_direction.xyz, -1, cascade.sun_irradiance.w, l, level_voxel(l), cascade.cone.w);
    return cone_march(ray, CONE_FETCH_TRANSMITTANCE).transmittance;
}

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= push.size.z * uint(PARTICLE_VERTICES)) return;
    uint particle = id / uint(PARTICLE_VERTICES), corner = id % uint(PARTICLE_VERTICES);
    GpuParticle p = particles[push.size.w + particle];
    vec3 right = vec3(frame.view[0][0], frame.view[1][0], frame.view[2][0]);
    vec3 up = vec3(frame.view[0][1], frame.view[1][1], frame.view[2][1]);
    float u = float(int(corner) % PARTICLE_GRID) / float(PARTICLE_GRID - 1) * 2.0 - 1.0;
    float w = float(int(corner) / PARTICLE_GRID) / float(PARTICLE_GRID - 1) * 2.0 - 1.0;
    vec3 x = p.position_size.xyz + (u * right + w * up) * p.position_size.w;

    vec3 c0 = vec3(0.0), c1 = vec3(0.0), c2 = vec3(0.0), c3 = vec3(0.0);  // basis order (Y00, y, z, x)
    for (int f = 0; f < 6; ++f) {
        vec3 d = face_dir(f);
        vec3 l = incoming(x, d);
        vec4 b = sh2_basis(d) * (4.0 * SHV_PI / 6.0);
        c0 += l * b.x, c1 += l * b.y, c2 += l * b.z, c3 += l * b.w;
    }
    vec3 v = normalize(x - frame.camera_position.xyz);
    float g = push.phase.x;
    vec4 bv = sh2_basis(v);
    vec3 scattered = c0 * bv.x + g * (c1 * bv.y + c2 * bv.z + c3 * bv.w);

    vec3 sun_dir = cascade.sun_direction.xyz;
    float sun_vis = sun_geometry_visibility(x) * particle_transmittance(x, sun_dir);
    vec3 e_sun = cascade.sun_irradiance.rgb * sun_vis;
    float cos_t = dot(sun_dir, v);
    float hg = (1.0 - g * g) / (4.0 * SHV_PI * pow(max(1.0 + g * g - 2.0 * g * cos_t, 1e-4), 1.5));

    GpuParticleVertexLight out_light;
    out_light.radiance = vec4(p.albedo_opacity.rgb * (max(scattered, vec3(0.0)) + e_sun * hg), 0.0);
    out_light.irradiance = vec4(SHV_PI * SH_Y0 * c0 + 0.25 * e_sun, sun_vis);
    if (int(particle) == push.probe.x) {  // the SH lobe view's particle
        probe.vertices[corner].sh_r = vec4(c0.r, c1.r, c2.r, c3.r);
        probe.vertices[corner].sh_g = vec4(c0.g, c1.g, c2.g, c3.g);
        probe.vertices[corner].sh_b = vec4(c0.b, c1.b, c2.b, c3.b);
        if (corner == 0u) probe.header = uvec4(particle, uint(push.probe.y), 0u, 0u);
    }
    vertex_light[id] = out_light;
}
