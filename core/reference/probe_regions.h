// Which pixels of a probe scene's image belong to which of its regions (ProbeScene::regions,
// e.g. the courtyard's sunlit floor, shadowed floor and covered walls), from the reference's
// own geometry: the camera rays of ReferenceRenderer (the same camera and pixel footprint as
// the path tracer and the G-buffer), their first hit's position and normal, a ray straight up
// (open or covered) and shadow rays toward the sun (Embree occlusion queries).
//
// Pixels near a region's boundary are left out, so that a region's figure measures light, not
// edge aliasing or a shadow edge's width: a pixel counts only if every point of an S x S grid
// over its footprint is of the region, if every pixel within `margin_pixels` is too, and, for
// the sun, if the sun is wholly visible or wholly hidden over a ring of `shadow_margin_deg`
// around its centre (a point that far from the shadow's edge, in angle from the occluder's edge).
#pragma once

#include <cstdint>
#include <vector>

#include "core/reference/path_tracer.h"
#include "core/scene/probe_scenes.h"
#include "core/snapshot.h"

namespace cs {

struct ProbeRegionSettings {
    uint32_t subsamples = 3;        // per axis, over each pixel's footprint
    uint32_t margin_pixels = 1;     // the neighbours (8-connected, this far) must agree
    // About atan 0.05, the sun cone's half-aperture in ConeScope's screen trace today (issue 12):
    // wider than the sun (0.27 degrees), so a penumbra of either size stays out.
    float shadow_margin_deg = 3.0f;
};

struct ProbeRegionMask {
    uint32_t width = 0, height = 0;
    std::vector<int> region;     // per pixel, row 0 at the top: an index into the regions, or -1
    std::vector<size_t> pixels;  // per region: its pixel count
    // One byte a pixel: 1 where region[p] == r (for mean_luminance and compare_to_reference).
    std::vector<uint8_t> mask(size_t r) const;
};

// `settings` gives the camera and the image size (as the reference renders them); `scene` is
// the probe's scene built for the reference.
ProbeRegionMask classify_probe_regions(const ReferenceScene& scene, const ReferenceSettings& settings,
                                       const ProbeScene& probe, const ProbeRegionSettings& region_settings = {});

// The region mask as an image to look at (linear RGBA, for write_png): each region in its
// colour (probe_region_colour), other pixels a dim grey of `background`'s luminance (the
// reference image, or nullptr for black).
ImageSnapshot probe_region_image(const ProbeRegionMask& mask, const ImageSnapshot* background);
// Region r's colour in probe_region_image: yellow, blue, magenta, then green, orange, cyan.
glm::vec3 probe_region_colour(size_t r);

}  // namespace cs
