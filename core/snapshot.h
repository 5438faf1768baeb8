// CPU snapshots of GPU data: what views, captures, tests and image files read, so none of
// them touches a Vulkan handle.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace cs {

class Image;

// A 2D image as floats, row-major from the top-left pixel, `channels` per pixel.
// RGBA16F and RGBA8 images give 4 channels (RGBA8 as 0..1), D32 depth gives 1, RGBA32UI 16
// (its bytes, 0..255), an R8 array one channel per layer (0..1).
struct ImageSnapshot {
    std::string name;
    uint32_t width = 0, height = 0, channels = 0;
    bool srgb_encoded = false;  // the values are sRGB-encoded display values, not linear
    std::vector<float> pixels;

    float at(uint32_t x, uint32_t y, uint32_t c) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

// Reads a 2D image (or an R8 2D image or array, as snapshot_image_layers) back (waits for the device).
ImageSnapshot snapshot_image(Image& image);
// Reads a 2D array image of a one-channel format (R8_UNORM) back as one image whose channel c
// is layer c (e.g. the 16-deep screen occlusion array: channel i is trace direction i).
ImageSnapshot snapshot_image_layers(Image& image);

// A 3D image as floats, x fastest, then y, then z; `channels` per texel (RGBA16F: 4, R32_SINT: 1).
struct VolumeSnapshot {
    std::string name;
    uint32_t width = 0, height = 0, depth = 0, channels = 0;
    std::vector<float> texels;

    float at(uint32_t x, uint32_t y, uint32_t z, uint32_t c) const {
        return texels[((size_t(z) * height + y) * width + x) * channels + c];
    }
};

// Reads a 3D image back (waits for the device). R32_SINT and R32_UINT give one channel, the
// integers as floats.
VolumeSnapshot snapshot_volume(Image& image);

// The particles' dynamic occlusion volume (P22, pass particle-volume) of one frame, as the
// cascades view draws it: `extinction` is resolution^3 voxels of one channel, x fastest, each the
// mean extinction coefficient over the voxel in 1/m (the R32UI texels times the pass's stored
// unit). Voxel (i, j, k) spans origin + (i, j, k) * voxel .. origin + (i + 1, j + 1, k + 1) * voxel,
// world metres. `empty`: the frame had no live particles (or particles.enabled=false): the pass
// did not run, readers skip the volume, and `extinction` holds no texels.
struct ParticleVolumeSnapshot {
    bool empty = true;
    uint32_t particles = 0;        // live particles splatted
    int resolution = 0;            // voxels per axis
    glm::vec3 origin{0.0f};        // world min corner, m
    float voxel = 0.0f;            // voxel edge, m
    float extinction_unit = 0.0f;  // 1/m per stored unit (the fixed point of the R32UI texels)
    uint64_t frame = 0;            // the renderer's frame it was taken after
    VolumeSnapshot extinction;

    glm::vec3 max() const { return origin + voxel * float(resolution); }
};

}  // namespace cs
