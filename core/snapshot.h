// CPU snapshots of GPU data: what views, captures, tests and image files read, so none of
// them touches a Vulkan handle.
#pragma once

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

// Reads a 3D image back (waits for the device).
VolumeSnapshot snapshot_volume(Image& image);

}  // namespace cs
