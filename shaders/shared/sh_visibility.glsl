// Visibility as two-band spherical harmonics and as spherical caps (P19-P21): the SH basis, the
// projection of a cap, the SH -> visibility cone conversion, the exact solid angle of two
// intersecting caps ("Ambient Aperture Lighting", Oat and Sander 2007, uses a fit; the exact
// formula is Mazonka 2012, "Solid angle of conical surfaces, polyhedral cones, and intersecting
// spherical caps", eq. 31), the occlusion of a trace cone by a sphere or a capsule, and the
// per-texel rules of the capsule-occlusion and dynamic-occlusion passes (which
// core/passes/occlusion_factors.cpp re-evaluates on the CPU for the lobe view's factor table).
// Shared by the shaders and by C++ (tests/unit/sh_visibility_test.cpp checks each against Monte
// Carlo integration); C++ includes it inside a namespace with `using namespace cs::glsl`.
//
// Conventions: directions are unit vectors in world space. A cap is (axis, cosine of its
// half-angle). SH coefficients are vec4(Y00, Y1-1, Y10, Y11) = (1, y, z, x) times the real
// orthonormal constants, so the linear band's vector is (w, y, z) of the vec4.
#ifndef CONESCOPE_SHADERS_SHARED_SH_VISIBILITY_GLSL
#define CONESCOPE_SHADERS_SHARED_SH_VISIBILITY_GLSL

const float SHV_PI = 3.14159265358979f;
const float SH_Y0 = 0.282094792f;  // sqrt(1 / (4 pi))
const float SH_Y1 = 0.488602512f;  // sqrt(3 / (4 pi))

vec4 sh2_basis(vec3 d) { return vec4(SH_Y0, SH_Y1 * d.y, SH_Y1 * d.z, SH_Y1 * d.x); }

float sh2_eval(vec4 sh, vec3 d) { return dot(sh, sh2_basis(d)); }

// The irradiance a surface of unit normal n receives from a radiance of L1 coefficients `sh`:
// the clamped cosine's zonal factors pi and 2 pi / 3 (Ramamoorthi and Hanrahan); pi L under a
// uniform radiance L. (The SH lobe view's particle vertices, P22.)
float sh2_irradiance(vec4 sh, vec3 n) {
    return dot(sh, sh2_basis(n) * vec4(SHV_PI, 2.0f * SHV_PI / 3.0f, 2.0f * SHV_PI / 3.0f, 2.0f * SHV_PI / 3.0f));
}

// The indicator function of a cap projected onto the basis: its zonal coefficients
// 2 pi Y0 (1 - c) and pi Y1 (1 - c^2), the linear one turned onto the cap's axis.
vec4 sh2_cap(vec3 axis, float cos_half) {
    float z0 = 2.0f * SHV_PI * SH_Y0 * (1.0f - cos_half);
    float z1 = SHV_PI * SH_Y1 * (1.0f - cos_half * cos_half);
    return vec4(z0, z1 * axis.y, z1 * axis.z, z1 * axis.x);
}

float cap_solid_angle(float cos_half) { return 2.0f * SHV_PI * (1.0f - cos_half); }

// The solid angle a visibility function's SH holds: the integral of V is Y00's coefficient / Y0.
float sh2_visible_solid_angle(vec4 sh) { return sh.x / SH_Y0; }

// A visibility function as a cap. The axis is the bent normal (the linear band's direction;
// `normal` where the band vanishes). The aperture holds the visible solid angle, as in Oat and
// Sander: the band ratio alone would call a surface under scattered clutter open (recorded in
// docs/pipeline-decisions.md, "SSDO as a visibility cone").
struct VisibilityCap {
    vec3 axis;
    float cos_half;
};

VisibilityCap sh2_visibility_cap(vec4 sh, vec3 normal) {
    VisibilityCap cap;
    vec3 linear = vec3(sh.w, sh.y, sh.z);
    float len = length(linear);
    cap.axis = len > 1e-6f ? linear / len : normal;
    float omega = clamp(sh2_visible_solid_angle(sh), 0.0f, 2.0f * SHV_PI);
    cap.cos_half = 1.0f - omega / (2.0f * SHV_PI);
    return cap;
}

float clamped_acos(float x) { return acos(clamp(x, -1.0f, 1.0f)); }

// Solid angle of the intersection of two caps of half-angles a and b whose axes are d apart,
// given as cosines; exact for caps up to a hemisphere each.
float cap_intersection_solid_angle(float cos_a, float cos_b, float cos_d) {
    float a = clamped_acos(cos_a), b = clamped_acos(cos_b), d = clamped_acos(cos_d);
    if (d >= a + b) return 0.0f;
    if (d <= abs(a - b)) return cap_solid_angle(max(cos_a, cos_b));  // the smaller inside the larger
    float sin_a = sqrt(max(1.0f - cos_a * cos_a, 1e-12f));
    float sin_b = sqrt(max(1.0f - cos_b * cos_b, 1e-12f));
    float sin_d = sqrt(max(1.0f - cos_d * cos_d, 1e-12f));
    float t0 = clamped_acos((cos_d - cos_a * cos_b) / (sin_a * sin_b));
    float t1 = clamped_acos((cos_b - cos_d * cos_a) / (sin_d * sin_a));
    float t2 = clamped_acos((cos_a - cos_d * cos_b) / (sin_d * sin_b));
    return max(2.0f * (SHV_PI - t0 - t1 * cos_a - t2 * cos_b), 0.0f);
}

// How open a trace cone (axis, cos of half-angle) is under a visibility cap, relative to what the
// open hemisphere around `normal` leaves of it: an unoccluded plane gives exactly 1 for every
// cone, cones that dip below the horizon included (the cosine weight already counts the horizon).
float cone_visibility_from_cap(VisibilityCap cap, vec3 normal, vec3 cone_axis, float cos_cone) {
    float open = cap_intersection_solid_angle(0.0f, cos_cone, dot(normal, cone_axis));
    if (open <= 1e-6f) return 1.0f;
    float seen = cap_intersection_solid_angle(cap.cos_half, cos_cone, dot(cap.axis, cone_axis));
    return clamp(seen / open, 0.0f, 1.0f);
}

// The fraction of a cone from p along unit `axis` that a sphere (centre c, radius r) covers: the
// sphere's silhouette cap intersected with the cone, over the cone's solid angle. 0 when p is
// inside the sphere (a surface of the occluder itself is not occluded by it here).
float sphere_cone_occlusion(vec3 p, vec3 axis, float cos_cone, vec3 c, float r) {
    vec3 to = c - p;
    float dist = length(to);
    if (dist <= r) return 0.0f;
    float sin_s = r / dist;
    float cos_s = sqrt(max(1.0f - sin_s * sin_s, 0.0f));
    return clamp(cap_intersection_solid_angle(cos_s, cos_cone, dot(to / dist, axis)) / cap_solid_angle(cos_cone),
                 0.0f, 1.0f);
}

// The capsule's sphere nearest the cone: the point of segment [a, b] closest to the cone's axis
// ray (as "Lighting Technology of The Last of Us" does for one direction; here per trace cone).
vec3 capsule_sphere_towards(vec3 p, vec3 axis, vec3 a, vec3 b) {
    vec3 v = b - a;
    vec3 w0 = p - a;
    float bb = dot(axis, v), cc = dot(v, v), dd = dot(axis, w0), ee = dot(v, w0);
    float denom = cc - bb * bb;  // |axis| = 1
    float s = cc > 1e-12f ? clamp(denom > 1e-8f ? (ee - bb * dd) / denom : ee / cc, 0.0f, 1.0f) : 0.0f;
    float t = max(s * bb - dd, 0.0f);  // along the ray, from p
    if (cc > 1e-12f) s = clamp((ee + t * bb) / cc, 0.0f, 1.0f);
    return a + s * v;
}

float capsule_cone_occlusion(vec3 p, vec3 axis, float cos_cone, vec3 a, vec3 b, float r) {
    return sphere_cone_occlusion(p, axis, cos_cone, capsule_sphere_towards(p, axis, a, b), r);
}

// capsule-occlusion's rule at a surface point p (normal n): a capsule counts within `range` of
// its radii of its axis, and not on its own surface (a texel on the capsule skips it).
float distance_to_segment(vec3 p, vec3 a, vec3 b) {
    vec3 v = b - a;
    float s = clamp(dot(p - a, v) / max(dot(v, v), 1e-12f), 0.0f, 1.0f);
    return length(p - (a + s * v));
}

bool capsule_occludes_at(vec3 p, vec3 a, vec3 b, float r, float range) {
    float d = distance_to_segment(p, a, b);
    return d <= range * r && d >= 1.05f * r;
}

// What one capsule leaves open of a cone: a cone wholly below the horizon keeps 1 (its cosine
// weight is 0 anyway).
float capsule_cone_open(vec3 p, vec3 n, vec3 cone_axis, float cos_cone, vec3 a, vec3 b, float r) {
    if (dot(cone_axis, n) <= -cos_cone) return 1.0f;
    return 1.0f - capsule_cone_occlusion(p, cone_axis, cos_cone, a, b, r);
}

// dynamic-occlusion's rule. A surface point po (object space, object-space normal no) in a baked
// grid [lo, hi] of `res` texels a side: where the grid is sampled and how much it counts.
struct DynamicGridSample {
    vec3 texel;  // grid coordinates in texels, kept half a texel inside (this object's own slab)
    float fade;  // 0 outside the grid, rising to 1 over its outer texel: no seam where it ends
};

DynamicGridSample dynamic_grid_sample(vec3 po, vec3 no, vec3 lo, vec3 hi, float res) {
    DynamicGridSample g;
    vec3 extent = hi - lo;
    vec3 texel = extent / res;
    g.fade = 0.0f;
    g.texel = vec3(0.5f);
    if (any(lessThan(po, lo)) || any(greaterThan(po, hi))) return g;
    // One texel off the surface along the normal, so that on the object's own surface the
    // trilinear filter does not reach the texels inside it (marked fully occluded).
    vec3 uvw = (po + no * max(texel.x, max(texel.y, texel.z)) - lo) / extent;
    vec3 inside = min(uvw, vec3(1.0f) - uvw) * res;
    g.fade = clamp(min(inside.x, min(inside.y, inside.z)), 0.0f, 1.0f);
    g.texel = clamp(uvw * res, vec3(0.5f), vec3(res - 0.5f));
    return g;
}

// The occluded part of a baked visibility sample as a cap in world space, and the share of it
// above the surface's horizon: on the object's own flat faces the occluder lies below, and the
// surface is not darkened by what the cosine weight already removes. `above` is 0 where there is
// nothing to occlude with (no occluded solid angle, or no direction to put a cap on).
struct OccluderCap {
    vec3 axis;
    float cos_half;
    float above;
};

OccluderCap dynamic_occluder_cap(vec4 visible, float fade, mat3 object_to_world, vec3 n) {
    OccluderCap c;
    c.axis = n;
    c.cos_half = 1.0f;
    c.above = 0.0f;
    // The occluded directions' SH: the whole sphere's (4 pi Y0, 0, 0, 0) less the visible.
    vec4 occluded = vec4(4.0f * SHV_PI * SH_Y0, 0.0f, 0.0f, 0.0f) - visible;
    float omega = clamp(occluded.x / SH_Y0 * fade, 0.0f, 2.0f * SHV_PI);
    vec3 linear = vec3(occluded.w, occluded.y, occluded.z);
    if (omega < 1e-4f || length(linear) < 1e-6f) return c;
    c.axis = normalize(object_to_world * linear);
    c.cos_half = 1.0f - omega / (2.0f * SHV_PI);
    float above = cap_intersection_solid_angle(c.cos_half, 0.0f, dot(c.axis, n)) / cap_solid_angle(c.cos_half);
    c.above = above > 1e-4f ? above : 0.0f;
    return c;
}

// What the occluder leaves open of a cone, relative to the cone's part above the horizon (as
// the SSDO's ratios are), blended by `strength` (dynamic.strength).
float dynamic_cone_open(OccluderCap c, vec3 n, vec3 cone_axis, float cos_cone, float strength) {
    float open_part = cap_intersection_solid_angle(0.0f, cos_cone, dot(n, cone_axis));
    if (open_part <= 1e-6f) return 1.0f;  // wholly below the horizon: weight 0
    float covered = cap_intersection_solid_angle(c.cos_half, cos_cone, dot(c.axis, cone_axis)) * c.above;
    float v = 1.0f - clamp(covered / open_part, 0.0f, 1.0f);
    return mix(1.0f, v, strength);
}

// P25's rule: the cones' start bias, in voxels, at a texel whose SSDO curvature metric is
// `metric` (0 flat .. 1 creased, occluded or a depth step): ssdo.bias_flat on flat ground,
// trace.bias from ssdo.curvature_full up (screen_trace.glsl's pixel_bias_voxels, and the
// workbench's curvature-bias view).
float curvature_bias_voxels(float bias, float bias_flat, float curvature_full, float metric) {
    return mix(max(bias_flat, bias), bias, smoothstep(0.0f, curvature_full, metric));
}

#endif
