#include "core/passes/screen_diffuse.h"

#include <cstring>

#include "core/cascades/cascades.h"
#include "core/check.h"
#include "core/params.h"

namespace cs {

namespace {

constexpr auto kUbo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
constexpr auto kSsbo = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
constexpr auto kStorage = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
constexpr auto kSampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;

ComputePipeline load(Context& ctx, const char* file, const char* name, const std::vector<VkDescriptorType>& bindings) {
    auto code = load_spirv(file);
    CS_CHECK(code.ok(), code.ok() ? "" : code.error().message.c_str());
    return create_compute_pipeline(ctx, name, *code, bindings, sizeof(gpu::TracePush));
}


}  // namespace

void ScreenDiffuse::declare_params(ParamRegistry& p) {
    p.declare_int("trace.scale", 4, 1, 8,
                  "trace at 1/scale of the width and of the height (P17: 4); 1 = full resolution, no upscale");
    p.declare_float("trace.bias", 0.5, 0.0, 4.0, "cones start this many voxels off the surface (P25)");
    p.declare_bool("trace.precombined", true, "sample the pre-combined directions (P13); false: blend 3 faces a step");
    p.declare_bool("trace.near_far", true, "near cone + far-cone texture (P18); false: full-length cones");
    p.declare_choice("trace.debug_light", "bounce-bounce", {"bounce-bounce", "direct", "bounce"},
                     "DEBUG: the light texture the cones gather (P9): bounce-bounce (the pipeline: every bounce), "
                     "direct (the first bounce at the pixel alone) or bounce (the second alone); other than "
                     "bounce-bounce it takes the 3-face, full-length cone path and leaves out the sun and the sky");
    p.declare_float("trace.upscale_depth_tolerance", 0.05, 0.0, 1.0,
                    "upscale: a low-resolution sample counts if its view depth is within this fraction");
    p.declare_float("trace.upscale_normal_tolerance", 0.9, -1.0, 1.0,
                    "upscale: ... and the cosine between the normals is at least this");
}

ScreenDiffuse::ScreenDiffuse(Context& ctx, const ParamRegistry& params, Cascades& cascades, GBuffer& gbuffer,
                             FrameConstantsRing& frame_constants, Image& radiance)
    : ctx_(ctx), params_(params), cascades_(cascades), gbuffer_(gbuffer), frame_constants_(frame_constants),
      radiance_(radiance), scale_(uint32_t(params.get_int("trace.scale"))) {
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
    const std::vector<VkDescriptorType> screen = {kUbo, kUbo, kSampled, kSampled, kSampled, kSampled, kSampled, kSampled};
    auto with = [](std::vector<VkDescriptorType> v, std::initializer_list<VkDescriptorType> more) {
        v.insert(v.end(), more);
        return v;
    };
    trace_ = load(ctx, "screen_trace.comp", "screen-trace", with(screen, {kStorage}));
    fail_trace_ = load(ctx, "fail_trace.comp", "fail-trace", with(screen, {kStorage, kSsbo}));
    upscale_ = load(ctx, "upscale.comp", "upscale", {kUbo, kSampled, kSampled, kSampled, kStorage, kStorage, kSsbo});
    fail_args_ = load(ctx, "fail_args.comp", "fail-args", {kSsbo, kSsbo});
    combine_ = load(ctx, "combine.comp", "combine", {kUbo, kSampled, kSampled, kSampled, kSampled, kStorage});
    nearest_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
}

ScreenDiffuse::~ScreenDiffuse() = default;

Image& ScreenDiffuse::gathered_light() {
    CascadeTextures& t = cascades_.textures();
    const std::string& which = params_.get_choice("trace.debug_light");
    return which == "direct" ? t.direct : which == "bounce" ? t.bounce : t.bounce_bounce;
}

uint32_t ScreenDiffuse::fail_count(uint32_t slot) const {
    uint32_t count;
    std::memcpy(&count, fail_count_readback_[slot].mapped(), 4);
    return count;
}

gpu::TracePush ScreenDiffuse::trace_push(uint32_t width, uint32_t height) const {
    uint32_t flags = 0;
    // The pre-combined and far-cone textures hold Bounce-Bounce only: a debug light takes the
    // 3-face path over the whole cone, which reads the light texture bound in their place.
    const bool debug_light = params_.get_choice("trace.debug_light") != "bounce-bounce";
    if (params_.get_bool("trace.precombined") && !debug_light) flags |= TRACE_PRECOMBINED;
    if (params_.get_bool("trace.near_far") && !debug_light) flags |= TRACE_NEAR_FAR;
    if (debug_light) flags |= TRACE_BOUNCE_ONLY;
    gpu::TracePush p;
    p.size = glm::uvec4(width, height, scale_, flags);
    p.params = glm::vec4(float(params_.get_float("trace.bias")), cascades_.config().far_split_voxels,
                         float(params_.get_float("trace.upscale_depth_tolerance")),
                         float(params_.get_float("trace.upscale_normal_tolerance")));
    return p;
}

void ScreenDiffuse::add_passes(PassGraph& graph, std::function<bool()> enabled) {
    using IA = ImageAccess;
    CascadeTextures& t = cascades_.textures();
    auto screen_descriptors = [this, &t](uint32_t slot) {
        return DescriptorPush()
            .uniform(frame_constants_.at(slot))
            .uniform(cascades_.constants_buffer(slot))
            .sampled_image(gbuffer_.depth, nearest_)
            .sampled_image(gbuffer_.normal, nearest_)
            .sampled_image(t.precombined, linear_)
            .sampled_image(t.far, linear_)
            .sampled_image(gathered_light(), linear_)
            .sampled_image(t.occlusion, linear_);
    };
    // Direct and Bounce are read only by the trace.debug_light views; declared always, so the
    // graph orders them whichever the frame binds.
    const std::vector<ImageUse> screen_inputs = {{&gbuffer_.depth, IA::Sampled},     {&gbuffer_.normal, IA::Sampled},
                                                 {&t.precombined, IA::Sampled},      {&t.far, IA::Sampled},
                                                 {&t.bounce_bounce, IA::Sampled},    {&t.occlusion, IA::Sampled},
                                                 {&t.direct, IA::Sampled},           {&t.bounce, IA::Sampled}};
    const bool upscaling = scale_ > 1;

    PassDesc trace{"screen-trace", BudgetGroup::ScreenTrace, "P17 P18 P25", PassKind::Compute, screen_inputs, {}, {}, enabled};
    trace.images.push_back({&low_, IA::StorageWrite});
    trace.record = [this, screen_descriptors](PassContext& pc) {
        const gpu::TracePush push = trace_push(low_.desc().width, low_.desc().height);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, trace_.pipeline);
        DescriptorPush d = screen_descriptors(pc.slot);
        d.storage_image(low_).push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, trace_.layout.layout);
        vkCmdPushConstants(pc.cmd, trace_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(push.size.x, 8), group_count(push.size.y, 8), 1);
    };
    graph.add_pass(std::move(trace));

    auto upscaling_on = [enabled, upscaling] { return upscaling && enabled(); };
    graph.add_pass({"upscale", BudgetGroup::UpscaleCombine, "P17", PassKind::Mixed,
                    {{&gbuffer_.depth, IA::Sampled}, {&gbuffer_.normal, IA::Sampled}, {&low_, IA::Sampled},
                     {&full_, IA::StorageWrite}, {&fail_mask_, IA::StorageWrite}},
                    {{&fails_, BufferAccess::StorageReadWrite}, {&args_, BufferAccess::StorageWrite}},
                    [this](PassContext& pc) {
                        const uint32_t w = full_.desc().width, h = full_.desc().height;
                        const gpu::TracePush push = trace_push(low_.desc().width, low_.desc().height);
                        vkCmdFillBuffer(pc.cmd, fails_.handle(), 0, 16, 0);
                        memory_barrier_all(pc.cmd);
                        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, upscale_.pipeline);
                        DescriptorPush()
                            .uniform(frame_constants_.at(pc.slot))
                            .sampled_image(gbuffer_.depth, nearest_)
                            .sampled_image(gbuffer_.normal, nearest_)
                            .sampled_image(low_, nearest_)
                            .storage_image(full_)
                            .storage_image(fail_mask_)
                            .storage(fails_)
                            .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, upscale_.layout.layout);
                        vkCmdPushConstants(pc.cmd, upscale_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
                        vkCmdDispatch(pc.cmd, group_count(w, 8), group_count(h, 8), 1);
                        memory_barrier_all(pc.cmd);
                        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fail_args_.pipeline);
                        DescriptorPush().storage(fails_).storage(args_).push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                                                                             fail_args_.layout.layout);
                        vkCmdPushConstants(pc.cmd, fail_args_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push,
                                           &push);
                        vkCmdDispatch(pc.cmd, 1, 1, 1);
                    },
                    upscaling_on});

    PassDesc fail{"fail-trace", BudgetGroup::UpscaleCombine, "P17", PassKind::Mixed, screen_inputs,
                  {{&fails_, BufferAccess::StorageRead}, {&args_, BufferAccess::IndirectArgs}}, {}, upscaling_on};
    fail.images.push_back({&full_, IA::StorageReadWrite});
    fail.record = [this, screen_descriptors](PassContext& pc) {
        const gpu::TracePush push = trace_push(full_.desc().width, full_.desc().height);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fail_trace_.pipeline);
        DescriptorPush d = screen_descriptors(pc.slot);
        d.storage_image(full_).storage(fails_).push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fail_trace_.layout.layout);
        vkCmdPushConstants(pc.cmd, fail_trace_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatchIndirect(pc.cmd, args_.handle(), 0);
        // The count, for timings.json: read on the CPU once this frame's fence has signalled.
        memory_barrier_all(pc.cmd);
        VkBufferCopy region{0, 0, 4};
        vkCmdCopyBuffer(pc.cmd, fails_.handle(), fail_count_readback_[pc.slot].handle(), 1, &region);
    };
    graph.add_pass(std::move(fail));

    Image& irr = irradiance();
    graph.add_pass({"combine", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute,
                    {{&gbuffer_.normal, IA::Sampled}, {&gbuffer_.albedo, IA::Sampled},
                     {&gbuffer_.emission, IA::Sampled}, {&irr, IA::Sampled}, {&radiance_, IA::StorageWrite}},
                    {},
                    [this, &irr](PassContext& pc) {
                        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, combine_.pipeline);
                        DescriptorPush()
                            .uniform(frame_constants_.at(pc.slot))
                            .sampled_image(gbuffer_.normal, nearest_)
                            .sampled_image(gbuffer_.albedo, nearest_)
                            .sampled_image(gbuffer_.emission, nearest_)
                            .sampled_image(irr, nearest_)
                            .storage_image(radiance_)
                            .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, combine_.layout.layout);
                        const uint32_t w = radiance_.desc().width, h = radiance_.desc().height;
                        vkCmdDispatch(pc.cmd, group_count(w, 8), group_count(h, 8), 1);
                    },
                    enabled});
}

}  // namespace cs
