#include "core/cascades/cone_footprint.h"

#include <algorithm>
#include <cmath>

namespace cs {

namespace {

glm::vec3 level_coord(const CascadePlacement& pl, int l, const glm::vec3& p) {
    return (p - pl.origin[size_t(l)]) / pl.voxel[size_t(l)];
}

bool inside_level(const CascadePlacement& pl, int l, const glm::vec3& p, float margin) {
    const glm::vec3 c = level_coord(pl, l, p);
    const float r = float(pl.resolution);
    return c.x >= margin && c.y >= margin && c.z >= margin && c.x <= r - margin && c.y <= r - margin &&
           c.z <= r - margin;
}

// cascade.glsl level_for_footprint().
int level_for_footprint(const CascadePlacement& pl, const glm::vec3& p, float diameter, int min_level) {
    int l = std::max(min_level, int(std::floor(std::log2(std::max(diameter / pl.voxel[0], 1.0f)) * pl.inv_log2_ratio)));
    l = std::min(l, pl.count - 1);
    for (; l < pl.count; ++l)
        if (pl.filled[size_t(l)] && inside_level(pl, l, p, 1.0f)) return l;
    return -1;
}

float opacity_for_half_voxel_step(float a) { return 1.0f - std::sqrt(std::clamp(1.0f - a, 0.0f, 1.0f)); }

struct Accumulated {
    glm::vec3 radiance{0.0f};
    float transmittance = 1.0f;
    bool escaped = false;
    float end = 0.0f;
};

// cone_trace.glsl trace_precombined(), recording every sample. `accumulate` false: positions
// only (the far part, which the far-cone texture stands for), until t1.
Accumulated march(const CascadePlacement& pl, const glm::vec3& origin, int dir, int start_level, float t0, float t1,
                  bool far, const VolumeSnapshot* precombined, std::vector<ConeSample>& out) {
    const glm::vec3 d = pl.directions[size_t(dir)];
    Accumulated acc;
    float t = t0;
    for (int step = 0; step < 256 && (far || acc.transmittance > 0.01f) && t < t1; ++step) {
        const glm::vec3 p = origin + d * t;
        const float diameter = std::max(2.0f * t * pl.tan_half, pl.voxel[size_t(start_level)]);
        const int l = level_for_footprint(pl, p, diameter, start_level);
        if (l < 0) {
            acc.escaped = true;
            break;
        }
        ConeSample s;
        s.position = p;
        s.distance = t;
        s.diameter = diameter;
        s.level = l;
        s.far = far;
        if (precombined) s.value = sample_cascade(*precombined, pl.resolution, dir, l, level_coord(pl, l, p));
        if (!far) {
            const float alpha = opacity_for_half_voxel_step(s.value.a);
            if (s.value.a > 1e-4f) acc.radiance += acc.transmittance * alpha / s.value.a * glm::vec3(s.value);
            acc.transmittance *= 1.0f - alpha;
        }
        out.push_back(s);
        acc.end = t;
        t += 0.5f * pl.voxel[size_t(l)];
    }
    if (t >= pl.max_distance_m) acc.escaped = true;
    return acc;
}

}  // namespace

CascadePlacement CascadePlacement::from(const gpu::CascadeConstants& c) {
    CascadePlacement pl;
    pl.count = int(c.info.x);
    pl.resolution = int(c.info.y);
    for (int l = 0; l < CASCADE_MAX_LEVELS; ++l) {
        pl.origin[size_t(l)] = glm::vec3(c.levels[l].origin_voxel);
        pl.voxel[size_t(l)] = c.levels[l].origin_voxel.w;
        pl.filled[size_t(l)] = c.levels[l].min_index.w != 0;
    }
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) pl.directions[size_t(i)] = glm::vec3(c.directions[i]);
    pl.tan_half = c.cone.x;
    pl.split_voxels = c.cone.z;
    pl.max_distance_m = c.cone.w;
    pl.inv_log2_ratio = c.bounce.z;
    return pl;
}

int start_level_for(const CascadePlacement& pl, const glm::vec3& p, float margin_voxels) {
    bool any = false;
    for (int l = 0; l < pl.count; ++l) any = any || pl.filled[size_t(l)];
    if (!any) return -1;
    int l = 0;
    while (l < pl.count - 1 && !(pl.filled[size_t(l)] && inside_level(pl, l, p, margin_voxels))) ++l;
    return l;
}

glm::vec3 world_position_of_pixel(const glm::mat4& inv_view_proj, uint32_t x, uint32_t y, uint32_t width,
                                  uint32_t height, float depth) {
    const glm::vec2 ndc = (glm::vec2(float(x), float(y)) + 0.5f) / glm::vec2(float(width), float(height)) * 2.0f - 1.0f;
    const glm::vec4 world = inv_view_proj * glm::vec4(ndc, depth, 1.0f);
    return glm::vec3(world) / world.w;
}

glm::vec4 sample_cascade(const VolumeSnapshot& tex, int resolution, int slot, int level, const glm::vec3& c) {
    const float r = float(resolution);
    const glm::vec3 cc = glm::clamp(c, glm::vec3(0.5f), glm::vec3(r - 0.5f));
    // Texel centres sit at integer + 0.5: find the lower texel and the blend weights.
    const glm::vec3 f = cc - 0.5f;
    const glm::ivec3 i0 = glm::ivec3(glm::floor(f));
    const glm::vec3 w = f - glm::vec3(i0);
    const int last = resolution - 1;
    glm::vec4 out(0.0f);
    for (int k = 0; k < 8; ++k) {
        const glm::ivec3 o((k & 1), (k >> 1) & 1, (k >> 2) & 1);
        const glm::ivec3 v = glm::min(i0 + o, glm::ivec3(last));
        const float wk = (o.x ? w.x : 1.0f - w.x) * (o.y ? w.y : 1.0f - w.y) * (o.z ? w.z : 1.0f - w.z);
        if (wk == 0.0f) continue;
        const uint32_t tx = uint32_t(slot * resolution + v.x), ty = uint32_t(level * resolution + v.y), tz = uint32_t(v.z);
        for (uint32_t ch = 0; ch < std::min<uint32_t>(tex.channels, 4); ++ch) out[int(ch)] += wk * tex.at(tx, ty, tz, ch);
    }
    return out;
}

PixelCones trace_cones(const CascadePlacement& pl, const ConeTraceSettings& settings, const glm::vec3& position,
                       const glm::vec3& normal_in, const VolumeSnapshot* precombined, const VolumeSnapshot* far,
                       const glm::vec3& sky_radiance) {
    PixelCones pc;
    pc.position = position;
    pc.normal = glm::normalize(normal_in);
    pc.start_level = start_level_for(pl, position);
    if (pc.start_level < 0) return pc;
    pc.hit = true;
    const int l = pc.start_level;
    const float voxel = pl.voxel[size_t(l)];
    pc.origin = position + pc.normal * settings.bias_voxels * voxel;
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) {
        ConeFootprint& cone = pc.cones[size_t(i)];
        cone.direction = i;
        cone.axis = pl.directions[size_t(i)];
        cone.tan_half = pl.tan_half;
        cone.weight = std::max(glm::dot(cone.axis, pc.normal), 0.0f);
        if (cone.weight <= 0.0f) continue;  // the screen trace skips it too
        pc.weight_sum += cone.weight;
        const float start = voxel;
        const float split = settings.near_far ? pl.split_voxels * voxel : pl.max_distance_m;
        cone.split_distance = split;
        const Accumulated near = march(pl, pc.origin, i, l, start, split, false, precombined, cone.samples);
        cone.occlusion = 1.0f - near.transmittance;
        cone.escaped = near.escaped;
        cone.end_distance = near.end;
        cone.radiance = near.radiance;
        if (near.escaped || !settings.near_far) {
            if (near.escaped) cone.radiance += near.transmittance * sky_radiance;
            continue;
        }
        if (far) {
            const glm::vec4 f = sample_cascade(*far, pl.resolution, i, l, level_coord(pl, l, pc.origin));
            cone.radiance += near.transmittance * glm::vec3(f);
        }
        // Where the far part lies (P14 traced it from the origin's voxel; positions follow the
        // same step rules from the split on, so they show its reach, not its exact samples).
        const Accumulated rest = march(pl, pc.origin, i, l, split, pl.max_distance_m, true, nullptr, cone.samples);
        cone.end_distance = std::max(cone.end_distance, rest.end);
    }
    return pc;
}

PixelCones pick_pixel_cones(const CascadePlacement& pl, const ConeTraceSettings& settings, const ImageSnapshot& depth,
                            const ImageSnapshot& normal, const glm::mat4& inv_view_proj, uint32_t x, uint32_t y,
                            const VolumeSnapshot* precombined, const VolumeSnapshot* far, const glm::vec3& sky) {
    PixelCones none;
    none.x = x;
    none.y = y;
    if (x >= depth.width || y >= depth.height || normal.width != depth.width || normal.height != depth.height ||
        normal.channels < 4 || depth.channels < 1)
        return none;
    if (normal.at(x, y, 3) == 0.0f) return none;  // sky
    const glm::vec3 n(normal.at(x, y, 0), normal.at(x, y, 1), normal.at(x, y, 2));
    if (glm::length(n) < 1e-6f) return none;
    const glm::vec3 p = world_position_of_pixel(inv_view_proj, x, y, depth.width, depth.height, depth.at(x, y, 0));
    PixelCones pc = trace_cones(pl, settings, p, n, precombined, far, sky);
    pc.x = x;
    pc.y = y;
    return pc;
}

}  // namespace cs
