// The occlusion array (P19-P21) applied to the cones' light: per cone a visibility, per pixel the
// luminance each cone brought (w_i x luminance of L_i, so the cosine weight is in it). The
// indirect irradiance is scaled by the luminance-weighted mean visibility of the cones,
//   E = E_direct + (E - E_direct) * sum(c_i v_i) / sum(c_i),
// exact for each cone's luminance, approximate only where the cones differ in colour as well
// (docs/pipeline-decisions.md, "Where the occlusion array meets the cones"). The includer
// declares `occlusion_array` (sampler2DArray, 16 layers) and `push` (TracePush).
#ifndef CONESCOPE_SHADERS_SHARED_OCCLUSION_APPLY_GLSL
#define CONESCOPE_SHADERS_SHARED_OCCLUSION_APPLY_GLSL

const int OCCLUSION_LAYERS = 16;

float cone_luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// The 16 cone luminances relative to their largest, square-root encoded in 8 bits each.
uvec4 pack_cone_weights(float cone[OCCLUSION_LAYERS]) {
    float m = 0.0;
    for (int i = 0; i < OCCLUSION_LAYERS; ++i) m = max(m, cone[i]);
    uvec4 packed = uvec4(0u);
    if (m <= 0.0) return packed;
    for (int i = 0; i < OCCLUSION_LAYERS; ++i) {
        uint q = uint(round(sqrt(clamp(cone[i] / m, 0.0, 1.0)) * 255.0));
        packed[i / 4] |= q << (8 * (i % 4));
    }
    return packed;
}

void unpack_cone_weights(uvec4 packed, out float cone[OCCLUSION_LAYERS]) {
    for (int i = 0; i < OCCLUSION_LAYERS; ++i) {
        float q = float((packed[i / 4] >> (8 * (i % 4))) & 255u) / 255.0;
        cone[i] = q * q;
    }
}

// The visibility of each cone at full-resolution pixel `pixel` (all 1 when the array is off).
void pixel_visibility(ivec2 pixel, out float vis[OCCLUSION_LAYERS]) {
    if (push.occlusion.x == 0u) {
        for (int i = 0; i < OCCLUSION_LAYERS; ++i) vis[i] = 1.0;
        return;
    }
    ivec2 texel = pixel / int(push.occlusion.y);
    for (int i = 0; i < OCCLUSION_LAYERS; ++i) vis[i] = texelFetch(occlusion_array, ivec3(texel, i), 0).r;
}

float cone_visibility_ratio(float cone[OCCLUSION_LAYERS], float vis[OCCLUSION_LAYERS]) {
    float num = 0.0, den = 0.0;
    for (int i = 0; i < OCCLUSION_LAYERS; ++i) {
        num += cone[i] * vis[i];
        den += cone[i];
    }
    return den > 0.0 ? num / den : 1.0;
}

vec3 occluded_irradiance(vec3 total, vec3 direct, float cone[OCCLUSION_LAYERS], float vis[OCCLUSION_LAYERS]) {
    return direct + (total - direct) * cone_visibility_ratio(cone, vis);
}

#endif
