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

// The point of triangle abc nearest p (Ericson, Real-Time Collision Detection, 5.1.5).
vec3 closest_point_on_triangle(vec3 p, vec3 a, vec3 b, vec3 c) {
    vec3 ab = b - a, ac = c - a, ap = p - a;
    float d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    vec3 bp = p - b;
    float d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
    vec3 cp = p - c;
    float d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
    float va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    float denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// Irradiance at p (normal n) from a triangle of radiance 1 that emits towards `t.normal`,
// unshadowed: Lambert's formula for a polygon, E = 1/2 |sum_k theta_k n . unit(u_k x u_k+1)|,
// over the part of the triangle above p's horizon (clipped), so it is exact for any placement.
// 0 when p is behind the emitting side (or within 0.1 mm of its plane), and 0 when the triangle
// comes within `min_distance` of p: every point of a voxel lies within sqrt(3)/2 voxel of its
// centre, so with 0.87 voxel a triangle through the voxel (its own emitter) does not light it.
// Only the triangle itself is excluded, not its whole plane: a surface beside a large emitter,
// in its plane's voxel slab but nowhere near it, is still lit (a plane test lost the furnace
// sphere 8 % of its light).
float triangle_irradiance(vec3 p, vec3 n, GpuEmitterTriangle t, float min_distance) {
    if (dot(t.normal.xyz, p - t.a.xyz) <= 1e-4) return 0.0;
    if (min_distance > 1e-4 && distance(p, closest_point_on_triangle(p, t.a.xyz, t.b.xyz, t.c.xyz)) <= min_distance)
        return 0.0;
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
vec3 emitter_irradiance(uint i, vec3 p, vec3 n, float min_distance) {
    uvec4 range = emitter_clusters[i].triangles;
    float e = 0.0;
    for (uint k = range.x; k < range.x + range.y; ++k) e += triangle_irradiance(p, n, emitter_triangles[k], min_distance);
    return e * emitter_clusters[i].radiance.rgb;
}

#endif
