// Owned Vulkan objects. Each resource frees itself (and its memory-ledger entry) when it goes
// out of scope, so no destroy calls are spread around; they are move-only.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "core/vk/context.h"
#include "core/vk/resource_state.h"

namespace cs {

// A device-owned handle with its destroy function, e.g. UniqueHandle<VkPipeline>(dev, p, vkDestroyPipeline).
template <typename T>
class UniqueHandle {
public:
    using Destroy = void (*)(VkDevice, T, const VkAllocationCallbacks*);
    UniqueHandle() = default;
    UniqueHandle(VkDevice device, T handle, Destroy destroy) : device_(device), handle_(handle), destroy_(destroy) {}
    UniqueHandle(UniqueHandle&& o) noexcept { *this = std::move(o); }
    UniqueHandle& operator=(UniqueHandle&& o) noexcept {
        if (this != &o) {
            reset();
            device_ = o.device_;
            handle_ = std::exchange(o.handle_, T(VK_NULL_HANDLE));
            destroy_ = o.destroy_;
        }
        return *this;
    }
    UniqueHandle(const UniqueHandle&) = delete;
    UniqueHandle& operator=(const UniqueHandle&) = delete;
    ~UniqueHandle() { reset(); }

    void reset() {
        if (handle_ != T(VK_NULL_HANDLE) && destroy_) destroy_(device_, handle_, nullptr);
        handle_ = T(VK_NULL_HANDLE);
    }
    T get() const { return handle_; }
    operator T() const { return handle_; }
    explicit operator bool() const { return handle_ != T(VK_NULL_HANDLE); }

private:
    VkDevice device_ = VK_NULL_HANDLE;
    T handle_ = T(VK_NULL_HANDLE);
    Destroy destroy_ = nullptr;
};

enum class MemoryKind {
    DeviceLocal,  // GPU-only; filled by uploads or passes
    Upload,       // host-visible, coherent, persistently mapped (per-frame constants, staging)
    Readback,     // host-visible, cached if possible, persistently mapped
};

class Buffer {
public:
    Buffer() = default;
    Buffer(Context& ctx, std::string name, VkDeviceSize size, VkBufferUsageFlags usage, MemoryKind kind);
    Buffer(Buffer&&) noexcept;
    Buffer& operator=(Buffer&&) noexcept;
    ~Buffer();

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    const std::string& name() const { return name_; }
    void* mapped() const { return mapped_; }  // null for DeviceLocal
    explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

    // Writes bytes: directly when mapped, through a staging buffer otherwise (waits).
    void upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
    // Reads the whole buffer back (waits for the queue to be idle first).
    std::vector<std::byte> read_back();

private:
    void release();
    Context* ctx_ = nullptr;
    std::string name_;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    VkDeviceSize allocation_size_ = 0;
    void* mapped_ = nullptr;
};

struct ImageDesc {
    VkImageType type = VK_IMAGE_TYPE_2D;
    VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
    uint32_t width = 1, height = 1, depth = 1;
    uint32_t layers = 1;  // > 1: a 2D array image (viewed as VK_IMAGE_VIEW_TYPE_2D_ARRAY)
    VkImageUsageFlags usage = 0;
};

// The last use of an image the pass graph knows of; it derives barriers from it.
// What the pass graph tracks per image (core/vk/resource_state.h).
using ImageState = ResourceState;

class Image {
public:
    Image() = default;
    Image(Context& ctx, std::string name, const ImageDesc& desc);
    Image(Image&&) noexcept;
    Image& operator=(Image&&) noexcept;
    ~Image();

    VkImage handle() const { return image_; }
    VkImageView view() const { return view_; }
    const ImageDesc& desc() const { return desc_; }
    const std::string& name() const { return name_; }
    VkImageAspectFlags aspect() const;
    uint32_t texel_bytes() const;
    uint64_t byte_size() const { return uint64_t(texel_bytes()) * desc_.width * desc_.height * desc_.depth * desc_.layers; }
    // The whole image: every layer of its one mip level.
    VkImageSubresourceRange whole_range() const { return {aspect(), 0, 1, 0, desc_.layers}; }
    explicit operator bool() const { return image_ != VK_NULL_HANDLE; }

    ImageState state;  // maintained by whoever records uses of the image (the pass graph)

    // Copies the whole image into host memory (tightly packed texels) and leaves it in the
    // layout it was in. Waits for the device; for tests, dumps and snapshots, not per frame.
    std::vector<std::byte> read_back();
    // Fills the whole image from host memory (tightly packed texels, layer-major), leaving it in
    // TRANSFER_DST layout with the copy recorded in `state` as its last write, so the graph's
    // first use waits for it. Waits for the device; for set-up, not per frame.
    void upload(const void* data, VkDeviceSize bytes);

private:
    void release();
    Context* ctx_ = nullptr;
    std::string name_;
    ImageDesc desc_;
    VkImage image_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize allocation_size_ = 0;
};

// A 2D or 3D image with one mip level; `usage` is or'ed with SAMPLED (and TRANSFER, as every Image).
Image create_image_2d(Context& ctx, const std::string& name, VkFormat format, uint32_t width, uint32_t height,
                      VkImageUsageFlags usage);
// A 2D array image of `layers` layers (layer-major in read_back).
Image create_image_2d_array(Context& ctx, const std::string& name, VkFormat format, uint32_t width, uint32_t height,
                            uint32_t layers, VkImageUsageFlags usage);
Image create_image_3d(Context& ctx, const std::string& name, VkFormat format, uint32_t width, uint32_t height,
                      uint32_t depth, VkImageUsageFlags usage);

// Bytes per texel of the formats ConeScope uses (aborts on others).
uint32_t format_texel_bytes(VkFormat format);
bool format_is_depth(VkFormat format);

// Records one image layout/memory barrier (synchronization2) from `image.state` to the new use
// and updates `image.state`.
void transition_image(VkCommandBuffer cmd, Image& image, VkImageLayout layout, VkPipelineStageFlags2 stages,
                      VkAccessFlags2 access);

// Clears the whole image to zero in GENERAL layout, outside any pass (set-up), and records in
// its state that it was written there, so the graph's first use waits for the clear and keeps it.
void clear_image_to_zero(VkCommandBuffer cmd, Image& image);

UniqueHandle<VkSampler> create_sampler(Context& ctx, VkFilter filter, VkSamplerAddressMode address);

// Converts a half float (IEEE 754 binary16) to float, for reading back RGBA16F images.
float half_to_float(uint16_t h);

}  // namespace cs
