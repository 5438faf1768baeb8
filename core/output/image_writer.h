// Image files through OpenImageIO, written atomically (a temporary file in the same directory,
// then renamed), so a reader never sees half a file and a crash never leaves one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/snapshot.h"

namespace cs {

// Linear float EXR of every channel.
Status write_exr(const std::string& path, const ImageSnapshot& image);
// 8-bit PNG. Linear images are tonemapped by clamping and sRGB-encoded; sRGB-encoded images
// (srgb_encoded) are written as they are. One channel becomes grey.
Status write_png(const std::string& path, const ImageSnapshot& image);

// The image as RGBA8 display values, exactly as write_png encodes them (linear: clamped and
// sRGB-encoded); one channel becomes grey, missing alpha 255. For on-screen display.
std::vector<uint8_t> display_rgba8(const ImageSnapshot& image);

// Writes text to `path` atomically.
Status write_text_file(const std::string& path, const std::string& text);

}  // namespace cs
