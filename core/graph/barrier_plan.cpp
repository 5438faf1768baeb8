#include "core/graph/barrier_plan.h"

namespace cs {

namespace {

struct AccessInfo {
    VkImageLayout layout;
    VkPipelineStageFlags2 stages;
    VkAccessFlags2 access;
    bool writes;
};

VkPipelineStageFlags2 shader_stages(PassKind kind) {
    switch (kind) {
        case PassKind::Compute: return VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
        case PassKind::Graphics: return VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
        case PassKind::Transfer: return VK_PIPELINE_STAGE_2_COPY_BIT;
        case PassKind::Mixed: return VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    }
    return VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
}

AccessInfo image_access_info(ImageAccess a, PassKind kind) {
    const VkPipelineStageFlags2 sh = shader_stages(kind);
    switch (a) {
        case ImageAccess::Sampled:
            return {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sh, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, false};
        // Storage accesses may also sample the image in GENERAL layout (e.g. trilinear reads of
        // one tile while writing another), so they include sampled reads.
        case ImageAccess::StorageRead:
            return {VK_IMAGE_LAYOUT_GENERAL, sh, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                    false};
        case ImageAccess::StorageWrite:
            return {VK_IMAGE_LAYOUT_GENERAL, sh, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, true};
        case ImageAccess::StorageReadWrite:
            return {VK_IMAGE_LAYOUT_GENERAL, sh,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT |
                        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    true};
        case ImageAccess::ColorAttachment:
            return {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, true};
        case ImageAccess::DepthAttachment:
            return {VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                    true};
        case ImageAccess::TransferSrc:
            return {VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_CLEAR_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT, false};
        case ImageAccess::TransferDst:
            return {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_CLEAR_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, true};
    }
    return {};
}

struct BufferAccessInfo {
    VkPipelineStageFlags2 stages;
    VkAccessFlags2 access;
    bool writes;
};

BufferAccessInfo buffer_access_info(BufferAccess a, PassKind kind) {
    const VkPipelineStageFlags2 sh = shader_stages(kind);
    switch (a) {
        case BufferAccess::Uniform: return {sh, VK_ACCESS_2_UNIFORM_READ_BIT, false};
        case BufferAccess::StorageRead: return {sh, VK_ACCESS_2_SHADER_STORAGE_READ_BIT, false};
        case BufferAccess::StorageWrite: return {sh, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, true};
        case BufferAccess::StorageReadWrite:
            return {sh, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, true};
        case BufferAccess::IndirectArgs:
            return {VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT, false};
        case BufferAccess::Vertex:
            return {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT, VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT, false};
        case BufferAccess::Index: return {VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT, VK_ACCESS_2_INDEX_READ_BIT, false};
        case BufferAccess::TransferSrc: return {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, false};
        case BufferAccess::TransferDst:
            return {VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true};
    }
    return {};
}

}  // namespace

namespace {

// A read after reads: no barrier if the last write is already visible to this stage and access
// (or there was none); else one from the writer's stages. Either way a later writer must wait
// for this reader too.
std::optional<PlannedBarrier> plan_read_after_read(ResourceState& s, VkPipelineStageFlags2 stages,
                                                   VkAccessFlags2 access) {
    std::optional<PlannedBarrier> b;
    const bool visible = (stages & ~s.visible_stages) == 0 && (access & ~s.visible_access) == 0;
    if (s.write_stages != VK_PIPELINE_STAGE_2_NONE && !visible) {
        b = PlannedBarrier{};
        b->src_stages = s.write_stages;
        b->src_access = s.write_access;
        b->dst_stages = stages;
        b->dst_access = access;
        b->old_layout = b->new_layout = s.layout;
        s.visible_stages |= stages;
        s.visible_access |= access;
    }
    s.stages |= stages;
    s.access |= access;
    return b;
}

// After a barrier to a use: remember the write it makes, or that the last write is visible to it.
void record_use(ResourceState& s, VkPipelineStageFlags2 stages, VkAccessFlags2 access, bool writes) {
    if (writes) {
        s.write_stages = stages;
        s.write_access = access;
        s.visible_stages = VK_PIPELINE_STAGE_2_NONE;
        s.visible_access = VK_ACCESS_2_NONE;
    } else {
        s.visible_stages |= stages;
        s.visible_access |= access;
    }
    s.stages = stages;
    s.access = access;
    s.written = writes;
}

}  // namespace

std::optional<PlannedBarrier> plan_image_use(ResourceState& s, ImageAccess use, PassKind kind) {
    const AccessInfo want = image_access_info(use, kind);
    const bool need = s.layout != want.layout || s.written || want.writes;
    if (!need) {
        auto b = plan_read_after_read(s, want.stages, want.access);
        if (b) b->old_layout = b->new_layout = want.layout;
        return b;
    }
    PlannedBarrier b;
    b.src_stages = s.stages == VK_PIPELINE_STAGE_2_NONE ? VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT : s.stages;
    b.src_access = s.written ? s.access : VK_ACCESS_2_NONE;
    b.dst_stages = want.stages;
    b.dst_access = want.access;
    // A pass that rewrites the whole image with storage writes does not need its old
    // contents: transition from UNDEFINED so the driver may discard them.
    b.old_layout = use == ImageAccess::StorageWrite ? VK_IMAGE_LAYOUT_UNDEFINED : s.layout;
    b.new_layout = want.layout;
    s.layout = want.layout;
    record_use(s, want.stages, want.access, want.writes);
    return b;
}

std::optional<PlannedBarrier> plan_buffer_use(ResourceState& s, BufferAccess use, PassKind kind) {
    const BufferAccessInfo want = buffer_access_info(use, kind);
    if (!s.written && !want.writes) return plan_read_after_read(s, want.stages, want.access);
    std::optional<PlannedBarrier> b;
    if (s.stages != VK_PIPELINE_STAGE_2_NONE) {
        b = PlannedBarrier{};
        b->src_stages = s.stages;
        b->src_access = s.written ? s.access : VK_ACCESS_2_NONE;
        b->dst_stages = want.stages;
        b->dst_access = want.access;
    }
    record_use(s, want.stages, want.access, want.writes);
    return b;
}

}  // namespace cs
