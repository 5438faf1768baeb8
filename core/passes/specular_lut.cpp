// The split-sum table of the specular lobe (Karis 2013), integrated once at start-up from the
// shared BRDF (shaders/shared/specular_brdf.glsl), so the table and the shaders cannot disagree.
#include <cmath>

#include "core/passes/specular.h"
#include "shaders/shared/prelude.h"

namespace cs::specular_brdf {
using namespace cs::glsl;
using glm::cos;
using glm::sin;
#include "shaders/shared/specular_brdf.glsl"
}  // namespace cs::specular_brdf

namespace cs {

std::vector<glm::vec2> specular_split_sum_table(int samples) {
    namespace b = specular_brdf;
    const int n = SPECULAR_LUT_SIZE;
    std::vector<glm::vec2> table(size_t(n) * n);
    for (int j = 0; j < n; ++j) {
        const float roughness = float(j) / float(n - 1);
        const float alpha = b::specular_alpha(roughness);
        for (int i = 0; i < n; ++i) {
            const float n_dot_v = std::max(float(i) / float(n - 1), 1e-3f);
            const glm::vec3 v(std::sqrt(1.0f - n_dot_v * n_dot_v), 0.0f, n_dot_v);
            double a = 0.0, bb = 0.0;
            for (int s = 0; s < samples; ++s) {
                // Hammersley points.
                uint32_t bits = uint32_t(s);
                bits = (bits << 16u) | (bits >> 16u);
                bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
                bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
                bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
                bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
                const float u1 = (float(s) + 0.5f) / float(samples), u2 = float(bits) * 2.3283064365386963e-10f;
                const glm::vec3 h = b::ggx_half_vector(u1, u2, alpha);
                const float v_dot_h = glm::dot(v, h);
                const glm::vec3 l = 2.0f * v_dot_h * h - v;
                const float n_dot_l = l.z, n_dot_h = h.z;
                if (n_dot_l <= 0.0f || v_dot_h <= 0.0f) continue;
                // D cos(h) / (4 v.h) is the pdf of l; f cos(l) / pdf = 4 V v.h n.l / n.h.
                const float g = 4.0f * b::smith_visibility(n_dot_v, n_dot_l, alpha) * v_dot_h * n_dot_l / n_dot_h;
                const float fc = b::schlick_weight(v_dot_h);
                a += (1.0 - fc) * g;
                bb += fc * g;
            }
            table[size_t(j) * n + size_t(i)] = glm::vec2(float(a / samples), float(bb / samples));
        }
    }
    return table;
}

}  // namespace cs
