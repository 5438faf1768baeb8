// Pass fail-args (P17; shaders/fail_args.comp): the fail count as vkCmdDispatchIndirect
// arguments for the fail trace.
#include "core/passes/screen_diffuse.h"

namespace cs {

void ScreenDiffuse::make_fail_args() {
    fail_args_bindings_.storage_buffer(0, fails_, BufferAccess::StorageRead)
        .storage_buffer(1, args_, BufferAccess::StorageWrite);
    fail_args_ = create_pass_pipeline(ctx_, "fail-args", "fail_args.comp", fail_args_bindings_, sizeof(gpu::TracePush));
}

PassDesc ScreenDiffuse::fail_args_pass(std::function<bool()> enabled) {
    PassDesc desc{"fail-args", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, fail_args_bindings_};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fail_args_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, fail_args_.layout.layout);
        push_trace_constants(pc, fail_args_, low_);
        vkCmdDispatch(pc.cmd, 1, 1, 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
