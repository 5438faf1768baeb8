#include "core/output/image_writer.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cs {

namespace fs = std::filesystem;

namespace {

// "dir/name.ext" -> "dir/.name.tmp-<pid>.ext": same directory (rename is atomic), same extension
// (OpenImageIO picks the format from it).
std::string temp_path_for(const std::string& path) {
    fs::path p(path);
    return (p.parent_path() / ("." + p.stem().string() + ".tmp-" + std::to_string(getpid()) + p.extension().string()))
        .string();
}

Status commit(const std::string& temp, const std::string& path) {
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) {
        fs::remove(temp, ec);
        return make_error(path + ": cannot write (" + ec.message() + ")");
    }
    return ok_status();
}

Status write_with_oiio(const std::string& path, const OIIO::ImageSpec& spec, const void* data) {
    const std::string temp = temp_path_for(path);
    auto out = OIIO::ImageOutput::create(path);
    if (!out) return make_error(path + ": OpenImageIO cannot write this format (" + OIIO::geterror() + ")");
    if (!out->open(temp, spec)) return make_error(path + ": cannot open for writing (" + out->geterror() + ")");
    const bool ok = out->write_image(spec.format, data);
    const bool closed = out->close();
    if (!ok || !closed) {
        std::remove(temp.c_str());
        return make_error(path + ": write failed (" + out->geterror() + ")");
    }
    return commit(temp, path);
}

float srgb_encode(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

uint8_t display_byte(float v, bool srgb_encoded, bool alpha) {
    if (!srgb_encoded && !alpha) v = srgb_encode(v);
    return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

}  // namespace

std::vector<uint8_t> display_rgba8(const ImageSnapshot& image) {
    const size_t n = size_t(image.width) * image.height;
    std::vector<uint8_t> out(n * 4, 255);
    const uint32_t ch = image.channels;
    for (size_t i = 0; i < n && ch > 0; ++i)
        for (uint32_t c = 0; c < 4; ++c) {
            if (c == 3 && ch < 4) break;
            const uint32_t from = ch == 1 ? 0 : std::min(c, ch - 1);
            out[i * 4 + c] = display_byte(image.pixels[i * ch + from], image.srgb_encoded, c == 3);
        }
    return out;
}

Status write_exr(const std::string& path, const ImageSnapshot& image) {
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), OIIO::TypeDesc::FLOAT);
    if (image.channels == 1) spec.channelnames = {"Y"};
    spec.attribute("compression", "zip");
    return write_with_oiio(path, spec, image.pixels.data());
}

Status write_png(const std::string& path, const ImageSnapshot& image) {
    std::vector<uint8_t> bytes(image.pixels.size());
    for (size_t i = 0; i < bytes.size(); ++i) {
        const bool alpha = image.channels == 4 && i % 4 == 3;
        bytes[i] = display_byte(image.pixels[i], image.srgb_encoded, alpha);
    }
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), OIIO::TypeDesc::UINT8);
    return write_with_oiio(path, spec, bytes.data());
}

Status write_text_file(const std::string& path, const std::string& text) {
    const std::string temp = temp_path_for(path);
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) return make_error(path + ": cannot open for writing");
        out << text;
        out.flush();
        if (!out) {
            std::remove(temp.c_str());
            return make_error(path + ": write failed");
        }
    }
    return commit(temp, path);
}

}  // namespace cs
