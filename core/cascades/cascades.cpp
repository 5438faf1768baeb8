#include "core/cascades/cascades.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/check.h"
#include "core/frame/mesh_pipeline.h"

namespace cs {

namespace {

constexpr float kPi = 3.14159265358979f;
// Half-aperture of the 16 cones: together they cover the sphere, 4 pi / 16 sr each, so
// 2 pi (1 - cos t) = pi / 4, cos t = 7/8.
const float kConeTanHalf = std::sqrt(1.0f - 0.875f * 0.875f) / 0.875f;

Image make_volume(Context& ctx, const std::string& name, uint32_t w, uint32_t h, uint32_t d, VkFormat format) {
    return create_image_3d(ctx, name, format, w, h, d, VK_IMAGE_USAGE_STORAGE_BIT);
}


ComputePipeline load_compute(Context& ctx, const char* file, const std::vector<VkDescriptorType>& bindings) {
    auto code = load_spirv(file);
    CS_CHECK(code.ok(), code.ok() ? "" : code.error().message.c_str());
    std::string name = file;
    name = name.substr(0, name.find('.'));
    std::replace(name.begin(), name.end(), '_', '-');
    return create_compute_pipeline(ctx, name, *code, bindings, sizeof(gpu::CascadePush));
}

constexpr auto kUbo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
constexpr auto kSsbo = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
constexpr auto kStorage = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
constexpr auto kSampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;

}  // namespace

std::vector<std::pair<std::string, Image*>> CascadeTextures::inspectable() {
    return {{"albedo", &albedo},   {"normal", &normal},   {"occlusion", &occlusion},
            {"emission", &emission}, {"input", &input},   {"direct", &direct},
            {"bounce", &bounce},   {"bounce-bounce", &bounce_bounce}, {"precombined", &precombined},
            {"far", &far}};
}

struct Cascades::Pipelines {
    PipelineLayout voxelize_layout;
    UniqueHandle<VkPipeline> voxelize;
    ComputePipeline solid_fill, resolve, inject, light, propagate, precombine, far, scroll;
};

const std::vector<std::string>& Cascades::pass_names() {
    static const std::vector<std::string> names = {
        "cascade-scroll", "cascade-scroll-commit", "cascade-voxelize",  "cascade-inject", "cascade-light",
        "cascade-light-commit", "cascade-propagate", "cascade-precombine", "cascade-far"};
    return names;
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
        for (Image* image : all) {
            transition_image(cmd, *image, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                             VK_ACCESS_2_TRANSFER_WRITE_BIT);
            VkClearColorValue zero{};
            VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            vkCmdClearColorImage(cmd, image->handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &range);
            image->state.written = true;
        }
    });

    for (auto& b : constants_)
        b = Buffer(ctx, "cascade-constants", sizeof(gpu::CascadeConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                   MemoryKind::Upload);
    levels_.resize(size_t(config.count));
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    pipelines_ = std::make_unique<Pipelines>();
    Pipelines& p = *pipelines_;
    p.solid_fill = load_compute(ctx, "cascade_solid_fill.comp", {kUbo, kStorage});
    p.resolve = load_compute(ctx, "cascade_resolve.comp", {kUbo, kStorage, kStorage, kStorage, kStorage, kStorage, kStorage});
    p.inject = load_compute(ctx, "cascade_inject.comp", {kUbo, kUbo, kSsbo, kStorage, kStorage, kStorage});
    p.light = load_compute(ctx, "cascade_light.comp",
                           {kUbo, kSampled, kSampled, kSampled, kSampled, kSampled, kSampled, kStorage, kStorage, kStorage});
    p.propagate = load_compute(ctx, "cascade_propagate.comp", {kUbo, kSampled, kSampled, kSampled, kStorage, kStorage, kStorage});
    p.precombine = load_compute(ctx, "cascade_precombine.comp", {kUbo, kStorage, kStorage, kStorage});
    p.far = load_compute(ctx, "cascade_far.comp", {kUbo, kSampled, kStorage});
    p.scroll = load_compute(ctx, "cascade_scroll.comp", {kUbo, kSampled, kSampled, kSampled, kStorage, kStorage, kStorage});

    // The voxelization pipeline: no attachments; the fragment shader writes with atomics.
    p.voxelize_layout = create_push_descriptor_layout(ctx, {kUbo, kSsbo, kStorage, kStorage},
                                                      VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                                                      sizeof(gpu::VoxelizePush));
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
                                DescriptorPush push, uint32_t groups_z_per_level) {
    const uint32_t r = uint32_t(config_.resolution);
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
    push.push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout.layout);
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

void Cascades::record_voxelize(PassContext& pc) {
    const uint32_t r = uint32_t(config_.resolution);
    auto& t = textures_;
    Pipelines& p = *pipelines_;
    const Buffer& constants = constants_[pc.slot];
    for (int l : voxelized_) {
        VkClearColorValue zero{};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        memory_barrier_all(pc.cmd);
        vkCmdClearColorImage(pc.cmd, t.voxel_accum.handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &range);
        vkCmdClearColorImage(pc.cmd, t.voxel_winding.handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &range);
        memory_barrier_all(pc.cmd);

        VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
        rendering.renderArea = {{0, 0}, {4 * r, 4 * r}};
        rendering.layerCount = 1;
        vkCmdBeginRendering(pc.cmd, &rendering);
        VkViewport viewport{0.0f, 0.0f, float(4 * r), float(4 * r), 0.0f, 1.0f};
        VkRect2D scissor{{0, 0}, {4 * r, 4 * r}};
        vkCmdSetViewport(pc.cmd, 0, 1, &viewport);
        vkCmdSetScissor(pc.cmd, 0, 1, &scissor);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.voxelize);
        DescriptorPush()
            .uniform(constants)
            .storage(scene_.materials())
            .storage_image(t.voxel_accum)
            .storage_image(t.voxel_winding)
            .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.voxelize_layout.layout);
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
        memory_barrier_all(pc.cmd);

        gpu::CascadePush level{glm::ivec4(l, 0, 0, 0)};
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.solid_fill.pipeline);
        DescriptorPush().uniform(constants).storage_image(t.voxel_winding).push(
            ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.solid_fill.layout.layout);
        vkCmdPushConstants(pc.cmd, p.solid_fill.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(level), &level);
        vkCmdDispatch(pc.cmd, group_count(4 * r, 8), group_count(4 * r, 8), 3);
        memory_barrier_all(pc.cmd);

        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.resolve.pipeline);
        DescriptorPush()
            .uniform(constants)
            .storage_image(t.voxel_accum)
            .storage_image(t.voxel_winding)
            .storage_image(t.albedo)
            .storage_image(t.normal)
            .storage_image(t.occlusion)
            .storage_image(t.emission)
            .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.resolve.layout.layout);
        vkCmdPushConstants(pc.cmd, p.resolve.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(level), &level);
        vkCmdDispatch(pc.cmd, r / 4, r / 4, r / 4);
    }
}

void Cascades::record_propagate(PassContext& pc) {
    if (updated_.empty() || config_.count < 2) return;
    const int lowest = *std::min_element(updated_.begin(), updated_.end());
    auto& t = textures_;
    Pipelines& p = *pipelines_;
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.propagate.pipeline);
    DescriptorPush()
        .uniform(constants_[pc.slot])
        .sampled_image(t.direct, linear_, VK_IMAGE_LAYOUT_GENERAL)
        .sampled_image(t.bounce, linear_, VK_IMAGE_LAYOUT_GENERAL)
        .sampled_image(t.bounce_bounce, linear_, VK_IMAGE_LAYOUT_GENERAL)
        .storage_image(t.direct)
        .storage_image(t.bounce)
        .storage_image(t.bounce_bounce)
        .push(ctx_, pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.propagate.layout.layout);
    const uint32_t r = uint32_t(config_.resolution);
    // From the level below the lowest updated one (its finer light replaces the fresh coarse
    // trace in the middle of the updated level) up the whole chain.
    for (int fine = std::max(0, lowest - 1); fine + 1 < config_.count; ++fine) {
        if (!levels_[size_t(fine)].filled || !levels_[size_t(fine + 1)].filled) continue;
        gpu::CascadePush level{glm::ivec4(fine, 0, 0, 0)};
        vkCmdPushConstants(pc.cmd, p.propagate.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(level), &level);
        vkCmdDispatch(pc.cmd, r / 4, r / 4, r / 4);
        memory_barrier_all(pc.cmd);
    }
}

void Cascades::add_commit_pass(PassGraph& graph, const char* name, const char* stages, const std::vector<int>& levels,
                               std::function<bool()> enabled) {
    auto& t = textures_;
    using IA = ImageAccess;
    graph.add_pass({name, BudgetGroup::CascadeUpdate, stages, PassKind::Transfer,
                    {{&t.direct_next, IA::TransferSrc}, {&t.bounce_next, IA::TransferSrc},
                     {&t.bounce_bounce_next, IA::TransferSrc}, {&t.direct, IA::TransferDst},
                     {&t.bounce, IA::TransferDst}, {&t.bounce_bounce, IA::TransferDst}},
                    {},
                    [this, &t, &levels](PassContext& pc) {
                        Image* from[3] = {&t.direct_next, &t.bounce_next, &t.bounce_bounce_next};
                        Image* to[3] = {&t.direct, &t.bounce, &t.bounce_bounce};
                        record_commit(pc, levels, from, to);
                    },
                    std::move(enabled)});
}

void Cascades::add_passes(PassGraph& graph) {
    auto& t = textures_;
    Pipelines& p = *pipelines_;
    using IA = ImageAccess;
    auto any_scrolled = [this] { return !scrolled_.empty(); };
    auto light_on = [this] { return !paused_ && !config_.debug_freeze_light; };
    auto updating = [this] { return !paused_; };

    graph.add_pass({"cascade-scroll", BudgetGroup::CascadeUpdate, "P6 P12", PassKind::Compute,
                    {{&t.direct, IA::Sampled}, {&t.bounce, IA::Sampled}, {&t.bounce_bounce, IA::Sampled},
                     {&t.direct_next, IA::StorageReadWrite}, {&t.bounce_next, IA::StorageReadWrite},
                     {&t.bounce_bounce_next, IA::StorageReadWrite}},
                    {},
                    [this, &t, &p](PassContext& pc) {
                        record_per_level(pc, p.scroll, scrolled_,
                                         DescriptorPush()
                                             .uniform(constants_[pc.slot])
                                             .sampled_image(t.direct, linear_)
                                             .sampled_image(t.bounce, linear_)
                                             .sampled_image(t.bounce_bounce, linear_)
                                             .storage_image(t.direct_next)
                                             .storage_image(t.bounce_next)
                                             .storage_image(t.bounce_bounce_next),
                                         uint32_t(config_.resolution) / 4);
                    },
                    any_scrolled});
    add_commit_pass(graph, "cascade-scroll-commit", "P6", scrolled_, any_scrolled);

    PassDesc voxelize{"cascade-voxelize", BudgetGroup::CascadeUpdate, "P7 P8", PassKind::Mixed,
                      {{&t.voxel_accum, IA::StorageReadWrite}, {&t.voxel_winding, IA::StorageReadWrite},
                       {&t.albedo, IA::StorageReadWrite}, {&t.normal, IA::StorageReadWrite},
                       {&t.occlusion, IA::StorageReadWrite}, {&t.emission, IA::StorageReadWrite}},
                      {{&scene_.materials(), BufferAccess::StorageRead}},
                      [this](PassContext& pc) { record_voxelize(pc); },
                      [this] { return !voxelized_.empty(); }};
    for (const auto& mesh : scene_.meshes()) {
        voxelize.buffers.push_back({const_cast<Buffer*>(&mesh.vertices), BufferAccess::Vertex});
        voxelize.buffers.push_back({const_cast<Buffer*>(&mesh.indices), BufferAccess::Index});
    }
    graph.add_pass(std::move(voxelize));

    graph.add_pass({"cascade-inject", BudgetGroup::CascadeUpdate, "P9", PassKind::Compute,
                    {{&t.albedo, IA::StorageRead}, {&t.emission, IA::StorageRead}, {&t.input, IA::StorageReadWrite}},
                    {{&scene_.lights(), BufferAccess::StorageRead}},
                    [this, &t, &p](PassContext& pc) {
                        record_per_level(pc, p.inject, updated_,
                                         DescriptorPush()
                                             .uniform(constants_[pc.slot])
                                             .uniform(frame_constants_.at(pc.slot))
                                             .storage(scene_.lights())
                                             .storage_image(t.albedo)
                                             .storage_image(t.emission)
                                             .storage_image(t.input),
                                         uint32_t(config_.resolution) / 4);
                    },
                    updating});

    graph.add_pass({"cascade-light", BudgetGroup::CascadeUpdate, "P9 P10 P11 P16", PassKind::Compute,
                    {{&t.occlusion, IA::Sampled}, {&t.input, IA::Sampled}, {&t.direct, IA::Sampled},
                     {&t.bounce, IA::Sampled}, {&t.albedo, IA::Sampled}, {&t.normal, IA::Sampled},
                     {&t.direct_next, IA::StorageReadWrite}, {&t.bounce_next, IA::StorageReadWrite},
                     {&t.bounce_bounce_next, IA::StorageReadWrite}},
                    {},
                    [this, &t, &p](PassContext& pc) {
                        record_per_level(pc, p.light, updated_,
                                         DescriptorPush()
                                             .uniform(constants_[pc.slot])
                                             .sampled_image(t.occlusion, linear_)
                                             .sampled_image(t.input, linear_)
                                             .sampled_image(t.direct, linear_)
                                             .sampled_image(t.bounce, linear_)
                                             .sampled_image(t.albedo, linear_)
                                             .sampled_image(t.normal, linear_)
                                             .storage_image(t.direct_next)
                                             .storage_image(t.bounce_next)
                                             .storage_image(t.bounce_bounce_next),
                                         uint32_t(config_.resolution) / 4);
                    },
                    light_on});

    add_commit_pass(graph, "cascade-light-commit", "P10", updated_, light_on);

    graph.add_pass({"cascade-propagate", BudgetGroup::CascadeUpdate, "P12", PassKind::Compute,
                    {{&t.direct, IA::StorageReadWrite}, {&t.bounce, IA::StorageReadWrite},
                     {&t.bounce_bounce, IA::StorageReadWrite}},
                    {},
                    [this](PassContext& pc) { record_propagate(pc); },
                    [this] { return config_.count > 1 && !paused_ && !config_.debug_freeze_light; }});

    graph.add_pass({"cascade-precombine", BudgetGroup::CascadeUpdate, "P13", PassKind::Compute,
                    {{&t.bounce_bounce, IA::StorageRead}, {&t.occlusion, IA::StorageRead},
                     {&t.precombined, IA::StorageReadWrite}},
                    {},
                    [this, &t, &p](PassContext& pc) {
                        record_per_level(pc, p.precombine, updated_,
                                         DescriptorPush()
                                             .uniform(constants_[pc.slot])
                                             .storage_image(t.bounce_bounce)
                                             .storage_image(t.occlusion)
                                             .storage_image(t.precombined),
                                         uint32_t(config_.resolution) * 16 / 4);
                    },
                    light_on});

    graph.add_pass({"cascade-far", BudgetGroup::CascadeUpdate, "P14", PassKind::Compute,
                    {{&t.precombined, IA::Sampled}, {&t.far, IA::StorageReadWrite}},
                    {},
                    [this, &t, &p](PassContext& pc) {
                        record_per_level(pc, p.far, updated_,
                                         DescriptorPush()
                                             .uniform(constants_[pc.slot])
                                             .sampled_image(t.precombined, linear_)
                                             .storage_image(t.far),
                                         uint32_t(config_.resolution) * 16 / 4);
                    },
                    light_on});
}

}  // namespace cs
