// The specular material model (P24, issue 15), shared by the specular march, the combine pass and
// C++ (core/passes/specular_lut.cpp builds the split-sum table from these functions;
// tests/unit/specular_brdf_test.cpp checks them). GLSL and C++ alike: float literals with an f,
// no swizzles, no global constants.
//
// Material (the G-buffer's `material` attachment): perceptual roughness r (GGX alpha = r^2),
// metalness m, dielectric reflectance at normal incidence f0d. The specular reflectance at
// normal incidence is F0 = mix(f0d, albedo, m); the diffuse albedo albedo * (1 - m). A material
// with F0 = 0 (the default: specular 0, metalness 0) has no specular lobe at all, so a scene
// that says nothing about gloss renders as it always did.
// Lobe: GGX (Trowbridge-Reitz) distribution, the height-correlated Smith visibility, Schlick's
// Fresnel. Incoming light is split as in Karis 2013 ("Real Shading in Unreal Engine 4"): the
// radiance the march gathers over the lobe, times the lobe's directional albedo
// F0 * A + B (A, B: the table of specular_lut.cpp over n.v and roughness). The diffuse takes
// what the specular does not reflect, (1 - F0 A - B) per channel, so diffuse plus specular never
// return more than arrives, for any F0 (issue 15's energy bound).
#ifndef CONESCOPE_SHADERS_SHARED_SPECULAR_BRDF_GLSL
#define CONESCOPE_SHADERS_SHARED_SPECULAR_BRDF_GLSL

#define SPECULAR_PI 3.14159265358979f
// Roughness is clamped to this below for the lights' highlights (a point or the sun's small disc
// seen in a perfect mirror would be a delta), not for the march's reflections.
#define SPECULAR_MIN_HIGHLIGHT_ROUGHNESS 0.05f
#define SPECULAR_LUT_SIZE 32

float specular_alpha(float roughness) { return roughness * roughness; }

vec3 specular_f0(vec3 albedo, float metalness, float dielectric_f0) {
    return mix(vec3(dielectric_f0), albedo, metalness);
}

bool has_specular(vec3 f0) { return max(f0.x, max(f0.y, f0.z)) > 0.0f; }

// GGX normal distribution D(h), per steradian of half vector.
float ggx_distribution(float n_dot_h, float alpha) {
    float a2 = alpha * alpha;
    float d = n_dot_h * n_dot_h * (a2 - 1.0f) + 1.0f;
    return a2 / max(SPECULAR_PI * d * d, 1e-12f);
}

// Height-correlated Smith visibility V = G / (4 n.l n.v).
float smith_visibility(float n_dot_v, float n_dot_l, float alpha) {
    float a2 = alpha * alpha;
    float gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0f - a2) + a2);
    float gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0f - a2) + a2);
    return 0.5f / max(gv + gl, 1e-12f);
}

float schlick_weight(float cos_theta) {
    float c = clamp(1.0f - cos_theta, 0.0f, 1.0f);
    float c2 = c * c;
    return c2 * c2 * c;
}

vec3 fresnel_schlick(vec3 f0, float cos_theta) {
    return f0 + (vec3(1.0f) - f0) * schlick_weight(cos_theta);
}

// GGX's half vector for the uniform pair (u1, u2), around +z (importance sampling D(h) cos).
vec3 ggx_half_vector(float u1, float u2, float alpha) {
    float phi = 2.0f * SPECULAR_PI * u1;
    float cos_t = sqrt((1.0f - u2) / (1.0f + (alpha * alpha - 1.0f) * u2));
    float sin_t = sqrt(max(1.0f - cos_t * cos_t, 0.0f));
    return vec3(sin_t * cos(phi), sin_t * sin(phi), cos_t);
}

// The lobe's directional albedo F0 A + B, clamped to [0, 1] per channel, from the table's (A, B).
vec3 specular_albedo(vec3 f0, vec2 ab) {
    return clamp(f0 * ab.x + vec3(ab.y), vec3(0.0f), vec3(1.0f));
}

// The table's texture coordinate for (n.v, roughness): texel centres sit on the grid
// n.v = i / (N - 1), roughness = j / (N - 1), so the exact rows (roughness 0: Schlick) are hit.
vec2 specular_lut_uv(float n_dot_v, float roughness) {
    float n = float(SPECULAR_LUT_SIZE);
    return vec2((clamp(n_dot_v, 0.0f, 1.0f) * (n - 1.0f) + 0.5f) / n, (clamp(roughness, 0.0f, 1.0f) * (n - 1.0f) + 0.5f) / n);
}

// Tangent of the half-aperture of the one cone that stands for the lobe around the mirror
// direction: half of GGX's half vectors lie within tan(theta_h) < alpha of the normal, and a
// reflected direction lies twice theta_h from the mirror direction, so a cone of tan 2 alpha
// holds about half the lobe. At least 0.002 (a mirror's cone is a ray of the finest voxels).
float specular_cone_tan(float roughness) { return max(2.0f * specular_alpha(roughness), 0.002f); }

#endif
