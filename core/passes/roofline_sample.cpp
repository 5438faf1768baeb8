// Pass roofline-sample (shaders/roofline_sample.comp): the device's raw trilinear 3D sample
// rate, from a volume of the cascades' light-texture format and size (core/passes/roofline.h).
#include "core/passes/roofline.h"

#include <vector>

namespace cs {

RooflineSamplePass::RooflineSamplePass(Context& ctx, uint32_t width, uint32_t height, uint32_t depth,
                                       uint32_t invocations, uint32_t samples_per_invocation, bool count)
    : invocations_(invocations), samples_per_invocation_(samples_per_invocation) {
    volume_ = create_image_3d(ctx, "roofline-volume", VK_FORMAT_R16G16B16A16_SFLOAT, width, height, depth, 0);
    // Non-negative halves between 0.25 and 1 (the shader's sink relies on a non-negative sum).
    std::vector<uint16_t> texels(size_t(width) * height * depth * 4);
    for (size_t i = 0; i < texels.size(); ++i) texels[i] = uint16_t(0x3400 + (i * 2654435761u >> 22) % 0x800);
    volume_.upload(texels.data(), texels.size() * sizeof(uint16_t));
    sink_ = Buffer(ctx, "roofline-sink", 64 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryKind::DeviceLocal);
    counter_ = FetchCounter(ctx, "roofline-sample-count");
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT);
    bindings_.sampled_image(0, volume_, linear_)
        .storage_buffer(1, sink_, BufferAccess::StorageWrite)
        .storage_buffer(2, counter_.buffer(), BufferAccess::StorageReadWrite);
    pipeline_ = create_pass_pipeline(ctx, "roofline-sample", "roofline_sample.comp", bindings_, sizeof(glm::uvec4),
                                     {count ? 1u : 0u});
}

void RooflineSamplePass::add_to(PassGraph& graph) {
    PassDesc desc{"roofline-sample", BudgetGroup::Other, "", PassKind::Compute, bindings_};
    desc.record = [this](PassContext& pc) {
        const glm::uvec4 push(invocations_, samples_per_invocation_, 0, 0);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdPushConstants(pc.cmd, pipeline_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(invocations_, 64), 1, 1);
    };
    graph.add_pass(std::move(desc));
}

}  // namespace cs
