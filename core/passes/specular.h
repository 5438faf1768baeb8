// P24, the specular ray march (issue 15), as the pass `specular` (group specular) after the
// screen trace and before combine; shaders/specular.comp says what it computes, and
// shaders/shared/specular_brdf.glsl the material model. Its distance fields and SH cascades are
// built by the cascade passes (cascade-sh, cascade-jfa-*, cascade-distance). The combine pass
// adds what it writes to the diffuse.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "core/graph/pass_graph.h"
#include "core/passes/specular_probe.h"
#include "core/render/frame_resources.h"
#include "core/vk/pipeline.h"

namespace cs {

class Cascades;
class ParamRegistry;

// The live parameters, read once a frame.
struct SpecularSettings {
    bool enabled = true;
    int steps = 64;               // per cone
    float hit_threshold = 0.25f;  // voxels
    int cones = 8;                // for rough lobes
    float glossy_below = 0.3f;    // roughness under which one cone along the mirror direction
    float roughness_cutoff = 0.8f;  // above: no march, the diffuse irradiance / pi stands in
    float bias_voxels = 1.0f;     // the march starts this many level-0 voxels off the surface
    static SpecularSettings read(const ParamRegistry& params);
};

// What the pass writes, at 1/specular.scale of the frame's width and height (shaders/specular.comp),
// and its split-sum table, which combine reads too (the diffuse factor, specular_surface.glsl).
struct SpecularImages {
    Image radiance;        // rgb reflected radiance
    Image split_sum_table; // SPECULAR_LUT_SIZE^2 (A, B), specular_split_sum_table()
    Image march;           // r steps, g first hit distance (m; -1 sky, -2 out of steps), b cones, a 1 = specular;
                           // 1 x 1 and not written unless specular.march_image (march_kept)
    bool march_kept = false;
    uint32_t scale = 1;
    static SpecularImages create(Context& ctx, const ParamRegistry& params, uint32_t width, uint32_t height);
};

// The split-sum table (A, B) of GGX with Smith visibility and Schlick's Fresnel over n.v (x) and
// roughness (y), SPECULAR_LUT_SIZE^2 entries, integrated here by importance sampling with
// `samples` half vectors each (specular_lut.cpp); row 0 (roughness 0) is exactly Schlick's
// (1 - (1-n.v)^5, (1-n.v)^5).
std::vector<glm::vec2> specular_split_sum_table(int samples = 512);

class SpecularPass {
public:
    static void declare_params(ParamRegistry& params);

    SpecularPass(Context& ctx, const ParamRegistry& params, Cascades& cascades, GBuffer& gbuffer,
                 FrameConstantsRing& frame_constants, Image& diffuse_irradiance, SpecularImages& images);
    ~SpecularPass();

    // `enabled`: whether the cone-traced shading is shown this frame.
    PassDesc pass(std::function<bool()> enabled);
    void set_settings(const SpecularSettings& settings) { settings_ = settings; }
    const SpecularSettings& settings() const { return settings_; }
    Image& split_sum_table() { return images_.split_sum_table; }

    // The march probe: the frames recorded from now on write the march of the texel holding
    // full-resolution pixel `pixel` (nothing: no texel) into the probe buffer.
    void set_probe(std::optional<glm::uvec2> pixel);
    std::optional<glm::uvec2> probe_pixel() const { return probe_pixel_; }
    // The probe's march from the last frame recorded, or nothing when no probe was set for that
    // frame or the pass did not run in it (specular off). Waits for the queue to be idle.
    std::optional<MarchTrace> read_probe();

private:
    SpecularImages& images_;
    SpecularSettings settings_;
    Buffer probe_;
    std::optional<glm::uvec2> probe_pixel_;
    uint32_t serial_ = 0;           // bumped by every recorded frame: what the probe's header must show
    bool probe_recorded_ = false;   // the last recorded frame ran the pass with the probe set
    UniqueHandle<VkSampler> nearest_, linear_;
    BindingTable bindings_;
    ComputePipeline pipeline_;
};

}  // namespace cs
