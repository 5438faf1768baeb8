// The subsurface probe's CPU snapshot: what the subsurface pass (P23) read at one picked pixel,
// sample by sample along its march through the object, as the GPU recorded it
// (GpuSubsurfaceProbe in shaders/shared/gpu_types.h). The SH lobe view draws each sample's SH
// (the light the voxels there send out) on the march. Plain data, no Vulkan: views/ reads it.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace cs {

namespace gpu {
struct GpuSubsurfaceProbe;
}

struct SubsurfaceSample {
    glm::vec3 point{0.0f};      // world, m
    float t = 0.0f;             // along the view ray from the surface (m)
    int level = 0;              // the cascade level read
    float footprint_m = 0.0f;   // the footprint diameter the level was chosen for (m)
    glm::vec3 seen{0.0f};       // radiance the shown surfaces send to the far side (+d)
    float coverage = 0.0f;      // their coverage that way (0: nothing shown, the sample adds nothing)
    glm::vec4 sh[4]{};          // the SH read: per coefficient (Y00, y, z, x), premultiplied rgb and coverage
};

struct SubsurfaceTrace {
    glm::uvec2 pixel{0};
    uint32_t serial = 0;
    bool marched = false;       // false: the pixel is opaque (translucency 0) or has no geometry
    glm::vec3 origin{0.0f};     // the visible surface point (world, m)
    glm::vec3 direction{0.0f};  // away from the eye
    float thickness_m = 0.0f;
    float transmittance = 0.0f; // exp(-thickness / mfp)
    float translucency = 0.0f;
    glm::vec3 back{0.0f};       // the coverage-weighted mean of the samples' radiance
    float covered = 0.0f;       // the coverage summed
    glm::vec3 result{0.0f};     // what the pixel adds to the image
    std::vector<SubsurfaceSample> samples;
};

// The probe buffer's contents; samples clamped to SUBSURFACE_PROBE_SAMPLES.
SubsurfaceTrace subsurface_trace_from(const gpu::GpuSubsurfaceProbe& probe, glm::uvec2 pixel);

}  // namespace cs
