// Passes fail-trace and fail-count-readback (P17; shaders/fail_trace.comp): the fail cases'
// own full-resolution cone traces, sized by the count (vkCmdDispatchIndirect); then the count
// is copied to the host for timings.json.
#include "core/passes/screen_diffuse.h"

namespace cs {

void ScreenDiffuse::make_fail_trace() {
    fail_trace_bindings_ = screen_bindings()
                               .storage_image(8, full_, ImageAccess::StorageReadWrite)
                               .storage_buffer(9, fails_, BufferAccess::StorageRead);
    fail_trace_ = create_pass_pipeline(ctx_, "fail-trace", "fail_trace.comp", fail_trace_bindings_, sizeof(gpu::TracePush));
}

PassDesc ScreenDiffuse::fail_trace_pass(std::function<bool()> enabled) {
    PassDesc desc{"fail-trace", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, fail_trace_bindings_};
    desc.buffers = {{&args_, BufferAccess::IndirectArgs}};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fail_trace_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, fail_trace_.layout.layout);
        push_trace_constants(pc, fail_trace_, full_);
        vkCmdDispatchIndirect(pc.cmd, args_.handle(), 0);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

// Read on the CPU once this frame's fence has signalled (the fence orders the host read).
PassDesc ScreenDiffuse::fail_count_readback_pass(std::function<bool()> enabled) {
    PassDesc desc{"fail-count-readback", BudgetGroup::UpscaleCombine, "P17", PassKind::Transfer};
    desc.buffers = {{&fails_, BufferAccess::TransferSrc}};
    desc.record = [this](PassContext& pc) {
        VkBufferCopy region{0, 0, 4};
        vkCmdCopyBuffer(pc.cmd, fails_.handle(), fail_count_readback_[pc.slot].handle(), 1, &region);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
