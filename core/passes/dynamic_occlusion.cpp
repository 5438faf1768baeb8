// Pass dynamic-occlusion (P21; shaders/dynamic_occlusion.comp): every dynamic mesh's visibility,
// baked at load into a grid of 2-band SH in its own space (dynamic_occlusion_bake.h), sampled at
// each texel of the occlusion array that lies in the mesh's padded grid at this frame's
// transform; its occluded part becomes a cap, intersected with each of the 16 cones, and the
// open fractions multiply into the array. Cost grows with array texels x objects in the block
// (a box test each) plus 16 cap intersections per object whose grid holds the texel.
#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cstring>
#include <numeric>

#include "core/cascades/cascades.h"
#include "core/passes/screen_occlusion.h"
#include "core/scene/scene.h"

namespace cs {

void ScreenOcclusion::make_dynamic_occlusion(const DynamicBakeSettings& bake) {
    const uint32_t max_depth = ctx_.properties().limits.maxImageDimension3D;
    for (size_t m = 0; m < scene_.meshes.size(); ++m) {
        const Mesh& mesh = scene_.meshes[m];
        if (!mesh.dynamic || mesh.triangle_count() == 0) continue;
        if (uint64_t(dynamic_grids_.size() + 1) * bake.resolution > max_depth)
            throw SetupError("dynamic-occlusion: " + std::to_string(dynamic_grids_.size() + 1) +
                             " dynamic meshes at dynamic.bake_resolution=" + std::to_string(bake.resolution) +
                             " exceed the device's 3D image depth of " + std::to_string(max_depth) +
                             " texels; lower dynamic.bake_resolution");
        Result<DynamicVisibilityGrid> grid = bake_dynamic_visibility(mesh, bake);
        if (!grid) throw SetupError(grid.error().message);
        dynamic_bake_ms_ += grid->bake_ms;
        dynamic_grids_.push_back(std::move(grid).value());
        dynamic_meshes_.push_back(m);
    }
    // The atlas: one slab of resolution^3 texels per grid along z (a 1-texel placeholder when the
    // scene has no dynamic mesh, so the binding is valid).
    const uint32_t res = dynamic_grids_.empty() ? 1u : bake.resolution;
    const uint32_t depth = dynamic_grids_.empty() ? 1u : res * uint32_t(dynamic_grids_.size());
    dynamic_atlas_ = create_image_3d(ctx_, "dynamic-visibility", VK_FORMAT_R16G16B16A16_SFLOAT, res, res, depth, 0);
    std::vector<uint16_t> texels(size_t(res) * res * depth * 4, 0);
    size_t at = 0;
    for (const DynamicVisibilityGrid& g : dynamic_grids_)
        for (const glm::vec4& sh : g.sh)
            for (int c = 0; c < 4; ++c) texels[at++] = glm::packHalf1x16(sh[c]);
    dynamic_atlas_.upload(texels.data(), texels.size() * sizeof(uint16_t));

    for (auto& b : dynamic_objects_)
        b = Buffer(ctx_, "dynamic-objects", sizeof(gpu::GpuDynamicObject) * kMaxDynamicObjects,
                   VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryKind::Upload);
    linear_ = create_sampler(ctx_, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    dynamic_bindings_.uniform(0, frame_constants_.slots)
        .uniform(1, cascades_.constants_ring())
        .sampled_image(2, gbuffer_.depth, nearest_)
        .sampled_image(3, gbuffer_.normal, nearest_)
        .storage_image(4, occlusion_, ImageAccess::StorageReadWrite)
        .uniform(5, dynamic_objects_)
        .sampled_image(6, dynamic_atlas_, linear_);
    dynamic_ = create_pass_pipeline(ctx_, "dynamic-occlusion", "dynamic_occlusion.comp", dynamic_bindings_,
                                    sizeof(gpu::OcclusionPush));
}

void ScreenOcclusion::write_dynamic_objects(uint32_t slot, double t_seconds, glm::vec3 camera) {
    std::vector<gpu::GpuDynamicObject> all;
    std::vector<float> distance;
    const float depth = float(dynamic_atlas_.desc().depth);
    for (size_t g = 0; g < dynamic_grids_.size(); ++g) {
        const DynamicVisibilityGrid& grid = dynamic_grids_[g];
        const glm::mat4 to_world = scene_.meshes[dynamic_meshes_[g]].path.transform_at(t_seconds);
        gpu::GpuDynamicObject o{};
        o.world_to_object = glm::inverse(to_world);
        o.grid_min = glm::vec4(grid.box.min, 0.0f);
        o.grid_max = glm::vec4(grid.box.max, 0.0f);
        o.atlas = glm::vec4(float(g * grid.resolution), float(grid.resolution), depth, 0.0f);
        all.push_back(o);
        const glm::vec3 centre = glm::vec3(to_world * glm::vec4(0.5f * (grid.box.min + grid.box.max), 1.0f));
        distance.push_back(glm::length(centre - camera));
    }
    // More than the block holds: the ones nearest the camera.
    if (all.size() > kMaxDynamicObjects) {
        std::vector<size_t> order(all.size());
        std::iota(order.begin(), order.end(), size_t(0));
        std::nth_element(order.begin(), order.begin() + long(kMaxDynamicObjects), order.end(),
                         [&](size_t a, size_t b) { return distance[a] < distance[b]; });
        std::vector<gpu::GpuDynamicObject> nearest;
        for (size_t i = 0; i < kMaxDynamicObjects; ++i) nearest.push_back(all[order[i]]);
        all = std::move(nearest);
    }
    dynamic_count_ = uint32_t(all.size());
    all.resize(kMaxDynamicObjects, gpu::GpuDynamicObject{});
    std::memcpy(dynamic_objects_[slot].mapped(), all.data(), all.size() * sizeof(gpu::GpuDynamicObject));
}

PassDesc ScreenOcclusion::dynamic_occlusion_pass(std::function<bool()> enabled) {
    PassDesc desc{"dynamic-occlusion", BudgetGroup::UpscaleCombine, "P21", PassKind::Compute, dynamic_bindings_};
    desc.record = [this](PassContext& pc) {
        const gpu::OcclusionPush p = push();
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, dynamic_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, dynamic_.layout.layout);
        vkCmdPushConstants(pc.cmd, dynamic_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
        vkCmdDispatch(pc.cmd, group_count(p.size.x, 8), group_count(p.size.y, 8), 1);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

}  // namespace cs
