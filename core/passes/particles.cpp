// P22's passes (core/passes/particles.h): particle-volume, particle-light, particle-bin, particles.
#include "core/passes/particles.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <numeric>

#include "core/cascades/cascades.h"
#include "core/params.h"
#include "core/scene/particles.h"

namespace cs {

namespace {

const BoolParam kEnabled{"particles.enabled", true,
                         "P22: draw the scene's particles and let them shadow the sun (false: the image as before "
                         "particles existed)",
                         Liveness::Live};
const IntParam kMax{"particles.max", 16384, 1, 262144,
                    "most particles drawn a frame: beyond it the nearest to the camera are kept (the buffers hold the "
                    "lesser of it and what the scene's emitters can have alive at once)"};
const FloatParam kPhase{"particles.phase_g", 0.3, -0.9, 0.9,
                        "Henyey-Greenstein asymmetry of the particles' scattering (0 isotropic, > 0 forward)",
                        Liveness::Live};
const FloatParam kShadow{"particles.shadow_strength", 1.0, 0.0, 8.0,
                         "scales the particles' extinction where the sun cones cross the occlusion volume (0: no shadow)",
                         Liveness::Live};
const IntParam kVolumeResolution{"particles.volume_resolution", 32, 8, 128,
                                 "voxels per axis of the particles' occlusion volume"};
const FloatParam kVolumeExtent{"particles.volume_extent", 64.0, 1.0, 4096.0,
                               "the most the occlusion volume spans, metres: it fits the live particles' bounds up "
                               "to this (particles beyond cast no shadow)"};
const ChoiceParam kView{"particles.view", "final", {"final", "alone", "lighting"},
                        "final: particles blended into the image; alone: the particles over black; lighting: their "
                        "per-vertex SH irradiance / pi over black (views particles, particle-lighting)",
                        Liveness::Live};
const BoolParam kBinning{"particles.binning", true,
                         "the particle draw walks, per 16 x 16 tile, only the particles that can touch it (pass "
                         "particle-bin); false: every pixel walks the whole sorted list (the brute-force reference, "
                         "the same image bit for bit)",
                         Liveness::Live};
const IntParam kBinCapacity{"particles.bin_capacity", 128, 1, 65536,
                            "particles a 16 x 16 tile's list holds (4 bytes each: 4 MiB at 1920x1080 for 128); a "
                            "tile touched by more walks the whole list"};

// One stored unit of the R32UI volume, in 1/m: fine enough for thin haze, and 2^32 units are
// 1e6 / m, beyond any smoke.
constexpr float kExtinctionUnit = 1.0f / 4096.0f;

}  // namespace

void Particles::declare_params(ParamRegistry& p) {
    kEnabled.declare(p);
    kMax.declare(p);
    kPhase.declare(p);
    kShadow.declare(p);
    kVolumeResolution.declare(p);
    kVolumeExtent.declare(p);
    kView.declare(p);
    kBinning.declare(p);
    kBinCapacity.declare(p);
}

ParticleSettings ParticleSettings::read(const ParamRegistry& p) {
    ParticleSettings s;
    s.enabled = kEnabled.read(p);
    s.phase_g = kPhase.read(p);
    s.shadow_strength = kShadow.read(p);
    s.view = int(kView.read(p));
    s.binning = kBinning.read(p);
    return s;
}

Particles::Particles(Context& ctx, const ParamRegistry& params, const Scene& scene)
    : ctx_(ctx), scene_(scene),
      // particles.max caps what the scene's emitters can have alive at once (most scenes need far fewer).
      capacity_(uint32_t(std::min<uint64_t>(uint64_t(kMax.read(params)), max_live_particles(scene)))),
      resolution_(uint32_t(kVolumeResolution.read(params))), max_extent_(kVolumeExtent.read(params)),
      settings_(ParticleSettings::read(params)), bin_capacity_(uint32_t(kBinCapacity.read(params))) {
    for (uint32_t i = 0; i < kFramesInFlight; ++i) {
        volume_.constants[i] = Buffer(ctx, "particle-volume-constants", sizeof(gpu::ParticleVolumeConstants),
                                      VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryKind::Upload);
        volume_.write(i, gpu::ParticleVolumeConstants{});  // empty until a frame has particles
    }
    volume_.extinction = create_image_3d(ctx, "particle-volume", VK_FORMAT_R32_UINT, resolution_, resolution_,
                                         resolution_, VK_IMAGE_USAGE_STORAGE_BIT);
    volume_.nearest = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    // A scene without emitters keeps the buffers minimal: nothing is ever drawn.
    const uint32_t cap = scene.particles.empty() ? 1u : capacity_;
    particles_ = Buffer(ctx, "particles", VkDeviceSize(kFramesInFlight) * cap * sizeof(gpu::GpuParticle),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryKind::Upload);
    vertex_light_ = Buffer(ctx, "particle-vertex-light", VkDeviceSize(cap) * PARTICLE_VERTICES * sizeof(gpu::GpuParticleVertexLight),
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryKind::DeviceLocal);
    probe_ = Buffer(ctx, "particle-probe", sizeof(gpu::GpuParticleProbe),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    MemoryKind::DeviceLocal);
    const std::vector<std::byte> zeros(sizeof(gpu::GpuParticleProbe));  // serial 0: no frame wrote it
    probe_.upload(zeros.data(), zeros.size());
    if (scene.particles.empty()) capacity_ = 0;
    nearest_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    volume_bindings_.uniform(0, volume_.constants)
        .storage_image(1, volume_.extinction, ImageAccess::StorageReadWrite)
        .storage_buffer(2, particles_, BufferAccess::StorageRead);
    volume_pipeline_ = create_pass_pipeline(ctx, "particle-volume", "particle_volume.comp", volume_bindings_,
                                            sizeof(gpu::ParticlePush));
}

Particles::~Particles() = default;

ParticleBinStats Particles::read_bin_stats() {
    ParticleBinStats stats;
    stats.tiles = tiles_x_ * tiles_y_;
    stats.capacity = bin_capacity_;
    if (stats.tiles == 0) return stats;
    const std::vector<std::byte> bytes = bin_counts_.read_back();
    std::vector<uint32_t> counts(stats.tiles);
    std::memcpy(counts.data(), bytes.data(), counts.size() * sizeof(uint32_t));
    for (uint32_t c : counts) {
        stats.max_touching = std::max(stats.max_touching, c);
        if (c == 0) ++stats.empty;
        if (c > bin_capacity_) ++stats.overflowed;
        else stats.listed += c;
    }
    return stats;
}

std::optional<ParticlePick> Particles::read_probe() {
    if (!probe_ray_ || !probe_recorded_ || !probe_hit_) return std::nullopt;
    const std::vector<std::byte> probe_bytes = probe_.read_back();
    gpu::GpuParticleProbe probe;
    std::memcpy(&probe, probe_bytes.data(), sizeof probe);
    if (probe.header.y != serial_ || probe.header.x != uint32_t(probe_hit_->index)) return std::nullopt;
    const std::vector<std::byte> bytes = vertex_light_.read_back();
    const size_t first = size_t(probe_hit_->index) * PARTICLE_VERTICES;
    std::array<gpu::GpuParticleVertexLight, PARTICLE_VERTICES> lights;
    std::memcpy(lights.data(), bytes.data() + first * sizeof(gpu::GpuParticleVertexLight), sizeof lights);
    return particle_pick_from(*probe_hit_, uploaded_[size_t(probe_hit_->index)], probe_ray_->view, lights.data(), probe);
}

void Particles::prepare_frame(uint32_t slot, double t, const glm::vec3& eye, const ParticleSettings& settings) {
    settings_ = settings;
    count_ = 0;
    first_ = slot * capacity_;
    uploaded_.clear();
    gpu::ParticleVolumeConstants vc{};
    if (settings.enabled && capacity_ > 0) {
        std::vector<gpu::GpuParticle> live = simulate_particles(scene_, t);
        // Farthest first; ties by simulation order, so the order (and the hash) is a function of
        // (scene, t, eye) alone.
        std::vector<float> distance(live.size());
        for (size_t i = 0; i < live.size(); ++i) distance[i] = glm::length(glm::vec3(live[i].position_size) - eye);
        std::vector<uint32_t> order(live.size());
        std::iota(order.begin(), order.end(), 0u);
        std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return distance[a] > distance[b]; });
        const size_t keep = std::min<size_t>(order.size(), capacity_);  // the nearest `keep`
        for (size_t i = order.size() - keep; i < order.size(); ++i) uploaded_.push_back(live[order[i]]);
        count_ = uint32_t(uploaded_.size());
    }
    hash_ = particle_hash(uploaded_);
    probe_hit_.reset();
    if (probe_ray_)
        probe_hit_ = pick_particle(uploaded_, probe_ray_->view, probe_ray_->eye, probe_ray_->direction, probe_ray_->scene_t);
    if (count_ > 0) {
        std::memcpy(static_cast<gpu::GpuParticle*>(particles_.mapped()) + first_, uploaded_.data(),
                    uploaded_.size() * sizeof(gpu::GpuParticle));
        Aabb box;
        for (const auto& p : uploaded_) {
            box.extend(glm::vec3(p.position_size) - glm::vec3(p.position_size.w));
            box.extend(glm::vec3(p.position_size) + glm::vec3(p.position_size.w));
        }
        const glm::vec3 centre = 0.5f * (box.min + box.max);
        const glm::vec3 e = box.extent();
        const float edge = std::clamp(std::max({e.x, e.y, e.z}), 0.5f, max_extent_);
        vc.origin_voxel = glm::vec4(centre - glm::vec3(0.5f * edge), edge / float(resolution_));
        vc.info = glm::uvec4(resolution_, 1u, count_, first_);
        vc.density = glm::vec4(kExtinctionUnit, settings.shadow_strength, float(2 * resolution_), 0.0f);
    }
    volume_.write(slot, vc);
    last_volume_ = vc;
}

ParticleVolumeSnapshot Particles::volume_snapshot(uint64_t frame) {
    ParticleVolumeSnapshot s;
    s.frame = frame;
    s.resolution = int(resolution_);
    s.extinction_unit = kExtinctionUnit;
    if (last_volume_.info.y == 0u) return s;  // empty: the pass did not run, the texture is stale
    s.empty = false;
    s.particles = last_volume_.info.z;
    s.origin = glm::vec3(last_volume_.origin_voxel);
    s.voxel = last_volume_.origin_voxel.w;
    s.extinction = snapshot_volume(volume_.extinction);
    for (float& t : s.extinction.texels) t *= last_volume_.density.x;
    return s;
}

PassDesc Particles::volume_pass() {
    PassDesc desc{"particle-volume", BudgetGroup::CascadeUpdate, "P22", PassKind::Compute, volume_bindings_};
    desc.record = [this](PassContext& pc) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, volume_pipeline_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, volume_pipeline_.layout.layout);
        gpu::ParticlePush push{};
        push.size = glm::uvec4(0u, 0u, count_, first_);
        vkCmdPushConstants(pc.cmd, volume_pipeline_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(resolution_ * resolution_ * resolution_, 64), 1, 1);
        // The clear must land before the splat's atomic adds (one pass, two dispatches).
        VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
        vkCmdPipelineBarrier(pc.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                             &barrier, 0, nullptr, 0, nullptr);
        push.size.x = 1u;
        vkCmdPushConstants(pc.cmd, volume_pipeline_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(count_, 64), 1, 1);
    };
    desc.enabled = [this] { return active(); };
    return desc;
}

void Particles::add_draw_passes(PassGraph& graph, Cascades& cascades, GBuffer& gbuffer,
                                FrameConstantsRing& frame_constants, Image& radiance, std::function<bool()> enabled) {
    CascadeTextures& t = cascades.textures();
    light_bindings_.uniform(0, frame_constants.slots)
        .uniform(1, cascades.constants_ring())
        .sampled_image(2, t.sh, linear_)
        .sampled_image(3, t.occlusion, linear_)
        .storage_buffer(4, particles_, BufferAccess::StorageRead)
        .storage_buffer(5, vertex_light_, BufferAccess::StorageWrite)
        .storage_buffer(8, probe_, BufferAccess::StorageWrite);
    volume_.bind(light_bindings_, 6);  // 6 and 7
    light_pipeline_ = create_pass_pipeline(ctx_, "particle-light", "particle_light.comp", light_bindings_,
                                           sizeof(gpu::ParticlePush));
    // The tile lists, sized by the image: a scene without emitters keeps one tile's worth.
    const uint32_t w = radiance.desc().width, h = radiance.desc().height;
    tiles_x_ = group_count(w, PARTICLE_TILE);
    tiles_y_ = group_count(h, PARTICLE_TILE);
    const VkDeviceSize tiles = capacity_ == 0 ? 1 : VkDeviceSize(tiles_x_) * tiles_y_;
    bin_counts_ = Buffer(ctx_, "particle-bin-counts", tiles * sizeof(uint32_t),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryKind::DeviceLocal);
    bin_lists_ = Buffer(ctx_, "particle-bin-lists", tiles * bin_capacity_ * sizeof(uint32_t),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryKind::DeviceLocal);
    if (capacity_ == 0) tiles_x_ = tiles_y_ = 0;
    bin_bindings_.uniform(0, frame_constants.slots)
        .storage_buffer(1, particles_, BufferAccess::StorageRead)
        .storage_buffer(2, bin_counts_, BufferAccess::StorageWrite)
        .storage_buffer(3, bin_lists_, BufferAccess::StorageWrite);
    bin_pipeline_ = create_pass_pipeline(ctx_, "particle-bin", "particle_bin.comp", bin_bindings_, sizeof(gpu::ParticlePush));
    draw_bindings_.uniform(0, frame_constants.slots)
        .sampled_image(1, gbuffer.depth, nearest_)
        .storage_buffer(2, particles_, BufferAccess::StorageRead)
        .storage_buffer(3, vertex_light_, BufferAccess::StorageRead)
        .storage_image(4, radiance, ImageAccess::StorageReadWrite)
        .storage_buffer(5, bin_counts_, BufferAccess::StorageRead)
        .storage_buffer(6, bin_lists_, BufferAccess::StorageRead);
    draw_pipeline_ = create_pass_pipeline(ctx_, "particles", "particles.comp", draw_bindings_, sizeof(gpu::ParticlePush));

    auto push = [this](uint32_t w, uint32_t h) {
        gpu::ParticlePush p{};
        p.size = glm::uvec4(w, h, count_, first_);
        p.phase = glm::vec4(settings_.phase_g, float(settings_.view), 0.0f, 0.0f);
        p.probe = glm::ivec4(probe_hit_ ? probe_hit_->index : -1, int(serial_), 0, 0);
        p.bin = glm::uvec4(bin_capacity_, tiles_x_, tiles_y_, settings_.binning ? 1u : 0u);
        return p;
    };
    // Every P22 draw-side pass records one dispatch of its pipeline with this frame's push.
    auto dispatch = [](PassContext& pc, const ComputePipeline& pipeline, const gpu::ParticlePush& p, uint32_t x,
                       uint32_t y) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout.layout);
        vkCmdPushConstants(pc.cmd, pipeline.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
        vkCmdDispatch(pc.cmd, x, y, 1);
    };
    PassDesc light{"particle-light", BudgetGroup::UpscaleCombine, "P22", PassKind::Compute, light_bindings_};
    light.record = [this, push, dispatch](PassContext& pc) {
        ++serial_;
        probe_recorded_ = probe_hit_.has_value();
        dispatch(pc, light_pipeline_, push(0, 0), group_count(count_ * PARTICLE_VERTICES, 64), 1);
    };
    light.enabled = [this, enabled] {
        const bool on = active() && enabled();
        if (!on) probe_recorded_ = false;  // this frame writes no probe
        return on;
    };
    graph.add_pass(std::move(light));

    PassDesc bin{"particle-bin", BudgetGroup::UpscaleCombine, "P22", PassKind::Compute, bin_bindings_};
    bin.record = [this, push, dispatch, w, h](PassContext& pc) {
        dispatch(pc, bin_pipeline_, push(w, h), group_count(tiles_x_, PARTICLE_BIN_GROUP),
                 group_count(tiles_y_, PARTICLE_BIN_GROUP));
    };
    bin.enabled = [this, enabled] { return active() && settings_.binning && enabled(); };
    graph.add_pass(std::move(bin));

    PassDesc draw{"particles", BudgetGroup::UpscaleCombine, "P22", PassKind::Compute, draw_bindings_};
    draw.record = [this, push, dispatch, w, h](PassContext& pc) {
        dispatch(pc, draw_pipeline_, push(w, h), group_count(w, 8), group_count(h, 8));
    };
    draw.enabled = [this, enabled] { return active() && enabled(); };
    graph.add_pass(std::move(draw));
}

}  // namespace cs
