// Pass roofline-bandwidth (shaders/roofline_bandwidth.comp): the device's raw streaming
// bandwidth, a buffer copy far larger than the caches (core/passes/roofline.h).
#include "core/passes/roofline.h"

#include <algorithm>
#include <vector>

namespace cs {

namespace {
// Invocations of the copy: enough groups to fill any device; each strides over the buffer.
constexpr uint32_t kCopyInvocations = 64 * 1024;
}  // namespace

RooflineBandwidthPass::RooflineBandwidthPass(Context& ctx, uint64_t bytes) : bytes_(bytes / 16 * 16) {
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    source_ = Buffer(ctx, "roofline-source", bytes_, usage, MemoryKind::DeviceLocal);
    destination_ = Buffer(ctx, "roofline-destination", bytes_, usage, MemoryKind::DeviceLocal);
    std::vector<float> data(bytes_ / sizeof(float));
    for (size_t i = 0; i < data.size(); ++i) data[i] = float(i & 1023);
    source_.upload(data.data(), bytes_);
    bindings_.storage_buffer(0, source_, BufferAccess::StorageRead).storage_buffer(1, destination_, BufferAccess::StorageWrite);
    pipeline_ = create_pass_pipeline(ctx, "roofline-bandwidth", "roofline_bandwidth.comp", bindings_, sizeof(glm::uvec4));
}

void RooflineBandwidthPass::add_to(PassGraph& graph) {
    PassDesc desc{"roofline-bandwidth", BudgetGroup::Other, "", PassKind::Compute, bindings_};
    desc.record = [this](PassContext& pc) {
        const uint32_t vec4s = uint32_t(bytes_ / 16);
        const uint32_t invocations = std::min(kCopyInvocations, (vec4s + 63) / 64 * 64);
        const glm::uvec4 push(vec4s, invocations, 0, 0);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdPushConstants(pc.cmd, pipeline_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(invocations, 64), 1, 1);
    };
    graph.add_pass(std::move(desc));
}

}  // namespace cs
