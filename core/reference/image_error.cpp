#include "core/reference/image_error.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace cs {

double luminance(float r, float g, float b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

namespace {

bool in_mask(const std::vector<uint8_t>& mask, size_t p) { return mask.empty() || mask[p] != 0; }

void check_same_size(const ImageSnapshot& a, const ImageSnapshot& b) {
    CS_CHECK(a.width == b.width && a.height == b.height && a.channels == 4 && b.channels == 4,
             "compared images must be RGBA of one size");
}

}  // namespace

std::vector<uint8_t> coverage_mask(const ImageSnapshot& reference, bool surfaces_only) {
    std::vector<uint8_t> mask(size_t(reference.width) * reference.height);
    for (size_t p = 0; p < mask.size(); ++p) {
        const float coverage = reference.pixels[4 * p + 3];
        mask[p] = surfaces_only ? coverage == 1.0f : (coverage == 1.0f || coverage == 0.0f);
    }
    return mask;
}

ImageComparison compare_to_reference(const ImageSnapshot& t, const ImageSnapshot& r, const ImageSnapshot& se,
                                     const std::vector<uint8_t>& mask) {
    check_same_size(t, r);
    check_same_size(t, se);
    ImageComparison c;
    double diff2 = 0, ref2 = 0, tr = 0, tt = 0, se2 = 0, yt = 0, yr = 0;
    const size_t count = size_t(t.width) * t.height;
    for (size_t p = 0; p < count; ++p) {
        if (!in_mask(mask, p)) continue;
        ++c.pixels;
        const float* a = &t.pixels[4 * p];
        const float* b = &r.pixels[4 * p];
        const float* s = &se.pixels[4 * p];
        for (int k = 0; k < 3; ++k) {
            diff2 += double(a[k] - b[k]) * (a[k] - b[k]);
            ref2 += double(b[k]) * b[k];
            tr += double(a[k]) * b[k];
            tt += double(a[k]) * a[k];
            se2 += double(s[k]) * s[k];
        }
        yt += luminance(a[0], a[1], a[2]);
        yr += luminance(b[0], b[1], b[2]);
    }
    if (c.pixels == 0) return c;
    c.mean_luminance_test = yt / double(c.pixels);
    c.mean_luminance_reference = yr / double(c.pixels);
    c.mean_ratio = yr > 0 ? yt / yr : 0.0;
    c.relative_rmse = ref2 > 0 ? std::sqrt(diff2 / ref2) : (diff2 > 0 ? INFINITY : 0.0);
    c.exposure_scale = tt > 0 ? tr / tt : 1.0;
    double matched2 = 0;
    for (size_t p = 0; p < count; ++p) {
        if (!in_mask(mask, p)) continue;
        for (int k = 0; k < 3; ++k) {
            const double d = c.exposure_scale * t.pixels[4 * p + k] - r.pixels[4 * p + k];
            matched2 += d * d;
        }
    }
    c.matched_relative_rmse = ref2 > 0 ? std::sqrt(matched2 / ref2) : 0.0;
    c.noise_floor = ref2 > 0 ? std::sqrt(se2 / ref2) : 0.0;
    return c;
}

ImageSnapshot signed_relative_error(const ImageSnapshot& t, const ImageSnapshot& r, const std::vector<uint8_t>& mask) {
    check_same_size(t, r);
    const size_t count = size_t(t.width) * t.height;
    double mean = 0;
    size_t n = 0;
    for (size_t p = 0; p < count; ++p)
        if (in_mask(mask, p)) {
            mean += luminance(r.pixels[4 * p], r.pixels[4 * p + 1], r.pixels[4 * p + 2]);
            ++n;
        }
    const double floor = std::max(0.01 * (n ? mean / double(n) : 0.0), 1e-6);
    ImageSnapshot e;
    e.name = t.name + "-error";
    e.width = t.width;
    e.height = t.height;
    e.channels = 4;
    e.pixels.assign(count * 4, 0.0f);
    for (size_t p = 0; p < count; ++p) {
        if (!in_mask(mask, p)) continue;
        const double yt = luminance(t.pixels[4 * p], t.pixels[4 * p + 1], t.pixels[4 * p + 2]);
        const double yr = luminance(r.pixels[4 * p], r.pixels[4 * p + 1], r.pixels[4 * p + 2]);
        const float v = float((yt - yr) / std::max(yr, floor));
        e.pixels[4 * p] = e.pixels[4 * p + 1] = e.pixels[4 * p + 2] = v;
        e.pixels[4 * p + 3] = 1.0f;
    }
    return e;
}

ImageSnapshot diverging_error_map(const ImageSnapshot& signed_error) {
    ImageSnapshot m = signed_error;
    m.name = signed_error.name + "-map";
    m.srgb_encoded = true;
    const size_t count = size_t(m.width) * m.height;
    for (size_t p = 0; p < count; ++p) {
        float* px = &m.pixels[4 * p];
        if (signed_error.pixels[4 * p + 3] == 0.0f) {
            px[0] = px[1] = px[2] = 0.35f;
        } else {
            const float v = std::clamp(signed_error.pixels[4 * p], -1.0f, 1.0f);
            const float a = std::abs(v);
            // White to red (too bright) or to blue (too dark), in display values.
            if (v >= 0) {
                px[0] = 1.0f;
                px[1] = px[2] = 1.0f - 0.85f * a;
            } else {
                px[2] = 1.0f;
                px[0] = px[1] = 1.0f - 0.85f * a;
            }
        }
        px[3] = 1.0f;
    }
    return m;
}

}  // namespace cs
