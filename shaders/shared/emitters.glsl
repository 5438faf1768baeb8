// Emissive surfaces as lights: their unshadowed irradiance (direct_light.glsl adds the shadow
// cone). GLSL only.
#ifndef CONESCOPE_SHADERS_SHARED_EMITTERS_GLSL
#define CONESCOPE_SHADERS_SHARED_EMITTERS_GLSL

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

#endif
