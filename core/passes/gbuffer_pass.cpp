#include "core/passes/gbuffer_pass.h"

#include "core/check.h"

namespace cs {

GBufferPass::GBufferPass(Context& ctx, SceneGpu& scene, GBuffer& gbuffer, FrameConstantsRing& constants)
    : ctx_(ctx), scene_(scene), gbuffer_(gbuffer), constants_(constants) {
    layout_ = create_push_descriptor_layout(
        ctx, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, sizeof(gpu::DrawConstants));
    auto vert_code = load_spirv("gbuffer.vert");
    auto frag_code = load_spirv("gbuffer.frag");
    CS_CHECK(vert_code.ok(), vert_code.ok() ? "" : vert_code.error().message.c_str());
    CS_CHECK(frag_code.ok(), frag_code.ok() ? "" : frag_code.error().message.c_str());
    auto vert = create_shader_module(ctx, *vert_code);
    auto frag = create_shader_module(ctx, *frag_code);

    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vert;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = frag;
    stages[1].pName = "main";

    VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription attributes[3] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, uint32_t(offsetof(Vertex, position))},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, uint32_t(offsetof(Vertex, normal))},
        {2, 0, VK_FORMAT_R32_UINT, uint32_t(offsetof(Vertex, material))},
    };
    VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertex_input.vertexBindingDescriptionCount = 1;
    vertex_input.pVertexBindingDescriptions = &binding;
    vertex_input.vertexAttributeDescriptionCount = 3;
    vertex_input.pVertexAttributeDescriptions = attributes;

    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;  // scene files are not consistently wound
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = VK_TRUE;
    depth.depthWriteEnable = VK_TRUE;
    depth.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState blend[3] = {};
    for (auto& b : blend) b.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo color_blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    color_blend.attachmentCount = 3;
    color_blend.pAttachments = blend;
    VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamic_states;

    VkFormat color_formats[3] = {gbuffer.normal.desc().format, gbuffer.albedo.desc().format,
                                 gbuffer.emission.desc().format};
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 3;
    rendering.pColorAttachmentFormats = color_formats;
    rendering.depthAttachmentFormat = gbuffer.depth.desc().format;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &color_blend;
    info.pDynamicState = &dynamic;
    info.layout = layout_.layout;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VK_CHECK(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
    ctx.set_name(VK_OBJECT_TYPE_PIPELINE, uint64_t(pipeline), "gbuffer");
    pipeline_ = UniqueHandle<VkPipeline>(ctx.device(), pipeline, vkDestroyPipeline);
}

void GBufferPass::add_to(PassGraph& graph) {
    PassDesc desc;
    desc.name = "gbuffer";
    desc.group = BudgetGroup::Other;
    desc.kind = PassKind::Graphics;
    desc.images = {{&gbuffer_.depth, ImageAccess::DepthAttachment},
                   {&gbuffer_.normal, ImageAccess::ColorAttachment},
                   {&gbuffer_.albedo, ImageAccess::ColorAttachment},
                   {&gbuffer_.emission, ImageAccess::ColorAttachment}};
    desc.buffers = {{&scene_.materials(), BufferAccess::StorageRead}};
    for (const auto& mesh : scene_.meshes()) {
        desc.buffers.push_back({const_cast<Buffer*>(&mesh.vertices), BufferAccess::Vertex});
        desc.buffers.push_back({const_cast<Buffer*>(&mesh.indices), BufferAccess::Index});
    }
    desc.record = [this](PassContext& pc) { record(pc); };
    graph.add_pass(std::move(desc));
}

void GBufferPass::record(PassContext& pc) {
    const uint32_t width = gbuffer_.depth.desc().width, height = gbuffer_.depth.desc().height;
    VkRenderingAttachmentInfo colors[3] = {};
    Image* color_images[3] = {&gbuffer_.normal, &gbuffer_.albedo, &gbuffer_.emission};
    for (int i = 0; i < 3; ++i) {
        colors[i] = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        colors[i].imageView = color_images[i]->view();
        colors[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        colors[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        colors[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        colors[i].clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};  // normal.w = 0 marks "no geometry"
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
    rendering.colorAttachmentCount = 3;
    rendering.pColorAttachments = colors;
    rendering.pDepthAttachment = &depth;
    vkCmdBeginRendering(pc.cmd, &rendering);

    VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, {width, height}};
    vkCmdSetViewport(pc.cmd, 0, 1, &viewport);
    vkCmdSetScissor(pc.cmd, 0, 1, &scissor);
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
    DescriptorPush()
        .uniform(constants_.at(pc.slot))
        .storage(scene_.materials())
        .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.layout);
    for (size_t i = 0; i < scene_.meshes().size(); ++i) {
        const GpuMesh& mesh = scene_.meshes()[i];
        gpu::DrawConstants draw{scene_.transform(i, time_s_)};
        vkCmdPushConstants(pc.cmd, layout_.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(draw), &draw);
        VkBuffer vb = mesh.vertices.handle();
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(pc.cmd, 0, 1, &vb, &offset);
        vkCmdBindIndexBuffer(pc.cmd, mesh.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(pc.cmd, mesh.index_count, 1, 0, 0, 0);
    }
    vkCmdEndRendering(pc.cmd);
}

}  // namespace cs
