// The capture functions that belong to neither side of the file: the output hash, the image
// check's metric and the time stamps. The file itself: capture_writer.cpp, capture_reader.cpp.
#include "captures/capture_file.h"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "captures/scene_codec.h"

namespace cs {

std::string utc_now_iso8601() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

std::string image_hash(const ImageSnapshot& image) {
    return fnv1a_hex(image.pixels.data(), image.pixels.size() * sizeof(float));
}

double relative_rmse(const ImageSnapshot& test, const ImageSnapshot& ref) {
    if (test.width != ref.width || test.height != ref.height || test.channels != ref.channels) return INFINITY;
    const uint32_t used = std::min(ref.channels, 3u);  // RGB, not alpha
    double sum_sq = 0, sum_abs = 0;
    size_t n = 0;
    for (size_t p = 0; p < size_t(ref.width) * ref.height; ++p)
        for (uint32_t c = 0; c < used; ++c) {
            const double r = ref.pixels[p * ref.channels + c], t = test.pixels[p * ref.channels + c];
            sum_sq += (t - r) * (t - r);
            sum_abs += std::abs(r);
            ++n;
        }
    if (n == 0) return 0.0;
    return std::sqrt(sum_sq / double(n)) / std::max(sum_abs / double(n), 1e-6);
}

}  // namespace cs
