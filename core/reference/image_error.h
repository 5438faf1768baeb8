// How far an image is from the reference: the figures `conescope quality` prints per stage,
// and the error maps it writes. CPU only, on snapshots.
#pragma once

#include <cstdint>
#include <vector>

#include "core/snapshot.h"

namespace cs {

struct ImageComparison {
    size_t pixels = 0;               // compared (the mask's)
    double mean_luminance_test = 0;  // Rec. 709 luminance of linear rgb, mean over the pixels
    double mean_luminance_reference = 0;
    double mean_ratio = 0;           // test / reference (0 when the reference is black)
    // sqrt(sum |t - r|^2 / sum |r|^2) over rgb: 0 is exact, 1 is as far off as black.
    double relative_rmse = 0;
    // The same after scaling the test by the least-squares exposure k = sum t.r / sum t.t:
    // what is left when only the overall brightness is wrong is the shape of the error.
    double exposure_scale = 1;
    double matched_relative_rmse = 0;
    // sqrt(sum se^2 / sum |r|^2): the relative RMSE the reference's own noise gives against the
    // truth; a relative RMSE near it is within the reference's noise, not ConeScope's error.
    double noise_floor = 0;
};

double luminance(float r, float g, float b);

// The pixels a comparison counts, from a reference image's coverage (its alpha: the fraction of
// the pixel's samples that hit geometry). Pixels partly covered are left out: the G-buffer
// point-samples the pixel centre, the reference integrates its footprint, so they differ by
// aliasing, not by light. `surfaces_only`: wholly geometry (irradiance stages); otherwise
// wholly geometry or wholly sky (radiance stages).
std::vector<uint8_t> coverage_mask(const ImageSnapshot& reference, bool surfaces_only);

// `test`, `reference` and `reference_stderr` are RGBA of one size; `mask` (one byte a pixel,
// or empty: all) picks the pixels.
ImageComparison compare_to_reference(const ImageSnapshot& test, const ImageSnapshot& reference,
                                     const ImageSnapshot& reference_stderr, const std::vector<uint8_t>& mask);

// Signed relative error of luminance per pixel, (Y_t - Y_r) / max(Y_r, floor), floor = 1 % of
// the reference's mean luminance; 0 outside the mask. RGBA: the error in r, g and b, a = mask.
ImageSnapshot signed_relative_error(const ImageSnapshot& test, const ImageSnapshot& reference,
                                    const std::vector<uint8_t>& mask);
// A diverging colour map of a signed_relative_error image for PNG: blue -100 % (and below),
// white 0, red +100 % (and above); grey outside the mask. sRGB-encoded RGBA.
ImageSnapshot diverging_error_map(const ImageSnapshot& signed_error);

}  // namespace cs
