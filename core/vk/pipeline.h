// Pipelines whose resources are bound with push descriptors: a pass lists its bindings once
// (set 0), then pushes the concrete buffers and images each time it records.
#pragma once

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "core/vk/context.h"
#include "core/vk/resources.h"
#include "core/vk/shader_compiler.h"

namespace cs {

class Buffer;
class Image;

struct PipelineLayout {
    UniqueHandle<VkDescriptorSetLayout> set_layout;
    UniqueHandle<VkPipelineLayout> layout;
};

// The bindings of set 0 (a pass's binding table gives them, core/graph/binding_table.h).
PipelineLayout create_push_descriptor_layout(Context& ctx, const std::vector<VkDescriptorSetLayoutBinding>& bindings,
                                             VkShaderStageFlags stages, uint32_t push_constant_bytes);
// bindings[i] is the descriptor type of binding i of set 0 (tests and one-off tools; passes
// use a binding table).
PipelineLayout create_push_descriptor_layout(Context& ctx, const std::vector<VkDescriptorType>& bindings,
                                             VkShaderStageFlags stages, uint32_t push_constant_bytes);

UniqueHandle<VkShaderModule> create_shader_module(Context& ctx, const Spirv& code);

struct ComputePipeline {
    PipelineLayout layout;
    UniqueHandle<VkPipeline> pipeline;
};

// `specialization[i]` is the value of the shader's 32-bit specialization constant constant_id i
// (e.g. shaders/shared/fetch_count.glsl's COUNT_FETCHES); empty: the shader's defaults.
ComputePipeline create_compute_pipeline(Context& ctx, const std::string& name, const Spirv& code,
                                        const std::vector<VkDescriptorSetLayoutBinding>& bindings,
                                        uint32_t push_constant_bytes = 0,
                                        const std::vector<uint32_t>& specialization = {});
ComputePipeline create_compute_pipeline(Context& ctx, const std::string& name, const Spirv& code,
                                        const std::vector<VkDescriptorType>& bindings,
                                        uint32_t push_constant_bytes = 0);

// Collects the descriptors of one dispatch and pushes them, binding = call order: for tests and
// one-off tools whose pipelines are not passes (a pass pushes its binding table).
class DescriptorPush {
public:
    DescriptorPush& uniform(const Buffer& buffer);
    DescriptorPush& storage(const Buffer& buffer);
    DescriptorPush& storage_image(const Image& image);  // image in GENERAL layout
    // The image in SHADER_READ_ONLY_OPTIMAL layout, or GENERAL when the pass also writes it.
    DescriptorPush& sampled_image(const Image& image, VkSampler sampler,
                                  VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    void push(const Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint bind_point, VkPipelineLayout layout);

private:
    struct Entry {
        VkDescriptorType type;
        VkDescriptorBufferInfo buffer{};
        VkDescriptorImageInfo image{};
    };
    std::vector<Entry> entries_;
};

inline uint32_t group_count(uint32_t size, uint32_t group) { return (size + group - 1) / group; }

}  // namespace cs
