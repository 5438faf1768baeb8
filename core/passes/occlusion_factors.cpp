#include "core/passes/occlusion_factors.h"

#include <algorithm>
#include <cmath>

#include "core/cascades/cone_footprint.h"
#include "shaders/shared/sh_visibility_cpp.h"

namespace cs {

namespace {

// capsule_occlusion.comp's loop for one texel, through its shared rule: every capsule in range
// multiplies each cone.
void capsule_factors(const OcclusionFrame& f, PixelOcclusion& o) {
    for (const CapsuleAt& c : f.capsules) {
        if (!shv::capsule_occludes_at(o.position, c.a, c.b, c.radius, f.settings.capsule_range)) continue;
        ++o.capsules_near;
        for (size_t i = 0; i < o.cones.size(); ++i)
            o.cones[i].capsule *= shv::capsule_cone_open(o.position, o.normal, f.directions[i], f.cos_cone, c.a, c.b, c.radius);
    }
}

// dynamic_occlusion.comp's loop for one texel, through its shared rule: every object whose grid
// holds the sample. The grid is filtered here as the atlas's sampler filters it.
void dynamic_factors(const OcclusionFrame& f, PixelOcclusion& o) {
    for (size_t k = 0; k < f.objects.size(); ++k) {
        const DynamicVisibilityGrid& grid = *f.objects[k].grid;
        const glm::mat4& to_object = f.objects[k].world_to_object;
        const glm::vec3 po = glm::vec3(to_object * glm::vec4(o.position, 1.0f));
        const glm::vec3 no = glm::normalize(glm::mat3(to_object) * o.normal);
        const shv::DynamicGridSample g = shv::dynamic_grid_sample(po, no, grid.box.min, grid.box.max, float(grid.resolution));
        if (g.fade <= 0.0f) continue;
        const glm::vec4 visible = sample_visibility_grid(grid, g.texel);
        const shv::OccluderCap occ = shv::dynamic_occluder_cap(visible, g.fade, glm::transpose(glm::mat3(to_object)), o.normal);
        if (occ.above <= 0.0f) continue;
        ++o.objects_near;
        for (size_t i = 0; i < o.cones.size(); ++i)
            o.cones[i].dynamic *= shv::dynamic_cone_open(occ, o.normal, f.directions[i], f.cos_cone, f.settings.dynamic_strength);
    }
}

}  // namespace

glm::vec4 sample_visibility_grid(const DynamicVisibilityGrid& grid, const glm::vec3& t) {
    const int r = int(grid.resolution);
    const glm::vec3 c = t - 0.5f;
    const glm::ivec3 i0 = glm::clamp(glm::ivec3(glm::floor(c)), glm::ivec3(0), glm::ivec3(r - 1));
    const glm::ivec3 i1 = glm::min(i0 + 1, glm::ivec3(r - 1));
    const glm::vec3 w = glm::clamp(c - glm::vec3(i0), 0.0f, 1.0f);
    glm::vec4 out(0.0f);
    for (int corner = 0; corner < 8; ++corner) {
        const bool bx = corner & 1, by = corner & 2, bz = corner & 4;
        const float weight = (bx ? w.x : 1.0f - w.x) * (by ? w.y : 1.0f - w.y) * (bz ? w.z : 1.0f - w.z);
        out += weight * grid.at(uint32_t(bx ? i1.x : i0.x), uint32_t(by ? i1.y : i0.y), uint32_t(bz ? i1.z : i0.z));
    }
    return out;
}

PixelOcclusion pick_pixel_occlusion(const OcclusionFrame& f, uint32_t x, uint32_t y) {
    PixelOcclusion o;
    o.x = x;
    o.y = y;
    o.settings = f.settings;
    o.directions = f.directions;
    o.cos_cone = f.cos_cone;
    const ImageSnapshot& depth = *f.depth;
    const ImageSnapshot& normal = *f.normal;
    if (x >= depth.width || y >= depth.height || f.scale == 0) return o;
    // The texel this pixel reads (occlusion_apply.glsl) and the G-buffer pixel the passes
    // computed that texel at (ssdo.comp: its footprint's centre).
    o.texel_x = x / f.scale;
    o.texel_y = y / f.scale;
    o.sample_x = std::min(o.texel_x * f.scale + f.scale / 2, depth.width - 1);
    o.sample_y = std::min(o.texel_y * f.scale + f.scale / 2, depth.height - 1);
    if (normal.at(o.sample_x, o.sample_y, 3) == 0.0f) return o;
    o.hit = true;
    o.normal = glm::normalize(glm::vec3(normal.at(o.sample_x, o.sample_y, 0), normal.at(o.sample_x, o.sample_y, 1),
                                        normal.at(o.sample_x, o.sample_y, 2)));
    o.position = world_position_of_pixel(f.inv_view_proj, o.sample_x, o.sample_y, depth.width, depth.height,
                                         depth.at(o.sample_x, o.sample_y, 0));
    o.array_applied = f.settings.any();
    o.ssdo_pass_ran = f.settings.ssdo_pass_runs() && f.ssdo_sh && o.texel_x < f.ssdo_sh->width && o.texel_y < f.ssdo_sh->height;
    o.ssdo_sh = o.ssdo_pass_ran ? glm::vec4(f.ssdo_sh->at(o.texel_x, o.texel_y, 0), f.ssdo_sh->at(o.texel_x, o.texel_y, 1),
                                            f.ssdo_sh->at(o.texel_x, o.texel_y, 2), f.ssdo_sh->at(o.texel_x, o.texel_y, 3))
                                : shv::sh2_cap(o.normal, 0.0f);  // what ssdo.comp stores with SSDO off
    const shv::VisibilityCap cap = shv::sh2_visibility_cap(o.ssdo_sh, o.normal);
    o.cap_axis = cap.axis;
    o.cap_cos_half = cap.cos_half;
    // The object the pixel shows (or stands beside): of the grids that hold the sample, the one
    // whose centre is nearest; with none holding it, the nearest centre.
    float nearest = 1e30f;
    bool held = false;
    for (size_t k = 0; k < f.objects.size(); ++k) {
        const Aabb& box = f.objects[k].grid->box;
        const glm::vec3 po = glm::vec3(f.objects[k].world_to_object * glm::vec4(o.position, 1.0f));
        const bool holds = glm::all(glm::greaterThanEqual(po, box.min)) && glm::all(glm::lessThanEqual(po, box.max));
        if (held && !holds) continue;
        const float d = glm::length(po - 0.5f * (box.min + box.max));
        if ((holds && !held) || d < nearest) nearest = d, o.nearest_object = int(k), held = held || holds;
    }
    if (!o.array_applied) return o;  // every cone open: the array is neither written nor applied
    // The SSDO gathers whenever ssdo.enabled or P25's curvature bias is on, but its cones go
    // into the array only with ssdo.enabled (OCCLUSION_SSDO_CONES in ScreenOcclusion::push).
    if (f.settings.ssdo)
        for (size_t i = 0; i < o.cones.size(); ++i) {
            const float v = shv::cone_visibility_from_cap(cap, o.normal, f.directions[i], f.cos_cone);
            o.cones[i].ssdo = 1.0f + (v - 1.0f) * f.settings.ssdo_strength;
        }
    if (f.settings.capsules) capsule_factors(f, o);
    if (f.settings.dynamic) dynamic_factors(f, o);
    if (f.occlusion && o.texel_x < f.occlusion->width && o.texel_y < f.occlusion->height)
        for (size_t i = 0; i < o.cones.size(); ++i) o.cones[i].array = f.occlusion->at(o.texel_x, o.texel_y, uint32_t(i));
    return o;
}

}  // namespace cs
