#include "core/passes/screen_diffuse.h"

#include <cstring>

#include "core/cascades/cascades.h"
#include "core/check.h"
#include "core/params.h"

namespace cs {

namespace {

ComputePipeline load(Context& ctx, const char* file, const char* pass, const BindingTable& table) {
    return create_pass_pipeline(ctx, pass, file, table, sizeof(gpu::TracePush));
}

}  // namespace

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
    "trace.debug_light", "bounce-bounce", {"bounce-bounce", "direct", "bounce"},
    "DEBUG: the light texture the cones gather (P9): bounce-bounce (the pipeline: every bounce), direct (the first "
    "bounce at the pixel alone) or bounce (the second alone); other than bounce-bounce it takes the 3-face, "
    "full-length cone path and leaves out the sun and the sky",
    Liveness::Live};
const FloatParam kDepthTolerance{"trace.upscale_depth_tolerance", 0.05, 0.0, 1.0,
                                 "upscale: a low-resolution sample counts if its view depth is within this fraction",
                                 Liveness::Live};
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

ScreenDiffuse::ScreenDiffuse(Context& ctx, const ParamRegistry& params, Cascades& cascades, GBuffer& gbuffer,
                             FrameConstantsRing& frame_constants, Image& radiance)
    : ctx_(ctx), cascades_(cascades), gbuffer_(gbuffer), frame_constants_(frame_constants), radiance_(radiance),
      scale_(uint32_t(kScale.read(params))), settings_(ScreenTraceSettings::read(params)) {
    const uint32_t w = gbuffer.depth.desc().width, h = gbuffer.depth.desc().height;
    low_ = create_image_2d(ctx, "screen-trace-irradiance", VK_FORMAT_R16G16B16A16_SFLOAT, (w + scale_ - 1) / scale_,
                   (h + scale_ - 1) / scale_, VK_IMAGE_USAGE_STORAGE_BIT);
    full_ = create_image_2d(ctx, "upscaled-irradiance", VK_FORMAT_R16G16B16A16_SFLOAT, scale_ == 1 ? 1 : w, scale_ == 1 ? 1 : h, VK_IMAGE_USAGE_STORAGE_BIT);
    fail_mask_ = create_image_2d(ctx, "fail-mask", VK_FORMAT_R8G8B8A8_UNORM, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
    fails_ = Buffer(ctx, "fail-pixels", 16 + 8 * VkDeviceSize(w) * h, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                    MemoryKind::DeviceLocal);
    args_ = Buffer(ctx, "fail-dispatch-args", 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                   MemoryKind::DeviceLocal);
    for (auto& b : fail_count_readback_) {
        b = Buffer(ctx, "fail-count-readback", 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryKind::Readback);
        std::memset(b.mapped(), 0, 4);
    }
    nearest_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    constexpr auto W = ImageAccess::StorageWrite;  // whole image rewritten
    trace_bindings_ = screen_bindings().storage_image(8, low_, W);
    fail_trace_bindings_ = screen_bindings()
                               .storage_image(8, full_, ImageAccess::StorageReadWrite)
                               .storage_buffer(9, fails_, BufferAccess::StorageRead);
    upscale_bindings_.uniform(0, frame_constants.slots)
        .sampled_image(1, gbuffer.depth, nearest_)
        .sampled_image(2, gbuffer.normal, nearest_)
        .sampled_image(3, low_, nearest_)
        .storage_image(4, full_, W)
        .storage_image(5, fail_mask_, W)
        .storage_buffer(6, fails_, BufferAccess::StorageReadWrite);
    fail_args_bindings_.storage_buffer(0, fails_, BufferAccess::StorageRead)
        .storage_buffer(1, args_, BufferAccess::StorageWrite);
    combine_bindings_.uniform(0, frame_constants.slots)
        .sampled_image(1, gbuffer.normal, nearest_)
        .sampled_image(2, gbuffer.albedo, nearest_)
        .sampled_image(3, gbuffer.emission, nearest_)
        .sampled_image(4, irradiance(), nearest_)
        .storage_image(5, radiance, W);
    trace_ = load(ctx, "screen_trace.comp", "screen-trace", trace_bindings_);
    fail_trace_ = load(ctx, "fail_trace.comp", "fail-trace", fail_trace_bindings_);
    upscale_ = load(ctx, "upscale.comp", "upscale", upscale_bindings_);
    fail_args_ = load(ctx, "fail_args.comp", "fail-args", fail_args_bindings_);
    combine_ = load(ctx, "combine.comp", "combine", combine_bindings_);
}

BindingTable ScreenDiffuse::screen_bindings() {
    CascadeTextures& t = cascades_.textures();
    BindingTable table;
    // Direct and Bounce are read only by the trace.debug_light views; candidates of binding 6,
    // so the graph orders whichever the frame binds.
    table.uniform(0, frame_constants_.slots)
        .uniform(1, cascades_.constants_ring())
        .sampled_image(2, gbuffer_.depth, nearest_)
        .sampled_image(3, gbuffer_.normal, nearest_)
        .sampled_image(4, t.precombined, linear_)
        .sampled_image(5, t.far, linear_)
        .sampled_image_of(6, {&t.bounce_bounce, &t.direct, &t.bounce}, [this] { return gathered_light(); }, linear_)
        .sampled_image(7, t.occlusion, linear_);
    return table;
}

ScreenDiffuse::~ScreenDiffuse() = default;

size_t ScreenDiffuse::gathered_light() const { return size_t(settings_.light); }

uint32_t ScreenDiffuse::fail_count(uint32_t slot) const {
    uint32_t count;
    std::memcpy(&count, fail_count_readback_[slot].mapped(), 4);
    return count;
}

gpu::TracePush ScreenDiffuse::trace_push(uint32_t width, uint32_t height) const {
    uint32_t flags = 0;
    // The pre-combined and far-cone textures hold Bounce-Bounce only: a debug light takes the
    // 3-face path over the whole cone, which reads the light texture bound in their place.
    const bool debug_light = settings_.light != ScreenTraceSettings::Light::BounceBounce;
    if (settings_.precombined && !debug_light) flags |= TRACE_PRECOMBINED;
    if (settings_.near_far && !debug_light) flags |= TRACE_NEAR_FAR;
    if (debug_light) flags |= TRACE_BOUNCE_ONLY;
    gpu::TracePush p;
    p.size = glm::uvec4(width, height, scale_, flags);
    p.params = glm::vec4(settings_.bias_voxels, cascades_.config().far_split_voxels, settings_.upscale_depth_tolerance,
                         settings_.upscale_normal_tolerance);
    return p;
}

void ScreenDiffuse::add_passes(PassGraph& graph, std::function<bool()> enabled) {
    PassDesc trace{"screen-trace", BudgetGroup::ScreenTrace, "P17 P18 P25", PassKind::Compute, trace_bindings_};
    trace.record = [this](PassContext& pc) {
        const gpu::TracePush push = trace_push(low_.desc().width, low_.desc().height);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, trace_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, trace_.layout.layout);
        vkCmdPushConstants(pc.cmd, trace_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(push.size.x, 8), group_count(push.size.y, 8), 1);
    };
    trace.enabled = enabled;
    graph.add_pass(std::move(trace));

    add_upscale_passes(graph, enabled);

    PassDesc combine{"combine", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, combine_bindings_};
    combine.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, combine_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, combine_.layout.layout);
        vkCmdDispatch(pc.cmd, group_count(radiance_.desc().width, 8), group_count(radiance_.desc().height, 8), 1);
    };
    combine.enabled = enabled;
    graph.add_pass(std::move(combine));
}

void ScreenDiffuse::add_upscale_passes(PassGraph& graph, std::function<bool()> enabled) {
    const bool upscaling = scale_ > 1;
    auto upscaling_on = [enabled, upscaling] { return upscaling && enabled(); };
    // The trace's push constants, which the upscale and the fail trace read too.
    auto push_trace_constants = [this](PassContext& pc, const ComputePipeline& pipeline, const Image& target) {
        const gpu::TracePush push = trace_push(target.desc().width, target.desc().height);
        vkCmdPushConstants(pc.cmd, pipeline.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    };

    PassDesc reset{"fail-reset", BudgetGroup::UpscaleCombine, "P17", PassKind::Transfer};
    reset.buffers = {{&fails_, BufferAccess::TransferDst}};
    reset.record = [this](PassContext& pc) { vkCmdFillBuffer(pc.cmd, fails_.handle(), 0, 16, 0); };
    reset.enabled = upscaling_on;
    graph.add_pass(std::move(reset));

    PassDesc upscale{"upscale", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, upscale_bindings_};
    upscale.record = [this, push_trace_constants](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, upscale_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, upscale_.layout.layout);
        push_trace_constants(pc, upscale_, low_);
        vkCmdDispatch(pc.cmd, group_count(full_.desc().width, 8), group_count(full_.desc().height, 8), 1);
    };
    upscale.enabled = upscaling_on;
    graph.add_pass(std::move(upscale));

    PassDesc args{"fail-args", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, fail_args_bindings_};
    args.record = [this, push_trace_constants](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fail_args_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, fail_args_.layout.layout);
        push_trace_constants(pc, fail_args_, low_);
        vkCmdDispatch(pc.cmd, 1, 1, 1);
    };
    args.enabled = upscaling_on;
    graph.add_pass(std::move(args));

    PassDesc fail{"fail-trace", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, fail_trace_bindings_};
    fail.buffers = {{&args_, BufferAccess::IndirectArgs}};
    fail.record = [this, push_trace_constants](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fail_trace_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, fail_trace_.layout.layout);
        push_trace_constants(pc, fail_trace_, full_);
        vkCmdDispatchIndirect(pc.cmd, args_.handle(), 0);
    };
    fail.enabled = upscaling_on;
    graph.add_pass(std::move(fail));

    // Read on the CPU once this frame's fence has signalled (the fence orders the host read).
    PassDesc readback{"fail-count-readback", BudgetGroup::UpscaleCombine, "P17", PassKind::Transfer};
    readback.buffers = {{&fails_, BufferAccess::TransferSrc}};
    readback.record = [this](PassContext& pc) {
        VkBufferCopy region{0, 0, 4};
        vkCmdCopyBuffer(pc.cmd, fails_.handle(), fail_count_readback_[pc.slot].handle(), 1, &region);
    };
    readback.enabled = upscaling_on;
    graph.add_pass(std::move(readback));
}

}  // namespace cs
