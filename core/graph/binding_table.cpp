#include "core/graph/binding_table.h"

#include <algorithm>
#include <map>

#include "core/check.h"

namespace cs {

namespace {

bool is_image(DescriptorKind kind) { return kind == DescriptorKind::StorageImage || kind == DescriptorKind::SampledImage; }

bool writes(ImageAccess a) {
    return a == ImageAccess::StorageWrite || a == ImageAccess::StorageReadWrite;
}

bool reads(ImageAccess a) {
    return a == ImageAccess::Sampled || a == ImageAccess::StorageRead || a == ImageAccess::StorageReadWrite;
}

// The one access a pass's rows on the same image add up to (a storage row puts the image in
// GENERAL layout, where the storage accesses' barriers cover sampled reads too).
ImageAccess merge(ImageAccess a, ImageAccess b) {
    if (a == b) return a;
    if (writes(a) || writes(b)) return reads(a) || reads(b) ? ImageAccess::StorageReadWrite : ImageAccess::StorageWrite;
    return ImageAccess::StorageRead;  // sampled + storage read
}

BufferAccess merge(BufferAccess a, BufferAccess b) {
    if (a == b) return a;
    return BufferAccess::StorageReadWrite;
}

VkDescriptorType vk_type(DescriptorKind kind) {
    switch (kind) {
        case DescriptorKind::UniformBuffer: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        case DescriptorKind::StorageBuffer: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case DescriptorKind::StorageImage: return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        case DescriptorKind::SampledImage: return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        case DescriptorKind::Other: break;
    }
    CS_CHECK(false, "binding row without a descriptor kind");
    return VK_DESCRIPTOR_TYPE_MAX_ENUM;
}

uint32_t image_dims(const Image& image) {
    switch (image.desc().type) {
        case VK_IMAGE_TYPE_1D: return 1;
        case VK_IMAGE_TYPE_2D: return 2;
        case VK_IMAGE_TYPE_3D: return 3;
        default: return 0;
    }
}

bool image_arrayed(const Image& image) { return image.desc().layers > 1; }

std::string describe(DescriptorKind kind, uint32_t dims, bool arrayed = false) {
    std::string s = descriptor_kind_name(kind);
    if (dims) s = std::to_string(dims) + (arrayed ? "D array " : "D ") + s;
    return s;
}

}  // namespace

std::string BindingRow::resource_name() const {
    if (!images.empty()) {
        std::string s;
        for (const Image* image : images) s += (s.empty() ? "" : "|") + image->name();
        return s;
    }
    if (buffer) return buffer->name();
    return per_slot[0] ? per_slot[0]->name() : "?";
}

BindingTable& BindingTable::add(BindingRow row) {
    for (const auto& r : rows_)
        CS_CHECK(r.binding != row.binding, ("binding table: binding " + std::to_string(row.binding) + " twice").c_str());
    for (const Image* image : row.images) CS_CHECK(image && *image, "binding table: a null image");
    rows_.push_back(std::move(row));
    return *this;
}

BindingTable& BindingTable::uniform(uint32_t binding, const Buffer (&per_slot)[kFramesInFlight]) {
    BindingRow row;
    row.binding = binding;
    row.kind = DescriptorKind::UniformBuffer;
    for (uint32_t s = 0; s < kFramesInFlight; ++s) row.per_slot[s] = &per_slot[s];
    row.buffer_access = BufferAccess::Uniform;
    return add(std::move(row));
}

BindingTable& BindingTable::storage_buffer(uint32_t binding, Buffer& buffer, BufferAccess access) {
    BindingRow row;
    row.binding = binding;
    row.kind = DescriptorKind::StorageBuffer;
    row.buffer = &buffer;
    row.buffer_access = access;
    return add(std::move(row));
}

BindingTable& BindingTable::storage_image(uint32_t binding, Image& image, ImageAccess access) {
    CS_CHECK(access == ImageAccess::StorageRead || access == ImageAccess::StorageWrite ||
                 access == ImageAccess::StorageReadWrite,
             "binding table: a storage image needs a storage access");
    BindingRow row;
    row.binding = binding;
    row.kind = DescriptorKind::StorageImage;
    row.images = {&image};
    row.image_access = access;
    return add(std::move(row));
}

BindingTable& BindingTable::sampled_image(uint32_t binding, Image& image, VkSampler sampler) {
    return sampled_image_of(binding, {&image}, {}, sampler);
}

BindingTable& BindingTable::sampled_image_of(uint32_t binding, std::vector<Image*> candidates,
                                             std::function<size_t()> choose, VkSampler sampler) {
    CS_CHECK(!candidates.empty(), "binding table: a sampled image row without an image");
    BindingRow row;
    row.binding = binding;
    row.kind = DescriptorKind::SampledImage;
    row.images = std::move(candidates);
    row.choose = std::move(choose);
    row.image_access = ImageAccess::Sampled;
    row.sampler = sampler;
    return add(std::move(row));
}

std::vector<ImageUse> BindingTable::image_uses() const {
    std::vector<ImageUse> uses;
    for (const auto& row : rows_)
        for (Image* image : row.images) {
            auto it = std::find_if(uses.begin(), uses.end(), [&](const ImageUse& u) { return u.image == image; });
            if (it == uses.end())
                uses.push_back({image, row.image_access});
            else
                it->access = merge(it->access, row.image_access);
        }
    return uses;
}

std::vector<BufferUse> BindingTable::buffer_uses() const {
    std::vector<BufferUse> uses;
    for (const auto& row : rows_) {
        if (!row.buffer) continue;  // per-slot constants: the slot's fence orders them
        auto it = std::find_if(uses.begin(), uses.end(), [&](const BufferUse& u) { return u.buffer == row.buffer; });
        if (it == uses.end())
            uses.push_back({row.buffer, row.buffer_access});
        else
            it->access = merge(it->access, row.buffer_access);
    }
    return uses;
}

VkImageLayout BindingTable::sampled_layout(const Image& image) const {
    for (const auto& row : rows_)
        if (row.kind == DescriptorKind::StorageImage && row.images.front() == &image) return VK_IMAGE_LAYOUT_GENERAL;
    return VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
}

std::vector<VkDescriptorSetLayoutBinding> BindingTable::layout_bindings(VkShaderStageFlags stages) const {
    std::vector<VkDescriptorSetLayoutBinding> out;
    for (const auto& row : rows_) out.push_back({row.binding, vk_type(row.kind), 1, stages, nullptr});
    return out;
}

void BindingTable::push(const Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint bind_point,
                        VkPipelineLayout layout, uint32_t slot) const {
    std::vector<VkDescriptorBufferInfo> buffers(rows_.size());
    std::vector<VkDescriptorImageInfo> images(rows_.size());
    std::vector<VkWriteDescriptorSet> writes;
    for (size_t i = 0; i < rows_.size(); ++i) {
        const BindingRow& row = rows_[i];
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = row.binding;
        w.descriptorCount = 1;
        w.descriptorType = vk_type(row.kind);
        if (is_image(row.kind)) {
            const size_t pick = row.choose ? row.choose() : 0;
            CS_CHECK(pick < row.images.size(), "binding table: choose() out of range");
            const Image& image = *row.images[pick];
            const VkImageLayout image_layout =
                row.kind == DescriptorKind::StorageImage ? VK_IMAGE_LAYOUT_GENERAL : sampled_layout(image);
            images[i] = {row.sampler, image.view(), image_layout};
            w.pImageInfo = &images[i];
        } else {
            const Buffer* buffer = row.buffer ? row.buffer : row.per_slot[slot];
            buffers[i] = {buffer->handle(), 0, VK_WHOLE_SIZE};
            w.pBufferInfo = &buffers[i];
        }
        writes.push_back(w);
    }
    ctx.cmd_push_descriptor_set(cmd, bind_point, layout, 0, uint32_t(writes.size()), writes.data());
}

Status BindingTable::check_against_shader(const std::vector<ShaderBinding>& shader, const std::string& pass,
                                          const std::string& shader_file) const {
    const std::string where = "pass '" + pass + "' (" + shader_file + "): ";
    for (const auto& s : shader)
        if (s.set != 0)
            return make_error(where + "'" + s.name + "' is in descriptor set " + std::to_string(s.set) +
                              "; passes bind set 0 only");
    std::map<uint32_t, const ShaderBinding*> by_binding;
    for (const auto& s : shader) by_binding[s.binding] = &s;
    for (const auto& row : rows_) {
        const bool row_image = is_image(row.kind);
        const std::string table_side =
            row.resource_name() + " as a " +
            describe(row.kind, row_image ? image_dims(*row.images.front()) : 0,
                     row_image && image_arrayed(*row.images.front()));
        auto it = by_binding.find(row.binding);
        if (it == by_binding.end())
            return make_error(where + "binding " + std::to_string(row.binding) + ": the pass's table binds " +
                              table_side + ", the shader declares no binding " + std::to_string(row.binding));
        const ShaderBinding& s = *it->second;
        const bool same_dims = !is_image(row.kind) ||
                               std::all_of(row.images.begin(), row.images.end(),
                                           [&](const Image* image) {
                                               return image_dims(*image) == s.image_dims &&
                                                      image_arrayed(*image) == s.image_arrayed;
                                           });
        if (s.kind != row.kind || !same_dims)
            return make_error(where + "binding " + std::to_string(row.binding) + ": the pass's table binds " +
                              table_side + ", the shader declares '" + s.name + "' as a " +
                              describe(s.kind, s.image_dims, s.image_arrayed));
    }
    for (const auto& s : shader)
        if (std::none_of(rows_.begin(), rows_.end(), [&](const BindingRow& r) { return r.binding == s.binding; }))
            return make_error(where + "binding " + std::to_string(s.binding) + ": the shader declares '" + s.name +
                              "' as a " + describe(s.kind, s.image_dims) + ", the pass's table has no binding " +
                              std::to_string(s.binding));
    return ok_status();
}

namespace {

std::vector<ShaderBinding> reflect_or_throw(const std::string& pass, const std::string& shader_file, Spirv* code_out) {
    auto code = load_spirv(shader_file);
    if (!code) throw SetupError("pass '" + pass + "': " + code.error().message);
    auto reflected = reflect_shader_bindings(*code, shader_file);
    if (!reflected) throw SetupError("pass '" + pass + "': " + reflected.error().message);
    if (code_out) *code_out = std::move(*code);
    return std::move(*reflected);
}

}  // namespace

ComputePipeline create_pass_pipeline(Context& ctx, const std::string& pass, const std::string& shader_file,
                                     const BindingTable& table, uint32_t push_constant_bytes,
                                     const std::vector<uint32_t>& specialization) {
    Spirv code;
    const auto reflected = reflect_or_throw(pass, shader_file, &code);
    if (auto s = table.check_against_shader(reflected, pass, shader_file); !s) throw SetupError(s.error().message);
    return create_compute_pipeline(ctx, pass, code, table.layout_bindings(VK_SHADER_STAGE_COMPUTE_BIT),
                                   push_constant_bytes, specialization);
}

PipelineLayout create_pass_layout(Context& ctx, const std::string& pass, const std::vector<std::string>& shader_files,
                                  const BindingTable& table, VkShaderStageFlags stages, uint32_t push_constant_bytes) {
    std::vector<ShaderBinding> all;
    std::string files;
    for (const auto& file : shader_files) {
        files += (files.empty() ? "" : " + ") + file;
        for (const auto& b : reflect_or_throw(pass, file, nullptr)) {
            auto same = std::find_if(all.begin(), all.end(), [&](const ShaderBinding& a) {
                return a.set == b.set && a.binding == b.binding;
            });
            if (same == all.end()) {
                all.push_back(b);
            } else if (same->kind != b.kind || same->image_dims != b.image_dims) {
                throw SetupError("pass '" + pass + "': binding " + std::to_string(b.binding) + " is '" + same->name +
                                 "' (" + describe(same->kind, same->image_dims) + ") in one stage and '" + b.name +
                                 "' (" + describe(b.kind, b.image_dims) + ") in " + file);
            }
        }
    }
    if (auto s = table.check_against_shader(all, pass, files); !s) throw SetupError(s.error().message);
    return create_push_descriptor_layout(ctx, table.layout_bindings(stages), stages, push_constant_bytes);
}

}  // namespace cs
