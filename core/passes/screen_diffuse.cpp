#include "core/passes/screen_diffuse.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/cascades/cascades.h"
#include "core/check.h"
#include "core/params.h"
#include "core/passes/screen_occlusion.h"

namespace cs {

namespace {

const IntParam kScale{"trace.scale", 4, 1, 8,
                      "trace at 1/scale of the width and of the height (P17: 4); 1 = full resolution, no upscale"};
const FloatParam kBias{"trace.bias", 0.5, 0.0, 4.0, "cones start this many voxels off the surface (P25)", Liveness::Live};
const BoolParam kPrecombined{"trace.precombined", true,
                             "sample the pre-combined directions (P13); false: blend 3 faces a step", Liveness::Live};
const BoolParam kNearFar{"trace.near_far", true, "near cone + far-cone texture (P18); false: full-length cones",
                         Liveness::Live};
// The order of the choices is ScreenTraceSettings::Light's.
const ChoiceParam kDebugLight{
    "trace.debug_light", "bounce-bounce", {"bounce-bounce", "direct", "bounce", "lights"},
    "DEBUG: the light texture the cones gather (P9): bounce-bounce (the pipeline: every bounce), direct (the first "
    "bounce at the pixel alone) or bounce (the second alone), which take the 3-face, full-length cone path and "
    "leave out the sun and the sky; or lights: the direct irradiance alone, the sun, point lights and emitters "
    "through their shadow cones and the sky through the 16 cones' occlusion",
    Liveness::Live};
const FloatParam kDepthTolerance{"trace.upscale_depth_tolerance", 0.05, 0.0, 1.0,
                                 "upscale: a low-resolution sample counts if its view depth is within this fraction",
                                 Liveness::Live};
const FloatParam kFailListFraction{
    "trace.fail_list_fraction", 0.125, 1.0 / 4096.0, 1.0,
    "upscale: the fail list holds this fraction of the pixels (or trace.fail_list_min_entries, at most one entry a "
    "pixel); a frame with more fail cases traces none of them again, they keep the blend of their low-resolution "
    "samples without the tolerances (timings.json per_frame fail_pixels_untraced)"};
const IntParam kFailListMinEntries{"trace.fail_list_min_entries", 16384, 1, 1 << 24,
                                   "upscale: the fail list holds at least this many entries (trace.fail_list_fraction)"};
const FloatParam kNormalTolerance{"trace.upscale_normal_tolerance", 0.9, -1.0, 1.0,
                                  "upscale: ... and the cosine between the normals is at least this", Liveness::Live};

}  // namespace

void ScreenDiffuse::declare_params(ParamRegistry& p) {
    kScale.declare(p);
    kBias.declare(p);
    kPrecombined.declare(p);
    kNearFar.declare(p);
    kDebugLight.declare(p);
    kDepthTolerance.declare(p);
    kNormalTolerance.declare(p);
    kFailListFraction.declare(p);
    kFailListMinEntries.declare(p);
}

ScreenTraceSettings ScreenTraceSettings::read(const ParamRegistry& p) {
    ScreenTraceSettings s;
    s.bias_voxels = kBias.read(p);
    s.precombined = kPrecombined.read(p);
    s.near_far = kNearFar.read(p);
    s.light = Light(kDebugLight.read(p));
    s.upscale_depth_tolerance = kDepthTolerance.read(p);
    s.upscale_normal_tolerance = kNormalTolerance.read(p);
    return s;
}

ScreenDiffuse::ScreenDiffuse(Context& ctx, const ParamRegistry& params, Cascades& cascades, ScreenOcclusion& occlusion,
                             GBuffer& gbuffer, FrameConstantsRing& frame_constants, Image& radiance,
                             SpecularImages& specular, Image& subsurface)
    : ctx_(ctx), cascades_(cascades), occlusion_(occlusion), gbuffer_(gbuffer), frame_constants_(frame_constants), radiance_(radiance),
      specular_(specular), subsurface_(subsurface),
      scale_(uint32_t(kScale.read(params))), settings_(ScreenTraceSettings::read(params)) {
    const uint32_t w = gbuffer.depth.desc().width, h = gbuffer.depth.desc().height;
    low_ = create_image_2d(ctx, "screen-trace-irradiance", VK_FORMAT_R16G16B16A16_SFLOAT, (w + scale_ - 1) / scale_,
                   (h + scale_ - 1) / scale_, VK_IMAGE_USAGE_STORAGE_BIT);
    const uint32_t low_w = scale_ == 1 ? 1 : low_.desc().width, low_h = scale_ == 1 ? 1 : low_.desc().height;
    low_direct_ = create_image_2d(ctx, "screen-trace-direct", VK_FORMAT_R16G16B16A16_SFLOAT, low_w, low_h,
                                  VK_IMAGE_USAGE_STORAGE_BIT);
    low_cone_weights_ = create_image_2d(ctx, "screen-trace-cone-weights", VK_FORMAT_R32G32B32A32_UINT, low_w, low_h,
                                        VK_IMAGE_USAGE_STORAGE_BIT);
    full_ = create_image_2d(ctx, "upscaled-irradiance", VK_FORMAT_R16G16B16A16_SFLOAT, scale_ == 1 ? 1 : w, scale_ == 1 ? 1 : h, VK_IMAGE_USAGE_STORAGE_BIT);
    fail_mask_ = create_image_2d(ctx, "fail-mask", VK_FORMAT_R8_UNORM, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
    // A count and the capacity (16 bytes with padding), then a packed 32-bit pixel per listed
    // fail case (shaders/shared/fail_list.glsl).
    const double pixels = double(w) * double(h);
    fail_capacity_ = uint32_t(std::min(pixels, std::max(std::ceil(kFailListFraction.read(params) * pixels),
                                                        double(kFailListMinEntries.read(params)))));
    fails_ = Buffer(ctx, "fail-pixels", 16 + 4 * VkDeviceSize(fail_capacity_),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryKind::DeviceLocal);
    args_ = Buffer(ctx, "fail-dispatch-args", 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                   MemoryKind::DeviceLocal);
    for (auto& b : fail_count_readback_) {
        b = Buffer(ctx, "fail-count-readback", 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryKind::Readback);
        std::memset(b.mapped(), 0, 4);
    }
    nearest_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    // Each pass's binding table and pipeline: in the file named like its shader.
    make_screen_trace();
    make_upscale();
    make_fail_args();
    make_fail_trace();
    make_combine();
}

// Binding 6's candidate: the light texture the cones gather (with Lights they gather none).
size_t ScreenDiffuse::gathered_light() const {
    return settings_.light == ScreenTraceSettings::Light::Lights ? 0 : size_t(settings_.light);
}

uint32_t ScreenDiffuse::fail_count(uint32_t slot) const {
    uint32_t count;
    std::memcpy(&count, fail_count_readback_[slot].mapped(), 4);
    return count;
}

void ScreenDiffuse::add_passes(PassGraph& graph, std::function<bool()> enabled,
                               const std::function<void(PassGraph&)>& before_combine) {
    const bool upscaling = scale_ > 1;
    auto upscaling_on = [enabled, upscaling] { return upscaling && enabled(); };
    graph.add_pass(screen_trace_pass(enabled));
    graph.add_pass(fail_reset_pass(upscaling_on));
    graph.add_pass(upscale_pass(upscaling_on));
    graph.add_pass(fail_args_pass(upscaling_on));
    graph.add_pass(fail_trace_pass(upscaling_on));
    graph.add_pass(fail_count_readback_pass(upscaling_on));
    before_combine(graph);
    graph.add_pass(combine_pass(enabled));
}

void ScreenDiffuse::push_trace_constants(PassContext& pc, const ComputePipeline& pipeline, const Image& target) const {
    const gpu::TracePush push = trace_push(target.desc().width, target.desc().height);
    vkCmdPushConstants(pc.cmd, pipeline.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
}

}  // namespace cs
