#include "core/reference/probe_regions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/reference/image_error.h"

namespace cs {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// How far off its surface a classification ray starts, m: far above Embree's self-hit distance,
// and enough that a pier face flush with the roof's edge above it counts as open, as the point
// in front of it is.
constexpr float kLift = 0.05f;
constexpr int kSunRing = 8;  // directions on the ring around the sun's centre

enum class SunVisibility { All, None, Part };

SunVisibility sun_visibility(const ReferenceScene& scene, glm::vec3 origin, glm::vec3 normal, float ring_radius) {
    const glm::vec3 axis = glm::normalize(scene.scene().sun.direction);
    const glm::vec3 helper = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 t = glm::normalize(glm::cross(axis, helper)), b = glm::cross(axis, t);
    int visible = 0;
    for (int i = 0; i <= kSunRing; ++i) {
        glm::vec3 w = axis;
        if (i > 0) {
            const float phi = 2.0f * 3.14159265f * float(i) / kSunRing;
            w = glm::normalize(std::cos(ring_radius) * axis +
                               std::sin(ring_radius) * (std::cos(phi) * t + std::sin(phi) * b));
        }
        if (glm::dot(normal, w) > 0.0f && !scene.occluded(origin, w, 0.0f, kInfinity)) ++visible;
    }
    return visible == kSunRing + 1 ? SunVisibility::All : visible == 0 ? SunVisibility::None : SunVisibility::Part;
}

// The surface kind at one point of a pixel's footprint, or -1 (sky, or none of the kinds).
int classify_point(const ReferenceScene& scene, const ReferenceRenderer& camera, const ProbeScene& probe, float fx,
                   float fy, float ring_radius) {
    const ReferenceHit hit = camera.primary_hit(fx, fy);
    if (!hit.hit) return -1;
    const glm::vec3 dir = camera.camera_direction(fx, fy);
    glm::vec3 n = hit.geometric_normal;
    if (glm::dot(n, dir) > 0.0f) n = -n;  // the side the camera sees
    const bool floor = n.y > 0.99f && std::abs(hit.position.y - probe.floor_height) < 0.01f;
    const bool wall = std::abs(n.y) < 0.02f;
    if (!floor && !wall) return -1;
    const glm::vec3 origin = hit.position + kLift * n;
    const bool open = !scene.occluded(origin, glm::vec3(0, 1, 0), 0.0f, kInfinity);
    const SunVisibility sun = sun_visibility(scene, origin, n, ring_radius);
    if (floor && open && sun == SunVisibility::All) return int(ProbeSurface::SunlitOpenFloor);
    if (floor && open && sun == SunVisibility::None) return int(ProbeSurface::ShadowedOpenFloor);
    if (wall && !open && sun == SunVisibility::None) return int(ProbeSurface::CoveredShadedWall);
    return -1;
}

}  // namespace

std::vector<uint8_t> ProbeRegionMask::mask(size_t r) const {
    std::vector<uint8_t> m(region.size());
    for (size_t p = 0; p < region.size(); ++p) m[p] = region[p] == int(r) ? 1 : 0;
    return m;
}

ProbeRegionMask classify_probe_regions(const ReferenceScene& scene, const ReferenceSettings& settings,
                                       const ProbeScene& probe, const ProbeRegionSettings& rs) {
    CS_CHECK(rs.subsamples >= 1, "classify_probe_regions: at least one point a pixel");
    const uint32_t w = settings.width, h = settings.height;
    const ReferenceRenderer camera(scene, settings);
    const float ring_radius =
        glm::radians(std::max(rs.shadow_margin_deg, scene.scene().sun.angular_diameter_deg * 0.5f));
    // The surface kind of each pixel: the one every point of its footprint has, else -1.
    std::vector<int> kind(size_t(w) * h, -1);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            int agreed = -2;
            for (uint32_t j = 0; j < rs.subsamples && agreed != -1; ++j)
                for (uint32_t i = 0; i < rs.subsamples && agreed != -1; ++i) {
                    const float fx = float(x) + (float(i) + 0.5f) / float(rs.subsamples);
                    const float fy = float(y) + (float(j) + 0.5f) / float(rs.subsamples);
                    const int k = classify_point(scene, camera, probe, fx, fy, ring_radius);
                    agreed = agreed == -2 || agreed == k ? k : -1;
                }
            kind[size_t(y) * w + x] = agreed;
        }
    // Kinds to regions, then the margin: a pixel whose neighbours are not all of its region is out.
    std::vector<int> region(kind.size(), -1);
    for (size_t p = 0; p < kind.size(); ++p)
        for (size_t r = 0; r < probe.regions.size(); ++r)
            if (kind[p] == int(probe.regions[r].surface)) region[p] = int(r);
    ProbeRegionMask out;
    out.width = w;
    out.height = h;
    out.region.assign(region.size(), -1);
    out.pixels.assign(probe.regions.size(), 0);
    const int m = int(rs.margin_pixels);
    for (int y = 0; y < int(h); ++y)
        for (int x = 0; x < int(w); ++x) {
            const int r = region[size_t(y) * w + size_t(x)];
            if (r < 0) continue;
            bool inside = true;
            for (int dy = -m; dy <= m && inside; ++dy)
                for (int dx = -m; dx <= m && inside; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= int(w) || ny >= int(h)) continue;
                    inside = region[size_t(ny) * w + size_t(nx)] == r;
                }
            if (!inside) continue;
            out.region[size_t(y) * w + size_t(x)] = r;
            ++out.pixels[size_t(r)];
        }
    return out;
}

glm::vec3 probe_region_colour(size_t r) {
    static const glm::vec3 colours[] = {{1.0f, 0.75f, 0.05f}, {0.1f, 0.3f, 1.0f},  {0.9f, 0.1f, 0.75f},
                                        {0.1f, 0.8f, 0.2f},   {1.0f, 0.35f, 0.0f}, {0.0f, 0.8f, 0.9f}};
    return colours[r % (sizeof(colours) / sizeof(colours[0]))];
}

ImageSnapshot probe_region_image(const ProbeRegionMask& mask, const ImageSnapshot* background) {
    ImageSnapshot img;
    img.name = "probe-regions";
    img.width = mask.width;
    img.height = mask.height;
    img.channels = 4;
    img.pixels.assign(size_t(mask.width) * mask.height * 4, 0.0f);
    for (size_t p = 0; p < mask.region.size(); ++p) {
        glm::vec3 c(0.0f);
        if (mask.region[p] >= 0) {
            c = probe_region_colour(size_t(mask.region[p]));
        } else if (background) {
            const double l = luminance(background->pixels[4 * p], background->pixels[4 * p + 1], background->pixels[4 * p + 2]);
            c = glm::vec3(float(0.25 * l / (l + 0.5)));  // dim, so the regions stand out
        }
        for (int i = 0; i < 3; ++i) img.pixels[4 * p + size_t(i)] = c[i];
        img.pixels[4 * p + 3] = 1.0f;
    }
    return img;
}

}  // namespace cs
