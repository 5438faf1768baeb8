#include "core/vk/resources.h"

#include "core/check.h"

namespace cs {

namespace {

VkMemoryPropertyFlags memory_flags(MemoryKind kind) {
    switch (kind) {
        case MemoryKind::DeviceLocal: return VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
        case MemoryKind::Upload: return VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        case MemoryKind::Readback: return VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    }
    return 0;
}

}  // namespace

// ---- Buffer ----------------------------------------------------------------------------------

Buffer::Buffer(Context& ctx, std::string name, VkDeviceSize size, VkBufferUsageFlags usage, MemoryKind kind)
    : ctx_(&ctx), name_(std::move(name)), size_(size) {
    CS_CHECK(size > 0, name_.c_str());
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VK_CHECK(vkCreateBuffer(ctx.device(), &info, nullptr, &buffer_));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = ctx.find_memory_type(req.memoryTypeBits, memory_flags(kind));
    VK_CHECK(vkAllocateMemory(ctx.device(), &alloc, nullptr, &memory_));
    VK_CHECK(vkBindBufferMemory(ctx.device(), buffer_, memory_, 0));
    if (kind != MemoryKind::DeviceLocal) VK_CHECK(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
    allocation_size_ = req.size;
    ctx.memory().add(name_, allocation_size_);
    ctx.set_name(VK_OBJECT_TYPE_BUFFER, uint64_t(buffer_), name_);
}

Buffer::Buffer(Buffer&& o) noexcept { *this = std::move(o); }

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = o.ctx_;
        name_ = std::move(o.name_);
        buffer_ = std::exchange(o.buffer_, VkBuffer(VK_NULL_HANDLE));
        memory_ = std::exchange(o.memory_, VkDeviceMemory(VK_NULL_HANDLE));
        size_ = o.size_;
        allocation_size_ = o.allocation_size_;
        mapped_ = std::exchange(o.mapped_, nullptr);
    }
    return *this;
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
    if (!buffer_) return;
    vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
    vkFreeMemory(ctx_->device(), memory_, nullptr);
    ctx_->memory().remove(name_, allocation_size_);
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
}

void Buffer::upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
    CS_CHECK(offset + bytes <= size_, name_.c_str());
    if (bytes == 0) return;
    if (mapped_) {
        std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
        return;
    }
    Buffer staging(*ctx_, name_ + "/staging", bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryKind::Upload);
    std::memcpy(staging.mapped(), data, bytes);
    ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, offset, bytes};
        vkCmdCopyBuffer(cmd, staging.handle(), buffer_, 1, &region);
    });
}

std::vector<std::byte> Buffer::read_back() {
    VK_CHECK(vkQueueWaitIdle(ctx_->queue()));
    std::vector<std::byte> out(size_);
    if (mapped_) {
        std::memcpy(out.data(), mapped_, size_);
        return out;
    }
    Buffer staging(*ctx_, name_ + "/readback", size_, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryKind::Readback);
    ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, size_};
        vkCmdCopyBuffer(cmd, buffer_, staging.handle(), 1, &region);
    });
    std::memcpy(out.data(), staging.mapped(), size_);
    return out;
}

// ---- Image -----------------------------------------------------------------------------------

uint32_t format_texel_bytes(VkFormat format) {
    switch (format) {
        case VK_FORMAT_R8G8B8A8_UNORM:
        case VK_FORMAT_R8G8B8A8_SRGB:
        case VK_FORMAT_R32_SFLOAT:
        case VK_FORMAT_R32_UINT:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_R16G16_SFLOAT:
        case VK_FORMAT_B10G11R11_UFLOAT_PACK32: return 4;
        case VK_FORMAT_R16_SFLOAT: return 2;
        case VK_FORMAT_R8_UNORM: return 1;
        case VK_FORMAT_R16G16B16A16_SFLOAT:
        case VK_FORMAT_R32G32_SFLOAT: return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT:
        case VK_FORMAT_R32G32B32A32_UINT: return 16;
        default: fail_check("format_texel_bytes", "format not used by ConeScope", __FILE__, __LINE__);
    }
}

bool format_is_depth(VkFormat format) { return format == VK_FORMAT_D32_SFLOAT; }

Image create_image_2d(Context& ctx, const std::string& name, VkFormat format, uint32_t width, uint32_t height,
                      VkImageUsageFlags usage) {
    ImageDesc desc;
    desc.format = format;
    desc.width = width;
    desc.height = height;
    desc.usage = usage | VK_IMAGE_USAGE_SAMPLED_BIT;
    return Image(ctx, name, desc);
}

Image create_image_2d_array(Context& ctx, const std::string& name, VkFormat format, uint32_t width, uint32_t height,
                            uint32_t layers, VkImageUsageFlags usage) {
    ImageDesc desc;
    desc.format = format;
    desc.width = width;
    desc.height = height;
    desc.layers = layers;
    desc.usage = usage | VK_IMAGE_USAGE_SAMPLED_BIT;
    return Image(ctx, name, desc);
}

Image create_image_3d(Context& ctx, const std::string& name, VkFormat format, uint32_t width, uint32_t height,
                      uint32_t depth, VkImageUsageFlags usage) {
    ImageDesc desc;
    desc.type = VK_IMAGE_TYPE_3D;
    desc.format = format;
    desc.width = width;
    desc.height = height;
    desc.depth = depth;
    desc.usage = usage | VK_IMAGE_USAGE_SAMPLED_BIT;
    return Image(ctx, name, desc);
}

Image::Image(Context& ctx, std::string name, const ImageDesc& desc) : ctx_(&ctx), name_(std::move(name)), desc_(desc) {
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = desc.type;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, desc.type == VK_IMAGE_TYPE_3D ? desc.depth : 1};
    info.mipLevels = 1;
    info.arrayLayers = desc.layers;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VK_CHECK(vkCreateImage(ctx.device(), &info, nullptr, &image_));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device(), image_, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = ctx.find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VK_CHECK(vkAllocateMemory(ctx.device(), &alloc, nullptr, &memory_));
    VK_CHECK(vkBindImageMemory(ctx.device(), image_, memory_, 0));
    allocation_size_ = req.size;

    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = image_;
    view.viewType = desc.type == VK_IMAGE_TYPE_3D ? VK_IMAGE_VIEW_TYPE_3D
                    : desc.layers > 1             ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                  : VK_IMAGE_VIEW_TYPE_2D;
    view.format = desc.format;
    view.subresourceRange = whole_range();
    VK_CHECK(vkCreateImageView(ctx.device(), &view, nullptr, &view_));
    ctx.memory().add(name_, allocation_size_);
    ctx.set_name(VK_OBJECT_TYPE_IMAGE, uint64_t(image_), name_);
}

Image::Image(Image&& o) noexcept { *this = std::move(o); }

Image& Image::operator=(Image&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = o.ctx_;
        name_ = std::move(o.name_);
        desc_ = o.desc_;
        image_ = std::exchange(o.image_, VkImage(VK_NULL_HANDLE));
        view_ = std::exchange(o.view_, VkImageView(VK_NULL_HANDLE));
        memory_ = std::exchange(o.memory_, VkDeviceMemory(VK_NULL_HANDLE));
        allocation_size_ = o.allocation_size_;
        state = o.state;
    }
    return *this;
}

Image::~Image() { release(); }

void Image::release() {
    if (!image_) return;
    vkDestroyImageView(ctx_->device(), view_, nullptr);
    vkDestroyImage(ctx_->device(), image_, nullptr);
    vkFreeMemory(ctx_->device(), memory_, nullptr);
    ctx_->memory().remove(name_, allocation_size_);
    image_ = VK_NULL_HANDLE;
}

VkImageAspectFlags Image::aspect() const {
    return format_is_depth(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

uint32_t Image::texel_bytes() const { return format_texel_bytes(desc_.format); }

void transition_image(VkCommandBuffer cmd, Image& image, VkImageLayout layout, VkPipelineStageFlags2 stages,
                      VkAccessFlags2 access) {
    VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    barrier.srcStageMask = image.state.stages == VK_PIPELINE_STAGE_2_NONE ? VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT
                                                                          : image.state.stages;
    barrier.srcAccessMask = image.state.written ? image.state.access : VK_ACCESS_2_NONE;
    barrier.dstStageMask = stages;
    barrier.dstAccessMask = access;
    barrier.oldLayout = image.state.layout;
    barrier.newLayout = layout;
    barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.image = image.handle();
    barrier.subresourceRange = image.whole_range();
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &barrier;
    vkCmdPipelineBarrier2(cmd, &dep);
    image.state.layout = layout;
    image.state.stages = stages;
    image.state.access = access;
}

void clear_image_to_zero(VkCommandBuffer cmd, Image& image) {
    transition_image(cmd, image, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkClearColorValue zero{};
    const VkImageSubresourceRange range = image.whole_range();
    vkCmdClearColorImage(cmd, image.handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &range);
    image.state.written = true;
    image.state.write_stages = VK_PIPELINE_STAGE_2_CLEAR_BIT;
    image.state.write_access = VK_ACCESS_2_TRANSFER_WRITE_BIT;
}

std::vector<std::byte> Image::read_back() {
    VK_CHECK(vkQueueWaitIdle(ctx_->queue()));
    const VkDeviceSize bytes = byte_size();
    Buffer staging(*ctx_, name_ + "/readback", bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryKind::Readback);
    const ImageState before = state;
    ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
        transition_image(cmd, *this, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                         VK_ACCESS_2_TRANSFER_READ_BIT);
        state.written = false;
        VkBufferImageCopy region{};
        region.imageSubresource = {aspect(), 0, 0, desc_.layers};
        region.imageExtent = {desc_.width, desc_.height, desc_.depth};
        vkCmdCopyImageToBuffer(cmd, image_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.handle(), 1, &region);
        if (before.layout != VK_IMAGE_LAYOUT_UNDEFINED) {
            transition_image(cmd, *this, before.layout, before.stages == VK_PIPELINE_STAGE_2_NONE
                                                             ? VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT
                                                             : before.stages,
                             before.access);
        }
    });
    // The image is back in its old layout and nothing wrote it, so later uses need no wait.
    state.written = false;
    std::vector<std::byte> out(bytes);
    std::memcpy(out.data(), staging.mapped(), bytes);
    return out;
}

void Image::upload(const void* data, VkDeviceSize bytes) {
    CS_CHECK(bytes == byte_size(), name_.c_str());
    Buffer staging(*ctx_, name_ + "/staging", bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryKind::Upload);
    std::memcpy(staging.mapped(), data, bytes);
    ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
        transition_image(cmd, *this, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                         VK_ACCESS_2_TRANSFER_WRITE_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {aspect(), 0, 0, desc_.layers};
        region.imageExtent = {desc_.width, desc_.height, desc_.depth};
        vkCmdCopyBufferToImage(cmd, staging.handle(), image_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    });
    state.written = true;
    state.write_stages = VK_PIPELINE_STAGE_2_COPY_BIT;
    state.write_access = VK_ACCESS_2_TRANSFER_WRITE_BIT;
}

UniqueHandle<VkSampler> create_sampler(Context& ctx, VkFilter filter, VkSamplerAddressMode address) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = filter;
    info.minFilter = filter;
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = info.addressModeV = info.addressModeW = address;
    info.maxLod = 0.0f;
    VkSampler sampler = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSampler(ctx.device(), &info, nullptr, &sampler));
    return UniqueHandle<VkSampler>(ctx.device(), sampler, vkDestroySampler);
}

float half_to_float(uint16_t h) {
    const uint32_t sign = uint32_t(h & 0x8000u) << 16;
    uint32_t exponent = (h >> 10) & 0x1fu;
    uint32_t mantissa = h & 0x3ffu;
    uint32_t bits;
    if (exponent == 0) {
        if (mantissa == 0) {
            bits = sign;
        } else {  // subnormal: normalise
            exponent = 127 - 15 + 1;
            while (!(mantissa & 0x400u)) {
                mantissa <<= 1;
                --exponent;
            }
            mantissa &= 0x3ffu;
            bits = sign | (exponent << 23) | (mantissa << 13);
        }
    } else if (exponent == 31) {
        bits = sign | 0x7f800000u | (mantissa << 13);
    } else {
        bits = sign | ((exponent + 127 - 15) << 23) | (mantissa << 13);
    }
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

}  // namespace cs
