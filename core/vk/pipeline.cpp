#include "core/vk/pipeline.h"

#include "core/check.h"

namespace cs {

namespace {

std::vector<VkDescriptorSetLayoutBinding> by_call_order(const std::vector<VkDescriptorType>& types,
                                                        VkShaderStageFlags stages) {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t i = 0; i < types.size(); ++i) bindings.push_back({i, types[i], 1, stages, nullptr});
    return bindings;
}

}  // namespace

PipelineLayout create_push_descriptor_layout(Context& ctx, const std::vector<VkDescriptorType>& bindings,
                                             VkShaderStageFlags stages, uint32_t push_constant_bytes) {
    return create_push_descriptor_layout(ctx, by_call_order(bindings, stages), stages, push_constant_bytes);
}

PipelineLayout create_push_descriptor_layout(Context& ctx, const std::vector<VkDescriptorSetLayoutBinding>& layout_bindings,
                                             VkShaderStageFlags stages, uint32_t push_constant_bytes) {
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    set_info.bindingCount = uint32_t(layout_bindings.size());
    set_info.pBindings = layout_bindings.data();
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &set_info, nullptr, &set_layout));

    VkPushConstantRange range{stages, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    info.setLayoutCount = 1;
    info.pSetLayouts = &set_layout;
    info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    info.pPushConstantRanges = &range;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VK_CHECK(vkCreatePipelineLayout(ctx.device(), &info, nullptr, &layout));
    return {UniqueHandle<VkDescriptorSetLayout>(ctx.device(), set_layout, vkDestroyDescriptorSetLayout),
            UniqueHandle<VkPipelineLayout>(ctx.device(), layout, vkDestroyPipelineLayout)};
}

UniqueHandle<VkShaderModule> create_shader_module(Context& ctx, const Spirv& code) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = code.size() * sizeof(uint32_t);
    info.pCode = code.data();
    VkShaderModule module = VK_NULL_HANDLE;
    VK_CHECK(vkCreateShaderModule(ctx.device(), &info, nullptr, &module));
    return UniqueHandle<VkShaderModule>(ctx.device(), module, vkDestroyShaderModule);
}

ComputePipeline create_compute_pipeline(Context& ctx, const std::string& name, const Spirv& code,
                                        const std::vector<VkDescriptorType>& bindings, uint32_t push_constant_bytes) {
    return create_compute_pipeline(ctx, name, code, by_call_order(bindings, VK_SHADER_STAGE_COMPUTE_BIT),
                                   push_constant_bytes);
}

ComputePipeline create_compute_pipeline(Context& ctx, const std::string& name, const Spirv& code,
                                        const std::vector<VkDescriptorSetLayoutBinding>& bindings,
                                        uint32_t push_constant_bytes, const std::vector<uint32_t>& specialization) {
    ComputePipeline result;
    result.layout = create_push_descriptor_layout(ctx, bindings, VK_SHADER_STAGE_COMPUTE_BIT, push_constant_bytes);
    auto module = create_shader_module(ctx, code);
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t i = 0; i < specialization.size(); ++i)
        entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
    VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(), specialization.size() * sizeof(uint32_t),
                              specialization.data()};
    if (!specialization.empty()) info.stage.pSpecializationInfo = &spec;
    info.layout = result.layout.layout;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VK_CHECK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
    ctx.set_name(VK_OBJECT_TYPE_PIPELINE, uint64_t(pipeline), name);
    result.pipeline = UniqueHandle<VkPipeline>(ctx.device(), pipeline, vkDestroyPipeline);
    return result;
}

DescriptorPush& DescriptorPush::uniform(const Buffer& buffer) {
    Entry e{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER};
    e.buffer = {buffer.handle(), 0, VK_WHOLE_SIZE};
    entries_.push_back(e);
    return *this;
}

DescriptorPush& DescriptorPush::storage(const Buffer& buffer) {
    Entry e{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
    e.buffer = {buffer.handle(), 0, VK_WHOLE_SIZE};
    entries_.push_back(e);
    return *this;
}

DescriptorPush& DescriptorPush::storage_image(const Image& image) {
    Entry e{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE};
    e.image = {VK_NULL_HANDLE, image.view(), VK_IMAGE_LAYOUT_GENERAL};
    entries_.push_back(e);
    return *this;
}

DescriptorPush& DescriptorPush::sampled_image(const Image& image, VkSampler sampler, VkImageLayout layout) {
    Entry e{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER};
    e.image = {sampler, image.view(), layout};
    entries_.push_back(e);
    return *this;
}

void DescriptorPush::push(const Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint bind_point,
                          VkPipelineLayout layout) {
    std::vector<VkWriteDescriptorSet> writes;
    for (uint32_t i = 0; i < entries_.size(); ++i) {
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = i;
        w.descriptorCount = 1;
        w.descriptorType = entries_[i].type;
        if (w.descriptorType == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER || w.descriptorType == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
            w.pBufferInfo = &entries_[i].buffer;
        else
            w.pImageInfo = &entries_[i].image;
        writes.push_back(w);
    }
    ctx.cmd_push_descriptor_set(cmd, bind_point, layout, 0, uint32_t(writes.size()), writes.data());
}

}  // namespace cs
