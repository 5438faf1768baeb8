#include "core/passes/screen_occlusion.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "core/cascades/cascades.h"
#include "core/params.h"
#include "core/scene/scene.h"

namespace cs {

namespace {

const BoolParam kSsdo{"ssdo.enabled", false,
                      "P19: screen-space directional occlusion as 2-band SH, intersected with each of the 16 cones",
                      Liveness::Live};
const FloatParam kSsdoRadius{"ssdo.radius", 0.5, 0.02, 8.0, "P19: how far the SSDO looks for occluders, metres",
                             Liveness::Live};
const IntParam kSsdoSamples{"ssdo.samples", 12, 2, 64,
                            "P19: directions the SSDO gathers per pixel (rounded down to an even count)",
                            Liveness::Live};
const FloatParam kSsdoStrength{"ssdo.strength", 1.0, 0.0, 1.0,
                               "P19: 1 applies the SSDO visibility in full, 0 leaves every cone open", Liveness::Live};
const BoolParam kSsdoHalf{"ssdo.half_resolution", true,
                          "P19, P20: the occlusion array at half the width and height (else full resolution)"};
const BoolParam kThickness{"ssdo.thickness", false,
                            "P23: measure the screen-space thickness (ssdo-thickness) that frosts thin objects; about "
                            "as many depth fetches again as the SSDO gather",
                            Liveness::Live};
const BoolParam kCapsules{"capsules.occlusion", false,
                          "P20: the character capsules occlude each of the 16 cones at the pixels near them",
                          Liveness::Live};
const BoolParam kCurvatureBias{"ssdo.curvature_bias", false,
                                "P25: raise the cones' start bias towards ssdo.bias_flat where the SSDO curvature "
                                "metric says the surface is flat or smoothly curved",
                                Liveness::Live};
const FloatParam kBiasFlat{"ssdo.bias_flat", 1.5, 0.0, 4.0,
                           "P25: the start bias, in voxels, on a flat surface (trace.bias where curved)", Liveness::Live};
const FloatParam kCurvatureFull{"ssdo.curvature_full", 0.25, 0.01, 1.0,
                                "P25: the curvature metric from which the bias is trace.bias alone", Liveness::Live};
const FloatParam kCapsuleRange{"capsules.range", 6.0, 1.0, 50.0,
                               "P20: a capsule occludes pixels within this many of its radii of its axis",
                               Liveness::Live};

const BoolParam kDynamic{"dynamic.occlusion", false,
                         "P21: the dynamic meshes occlude each of the 16 cones at the pixels near them, by their "
                         "visibility baked at load",
                         Liveness::Live};
const FloatParam kDynamicStrength{"dynamic.strength", 1.0, 0.0, 1.0,
                                  "P21: 1 applies the dynamic meshes' occlusion in full, 0 leaves every cone open",
                                  Liveness::Live};
const IntParam kDynamicResolution{"dynamic.bake_resolution", 16, 4, 64,
                                  "P21: texels per axis of each dynamic mesh's baked visibility grid"};
const IntParam kDynamicRays{"dynamic.bake_rays", 128, 16, 4096,
                            "P21: rays per texel of the visibility bake (Fibonacci directions over the sphere)"};

}  // namespace

void ScreenOcclusion::declare_params(ParamRegistry& p) {
    kSsdo.declare(p);
    kSsdoRadius.declare(p);
    kSsdoSamples.declare(p);
    kSsdoStrength.declare(p);
    kThickness.declare(p);
    kSsdoHalf.declare(p);
    kCapsules.declare(p);
    kCapsuleRange.declare(p);
    kCurvatureBias.declare(p);
    kBiasFlat.declare(p);
    kCurvatureFull.declare(p);
    kDynamic.declare(p);
    kDynamicStrength.declare(p);
    kDynamicResolution.declare(p);
    kDynamicRays.declare(p);
}

ScreenOcclusionSettings ScreenOcclusionSettings::read(const ParamRegistry& p) {
    ScreenOcclusionSettings s;
    s.ssdo = kSsdo.read(p);
    s.ssdo_radius_m = kSsdoRadius.read(p);
    s.ssdo_samples = std::max(2, kSsdoSamples.read(p) / 2 * 2);
    s.ssdo_strength = kSsdoStrength.read(p);
    s.thickness = kThickness.read(p);
    s.capsules = kCapsules.read(p);
    s.capsule_range = kCapsuleRange.read(p);
    s.curvature_bias = kCurvatureBias.read(p);
    s.bias_flat_voxels = kBiasFlat.read(p);
    s.curvature_full = kCurvatureFull.read(p);
    s.dynamic = kDynamic.read(p);
    s.dynamic_strength = kDynamicStrength.read(p);
    return s;
}

ScreenOcclusion::ScreenOcclusion(Context& ctx, const ParamRegistry& params, const Scene& scene, Cascades& cascades,
                                 GBuffer& gbuffer, FrameConstantsRing& frame_constants)
    : ctx_(ctx), scene_(scene), cascades_(cascades), gbuffer_(gbuffer), frame_constants_(frame_constants),
      scale_(kSsdoHalf.read(params) ? 2u : 1u), settings_(ScreenOcclusionSettings::read(params)) {
    const uint32_t w = (gbuffer.depth.desc().width + scale_ - 1) / scale_;
    const uint32_t h = (gbuffer.depth.desc().height + scale_ - 1) / scale_;
    occlusion_ = create_image_2d_array(ctx, "occlusion-array", VK_FORMAT_R8_UNORM, w, h, kLayers,
                                       VK_IMAGE_USAGE_STORAGE_BIT);
    ssdo_sh_ = create_image_2d(ctx, "ssdo-visibility", VK_FORMAT_R16G16B16A16_SFLOAT, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
    curvature_ = create_image_2d(ctx, "ssdo-curvature", VK_FORMAT_R8_UNORM, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
    thickness_ = create_image_2d(ctx, "ssdo-thickness", VK_FORMAT_R32_SFLOAT, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
    capsule_count_ = uint32_t(std::min<size_t>(scene.capsules.size(), kMaxCapsules));
    for (auto& b : capsules_)
        b = Buffer(ctx, "capsules", sizeof(gpu::GpuCapsule) * kMaxCapsules, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                   MemoryKind::Upload);
    nearest_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    make_ssdo();
    make_capsule_occlusion();
    make_dynamic_occlusion({uint32_t(kDynamicResolution.read(params)), uint32_t(kDynamicRays.read(params))});
}

ScreenOcclusion::~ScreenOcclusion() = default;

void ScreenOcclusion::prepare_frame(uint32_t slot, double t_seconds, glm::vec3 camera,
                                    const ScreenOcclusionSettings& settings) {
    settings_ = settings;
    std::vector<gpu::GpuCapsule> all;
    for (const Capsule& c : scene_.capsules) {
        glm::vec3 a, b;
        c.endpoints_at(t_seconds, a, b);
        all.push_back({glm::vec4(a, c.radius), glm::vec4(b, 0.0f)});
    }
    // More than the block holds: the ones nearest the camera.
    if (all.size() > kMaxCapsules) {
        auto distance = [&](const gpu::GpuCapsule& c) { return glm::length(glm::vec3(c.a_radius) - camera); };
        std::nth_element(all.begin(), all.begin() + long(kMaxCapsules), all.end(),
                         [&](const auto& x, const auto& y) { return distance(x) < distance(y); });
        all.resize(kMaxCapsules);
    }
    all.resize(kMaxCapsules, gpu::GpuCapsule{});
    std::memcpy(capsules_[slot].mapped(), all.data(), all.size() * sizeof(gpu::GpuCapsule));
    write_dynamic_objects(slot, t_seconds, camera);
}

gpu::OcclusionPush ScreenOcclusion::push() const {
    gpu::OcclusionPush p{};
    uint32_t flags = 0;
    if (settings_.ssdo || settings_.curvature_bias) flags |= OCCLUSION_SSDO;  // P25's metric needs it too
    if (settings_.ssdo) flags |= OCCLUSION_SSDO_CONES;  // only ssdo.enabled occludes the cones
    if (settings_.thickness) flags |= OCCLUSION_THICKNESS;
    if (settings_.capsules && capsule_count_ > 0) flags |= OCCLUSION_CAPSULES;
    if (settings_.dynamic && dynamic_count_ > 0) flags |= OCCLUSION_DYNAMIC;
    p.size = glm::uvec4(occlusion_.desc().width, occlusion_.desc().height, scale_, flags);
    p.params = glm::vec4(settings_.ssdo_radius_m, float(settings_.ssdo_samples), settings_.ssdo_strength,
                         settings_.capsule_range);
    p.counts = glm::uvec4(capsule_count_, dynamic_count_, 0, 0);
    p.dynamic = glm::vec4(settings_.dynamic_strength, 0.0f, 0.0f, 0.0f);
    return p;
}

void ScreenOcclusion::add_passes(PassGraph& graph, std::function<bool()> enabled) {
    graph.add_pass(ssdo_pass([this, enabled] { return settings_.ssdo_pass_runs() && enabled(); }));
    graph.add_pass(capsule_occlusion_pass(
        [this, enabled] { return settings_.capsules && capsule_count_ > 0 && enabled(); }));
    graph.add_pass(dynamic_occlusion_pass(
        [this, enabled] { return settings_.dynamic && dynamic_count_ > 0 && enabled(); }));
}

}  // namespace cs
