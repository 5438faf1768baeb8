#include "core/passes/particle_probe.h"

#include <algorithm>
#include <cmath>

namespace cs {

namespace {
glm::vec3 view_row(const glm::mat4& view, int row) { return glm::vec3(view[0][row], view[1][row], view[2][row]); }
}  // namespace

std::optional<ParticleHit> pick_particle(const std::vector<gpu::GpuParticle>& sorted, const glm::mat4& view,
                                         const glm::vec3& eye, const glm::vec3& ray_dir, float scene_t) {
    const glm::vec3 right = view_row(view, 0), up = view_row(view, 1), forward = -view_row(view, 2);
    const float dir_forward = glm::dot(ray_dir, forward);
    if (dir_forward <= 0.0f) return std::nullopt;
    std::optional<ParticleHit> front;
    for (size_t i = 0; i < sorted.size(); ++i) {  // farthest first: the last hit is drawn over the others
        const glm::vec4 ps = sorted[i].position_size;
        if (sorted[i].albedo_opacity.a <= 0.0f || ps.w <= 0.0f) continue;
        const float plane = glm::dot(glm::vec3(ps) - eye, forward);
        if (plane <= 0.0f) continue;
        const float t = plane / dir_forward;
        if (t >= scene_t) continue;
        const glm::vec3 q = eye + ray_dir * t - glm::vec3(ps);
        const float u = glm::dot(q, right) / ps.w, v = glm::dot(q, up) / ps.w;
        if (u * u + v * v >= 1.0f) continue;
        ParticleHit hit;
        hit.index = int(i);
        hit.u = u;
        hit.v = v;
        hit.t = t;
        const auto nearest = [](float c) {
            return std::clamp(int(std::lround((c + 1.0f) * 0.5f * float(PARTICLE_GRID - 1))), 0, PARTICLE_GRID - 1);
        };
        hit.vertex = nearest(v) * PARTICLE_GRID + nearest(u);
        front = hit;
    }
    return front;
}

ParticlePick particle_pick_from(const ParticleHit& hit, const gpu::GpuParticle& particle, const glm::mat4& view,
                                const gpu::GpuParticleVertexLight* lights, const gpu::GpuParticleProbe& probe) {
    ParticlePick pick;
    pick.hit = hit;
    pick.centre = glm::vec3(particle.position_size);
    pick.half_size = particle.position_size.w;
    pick.right = view_row(view, 0);
    pick.up = view_row(view, 1);
    pick.albedo = glm::vec3(particle.albedo_opacity);
    pick.opacity = particle.albedo_opacity.a;
    for (int corner = 0; corner < PARTICLE_VERTICES; ++corner) {  // as particle_light.comp
        const float u = float(corner % PARTICLE_GRID) / float(PARTICLE_GRID - 1) * 2.0f - 1.0f;
        const float w = float(corner / PARTICLE_GRID) / float(PARTICLE_GRID - 1) * 2.0f - 1.0f;
        ParticleVertexProbe& out = pick.vertices[size_t(corner)];
        out.position = pick.centre + (u * pick.right + w * pick.up) * pick.half_size;
        const gpu::GpuParticleVertexLight& l = lights[corner];
        const gpu::GpuParticleProbeVertex& sh = probe.vertices[corner];
        out.sh = {sh.sh_r, sh.sh_g, sh.sh_b};
        out.irradiance = glm::vec3(l.irradiance);
        out.sun_visibility = l.irradiance.a;
        out.radiance = glm::vec3(l.radiance);
    }
    return pick;
}

glm::vec4 sh_luminance(const std::array<glm::vec4, 3>& sh) { return 0.2126f * sh[0] + 0.7152f * sh[1] + 0.0722f * sh[2]; }

}  // namespace cs
