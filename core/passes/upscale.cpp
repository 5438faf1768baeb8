// Passes fail-reset and upscale (P17; shaders/upscale.comp): the fail count is zeroed, then
// each full-resolution pixel blends the 4 low-resolution samples around it that pass the depth
// and normal tolerances; a pixel with none is a fail case, appended to fail-pixels.
#include "core/passes/screen_diffuse.h"

#include "core/passes/screen_occlusion.h"

namespace cs {

void ScreenDiffuse::make_upscale() {
    upscale_bindings_.uniform(0, frame_constants_.slots)
        .sampled_image(1, gbuffer_.depth, nearest_)
        .sampled_image(2, gbuffer_.normal, nearest_)
        .sampled_image(3, low_, nearest_)
        .storage_image(4, full_, ImageAccess::StorageWrite)
        .storage_image(5, fail_mask_, ImageAccess::StorageWrite)
        .storage_buffer(6, fails_, BufferAccess::StorageReadWrite)
        .sampled_image(7, low_direct_, nearest_)
        .sampled_image(8, low_cone_weights_, nearest_)
        .sampled_image(9, occlusion_.occlusion(), nearest_);
    upscale_ = create_pass_pipeline(ctx_, "upscale", "upscale.comp", upscale_bindings_, sizeof(gpu::TracePush));
}

PassDesc ScreenDiffuse::fail_reset_pass(std::function<bool()> enabled) {
    PassDesc desc{"fail-reset", BudgetGroup::UpscaleCombine, "P17", PassKind::Transfer};
    desc.buffers = {{&fails_, BufferAccess::TransferDst}};
    desc.record = [this](PassContext& pc) {
        const uint32_t header[4] = {0u, fail_capacity_, 0u, 0u};  // count, capacity (fail_list.glsl)
        vkCmdUpdateBuffer(pc.cmd, fails_.handle(), 0, sizeof header, header);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

PassDesc ScreenDiffuse::upscale_pass(std::function<bool()> enabled) {
    PassDesc desc{"upscale", BudgetGroup::UpscaleCombine, "P17", PassKind::Compute, upscale_bindings_};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, upscale_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, upscale_.layout.layout);
        push_trace_constants(pc, upscale_, low_);
        vkCmdDispatch(pc.cmd, group_count(full_.desc().width, 8), group_count(full_.desc().height, 8), 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
