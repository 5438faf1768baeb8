#include "core/snapshot.h"

#include <cstring>

#include <glm/gtc/packing.hpp>

#include "core/check.h"
#include "core/vk/resources.h"

namespace cs {

ImageSnapshot snapshot_image(Image& image) {
    const ImageDesc& d = image.desc();
    CS_CHECK(d.type == VK_IMAGE_TYPE_2D, "snapshot_image takes 2D images");
    // R8 images (the occlusion array, the SSDO's curvature metric) are read layer by layer, a
    // single layer being one channel.
    if (d.layers > 1 || d.format == VK_FORMAT_R8_UNORM) return snapshot_image_layers(image);
    std::vector<std::byte> raw = image.read_back();
    ImageSnapshot s;
    s.name = image.name();
    s.width = d.width;
    s.height = d.height;
    const size_t n = size_t(d.width) * d.height;
    switch (d.format) {
        case VK_FORMAT_R16G16B16A16_SFLOAT: {
            s.channels = 4;
            s.pixels.resize(n * 4);
            const auto* h = reinterpret_cast<const uint16_t*>(raw.data());
            for (size_t i = 0; i < n * 4; ++i) s.pixels[i] = half_to_float(h[i]);
            break;
        }
        case VK_FORMAT_B10G11R11_UFLOAT_PACK32: {
            // Non-negative rgb radiance in 11/11/10-bit floats (the specular and subsurface
            // images): 4 channels with alpha 1, like the RGBA16F images they were.
            s.channels = 4;
            s.pixels.resize(n * 4);
            const auto* w = reinterpret_cast<const uint32_t*>(raw.data());
            for (size_t i = 0; i < n; ++i) {
                const glm::vec3 rgb = glm::unpackF2x11_1x10(w[i]);
                s.pixels[i * 4 + 0] = rgb.r;
                s.pixels[i * 4 + 1] = rgb.g;
                s.pixels[i * 4 + 2] = rgb.b;
                s.pixels[i * 4 + 3] = 1.0f;
            }
            break;
        }
        case VK_FORMAT_R8G8B8A8_UNORM: {
            s.channels = 4;
            s.srgb_encoded = true;  // ConeScope's RGBA8 targets hold sRGB-encoded display values
            s.pixels.resize(n * 4);
            const auto* b = reinterpret_cast<const uint8_t*>(raw.data());
            for (size_t i = 0; i < n * 4; ++i) s.pixels[i] = float(b[i]) / 255.0f;
            break;
        }
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_R32_SFLOAT: {
            s.channels = 1;
            s.pixels.resize(n);
            std::memcpy(s.pixels.data(), raw.data(), n * sizeof(float));
            break;
        }
        case VK_FORMAT_R32G32B32A32_SFLOAT: {
            s.channels = 4;
            s.pixels.resize(n * 4);
            std::memcpy(s.pixels.data(), raw.data(), n * 4 * sizeof(float));
            break;
        }
        case VK_FORMAT_R32G32B32A32_UINT: {
            // ConeScope's one RGBA32UI image packs 16 bytes a texel (the screen trace's cone
            // weights, shaders/shared/occlusion_apply.glsl): 16 channels, each the byte's value
            // 0..255 (integers, so a capture's half-float copy holds them exactly).
            s.channels = 16;
            s.pixels.resize(n * 16);
            const auto* b = reinterpret_cast<const uint8_t*>(raw.data());
            for (size_t i = 0; i < n * 16; ++i) s.pixels[i] = float(b[i]);
            break;
        }
        default: fail_check("snapshot_image", "format not supported", __FILE__, __LINE__);
    }
    return s;
}

ImageSnapshot snapshot_image_layers(Image& image) {
    const ImageDesc& d = image.desc();
    CS_CHECK(d.type == VK_IMAGE_TYPE_2D && d.format == VK_FORMAT_R8_UNORM,
             "snapshot_image_layers takes R8_UNORM 2D (array) images");
    std::vector<std::byte> raw = image.read_back();  // layer-major
    ImageSnapshot s;
    s.name = image.name();
    s.width = d.width;
    s.height = d.height;
    s.channels = d.layers;
    const size_t n = size_t(d.width) * d.height;
    s.pixels.resize(n * d.layers);
    const auto* b = reinterpret_cast<const uint8_t*>(raw.data());
    for (size_t layer = 0; layer < d.layers; ++layer)
        for (size_t i = 0; i < n; ++i) s.pixels[i * d.layers + layer] = float(b[layer * n + i]) / 255.0f;
    return s;
}

VolumeSnapshot snapshot_volume(Image& image) {
    const ImageDesc& d = image.desc();
    CS_CHECK(d.type == VK_IMAGE_TYPE_3D, "snapshot_volume takes 3D images");
    std::vector<std::byte> raw = image.read_back();
    VolumeSnapshot s;
    s.name = image.name();
    s.width = d.width;
    s.height = d.height;
    s.depth = d.depth;
    const size_t n = size_t(d.width) * d.height * d.depth;
    switch (d.format) {
        case VK_FORMAT_R16G16B16A16_SFLOAT: {
            s.channels = 4;
            s.texels.resize(n * 4);
            const auto* h = reinterpret_cast<const uint16_t*>(raw.data());
            for (size_t i = 0; i < n * 4; ++i) s.texels[i] = half_to_float(h[i]);
            break;
        }
        case VK_FORMAT_R8G8B8A8_UNORM: {  // the cascades' albedo: linear reflectance
            s.channels = 4;
            s.texels.resize(n * 4);
            const auto* b = reinterpret_cast<const uint8_t*>(raw.data());
            for (size_t i = 0; i < n * 4; ++i) s.texels[i] = float(b[i]) / 255.0f;
            break;
        }
        case VK_FORMAT_R16G16_SFLOAT: {
            // Two-channel volumes (the cascades' occlusion): 4 channels (r, g, 0, 1), as a
            // sampler returns them.
            s.channels = 4;
            s.texels.resize(n * 4);
            const auto* h = reinterpret_cast<const uint16_t*>(raw.data());
            for (size_t i = 0; i < n; ++i) {
                s.texels[i * 4 + 0] = half_to_float(h[i * 2 + 0]);
                s.texels[i * 4 + 1] = half_to_float(h[i * 2 + 1]);
                s.texels[i * 4 + 2] = 0.0f;
                s.texels[i * 4 + 3] = 1.0f;
            }
            break;
        }
        case VK_FORMAT_R32_SINT:
        case VK_FORMAT_R32_UINT: {
            s.channels = 1;
            s.texels.resize(n);
            const bool is_signed = d.format == VK_FORMAT_R32_SINT;
            for (size_t i = 0; i < n; ++i) {
                uint32_t bits;
                std::memcpy(&bits, raw.data() + i * 4, 4);
                s.texels[i] = is_signed ? float(int32_t(bits)) : float(bits);
            }
            break;
        }
        default: fail_check("snapshot_volume", "format not supported", __FILE__, __LINE__);
    }
    return s;
}

}  // namespace cs
