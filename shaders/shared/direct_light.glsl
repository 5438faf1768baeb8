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
    return cone_march(ray, CONE_FETCH_TRANSMITTANCE).transmittance;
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

// Emissive surfaces as lights. The including shader also declares the buffers
//   EmitterClusters { uvec4 emitter_header; GpuEmitterCluster emitter_clusters[]; }
//   EmitterTriangles { GpuEmitterTriangle emitter_triangles[]; }
// (SceneGpu::emitter_clusters()). With none (emitter_header.x == 0), emission lights the scene
// through the voxels alone; with them, the voxels' own emission is left out of what the cones
// gather (Input at voxels, Bounce-Bounce's own emission), so it is not counted twice.
uint emitter_cluster_count() { return emitter_header.x; }
bool emitters_are_lights() { return emitter_header.x > 0u; }

// Irradiance at p (normal n) from a triangle of radiance 1 that emits towards `t.normal`,
// unshadowed: Lambert's formula for a polygon, E = 1/2 |sum_k theta_k n . unit(u_k x u_k+1)|,
// over the part of the triangle above p's horizon (clipped), so it is exact for any placement.
// 0 when p is behind the emitting side or within `min_plane_distance` of the triangle's plane
// (the emitter's own voxel must not light itself).
float triangle_irradiance(vec3 p, vec3 n, GpuEmitterTriangle t, float min_plane_distance) {
    if (dot(t.normal.xyz, p - t.a.xyz) <= min_plane_distance) return 0.0;
    vec3 q[3] = vec3[3](t.a.xyz - p, t.b.xyz - p, t.c.xyz - p);
    vec3 poly[4];
    int count = 0;
    for (int i = 0; i < 3; ++i) {  // Sutherland-Hodgman against the plane n . q >= 0
        vec3 a = q[i], b = q[(i + 1) % 3];
        float ha = dot(n, a), hb = dot(n, b);
        if (ha >= 0.0) poly[count++] = a;
        if ((ha >= 0.0) != (hb >= 0.0)) poly[count++] = a + (b - a) * (ha / (ha - hb));
    }
    if (count < 3) return 0.0;
    float sum = 0.0;
    for (int k = 0; k < count; ++k) {
        vec3 u = normalize(poly[k]), w = normalize(poly[(k + 1) % count]);
        vec3 c = cross(u, w);
        float len = length(c);
        if (len < 1e-8) continue;
        sum += acos(clamp(dot(u, w), -1.0, 1.0)) * dot(n, c / len);
    }
    return 0.5 * abs(sum);
}

// Unshadowed irradiance at p (normal n) from emitter cluster i.
vec3 emitter_irradiance(uint i, vec3 p, vec3 n, float min_plane_distance) {
    uvec4 range = emitter_clusters[i].triangles;
    float e = 0.0;
    for (uint k = range.x; k < range.x + range.y; ++k) e += triangle_irradiance(p, n, emitter_triangles[k], min_plane_distance);
    return e * emitter_clusters[i].radiance.rgb;
}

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
