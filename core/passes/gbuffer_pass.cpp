#include "core/passes/gbuffer_pass.h"

#include "core/check.h"
#include "core/render/mesh_pipeline.h"

namespace cs {

GBufferPass::GBufferPass(Context& ctx, SceneGpu& scene, GBuffer& gbuffer, FrameConstantsRing& constants)
    : scene_(scene), gbuffer_(gbuffer) {
    bindings_.uniform(0, constants.slots).storage_buffer(1, scene.materials(), BufferAccess::StorageRead);
    layout_ = create_pass_layout(ctx, "gbuffer", {"gbuffer.vert", "gbuffer.frag"}, bindings_,
                                 VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, sizeof(gpu::DrawConstants));
    MeshPipelineDesc desc;
    desc.name = "gbuffer";
    desc.vertex_shader = "gbuffer.vert";
    desc.fragment_shader = "gbuffer.frag";
    desc.layout = layout_.layout;
    desc.color_formats = {gbuffer.normal.desc().format, gbuffer.albedo.desc().format, gbuffer.emission.desc().format,
                          gbuffer.material.desc().format};
    desc.depth_format = gbuffer.depth.desc().format;
    pipeline_ = create_mesh_pipeline(ctx, desc);
}

void GBufferPass::add_to(PassGraph& graph) {
    PassDesc desc;
    desc.name = "gbuffer";
    desc.group = BudgetGroup::Other;
    desc.kind = PassKind::Graphics;
    desc.images = {{&gbuffer_.depth, ImageAccess::DepthAttachment},
                   {&gbuffer_.normal, ImageAccess::ColorAttachment},
                   {&gbuffer_.albedo, ImageAccess::ColorAttachment},
                   {&gbuffer_.emission, ImageAccess::ColorAttachment},
                   {&gbuffer_.material, ImageAccess::ColorAttachment}};
    desc.bindings = bindings_;
    for (const auto& mesh : scene_.meshes()) {
        desc.buffers.push_back({const_cast<Buffer*>(&mesh.vertices), BufferAccess::Vertex});
        desc.buffers.push_back({const_cast<Buffer*>(&mesh.indices), BufferAccess::Index});
    }
    desc.record = [this](PassContext& pc) { record(pc); };
    graph.add_pass(std::move(desc));
}

void GBufferPass::record(PassContext& pc) {
    const uint32_t width = gbuffer_.depth.desc().width, height = gbuffer_.depth.desc().height;
    // In the order of gbuffer.frag's outputs (locations 0..3).
    Image* color_images[] = {&gbuffer_.normal, &gbuffer_.albedo, &gbuffer_.emission, &gbuffer_.material};
    constexpr uint32_t kColorCount = sizeof(color_images) / sizeof(color_images[0]);
    VkRenderingAttachmentInfo colors[kColorCount] = {};
    for (uint32_t i = 0; i < kColorCount; ++i) {
        colors[i] = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        colors[i].imageView = color_images[i]->view();
        colors[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        colors[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        colors[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        colors[i].clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};  // normal.w = material.a = 0 marks "no geometry"
    }
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = gbuffer_.depth.view();
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, {width, height}};
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = kColorCount;
    rendering.pColorAttachments = colors;
    rendering.pDepthAttachment = &depth;
    vkCmdBeginRendering(pc.cmd, &rendering);

    VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, {width, height}};
    vkCmdSetViewport(pc.cmd, 0, 1, &viewport);
    vkCmdSetScissor(pc.cmd, 0, 1, &scissor);
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
    pc.push_bindings(VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.layout);
    for (size_t i = 0; i < scene_.meshes().size(); ++i) {
        const GpuMesh& mesh = scene_.meshes()[i];
        gpu::DrawConstants draw{scene_.transform(i, time_s_)};
        vkCmdPushConstants(pc.cmd, layout_.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(draw), &draw);
        draw_mesh(pc.cmd, mesh);
    }
    vkCmdEndRendering(pc.cmd);
}

}  // namespace cs
