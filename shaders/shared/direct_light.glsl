// Direct light from the sun and the point lights at a point, each seen through one narrow cone
// of the cascades' occlusion alone (CONE_FETCH_TRANSMITTANCE), shared by the screen trace (at
// pixels) and the voxel light pass (at surface voxels), so the two are shadowed alike. The 16
// wide cones would smear a small bright source over a quarter of the sky, and point lights
// are not in the voxels at all. The including shader declares `cascade`, `frame` (its
// frame_info.z is the light count) and the buffer `lights`, includes cone_trace.glsl, and
// defines cone_fetch() for CONE_FETCH_TRANSMITTANCE; and the emitter buffers (below). GLSL only.
#ifndef CONESCOPE_SHADERS_SHARED_DIRECT_LIGHT_GLSL
#define CONESCOPE_SHADERS_SHARED_DIRECT_LIGHT_GLSL

// What of the sun reaches `origin` (0..1): a cone as wide as the sun's disc (its tan half angle
// is sun_irradiance.w), at least a voxel of the start level across, so it stays in fine levels
// along its whole path. 0 when the sun is off.
float sun_visibility(vec3 origin, int level, float start) {
    if (cascade.sun_direction.w <= 0.0) return 0.0;
    ConeRay ray = cone_ray(origin, cascade.sun_direction.xyz, -1, cascade.sun_irradiance.w, level, start, cascade.cone.w);
#ifdef PARTICLE_VOLUME_BINDING
    // P22: the smoke between the point and the sun (1.0 exactly where there are no particles).
    return cone_march(ray, CONE_FETCH_TRANSMITTANCE).transmittance * particle_transmittance(origin, cascade.sun_direction.xyz);
#else
    return cone_march(ray, CONE_FETCH_TRANSMITTANCE).transmittance;
#endif
}

// Point light i as seen from surface point p: the direction towards it, and the irradiance it
// gives a surface facing it (I / d^2, d at least the light's radius and `min_distance`),
// shadowed by a cone from `origin` (p moved off its surface, as the other cones start) that is
// as wide as the light where it reaches it and ends there.
struct PointLightSeen {
    vec3 direction;
    vec3 irradiance;  // W/m^2 at normal incidence, shadowed
};

PointLightSeen point_light_seen(uint i, vec3 p, vec3 origin, int level, float start, float min_distance) {
    PointLightSeen seen;
    vec3 light = lights[i].position_radius.xyz;
    float light_radius = lights[i].position_radius.w;
    vec3 to_light = light - p;
    float d = length(to_light);
    float radius = max(light_radius, min_distance);
    seen.direction = d > 1e-6 ? to_light / d : vec3(0.0, 1.0, 0.0);
    seen.irradiance = lights[i].intensity.rgb / max(d * d, radius * radius);
    vec3 from_origin = light - origin;
    float d_origin = length(from_origin);
    if (d_origin > start) {
        ConeRay ray = cone_ray(origin, from_origin / d_origin, -1, light_radius / d_origin, level, start, d_origin);
        seen.irradiance *= cone_march(ray, CONE_FETCH_TRANSMITTANCE).transmittance;
    }
    return seen;
}

uint point_light_count() { return frame.frame_info.z; }

#include "emitters.glsl"

// What reaches `origin` of emitter cluster i (0..1): a cone towards its centre as wide as the
// cluster there, ending a cluster radius and a voxel short of the centre so the emitter's own
// voxels do not shadow it.
float emitter_visibility(uint i, vec3 origin, int level, float start) {
    vec3 to_centre = emitter_clusters[i].centre_radius.xyz - origin;
    float d = length(to_centre);
    float radius = emitter_clusters[i].centre_radius.w;
    float end = d - radius - 2.0 * level_voxel(level);
    if (end <= start) return 1.0;
    ConeRay ray = cone_ray(origin, to_centre / d, -1, min(0.5 * radius / d, 1.0), level, start, end);
    return cone_march(ray, CONE_FETCH_TRANSMITTANCE).transmittance;
}

#endif
