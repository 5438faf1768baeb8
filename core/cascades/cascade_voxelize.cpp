// Passes cascade-voxelize-clear and cascade-voxelize (P7; shaders/cascade_voxelize.vert,
// .frag): for one level (a run of the voxelize chain), the scratch volumes are cleared, then
// the static meshes are rasterized along X, Y and Z at (4R)^2 with depth clamp; each crossing
// adds to a winding count per column and to per-voxel accumulators (atomics, no attachments).
#include "core/cascades/cascade_passes.h"
#include "core/render/mesh_pipeline.h"

namespace cs {

void Cascades::make_voxelize() {
    auto& t = textures_;
    Pipelines& p = *pipelines_;
    p.voxelize_bindings.uniform(0, constants_)
        .storage_buffer(1, scene_.materials(), BufferAccess::StorageRead)
        .storage_image(2, t.voxel_accum, kLevelRegion)
        .storage_image(3, t.voxel_winding, kLevelRegion);
    const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    p.voxelize_layout = create_pass_layout(ctx_, "cascade-voxelize", {"cascade_voxelize.vert", "cascade_voxelize.frag"},
                                           p.voxelize_bindings, stages, sizeof(gpu::VoxelizePush));
    MeshPipelineDesc desc;
    desc.name = "cascade-voxelize";
    desc.vertex_shader = "cascade_voxelize.vert";
    desc.fragment_shader = "cascade_voxelize.frag";
    desc.layout = p.voxelize_layout.layout;
    desc.depth_clamp = true;  // keep crossings in front of the level (winding count)
    p.voxelize = create_mesh_pipeline(ctx_, desc);
}

PassDesc Cascades::voxelize_clear_pass() {
    auto& t = textures_;
    PassDesc desc{"cascade-voxelize-clear", BudgetGroup::CascadeUpdate, "P7", PassKind::Transfer};
    desc.images = {{&t.voxel_accum, ImageAccess::TransferDst}, {&t.voxel_winding, ImageAccess::TransferDst}};
    desc.record = [&t](PassContext& pc) {
        VkClearColorValue zero{};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(pc.cmd, t.voxel_accum.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
        vkCmdClearColorImage(pc.cmd, t.voxel_winding.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
    };
    return desc;
}

PassDesc Cascades::voxelize_pass() {
    PassDesc desc{"cascade-voxelize", BudgetGroup::CascadeUpdate, "P7", PassKind::Graphics,
                  pipelines_->voxelize_bindings};
    for (const auto& mesh : scene_.meshes()) {
        desc.buffers.push_back({const_cast<Buffer*>(&mesh.vertices), BufferAccess::Vertex});
        desc.buffers.push_back({const_cast<Buffer*>(&mesh.indices), BufferAccess::Index});
    }
    desc.record = [this](PassContext& pc) { record_voxelize(pc); };
    return desc;
}

void Cascades::record_voxelize(PassContext& pc) {
    const uint32_t r = uint32_t(config_.resolution);
    const int l = voxelized_[pc.iteration];
    Pipelines& p = *pipelines_;
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, {4 * r, 4 * r}};
    rendering.layerCount = 1;
    vkCmdBeginRendering(pc.cmd, &rendering);
    VkViewport viewport{0.0f, 0.0f, float(4 * r), float(4 * r), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, {4 * r, 4 * r}};
    vkCmdSetViewport(pc.cmd, 0, 1, &viewport);
    vkCmdSetScissor(pc.cmd, 0, 1, &scissor);
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.voxelize);
    pc.push_bindings(VK_PIPELINE_BIND_POINT_GRAPHICS, p.voxelize_layout.layout);
    for (int axis = 0; axis < 3; ++axis) {
        for (size_t i = 0; i < scene_.meshes().size(); ++i) {
            const GpuMesh& mesh = scene_.meshes()[i];
            if (mesh.dynamic) continue;  // P7: static geometry only (dynamic objects: P21)
            gpu::VoxelizePush push{scene_.transform(i, 0.0), glm::ivec4(l, axis, 0, 0)};
            vkCmdPushConstants(pc.cmd, p.voxelize_layout.layout,
                               VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
            draw_mesh(pc.cmd, mesh);
        }
    }
    vkCmdEndRendering(pc.cmd);
}

}  // namespace cs
