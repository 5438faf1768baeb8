#include "core/cascades/cascades.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/check.h"
#include "core/render/mesh_pipeline.h"

namespace cs {

namespace {

constexpr float kPi = 3.14159265358979f;
// Half-aperture of the 16 cones: together they cover the sphere, 4 pi / 16 sr each, so
// 2 pi (1 - cos t) = pi / 4, cos t = 7/8.
const float kConeTanHalf = std::sqrt(1.0f - 0.875f * 0.875f) / 0.875f;

Image make_volume(Context& ctx, const std::string& name, uint32_t w, uint32_t h, uint32_t d, VkFormat format) {
    return create_image_3d(ctx, name, format, w, h, d, VK_IMAGE_USAGE_STORAGE_BIT);
}

// The pass name of a compute shader: its file name in kebab case ("cascade_light.comp" is
// pass "cascade-light").
std::string pass_name_of(const std::string& shader_file) {
    std::string name = shader_file.substr(0, shader_file.find('.'));
    std::replace(name.begin(), name.end(), '_', '-');
    return name;
}

ComputePipeline load_compute(Context& ctx, const std::string& file, const BindingTable& table) {
    return create_pass_pipeline(ctx, pass_name_of(file), file, table, sizeof(gpu::CascadePush));
}

constexpr auto RW = ImageAccess::StorageReadWrite;  // a level's region of a shared volume
constexpr auto R = ImageAccess::StorageRead;

}  // namespace

std::vector<std::pair<std::string, Image*>> CascadeTextures::inspectable() {
    return {{"albedo", &albedo},   {"normal", &normal},   {"occlusion", &occlusion},
            {"emission", &emission}, {"input", &input},   {"direct", &direct},
            {"bounce", &bounce},   {"bounce-bounce", &bounce_bounce}, {"precombined", &precombined},
            {"far", &far}};
}

struct Cascades::Pipelines {
    BindingTable scroll_bindings, voxelize_bindings, solid_fill_bindings, resolve_bindings, inject_bindings,
        light_bindings, propagate_bindings, precombine_bindings, far_bindings;
    PipelineLayout voxelize_layout;
    UniqueHandle<VkPipeline> voxelize;
    ComputePipeline solid_fill, resolve, inject, light, propagate, precombine, far, scroll;
};

const std::vector<std::string>& Cascades::pass_names() {
    static const std::vector<std::string> names = {
        "cascade-scroll", "cascade-scroll-commit", "cascade-voxelize-clear", "cascade-voxelize", "cascade-solid-fill",
        "cascade-resolve", "cascade-inject", "cascade-light", "cascade-light-commit", "cascade-propagate",
        "cascade-precombine", "cascade-far"};
    return names;
}

// One table per pass, binding for binding as its shader declares them (checked when its
// pipeline is made).
void Cascades::make_binding_tables() {
    auto& t = textures_;
    Pipelines& p = *pipelines_;
    VkSampler linear = linear_;
    p.scroll_bindings.uniform(0, constants_)
        .sampled_image(1, t.direct, linear)
        .sampled_image(2, t.bounce, linear)
        .sampled_image(3, t.bounce_bounce, linear)
        .storage_image(4, t.direct_next, RW)
        .storage_image(5, t.bounce_next, RW)
        .storage_image(6, t.bounce_bounce_next, RW);
    p.voxelize_bindings.uniform(0, constants_)
        .storage_buffer(1, scene_.materials(), BufferAccess::StorageRead)
        .storage_image(2, t.voxel_accum, RW)
        .storage_image(3, t.voxel_winding, RW);
    p.solid_fill_bindings.uniform(0, constants_).storage_image(1, t.voxel_winding, RW);
    p.resolve_bindings.uniform(0, constants_)
        .storage_image(1, t.voxel_accum, RW)
        .storage_image(2, t.voxel_winding, RW)
        .storage_image(3, t.albedo, RW)
        .storage_image(4, t.normal, RW)
        .storage_image(5, t.occlusion, RW)
        .storage_image(6, t.emission, RW);
    p.inject_bindings.uniform(0, constants_)
        .uniform(1, frame_constants_.slots)
        .storage_buffer(2, scene_.lights(), BufferAccess::StorageRead)
        .storage_image(3, t.albedo, R)
        .storage_image(4, t.emission, R)
        .storage_image(5, t.input, RW);
    p.light_bindings.uniform(0, constants_)
        .sampled_image(1, t.occlusion, linear)
        .sampled_image(2, t.input, linear)
        .sampled_image(3, t.direct, linear)
        .sampled_image(4, t.bounce, linear)
        .sampled_image(5, t.albedo, linear)
        .sampled_image(6, t.normal, linear)
        .storage_image(7, t.direct_next, RW)
        .storage_image(8, t.bounce_next, RW)
        .storage_image(9, t.bounce_bounce_next, RW);
    // Reads the finer level's light (sampled) where it writes the coarser one's: GENERAL layout.
    p.propagate_bindings.uniform(0, constants_)
        .sampled_image(1, t.direct, linear)
        .sampled_image(2, t.bounce, linear)
        .sampled_image(3, t.bounce_bounce, linear)
        .storage_image(4, t.direct, RW)
        .storage_image(5, t.bounce, RW)
        .storage_image(6, t.bounce_bounce, RW);
    p.precombine_bindings.uniform(0, constants_)
        .storage_image(1, t.bounce_bounce, R)
        .storage_image(2, t.occlusion, R)
        .storage_image(3, t.precombined, RW);
    p.far_bindings.uniform(0, constants_).sampled_image(1, t.precombined, linear).storage_image(2, t.far, RW);
}

Cascades::Cascades(Context& ctx, const CascadeConfig& config, SceneGpu& scene, const Scene& scene_desc,
                   FrameConstantsRing& frame_constants)
    : ctx_(ctx), config_(config), scene_(scene), scene_desc_(scene_desc), frame_constants_(frame_constants) {
    CS_CHECK(config.count >= 1 && config.count <= CASCADE_MAX_LEVELS, "cascades.count out of range");
    const uint32_t r = uint32_t(config.resolution), c = uint32_t(config.count);
    const VkFormat rgba16 = VK_FORMAT_R16G16B16A16_SFLOAT;
    auto& t = textures_;
    t.albedo = make_volume(ctx, "cascade-albedo", 6 * r, c * r, r, rgba16);
    t.normal = make_volume(ctx, "cascade-normal", 6 * r, c * r, r, rgba16);
    t.occlusion = make_volume(ctx, "cascade-occlusion", 6 * r, c * r, r, rgba16);
    t.emission = make_volume(ctx, "cascade-emission", 6 * r, c * r, r, rgba16);
    t.input = make_volume(ctx, "cascade-input-light", 6 * r, c * r, r, rgba16);
    t.direct = make_volume(ctx, "cascade-direct-light", 6 * r, c * r, r, rgba16);
    t.bounce = make_volume(ctx, "cascade-bounce-light", 6 * r, c * r, r, rgba16);
    t.bounce_bounce = make_volume(ctx, "cascade-bounce-bounce-light", 6 * r, c * r, r, rgba16);
    t.direct_next = make_volume(ctx, "cascade-direct-light-next", 6 * r, c * r, r, rgba16);
    t.bounce_next = make_volume(ctx, "cascade-bounce-light-next", 6 * r, c * r, r, rgba16);
    t.bounce_bounce_next = make_volume(ctx, "cascade-bounce-bounce-light-next", 6 * r, c * r, r, rgba16);
    t.precombined = make_volume(ctx, "cascade-precombined", 16 * r, c * r, r, rgba16);
    t.far = make_volume(ctx, "cascade-far", 16 * r, c * r, r, rgba16);
    t.voxel_accum = make_volume(ctx, "cascade-voxel-accumulators", 8 * r, 6 * r, r, VK_FORMAT_R32_SINT);
    t.voxel_winding = make_volume(ctx, "cascade-voxel-winding", 4 * r, 4 * r, 3 * r, VK_FORMAT_R32_SINT);

    // Everything starts at zero: empty, dark levels.
    std::vector<Image*> all = {&t.albedo, &t.normal, &t.occlusion, &t.emission, &t.input, &t.direct,
                               &t.bounce, &t.bounce_bounce, &t.direct_next, &t.bounce_next,
                               &t.bounce_bounce_next, &t.precombined, &t.far, &t.voxel_accum, &t.voxel_winding};
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
        for (Image* image : all) clear_image_to_zero(cmd, *image);
    });

    for (auto& b : constants_)
        b = Buffer(ctx, "cascade-constants", sizeof(gpu::CascadeConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                   MemoryKind::Upload);
    levels_.resize(size_t(config.count));
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    pipelines_ = std::make_unique<Pipelines>();
    make_binding_tables();
    Pipelines& p = *pipelines_;
    p.scroll = load_compute(ctx, "cascade_scroll.comp", p.scroll_bindings);
    p.solid_fill = load_compute(ctx, "cascade_solid_fill.comp", p.solid_fill_bindings);
    p.resolve = load_compute(ctx, "cascade_resolve.comp", p.resolve_bindings);
    p.inject = load_compute(ctx, "cascade_inject.comp", p.inject_bindings);
    p.light = load_compute(ctx, "cascade_light.comp", p.light_bindings);
    p.propagate = load_compute(ctx, "cascade_propagate.comp", p.propagate_bindings);
    p.precombine = load_compute(ctx, "cascade_precombine.comp", p.precombine_bindings);
    p.far = load_compute(ctx, "cascade_far.comp", p.far_bindings);

    // The voxelization pipeline: no attachments; the fragment shader writes with atomics.
    const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    p.voxelize_layout = create_pass_layout(ctx, "cascade-voxelize", {"cascade_voxelize.vert", "cascade_voxelize.frag"},
                                           p.voxelize_bindings, stages, sizeof(gpu::VoxelizePush));
    MeshPipelineDesc desc;
    desc.name = "cascade-voxelize";
    desc.vertex_shader = "cascade_voxelize.vert";
    desc.fragment_shader = "cascade_voxelize.frag";
    desc.layout = p.voxelize_layout.layout;
    desc.depth_clamp = true;  // keep crossings in front of the level (winding count)
    p.voxelize = create_mesh_pipeline(ctx, desc);
}

Cascades::~Cascades() = default;

void Cascades::prepare_frame(uint32_t slot, uint64_t frame, const glm::vec3& camera) {
    scrolled_.clear();
    voxelized_.clear();
    gpu::CascadeConstants& c = constants_cpu_;
    if (paused_) {  // nothing moves, nothing updates; the screen passes still need the constants
        updated_.clear();
        propagate_from_ = config_.count;
        for (int l = 0; l < CASCADE_MAX_LEVELS; ++l) c.previous[l] = c.levels[l];
        std::memcpy(constants_[slot].mapped(), &c, sizeof(c));
        return;
    }
    updated_ = levels_for_frame(config_.schedule, frame, config_.count);
    for (int l = 0; l < CASCADE_MAX_LEVELS; ++l) c.previous[l] = c.levels[l];
    for (int l : updated_) {
        CascadeLevelState& state = levels_[size_t(l)];
        const glm::ivec3 placement = level_min_index(config_, l, camera);
        if (state.filled && placement != state.min_index) scrolled_.push_back(l);
        // Static geometry is voxelized when a level is first filled and when it moves; the
        // moved level is voxelized whole, which also covers the slabs that scrolled in.
        if (!state.filled || placement != state.min_index) voxelized_.push_back(l);
        state.min_index = placement;
        state.filled = true;
    }
    for (int l = 0; l < config_.count; ++l) {
        const float s = config_.level_voxel_size(l);
        const CascadeLevelState& state = levels_[size_t(l)];
        c.levels[l].origin_voxel = glm::vec4(glm::vec3(state.min_index) * s, s);
        c.levels[l].min_index = glm::ivec4(state.min_index, state.filled ? 1 : 0);
    }
    // Propagation (P12) runs from the level below the lowest updated one (its finer light
    // replaces the fresh coarse trace in the middle of the updated level) up the whole chain.
    propagate_from_ = updated_.empty() ? config_.count : std::max(0, *std::min_element(updated_.begin(), updated_.end()) - 1);
    const auto& dirs = cascade_directions();
    for (int i = 0; i < kCascadeDirections; ++i) c.directions[i] = glm::vec4(dirs[size_t(i)], 4.0f * kPi / 16.0f);
    c.info = glm::uvec4(uint32_t(config_.count), uint32_t(config_.resolution), 0u, uint32_t(frame));
    c.cone = glm::vec4(kConeTanHalf, 1.0f, config_.far_split_voxels, 2.0f * config_.level_extent(config_.count - 1));
    c.bounce = glm::vec4(config_.boost_scale, config_.boost_limit, 1.0f / std::log2(config_.ratio), 0.0f);
    const Sun& sun = scene_desc_.sun;
    const bool sun_on = glm::length(sun.direction) > 0.0f && glm::length(sun.irradiance) > 0.0f;
    c.sun_direction = glm::vec4(sun_on ? glm::normalize(sun.direction) : glm::vec3(0, 1, 0), sun_on ? 1.0f : 0.0f);
    c.sun_irradiance = glm::vec4(sun.irradiance, 0.0f);
    c.sky_radiance = glm::vec4(scene_desc_.sky.radiance, 0.0f);
    std::memcpy(constants_[slot].mapped(), &c, sizeof(c));
}

void Cascades::record_per_level(PassContext& pc, const ComputePipeline& pipeline, const std::vector<int>& levels,
                                uint32_t groups_z_per_level) {
    const uint32_t r = uint32_t(config_.resolution);
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
    pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout.layout);
    // The levels' regions of the volumes are disjoint: one dispatch after another, no barrier.
    for (int l : levels) {
        gpu::CascadePush constants{glm::ivec4(l, 0, 0, 0)};
        vkCmdPushConstants(pc.cmd, pipeline.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(constants), &constants);
        vkCmdDispatch(pc.cmd, r / 4, r / 4, groups_z_per_level);
    }
}

void Cascades::record_commit(PassContext& pc, const std::vector<int>& levels, Image* const* from, Image* const* to) {
    const uint32_t r = uint32_t(config_.resolution);
    for (int l : levels) {
        VkImageCopy region{};
        region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.srcOffset = region.dstOffset = {0, int32_t(uint32_t(l) * r), 0};
        region.extent = {6 * r, r, r};
        for (int i = 0; i < 3; ++i)
            vkCmdCopyImage(pc.cmd, from[i]->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, to[i]->handle(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    }
}

void Cascades::record_voxelize_clear(PassContext& pc) {
    VkClearColorValue zero{};
    VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(pc.cmd, textures_.voxel_accum.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
    vkCmdClearColorImage(pc.cmd, textures_.voxel_winding.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
}

void Cascades::record_voxelize_raster(PassContext& pc) {
    const uint32_t r = uint32_t(config_.resolution);
    const int l = voxelized_[pc.iteration];
    Pipelines& p = *pipelines_;
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, {4 * r, 4 * r}};
    rendering.layerCount = 1;
    vkCmdBeginRendering(pc.cmd, &rendering);
    VkViewport viewport{0.0f, 0.0f, float(4 * r), float(4 * r), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, {4 * r, 4 * r}};
    vkCmdSetViewport(pc.cmd, 0, 1, &viewport);
    vkCmdSetScissor(pc.cmd, 0, 1, &scissor);
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.voxelize);
    pc.push_bindings(VK_PIPELINE_BIND_POINT_GRAPHICS, p.voxelize_layout.layout);
    for (int axis = 0; axis < 3; ++axis) {
        for (size_t i = 0; i < scene_.meshes().size(); ++i) {
            const GpuMesh& mesh = scene_.meshes()[i];
            if (mesh.dynamic) continue;  // P7: static geometry only (dynamic objects: P21)
            gpu::VoxelizePush push{scene_.transform(i, 0.0), glm::ivec4(l, axis, 0, 0)};
            vkCmdPushConstants(pc.cmd, p.voxelize_layout.layout,
                               VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
            draw_mesh(pc.cmd, mesh);
        }
    }
    vkCmdEndRendering(pc.cmd);
}

void Cascades::record_level_dispatch(PassContext& pc, const ComputePipeline& pipeline, int level, glm::uvec3 groups) {
    gpu::CascadePush push{glm::ivec4(level, 0, 0, 0)};
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
    pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout.layout);
    vkCmdPushConstants(pc.cmd, pipeline.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(pc.cmd, groups.x, groups.y, groups.z);
}

void Cascades::add_commit_pass(PassGraph& graph, const char* name, const char* stages, const std::vector<int>& levels,
                               std::function<bool()> enabled) {
    auto& t = textures_;
    using IA = ImageAccess;
    PassDesc desc{name, BudgetGroup::CascadeUpdate, stages, PassKind::Transfer};
    desc.images = {{&t.direct_next, IA::TransferSrc}, {&t.bounce_next, IA::TransferSrc},
                   {&t.bounce_bounce_next, IA::TransferSrc}, {&t.direct, IA::TransferDst},
                   {&t.bounce, IA::TransferDst}, {&t.bounce_bounce, IA::TransferDst}};
    desc.record = [this, &t, &levels](PassContext& pc) {
        Image* from[3] = {&t.direct_next, &t.bounce_next, &t.bounce_bounce_next};
        Image* to[3] = {&t.direct, &t.bounce, &t.bounce_bounce};
        record_commit(pc, levels, from, to);
    };
    desc.enabled = std::move(enabled);
    graph.add_pass(std::move(desc));
}

PassDesc Cascades::per_level_pass(const char* name, const char* stages, const BindingTable& bindings,
                                  const ComputePipeline& pipeline, uint32_t groups_z_per_level,
                                  std::function<bool()> enabled) {
    PassDesc desc{name, BudgetGroup::CascadeUpdate, stages, PassKind::Compute, bindings};
    desc.record = [this, &pipeline, groups_z_per_level](PassContext& pc) {
        record_per_level(pc, pipeline, updated_, groups_z_per_level);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

void Cascades::add_passes(PassGraph& graph) {
    auto& t = textures_;
    Pipelines& p = *pipelines_;
    using IA = ImageAccess;
    const uint32_t r = uint32_t(config_.resolution);
    auto any_scrolled = [this] { return !scrolled_.empty(); };
    auto light_on = [this] { return !paused_ && !config_.debug_freeze_light; };
    auto updating = [this] { return !paused_; };

    PassDesc scroll{"cascade-scroll", BudgetGroup::CascadeUpdate, "P6 P12", PassKind::Compute, p.scroll_bindings};
    scroll.record = [this, &p, r](PassContext& pc) { record_per_level(pc, p.scroll, scrolled_, r / 4); };
    scroll.enabled = any_scrolled;
    graph.add_pass(std::move(scroll));
    add_commit_pass(graph, "cascade-scroll-commit", "P6", scrolled_, any_scrolled);

    // P7/P8 for each level to voxelize, one level after another: they share the scratch volumes.
    std::vector<PassDesc> voxelize;
    {
        PassDesc clear{"cascade-voxelize-clear", BudgetGroup::CascadeUpdate, "P7", PassKind::Transfer};
        clear.images = {{&t.voxel_accum, IA::TransferDst}, {&t.voxel_winding, IA::TransferDst}};
        clear.record = [this](PassContext& pc) { record_voxelize_clear(pc); };
        voxelize.push_back(std::move(clear));

        PassDesc raster{"cascade-voxelize", BudgetGroup::CascadeUpdate, "P7", PassKind::Graphics, p.voxelize_bindings};
        for (const auto& mesh : scene_.meshes()) {
            raster.buffers.push_back({const_cast<Buffer*>(&mesh.vertices), BufferAccess::Vertex});
            raster.buffers.push_back({const_cast<Buffer*>(&mesh.indices), BufferAccess::Index});
        }
        raster.record = [this](PassContext& pc) { record_voxelize_raster(pc); };
        voxelize.push_back(std::move(raster));

        PassDesc fill{"cascade-solid-fill", BudgetGroup::CascadeUpdate, "P8", PassKind::Compute, p.solid_fill_bindings};
        fill.record = [this, &p, r](PassContext& pc) {
            record_level_dispatch(pc, p.solid_fill, voxelized_[pc.iteration],
                                  {group_count(4 * r, 8), group_count(4 * r, 8), 3});
        };
        voxelize.push_back(std::move(fill));

        PassDesc resolve{"cascade-resolve", BudgetGroup::CascadeUpdate, "P7 P8", PassKind::Compute, p.resolve_bindings};
        resolve.record = [this, &p, r](PassContext& pc) {
            record_level_dispatch(pc, p.resolve, voxelized_[pc.iteration], {r / 4, r / 4, r / 4});
        };
        voxelize.push_back(std::move(resolve));
    }
    graph.add_repeated(std::move(voxelize), [this] { return uint32_t(voxelized_.size()); });

    graph.add_pass(per_level_pass("cascade-inject", "P9", p.inject_bindings, p.inject, r / 4, updating));
    graph.add_pass(per_level_pass("cascade-light", "P9 P10 P11 P16", p.light_bindings, p.light, r / 4, light_on));
    add_commit_pass(graph, "cascade-light-commit", "P10", updated_, light_on);

    // P12, one finer-to-coarser step a run: each reads what the previous run wrote.
    PassDesc propagate{"cascade-propagate", BudgetGroup::CascadeUpdate, "P12", PassKind::Compute, p.propagate_bindings};
    propagate.record = [this, &p, r](PassContext& pc) {
        const int fine = propagate_from_ + int(pc.iteration);
        if (!levels_[size_t(fine)].filled || !levels_[size_t(fine + 1)].filled) return;
        record_level_dispatch(pc, p.propagate, fine, {r / 4, r / 4, r / 4});
    };
    propagate.enabled = [this] { return config_.count > 1 && !paused_ && !config_.debug_freeze_light; };
    graph.add_repeated({std::move(propagate)},
                       [this] { return uint32_t(std::max(0, config_.count - 1 - propagate_from_)); });

    graph.add_pass(per_level_pass("cascade-precombine", "P13", p.precombine_bindings, p.precombine, r * 16 / 4, light_on));
    graph.add_pass(per_level_pass("cascade-far", "P14", p.far_bindings, p.far, r * 16 / 4, light_on));
}

}  // namespace cs
