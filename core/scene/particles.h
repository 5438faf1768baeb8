// The particle simulation of P22: the live particles of a scene at time t, on the CPU.
//
// Contract: simulate_particles(scene, t) is a pure function of (scene, t). Particle k of emitter
// e is born at start_s + k / rate_per_s; its spawn point and velocity spread come from a
// counter-based hash of (e, k, draw), so the result does not depend on which frames came before,
// on the frame rate or on the machine (double-precision closed form, then rounded to float).
// The list is in (emitter, k) order; the draw sorts its own copy back to front.
#pragma once

#include "core/scene/scene.h"
#include "shaders/shared/particle_types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace cs {

// The most particles one emitter may have alive at once (rate_per_s * lifetime_s): validate_scene
// refuses more, so a typo (rate 1e9) cannot allocate gigabytes.
inline constexpr double kMaxLiveParticlesPerEmitter = 1.0e6;

std::vector<gpu::GpuParticle> simulate_particles(const Scene& scene, double t_seconds);

// The most particles simulate_particles can return at any time: per emitter ceil(rate x
// lifetime) + 1 (particles k with (since - life) rate < k <= since rate, plus one for rounding).
// The particle buffers are sized by it (issue 13: the demo's 4 emitters need a few hundred, not
// particles.max).
uint64_t max_live_particles(const Scene& scene);

// FNV-1a 64 over the particles' bytes, as 16 hex digits: "same particles" means the same hash.
std::string particle_hash(const std::vector<gpu::GpuParticle>& particles);

// Checks one emitter's fields (ranges, finiteness, the mesh it names); validate_scene calls it.
Status validate_emitter(const Scene& scene, const ParticleEmitter& e, const std::string& where);

}  // namespace cs
