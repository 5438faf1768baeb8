// The SH lobe view's particle (P22, issue 16): which billboard a picked pixel shows, found on the
// CPU the way shaders/particles.comp draws it, and that billboard's lit vertices as particle-light
// wrote them (GpuParticleVertexLight: the isotropic irradiance, the sun's visibility) and particle-light's probe wrote them (the incoming
// radiance's L1 SH per channel). Plain data, no Vulkan: views/ reads it.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "shaders/shared/particle_types.h"

namespace cs {

// The billboard a view ray meets last in the draw's back-to-front order (so the one in front),
// as particles.comp places it: in the plane through its centre facing the camera (along the
// view's forward axis), inside its round puff (u^2 + v^2 < 1) and nearer than the surface behind.
struct ParticleHit {
    int index = -1;          // in the uploaded (sorted) order: GpuParticle index and vertex_light block
    float u = 0.0f, v = 0.0f;  // on the billboard, -1..1 along the camera's right and up
    float t = 0.0f;          // distance along the ray (m)
    int vertex = 0;          // the nearest of its PARTICLE_GRID^2 vertices (row-major, j * GRID + i)
};
// `view`: the frame's view matrix (its rows give right, up and -forward); `ray_dir` unit, from
// `eye`; `scene_t`: the distance to the G-buffer's surface along the ray (infinity on the sky).
// Particles of zero opacity are skipped (they draw nothing).
std::optional<ParticleHit> pick_particle(const std::vector<gpu::GpuParticle>& sorted, const glm::mat4& view,
                                         const glm::vec3& eye, const glm::vec3& ray_dir, float scene_t);

// A pick's view ray, from the frame that showed the pixel.
struct ParticleRay {
    glm::mat4 view{1.0f};
    glm::vec3 eye{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit
    float scene_t = 0.0f;                    // to the G-buffer's surface (infinity: sky)
};

struct ParticleVertexProbe {
    glm::vec3 position{0.0f};    // world, m
    std::array<glm::vec4, 3> sh{};  // r, g, b: L1 SH of the incoming radiance (sun excepted), (Y00, y, z, x)
    glm::vec3 irradiance{0.0f};  // isotropic irradiance (W/m^2), the sun's shadowed share included
    float sun_visibility = 0.0f;
    glm::vec3 radiance{0.0f};    // what it scatters towards the eye
};

// The picked billboard and its lit vertices.
struct ParticlePick {
    ParticleHit hit;
    glm::vec3 centre{0.0f};
    float half_size = 0.0f;      // m
    glm::vec3 right{1, 0, 0}, up{0, 1, 0};  // the camera's, as the billboard was drawn
    glm::vec3 albedo{0.0f};
    float opacity = 0.0f;
    std::array<ParticleVertexProbe, PARTICLE_VERTICES> vertices{};
};

// The vertex positions of the hit billboard (as particle-light places them), its vertices'
// lights (PARTICLE_VERTICES of the per-vertex buffer) and SH (the probe).
ParticlePick particle_pick_from(const ParticleHit& hit, const gpu::GpuParticle& particle, const glm::mat4& view,
                                const gpu::GpuParticleVertexLight* lights, const gpu::GpuParticleProbe& probe);

// The luminance (Rec. 709) of a vertex's SH, one L1 function.
glm::vec4 sh_luminance(const std::array<glm::vec4, 3>& sh);

}  // namespace cs
