// Visibility as two-band spherical harmonics and as spherical caps (P19-P21): the SH basis, the
// projection of a cap, the SH -> visibility cone conversion, the exact solid angle of two
// intersecting caps ("Ambient Aperture Lighting", Oat and Sander 2007, uses a fit; the exact
// formula is Mazonka 2012, "Solid angle of conical surfaces, polyhedral cones, and intersecting
// spherical caps", eq. 31), and the occlusion of a trace cone by a sphere or a capsule.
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

#endif
