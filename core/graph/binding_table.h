// A pass's binding table: one row per descriptor of set 0 {binding, resource, access, sampler},
// written once. From it come the uses the graph plans barriers and layouts from, the
// descriptor set layout of the pass's pipeline and the descriptor writes pushed each time the
// pass records; and the table is checked against the shader's own reflection when the
// pipeline is made (check_against_shader), so the four lists a pass used to keep by hand
// (layout types, declared uses, push order, GLSL bindings) are one, and cannot disagree.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/graph/barrier_plan.h"
#include "core/result.h"
#include "core/vk/context.h"
#include "core/vk/pipeline.h"
#include "core/vk/resources.h"
#include "core/vk/shader_reflection.h"

namespace cs {

inline constexpr uint32_t kFramesInFlight = 2;

// How a pass uses an image or a buffer; the graph plans its barriers from these.
struct ImageUse {
    Image* image = nullptr;
    ImageAccess access = ImageAccess::Sampled;
};

struct BufferUse {
    Buffer* buffer = nullptr;
    BufferAccess access = BufferAccess::StorageRead;
};

// One descriptor of set 0.
struct BindingRow {
    uint32_t binding = 0;
    DescriptorKind kind = DescriptorKind::Other;
    // Images: one, or the candidates a frame chooses among with `choose` (all are declared as
    // uses, so the graph orders whichever is bound).
    std::vector<Image*> images;
    std::function<size_t()> choose;  // index into images; empty: images[0]
    ImageAccess image_access = ImageAccess::Sampled;
    VkSampler sampler = VK_NULL_HANDLE;
    // Buffers: one buffer, or one per frame-in-flight slot (host-written constants, which need
    // no barriers: the slot's fence orders them).
    Buffer* buffer = nullptr;
    std::array<const Buffer*, kFramesInFlight> per_slot{};
    BufferAccess buffer_access = BufferAccess::StorageRead;

    std::string resource_name() const;
};

class BindingTable {
public:
    // Constants written by the host, one buffer per frame-in-flight slot.
    BindingTable& uniform(uint32_t binding, const Buffer (&per_slot)[kFramesInFlight]);
    BindingTable& storage_buffer(uint32_t binding, Buffer& buffer, BufferAccess access);
    BindingTable& storage_image(uint32_t binding, Image& image, ImageAccess access);
    BindingTable& sampled_image(uint32_t binding, Image& image, VkSampler sampler);
    // A sampled image chosen per frame among `candidates` by `choose` (e.g. a debug view's texture).
    BindingTable& sampled_image_of(uint32_t binding, std::vector<Image*> candidates, std::function<size_t()> choose,
                                   VkSampler sampler);

    const std::vector<BindingRow>& rows() const { return rows_; }
    bool empty() const { return rows_.empty(); }

    // The uses the graph plans barriers from: one per image and buffer, the accesses of every
    // row that names it merged (sampled + storage write = read-write in GENERAL layout).
    std::vector<ImageUse> image_uses() const;
    std::vector<BufferUse> buffer_uses() const;
    // The layout a sampled row's image is in while the pass runs: GENERAL when the table also
    // binds it as a storage image, else SHADER_READ_ONLY_OPTIMAL (what the graph transitions to).
    VkImageLayout sampled_layout(const Image& image) const;

    // The descriptor set layout bindings, for the pipeline's push-descriptor layout.
    std::vector<VkDescriptorSetLayoutBinding> layout_bindings(VkShaderStageFlags stages) const;
    // Pushes every row's descriptor for frame slot `slot`.
    void push(const Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint bind_point, VkPipelineLayout layout,
              uint32_t slot) const;

    // Compares the table with the shader's reflected bindings: a binding on one side only, a
    // descriptor type or an image dimension that differs, or a set other than 0 is an error
    // naming the pass, the shader, the binding and both sides.
    Status check_against_shader(const std::vector<ShaderBinding>& shader, const std::string& pass,
                                const std::string& shader_file) const;

private:
    BindingTable& add(BindingRow row);
    std::vector<BindingRow> rows_;
};

// A pass that cannot be set up: its shader is missing, fails reflection, or disagrees with the
// pass's binding table. Thrown while a renderer is made (a pass constructor has no other way
// to fail); commands report it and exit 1, the GUI's hot reload keeps the previous renderer.
struct SetupError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Loads `shader_file`'s SPIR-V, checks `table` against its reflection and makes the compute
// pipeline (debug name `pass`) with a push-descriptor layout from the table. Throws SetupError.
// `specialization`: the shader's specialization constants by constant_id (create_compute_pipeline).
ComputePipeline create_pass_pipeline(Context& ctx, const std::string& pass, const std::string& shader_file,
                                     const BindingTable& table, uint32_t push_constant_bytes,
                                     const std::vector<uint32_t>& specialization = {});
// For a graphics pass: checks `table` against the union of its shaders' bindings (a binding
// in two stages must agree) and makes the push-descriptor layout. Throws SetupError.
PipelineLayout create_pass_layout(Context& ctx, const std::string& pass, const std::vector<std::string>& shader_files,
                                  const BindingTable& table, VkShaderStageFlags stages, uint32_t push_constant_bytes);

}  // namespace cs
