// Resources every pass of a frame may read: the per-slot frame constants and the G-buffer.
#pragma once

#include "core/graph/pass_graph.h"
#include "core/vk/resources.h"
#include "shaders/shared/gpu_types.h"

namespace cs {

struct FrameConstantsRing {
    Buffer slots[kFramesInFlight];  // host-visible, one per frame in flight
    void write(uint32_t slot, const gpu::FrameConstants& constants) {
        std::memcpy(slots[slot].mapped(), &constants, sizeof(constants));
    }
};

// The format of the images whose radiance combine adds to the diffuse (specular-radiance,
// subsurface-radiance): rgb only and never negative, so 11/11/10-bit unsigned floats, 4 bytes
// a texel instead of RGBA16F's 8 (issue 13: 7.9 MiB less each at 1920x1080). Rounding stays
// within 2^-7 = 0.8 % of the value in r and g, 2^-6 = 1.6 % in b. Context requires its storage
// support.
inline constexpr VkFormat kAddedRadianceFormat = VK_FORMAT_B10G11R11_UFLOAT_PACK32;

// G-buffer of one frame (pass `gbuffer`), full resolution.
struct GBuffer {
    Image depth;     // D32_SFLOAT, Vulkan depth 0 (near) .. 1 (far)
    Image normal;    // RGBA16F: xyz unit world normal facing the camera, w 1 where geometry
    Image albedo;    // RGBA16F: rgb diffuse reflectance (the whole albedo, metals' too)
    Image emission;  // RGBA16F: rgb emitted radiance
    // RGBA8_UNORM: r perceptual roughness, g metalness, b dielectric F0 (Material::specular),
    // a 1 where geometry (0 elsewhere, all cleared to 0). 8 bits are the precision these [0,1]
    // factors have in the usual authoring textures; quantisation is 1/255.
    Image material;
};

}  // namespace cs
