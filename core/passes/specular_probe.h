// The march probe's CPU snapshot: what the specular pass (P24) marched at one picked texel, step
// by step, as the GPU recorded it (GpuMarchProbe in shaders/shared/gpu_types.h). The distance tab
// draws it as spheres, one per step, each as large as the distance the step read. Plain data, no
// Vulkan: views/ reads it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace cs {

namespace gpu {
struct GpuMarchProbe;
}

enum class MarchStepAction { Advance, Cover, Pass };  // SPECULAR_STEP_*
enum class MarchEnd { NoLobe, Cutoff, Sky, OutOfSteps, Covered, NoCone };  // SPECULAR_END_*
const char* march_step_action_name(MarchStepAction a);  // "advance", "cover", "pass"
const char* march_end_name(MarchEnd e);  // "no-lobe", "cutoff", "sky", "out-of-steps", "covered", "no-cone"

struct MarchStep {
    glm::vec3 point{0.0f};       // where the step read the fields (world, m)
    float distance_m = 0.0f;     // the distance read there, min(geometry, lights), in m
    int level = 0;               // the cascade level read
    float t = 0.0f;              // distance along the cone from its origin (m)
    float cone_radius = 0.0f;    // the cone's radius at t (m)
    MarchStepAction action = MarchStepAction::Advance;
};

struct MarchTrace {
    glm::uvec2 texel{0};         // the specular image's texel (full-resolution pixel / specular.scale)
    uint32_t serial = 0;         // the frame serial that wrote it
    MarchEnd end = MarchEnd::NoLobe;
    int cones = 0;               // cones the pixel marched (the first is recorded)
    glm::vec3 origin{0.0f};      // world, m
    glm::vec3 direction{0.0f};   // unit
    float tan_half = 0.0f;
    float hit_distance = -1.0f;  // m along the cone to the first surface; -1 sky, -2 out of steps
    glm::vec3 radiance{0.0f};    // what the recorded cone gathered
    float transmittance = 1.0f;  // what got through to its end
    std::vector<MarchStep> steps;
};

// The probe buffer's contents as a trace; `steps` clamped to SPECULAR_PROBE_STEPS.
MarchTrace march_trace_from(const gpu::GpuMarchProbe& probe, glm::uvec2 texel);

}  // namespace cs
