#include "core/cascades/cascades.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/cascades/cascade_passes.h"
#include "core/check.h"

namespace cs {

namespace {

constexpr float kPi = 3.14159265358979f;
// Half-aperture of the 16 cones: together they cover the sphere, 4 pi / 16 sr each, so
// 2 pi (1 - cos t) = pi / 4, cos t = 7/8.
const float kConeTanHalf = std::sqrt(1.0f - kConeCosHalf * kConeCosHalf) / kConeCosHalf;

Image make_volume(Context& ctx, const std::string& name, uint32_t w, uint32_t h, uint32_t d, VkFormat format) {
    return create_image_3d(ctx, name, format, w, h, d, VK_IMAGE_USAGE_STORAGE_BIT);
}

}  // namespace

void make_cascade_pipeline(Context& ctx, const std::string& shader_file, CascadeComputePass& pass,
                           bool counting_variant) {
    std::string name = shader_file.substr(0, shader_file.find('.'));
    std::replace(name.begin(), name.end(), '_', '-');
    pass.pipeline = create_pass_pipeline(ctx, name, shader_file, pass.bindings, sizeof(gpu::CascadePush));
    if (counting_variant)
        pass.counting = create_pass_pipeline(ctx, name, shader_file, pass.bindings, sizeof(gpu::CascadePush), {1u});
}

std::vector<std::pair<std::string, Image*>> CascadeTextures::inspectable() {
    return {{"albedo", &albedo},   {"normal", &normal},   {"occlusion", &occlusion},
            {"input", &input},     {"direct", &direct},
            {"bounce", &bounce},   {"bounce-bounce", &bounce_bounce}, {"precombined", &precombined},
            {"far", &far},         {"sh", &sh},           {"distance", &distance}};
}

std::map<std::string, uint64_t> Cascades::read_fetch_counts() {
    return {{"cascade-light", light_fetches_.read()}, {"cascade-far", far_fetches_.read()}};
}

const std::vector<std::string>& Cascades::pass_names() {
    static const std::vector<std::string> names = {
        "cascade-scroll", "cascade-scroll-commit", "cascade-voxelize-clear", "cascade-voxelize", "cascade-solid-fill",
        "cascade-resolve", "cascade-light", "cascade-light-fill", "cascade-light-commit", "cascade-propagate",
        "cascade-precombine", "cascade-far", "cascade-sh", "cascade-jfa-seed", "cascade-jfa-step", "cascade-distance"};
    return names;
}

Cascades::Cascades(Context& ctx, const CascadeConfig& config, SceneGpu& scene, const Scene& scene_desc,
                   FrameConstantsRing& frame_constants, ParticleVolume& particle_volume)
    : ctx_(ctx), config_(config), scene_(scene), scene_desc_(scene_desc), frame_constants_(frame_constants),
      particle_volume_(particle_volume) {
    CS_CHECK(config.count >= 1 && config.count <= CASCADE_MAX_LEVELS, "cascades.count out of range");
    const uint32_t r = uint32_t(config.resolution), c = uint32_t(config.count);
    const VkFormat rgba16 = VK_FORMAT_R16G16B16A16_SFLOAT;
    auto& t = textures_;
    // Albedo is a reflectance in [0, 1]: 8-bit unorm (1/255, the precision of the usual authoring
    // textures), 4.5 MiB less at R 32 x 6 levels than RGBA16F.
    t.albedo = make_volume(ctx, "cascade-albedo", 6 * r, c * r, r, VK_FORMAT_R8G8B8A8_UNORM);
    t.normal = make_volume(ctx, "cascade-normal", 6 * r, c * r, r, rgba16);
    // Two channels (r occlusion, g shown coverage): RG16F, 4.5 MiB less at R 32 x 6 levels than RGBA16F.
    t.occlusion = make_volume(ctx, "cascade-occlusion", 6 * r, c * r, r, VK_FORMAT_R16G16_SFLOAT);
    t.input = make_volume(ctx, "cascade-input-light", 6 * r, c * r, r, rgba16);
    t.direct = make_volume(ctx, "cascade-direct-light", 6 * r, c * r, r, rgba16);
    t.bounce = make_volume(ctx, "cascade-bounce-light", 6 * r, c * r, r, rgba16);
    t.bounce_bounce = make_volume(ctx, "cascade-bounce-bounce-light", 6 * r, c * r, r, rgba16);
    scratch_tiles_ = max_levels_per_frame(config.schedule, config.count);
    const uint32_t n = uint32_t(scratch_tiles_);
    t.direct_next = make_volume(ctx, "cascade-direct-light-next", 6 * r, n * r, r, rgba16);
    t.bounce_next = make_volume(ctx, "cascade-bounce-light-next", 6 * r, n * r, r, rgba16);
    t.bounce_bounce_next = make_volume(ctx, "cascade-bounce-bounce-light-next", 6 * r, n * r, r, rgba16);
    t.precombined = make_volume(ctx, "cascade-precombined", 16 * r, c * r, r, rgba16);
    t.far = make_volume(ctx, "cascade-far", 16 * r, c * r, r, rgba16);
    t.sh = make_volume(ctx, "cascade-sh", 4 * r, c * r, r, rgba16);
    t.distance = make_volume(ctx, "cascade-distance", r, c * r, r, rgba16);
    t.jfa_seeds = make_volume(ctx, "cascade-jfa-seeds", 4 * r, n * r, r, VK_FORMAT_R32_UINT);
    t.voxel_accum = make_volume(ctx, "cascade-voxel-accumulators", 8 * r, 9 * r, r, VK_FORMAT_R32_SINT);
    t.voxel_winding = make_volume(ctx, "cascade-voxel-winding", 4 * r, 4 * r, 3 * r, VK_FORMAT_R32_SINT);

    // Everything starts at zero: empty, dark levels.
    std::vector<Image*> all = {&t.albedo, &t.normal, &t.occlusion, &t.input, &t.direct,
                               &t.bounce, &t.bounce_bounce, &t.direct_next, &t.bounce_next,
                               &t.bounce_bounce_next, &t.precombined, &t.far, &t.sh, &t.distance, &t.jfa_seeds,
                               &t.voxel_accum, &t.voxel_winding};
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
        for (Image* image : all) clear_image_to_zero(cmd, *image);
    });

    for (auto& b : constants_)
        b = Buffer(ctx, "cascade-constants", sizeof(gpu::CascadeConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                   MemoryKind::Upload);
    levels_.resize(size_t(config.count));
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    light_fetches_ = FetchCounter(ctx, "cascade-light-fetch-count");
    far_fetches_ = FetchCounter(ctx, "cascade-far-fetch-count");
    // Each pass's binding table and pipeline (its own file, named like its shader).
    pipelines_ = std::make_unique<Pipelines>();
    make_scroll();
    make_voxelize();
    make_solid_fill();
    make_resolve();
    make_light();
    make_light_fill();
    make_propagate();
    make_precombine();
    make_far();
    make_sh();
    make_jfa_seed();
    make_jfa_step();
    make_distance();
}

Cascades::~Cascades() = default;

void Cascades::prepare_frame(uint32_t slot, uint64_t frame, const glm::vec3& camera) {
    scrolled_.clear();
    voxelized_.clear();
    gpu::CascadeConstants& c = constants_cpu_;
    if (paused_) {  // nothing moves, nothing updates; the screen passes still need the constants
        updated_.clear();
        relit_.clear();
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
    relit_ = updated_;
    for (int l = propagate_from_ + 1; l < config_.count; ++l)
        if (levels_[size_t(l)].filled && std::find(relit_.begin(), relit_.end(), l) == relit_.end()) relit_.push_back(l);
    const auto& dirs = cascade_directions();
    for (int i = 0; i < kCascadeDirections; ++i) c.directions[i] = glm::vec4(dirs[size_t(i)], 4.0f * kPi / 16.0f);
    c.info = glm::uvec4(uint32_t(config_.count), uint32_t(config_.resolution), 0u, uint32_t(frame));
    c.cone = glm::vec4(kConeTanHalf, 1.0f, config_.far_split_voxels, 2.0f * config_.level_extent(config_.count - 1));
    c.bounce = glm::vec4(config_.boost_scale, config_.boost_limit, 1.0f / std::log2(config_.ratio),
                         config_.infinite_bounces ? 1.0f : 0.0f);
    const Sun& sun = scene_desc_.sun;
    const bool sun_on = glm::length(sun.direction) > 0.0f && glm::length(sun.irradiance) > 0.0f;
    c.sun_direction = glm::vec4(sun_on ? glm::normalize(sun.direction) : glm::vec3(0, 1, 0), sun_on ? 1.0f : 0.0f);
    // w: tan of the sun's angular radius, the aperture of every sun cone (direct_light.glsl).
    c.sun_irradiance = glm::vec4(sun.irradiance, std::tan(0.5f * sun.angular_diameter_deg * kPi / 180.0f));
    c.sky_radiance = glm::vec4(scene_desc_.sky.radiance, 0.0f);
    std::memcpy(constants_[slot].mapped(), &c, sizeof(c));
}

void Cascades::record_per_level(PassContext& pc, const ComputePipeline& pipeline, const std::vector<int>& levels,
                                uint32_t groups_z_per_level, int push_y) {
    const uint32_t r = uint32_t(config_.resolution);
    vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
    pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout.layout);
    // The levels' regions of the volumes are disjoint: one dispatch after another, no barrier.
    for (int l : levels) {
        gpu::CascadePush constants{glm::ivec4(l, push_y, scratch_tile(l), 0)};
        vkCmdPushConstants(pc.cmd, pipeline.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(constants), &constants);
        vkCmdDispatch(pc.cmd, r / 4, r / 4, groups_z_per_level);
    }
}

void Cascades::record_commit(PassContext& pc, const std::vector<int>& levels) {
    auto& t = textures_;
    const Image* from[3] = {&t.direct_next, &t.bounce_next, &t.bounce_bounce_next};
    const Image* to[3] = {&t.direct, &t.bounce, &t.bounce_bounce};
    const uint32_t r = uint32_t(config_.resolution);
    for (int l : levels) {
        VkImageCopy region{};
        region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.srcOffset = {0, int32_t(uint32_t(scratch_tile(l)) * r), 0};
        region.dstOffset = {0, int32_t(uint32_t(l) * r), 0};
        region.extent = {6 * r, r, r};
        for (int i = 0; i < 3; ++i)
            vkCmdCopyImage(pc.cmd, from[i]->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, to[i]->handle(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    }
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
    desc.record = [this, &levels](PassContext& pc) { record_commit(pc, levels); };
    desc.enabled = std::move(enabled);
    graph.add_pass(std::move(desc));
}

PassDesc Cascades::per_level_pass(const char* name, const char* stages, const CascadeComputePass& pass,
                                  uint32_t groups_z_per_level, std::function<bool()> enabled,
                                  const std::vector<int>* levels) {
    PassDesc desc{name, BudgetGroup::CascadeUpdate, stages, PassKind::Compute, pass.bindings};
    const std::vector<int>* which = levels ? levels : &updated_;
    desc.record = [this, &pass, groups_z_per_level, which](PassContext& pc) {
        const bool counting = count_fetches_ && pass.counting.pipeline != VK_NULL_HANDLE;
        record_per_level(pc, counting ? pass.counting : pass.pipeline, *which, groups_z_per_level);
    };
    desc.enabled = std::move(enabled);
    return desc;
}

void Cascades::add_passes(PassGraph& graph) {
    auto any_scrolled = [this] { return !scrolled_.empty(); };
    auto light_on = [this] { return !paused_ && !config_.debug_freeze_light; };
    graph.add_pass(scroll_pass());
    add_commit_pass(graph, "cascade-scroll-commit", "P6", scrolled_, any_scrolled);
    // P7/P8 for each level to voxelize, one level after another: they share the scratch volumes.
    graph.add_repeated({voxelize_clear_pass(), voxelize_pass(), solid_fill_pass(), resolve_pass()},
                       [this] { return uint32_t(voxelized_.size()); });
    graph.add_pass(light_pass());
    graph.add_pass(light_fill_pass());
    add_commit_pass(graph, "cascade-light-commit", "P10", updated_, light_on);
    // P12, one finer-to-coarser step a run: each reads what the previous run wrote.
    graph.add_repeated({propagate_pass()}, [this] { return uint32_t(std::max(0, config_.count - 1 - propagate_from_)); });
    graph.add_pass(precombine_pass());
    graph.add_pass(far_pass());
    graph.add_pass(sh_pass());
    // P24's distance fields: the seeds, one jump-flood step a run (each reads what the last
    // wrote), then the distances.
    graph.add_pass(jfa_seed_pass());
    const uint32_t jfa_runs = uint32_t(jfa_step_runs(config_.resolution));
    graph.add_repeated({jfa_step_pass()}, [this, jfa_runs] { return updated_.empty() ? 0u : jfa_runs; });
    graph.add_pass(distance_pass());
}

}  // namespace cs
