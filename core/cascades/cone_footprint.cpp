#include "core/cascades/cone_footprint.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace cs {

namespace {

using namespace cs::glsl;

// The GPU's cone march, compiled here: cascade.glsl and cone_trace.glsl are included as member
// functions of this struct, whose `cascade` stands for the shaders' uniform, and the step's
// fetch is a CPU callback. So the cone view steps, chooses levels, composites and ends its
// cones with the very code the screen trace runs.
struct SharedConeMarch {
    gpu::CascadeConstants cascade;
#include "shaders/shared/cascade.glsl"
#include "shaders/shared/cone_trace.glsl"
    std::function<ConeFetch(const ConeRay&, const ConeStep&)> fetch;
    ConeFetch cone_fetch(int /*what: CONE_FETCH_PRECOMBINED*/, const ConeRay& ray, const ConeStep& at) {
        return fetch(ray, at);
    }
};

struct Accumulated {
    glm::vec3 radiance{0.0f};
    float transmittance = 1.0f;
    bool escaped = false;
    float end = 0.0f;
};

// The shared march through the pre-combined texture (as the screen trace's near part and the
// far-cone pass run it), recording every sample. `far`: positions only (the far part, which the
// far-cone texture stands for): every sample is clear, so the march runs on to t1.
Accumulated march(SharedConeMarch& shader, const glm::vec3& origin, int dir, int start_level, float t0, float t1,
                  bool far, const VolumeSnapshot* precombined, std::vector<ConeSample>& out) {
    using Ray = SharedConeMarch::ConeRay;
    using Step = SharedConeMarch::ConeStep;
    Accumulated acc;
    shader.fetch = [&](const Ray& ray, const Step& at) {
        ConeSample s;
        s.position = at.position;
        s.distance = at.distance;
        s.diameter = at.diameter;
        s.level = at.level;
        s.far = far;
        if (precombined)
            s.value = sample_cascade(*precombined, shader.cascade_resolution(), ray.direction_index, at.level, at.coord);
        out.push_back(s);
        acc.end = at.distance;
        SharedConeMarch::ConeFetch f = shader.cone_fetch_occlusion(far ? 0.0f : s.value.a);
        if (!far) f.radiance = glm::vec3(s.value);
        return f;
    };
    const glm::vec3 axis(shader.cascade.directions[dir]);
    const Ray ray = shader.cone_ray(origin, axis, dir, shader.cascade.cone.x, start_level, t0, t1);
    const SharedConeMarch::ConeResult r = shader.cone_march(ray, CONE_FETCH_PRECOMBINED);
    acc.radiance = r.radiance;
    acc.transmittance = r.transmittance;
    acc.escaped = r.escaped;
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

gpu::CascadeConstants CascadePlacement::constants() const {
    gpu::CascadeConstants c{};
    c.info = glm::uvec4(uint32_t(count), uint32_t(resolution), 0u, 0u);
    for (int l = 0; l < CASCADE_MAX_LEVELS; ++l) {
        c.levels[l].origin_voxel = glm::vec4(origin[size_t(l)], voxel[size_t(l)]);
        c.levels[l].min_index = glm::ivec4(0, 0, 0, filled[size_t(l)] ? 1 : 0);  // xyz: not read by the march
    }
    for (int i = 0; i < CASCADE_DIRECTIONS; ++i) c.directions[i] = glm::vec4(directions[size_t(i)], 0.0f);
    c.cone = glm::vec4(tan_half, 0.0f, split_voxels, max_distance_m);
    c.bounce = glm::vec4(0.0f, 0.0f, inv_log2_ratio, 0.0f);
    return c;
}

int start_level_for(const CascadePlacement& pl, const glm::vec3& p, float margin_voxels) {
    bool any = false;
    for (int l = 0; l < pl.count; ++l) any = any || pl.filled[size_t(l)];
    if (!any) return -1;
    SharedConeMarch shader{pl.constants(), {}};
    int l = 0;
    while (l < pl.count - 1 && !(pl.filled[size_t(l)] && shader.inside_level(l, p, margin_voxels))) ++l;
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
    SharedConeMarch shader{pl.constants(), {}};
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
        const Accumulated near = march(shader, pc.origin, i, l, start, split, false, precombined, cone.samples);
        cone.occlusion = 1.0f - near.transmittance;
        cone.escaped = near.escaped;
        cone.end_distance = near.end;
        cone.radiance = near.radiance;
        if (near.escaped || !settings.near_far) {
            if (near.escaped) cone.radiance += near.transmittance * sky_radiance;
            continue;
        }
        if (far) {
            const glm::vec4 f = sample_cascade(*far, pl.resolution, i, l, shader.level_coord(l, pc.origin));
            cone.radiance += near.transmittance * glm::vec3(f);
        }
        // Where the far part lies (P14 traced it from the origin's voxel; positions follow the
        // same step rules from the split on, so they show its reach, not its exact samples).
        const Accumulated rest = march(shader, pc.origin, i, l, split, pl.max_distance_m, true, nullptr, cone.samples);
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
