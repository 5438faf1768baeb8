// The reference: a CPU path tracer on Embree of the very Scene the passes render, with the
// same camera and pixel footprint, so that ConeScope's light can be measured against it.
//
// Light transport (docs/quality.md says why each choice):
//   - Lambertian surfaces, two-sided; emission one-sided, on the side the vertex normals point.
//   - Next-event estimation at every vertex for the sun (a disc of its angular diameter), every
//     point light (a sphere of its radius and radiance I / (pi r^2), sampled in the cone it
//     subtends; a point where r = 0) and one emissive triangle chosen by power. Emission found
//     by a bounce ray is not added (NEE counts it), so there is no double counting and no MIS.
//   - The uniform sky is found by bounce rays (cosine sampling is exact importance sampling
//     of an unoccluded uniform sky). Camera rays that miss see the sky only: ConeScope draws
//     neither the sun disc nor point-light spheres, and neither does the reference.
//   - Russian roulette from bounce `russian_roulette_from` on; at most `max_bounces` bounces.
//
// Each camera path gives every stage at once, by how many reflections the light had made
// before reaching the visible surface x1 (the pixel's surface): E_k, the irradiance at x1 of
// light reflected k - 1 times on the way (E_1 = direct light). Radiance stages add
// Le(x1) + albedo(x1) / pi * sum E_k; irradiance stages are the E sums themselves.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/reference/reference_scene.h"
#include "core/snapshot.h"

namespace cs {

enum class ReferenceStage : int {
    Final = 0,           // radiance, every bounce
    Direct,              // radiance: Le + albedo / pi * E_1 (direct light only, shadowed)
    OneBounce,           // radiance with E_1 + E_2
    TwoBounce,           // radiance with E_1 + E_2 + E_3
    Irradiance,          // irradiance at x1, every bounce (ConeScope's `irradiance` view)
    IrradianceDirect,    // E_1
    IrradianceBounce1,   // E_2: light reflected once before x1 (ConeScope's `bounce-1` view)
    IrradianceBounce2,   // E_3 (ConeScope's `bounce-2` view)
};
inline constexpr int kReferenceStageCount = 8;

struct ReferenceStageInfo {
    ReferenceStage stage;
    const char* name;         // file name stem and JSON key
    bool irradiance;          // W / m^2 at the visible surface (else radiance)
    const char* description;
};
const std::array<ReferenceStageInfo, kReferenceStageCount>& reference_stages();
const ReferenceStageInfo& reference_stage_info(ReferenceStage stage);

struct ReferenceSettings {
    uint32_t width = 320, height = 180;
    uint32_t spp = 64;              // samples per pixel
    int max_bounces = 32;           // indirect bounces after the visible surface; 0 = direct light only
    int russian_roulette_from = 3;  // bounces before Russian roulette may end a path
    uint64_t seed = 1;              // the same seed gives the same image bit for bit
    double time_seconds = 0.0;      // scene time (moving meshes and capsules)
    Camera camera;
    unsigned threads = 0;           // 0: one per hardware thread
};

// Sums of per-sample estimates per pixel, stage and channel: the mean and its standard error.
class ReferenceAccumulator {
public:
    ReferenceAccumulator(uint32_t width, uint32_t height);
    uint32_t width() const { return width_; }
    uint32_t height() const { return height_; }
    uint32_t samples() const { return samples_; }
    // RGBA float: rgb the mean, a the fraction of samples whose camera ray hit geometry.
    ImageSnapshot mean(ReferenceStage stage) const;
    // RGBA float: rgb the standard error of the mean (sample standard deviation / sqrt(n)), a = 1.
    ImageSnapshot standard_error(ReferenceStage stage) const;

private:
    friend class ReferenceRenderer;
    static constexpr int kValues = kReferenceStageCount * 3;
    uint32_t width_, height_, samples_ = 0;
    std::vector<double> sum_, sum_sq_;    // kValues per pixel
    std::vector<uint32_t> geometry_hits_;  // per pixel
};

struct ReferenceStats {
    uint32_t spp = 0;
    uint64_t camera_rays = 0, bounce_rays = 0, shadow_rays = 0;
    double seconds = 0.0;
    unsigned threads = 0;
    uint64_t rays() const { return camera_rays + bounce_rays + shadow_rays; }
    double rays_per_second() const { return seconds > 0.0 ? double(rays()) / seconds : 0.0; }
};

struct ReferenceProgress {
    uint32_t spp_done = 0, spp_target = 0;  // whole passes finished
    double fraction = 0.0;                  // of all samples
    double seconds = 0.0, seconds_left = 0.0;
    uint64_t rays = 0;
};

class ReferenceRenderer {
public:
    ReferenceRenderer(const ReferenceScene& scene, const ReferenceSettings& settings);

    // Renders progressively: passes of 1, 1, 2, 4, ... samples per pixel (so `on_pass` sees the
    // image after each doubling of spp) up to settings.spp. `on_progress` is called from the
    // calling thread about every `progress_interval_s` while a pass runs.
    // A set `cancel` stops the render between tiles; the pass in progress is then dropped, so
    // `out` holds the last whole pass.
    ReferenceStats render(ReferenceAccumulator& out,
                          const std::function<void(const ReferenceAccumulator&, const ReferenceStats&)>& on_pass = {},
                          const std::function<void(const ReferenceProgress&)>& on_progress = {},
                          double progress_interval_s = 1.0, const std::atomic<bool>* cancel = nullptr);

    // One path's estimate for every stage (kReferenceStageCount x rgb) through pixel (x, y),
    // sample `index`; returns whether the camera ray hit geometry. Deterministic in its inputs.
    struct RayCounts {
        uint64_t camera = 0, bounce = 0, shadow = 0;
    };
    bool trace_sample(uint32_t x, uint32_t y, uint32_t index, float* estimate, RayCounts& counts) const;

    // The camera ray through image point (fx, fy) in pixels (row 0 at the top; pixel (x, y)
    // covers [x, x + 1) x [y, y + 1)), exactly as trace_sample shoots it: its unit direction,
    // and its first hit between the near and far planes. For per-pixel geometry (G-buffer-like
    // classification, core/reference/probe_regions.h).
    glm::vec3 camera_direction(float fx, float fy) const;
    ReferenceHit primary_hit(float fx, float fy) const;

private:
    ReferenceHit primary_hit_along(glm::vec3 dir) const;

    const ReferenceScene& scene_;
    ReferenceSettings settings_;
    glm::vec3 forward_, right_, up_;
    float tan_half_fov_, aspect_;
    float epsilon_;
};

}  // namespace cs
