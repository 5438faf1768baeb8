// The specular lobe of the G-buffer pixel a specular texel stands for (P24), shared by the
// specular march and the combine pass, so the diffuse factor combine applies is computed by the
// same code from the same pixel as the lobe the march reflects with (issue 13: combine computes
// the factor instead of reading a full-resolution image of it, 15.8 MiB at 1920x1080).
// Requires, before the include: the uniform `frame` (FrameConstants), the samplers
// gbuffer_depth, gbuffer_normal, gbuffer_albedo, gbuffer_material and split_sum_table, and
// common.glsl and specular_brdf.glsl.
#ifndef CONESCOPE_SHADERS_SHARED_SPECULAR_SURFACE_GLSL
#define CONESCOPE_SHADERS_SHARED_SPECULAR_SURFACE_GLSL

struct SpecularSurface {
    bool lobe;          // geometry with a specular lobe (false: the sky, or F0 = 0)
    vec3 n;             // unit normal
    vec3 p;             // world position (m)
    vec3 v;             // unit direction to the eye
    float n_dot_v;      // at least 1e-3
    vec4 material;      // the G-buffer's: r roughness, g metalness, b dielectric f0
    vec3 f0;
    vec3 lobe_albedo;   // F0 A + B from the split-sum table
};

// The full-resolution pixel that specular texel q (at 1/scale) stands for: its centre pixel.
ivec2 specular_texel_pixel(ivec2 q, int scale) {
    return min(q * scale + scale / 2, ivec2(frame.frame_info.xy) - 1);
}

SpecularSurface specular_surface(ivec2 full) {
    SpecularSurface s;
    vec4 normal_w = texelFetch(gbuffer_normal, full, 0);
    s.material = texelFetch(gbuffer_material, full, 0);
    s.f0 = specular_f0(texelFetch(gbuffer_albedo, full, 0).rgb, s.material.g, s.material.b);
    s.lobe = normal_w.w != 0.0 && has_specular(s.f0);
    s.n = vec3(0.0, 0.0, 1.0);
    s.p = vec3(0.0);
    s.v = vec3(0.0, 0.0, 1.0);
    s.n_dot_v = 1.0;
    s.lobe_albedo = vec3(0.0);
    if (!s.lobe) return s;
    s.n = normalize(normal_w.xyz);
    s.p = reconstruct_world_position(full, vec2(frame.frame_info.xy), texelFetch(gbuffer_depth, full, 0).r,
                                     frame.inv_view_proj);
    s.v = normalize(frame.camera_position.xyz - s.p);
    s.n_dot_v = max(dot(s.n, s.v), 1e-3);
    s.lobe_albedo = specular_albedo(s.f0, textureLod(split_sum_table, specular_lut_uv(s.n_dot_v, s.material.r), 0.0).rg);
    return s;
}

// What of the diffuse the lobe leaves: (1 - lobe albedo) (1 - metalness); exactly 1 without a lobe.
vec3 specular_diffuse_factor(SpecularSurface s) {
    return s.lobe ? (vec3(1.0) - s.lobe_albedo) * (1.0 - s.material.g) : vec3(1.0);
}

#endif
