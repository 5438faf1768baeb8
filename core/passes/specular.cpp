// Pass specular (P24; shaders/specular.comp): the reflected light per pixel, by marching the
// cascades' distance fields along the reflected view direction and reading the SH cascades.
#include "core/passes/specular.h"

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstring>

#include "core/cascades/cascades.h"
#include "core/params.h"

namespace cs {

namespace {

const BoolParam kEnabled{"specular.enabled", true,
                         "P24: reflections (the specular march) and the lights' highlights; false: diffuse only, the "
                         "image as before specular existed",
                         Liveness::Live};
const IntParam kScale{"specular.scale", 1, 1, 4,
                      "march at 1/scale of the width and of the height; the combine takes the nearest texel (a "
                      "preview-quality upscale, no edge awareness)"};
const IntParam kSteps{"specular.steps", 64, 4, 512, "most sphere-tracing steps per cone; a cone out of steps ends dark",
                      Liveness::Live};
const FloatParam kHitThreshold{"specular.hit_threshold", 0.25, 0.0, 4.0,
                               "a cone meets a surface within this many voxels (plus its own radius) of a seed",
                               Liveness::Live};
const IntParam kCones{"specular.cones", 8, 1, 16, "cones per pixel for rough lobes (roughness >= specular.glossy_below)",
                      Liveness::Live};
const FloatParam kGlossyBelow{"specular.glossy_below", 0.3, 0.0, 1.0,
                              "roughness under which one cone along the mirror direction stands for the lobe",
                              Liveness::Live};
const FloatParam kCutoff{"specular.roughness_cutoff", 0.8, 0.0, 1.0,
                         "roughness above which nothing is marched: the diffuse irradiance / pi stands in for the lobe",
                         Liveness::Live};
const FloatParam kBias{"specular.bias", 1.0, 0.0, 4.0, "the march starts this many level-0 voxels off the surface",
                       Liveness::Live};
const BoolParam kMarchImage{"specular.march_image", false,
                            "keep the march image (steps, first hit, cones per pixel: 8 bytes a pixel) for the "
                            "specular-steps and specular-hit-distance views, which set it, and --dump-passes; false: "
                            "1 x 1, not written (the final image is the same either way)"};

}  // namespace

void SpecularPass::declare_params(ParamRegistry& p) {
    kEnabled.declare(p);
    kScale.declare(p);
    kSteps.declare(p);
    kHitThreshold.declare(p);
    kCones.declare(p);
    kGlossyBelow.declare(p);
    kCutoff.declare(p);
    kBias.declare(p);
    kMarchImage.declare(p);
}

SpecularSettings SpecularSettings::read(const ParamRegistry& p) {
    SpecularSettings s;
    s.enabled = kEnabled.read(p);
    s.steps = kSteps.read(p);
    s.hit_threshold = kHitThreshold.read(p);
    s.cones = kCones.read(p);
    s.glossy_below = kGlossyBelow.read(p);
    s.roughness_cutoff = kCutoff.read(p);
    s.bias_voxels = kBias.read(p);
    return s;
}

SpecularImages SpecularImages::create(Context& ctx, const ParamRegistry& params, uint32_t width, uint32_t height) {
    SpecularImages images;
    images.scale = uint32_t(kScale.read(params));
    const uint32_t w = (width + images.scale - 1) / images.scale, h = (height + images.scale - 1) / images.scale;
    const VkFormat rgba16 = VK_FORMAT_R16G16B16A16_SFLOAT;
    images.radiance = create_image_2d(ctx, "specular-radiance", kAddedRadianceFormat, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
    const std::vector<glm::vec2> table = specular_split_sum_table();
    const uint32_t table_size = uint32_t(std::lround(std::sqrt(double(table.size()))));  // SPECULAR_LUT_SIZE
    std::vector<uint16_t> texels;
    texels.reserve(table.size() * 4);
    for (const glm::vec2& ab : table)
        for (float c : {ab.x, ab.y, 0.0f, 1.0f}) texels.push_back(glm::packHalf1x16(c));
    images.split_sum_table = create_image_2d(ctx, "specular-split-sum", rgba16, table_size, table_size,
                                             VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    images.split_sum_table.upload(texels.data(), texels.size() * sizeof(uint16_t));
    images.march_kept = kMarchImage.read(params);
    if (images.march_kept) {
        images.march = create_image_2d(ctx, "specular-march", rgba16, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
    } else {
        // Never written, but still the pass's output: zeroed once, so a capture's hash of it is
        // the same in every run.
        images.march = create_image_2d(ctx, "specular-march", rgba16, 1, 1,
                                       VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        const uint16_t zeros[4] = {0, 0, 0, 0};
        images.march.upload(zeros, sizeof zeros);
    }
    return images;
}

SpecularPass::SpecularPass(Context& ctx, const ParamRegistry& params, Cascades& cascades, GBuffer& gbuffer,
                           FrameConstantsRing& frame_constants, Image& diffuse_irradiance, SpecularImages& images)
    : images_(images), settings_(SpecularSettings::read(params)) {
    nearest_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    probe_ = Buffer(ctx, "specular-march-probe", sizeof(gpu::GpuMarchProbe),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    MemoryKind::DeviceLocal);
    const std::vector<std::byte> zeros(sizeof(gpu::GpuMarchProbe));  // serial 0: no frame wrote it
    probe_.upload(zeros.data(), zeros.size());
    CascadeTextures& t = cascades.textures();
    SceneGpu& scene = cascades.scene_gpu();
    bindings_.uniform(0, frame_constants.slots)
        .uniform(1, cascades.constants_ring())
        .sampled_image(2, gbuffer.depth, nearest_)
        .sampled_image(3, gbuffer.normal, nearest_)
        .sampled_image(4, gbuffer.albedo, nearest_)
        .sampled_image(5, gbuffer.material, nearest_)
        .sampled_image(6, t.sh, linear_)
        .sampled_image(7, t.distance, linear_)
        .sampled_image(9, diffuse_irradiance, nearest_)
        .storage_buffer(10, scene.lights(), BufferAccess::StorageRead)
        .sampled_image(13, images.split_sum_table, linear_)
        .storage_image(14, images.radiance, ImageAccess::StorageWrite)
        .storage_image(16, images.march, ImageAccess::StorageWrite)
        .storage_buffer(17, probe_, BufferAccess::StorageWrite);
    pipeline_ = create_pass_pipeline(ctx, "specular", "specular.comp", bindings_, sizeof(gpu::SpecularPush));
}

SpecularPass::~SpecularPass() = default;

PassDesc SpecularPass::pass(std::function<bool()> enabled) {
    PassDesc desc{"specular", BudgetGroup::Specular, "P24", PassKind::Compute, bindings_};
    desc.record = [this](PassContext& pc) {
        const SpecularSettings& s = settings_;
        gpu::SpecularPush push;
        push.size = glm::uvec4(images_.radiance.desc().width, images_.radiance.desc().height, images_.scale,
                               uint32_t(s.cones));
        push.march = glm::vec4(float(s.steps), s.hit_threshold, s.roughness_cutoff, s.glossy_below);
        push.bias = glm::vec4(s.bias_voxels, images_.march_kept ? 1.0f : 0.0f, 0.0f, 0.0f);
        ++serial_;
        probe_recorded_ = probe_pixel_.has_value();
        push.probe = probe_pixel_ ? glm::ivec4(glm::ivec2(*probe_pixel_ / images_.scale), int(serial_), 0)
                                  : glm::ivec4(-1, -1, int(serial_), 0);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdPushConstants(pc.cmd, pipeline_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(push.size.x, 8), group_count(push.size.y, 8), 1);
    };
    desc.enabled = [this, enabled] {
        const bool on = settings_.enabled && enabled();
        if (!on) probe_recorded_ = false;  // this frame writes no probe
        return on;
    };
    return desc;
}

void SpecularPass::set_probe(std::optional<glm::uvec2> pixel) { probe_pixel_ = pixel; }

std::optional<MarchTrace> SpecularPass::read_probe() {
    if (!probe_pixel_ || !probe_recorded_) return std::nullopt;
    const std::vector<std::byte> bytes = probe_.read_back();
    gpu::GpuMarchProbe probe;
    std::memcpy(&probe, bytes.data(), sizeof probe);
    if (probe.header.y != serial_) return std::nullopt;  // the texel lies outside the image
    return march_trace_from(probe, *probe_pixel_ / images_.scale);
}

}  // namespace cs
