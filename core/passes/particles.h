// P22, particles (issue 16): the scene's emitters simulated on the CPU each frame
// (core/scene/particles.h, a pure function of the frame's time), sorted back to front, uploaded,
// and four passes:
//   particle-volume  (cascade-update)  the dynamic occlusion volume the sun cones read
//                                      (shaders/particle_volume.comp, core/render/particle_volume.h)
//   particle-light   (upscale-combine) the SH cascades' light at every billboard vertex
//                                      (shaders/particle_light.comp)
//   particle-bin     (upscale-combine) per 16 x 16 pixel tile, the particles that can touch it, in
//                                      the sorted order (shaders/particle_bin.comp); runs only
//                                      while particles.binning is on
//   particles        (upscale-combine) the billboards blended into the final radiance, back to
//                                      front, depth-tested against the G-buffer (shaders/particles.comp),
//                                      each pixel walking its tile's list (or, binning off or the
//                                      tile's list overflowed, the whole list: the same image bit for bit)
// A frame with no live particles (or particles.enabled false) runs none of them and its volume
// says "empty": the image is bit for bit what it was before P22.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <optional>

#include "core/graph/pass_graph.h"
#include "core/passes/particle_probe.h"
#include "core/render/frame_resources.h"
#include "core/render/particle_volume.h"
#include "core/scene/scene.h"
#include "core/snapshot.h"
#include "core/vk/pipeline.h"
#include "shaders/shared/particle_types.h"

namespace cs {

class Cascades;
class ParamRegistry;

// The live parameters, read once a frame.
struct ParticleSettings {
    bool enabled = true;
    float phase_g = 0.3f;          // Henyey-Greenstein asymmetry
    float shadow_strength = 1.0f;  // scales the extinction the sun cones see
    int view = 0;                  // 0 final, 1 particles alone, 2 particle-lighting
    bool binning = true;           // false: the draw's brute-force walk of the whole list (the reference)
    static ParticleSettings read(const ParamRegistry& params);
};

// What the last frame's particle-bin wrote (Particles::read_bin_stats), over the tiles.
struct ParticleBinStats {
    uint32_t tiles = 0;       // tiles across x down
    uint32_t capacity = 0;    // entries a tile (particles.bin_capacity)
    uint32_t overflowed = 0;  // tiles with more particles than the capacity: their pixels walk the whole list
    uint32_t empty = 0;       // tiles no particle touches
    uint32_t max_touching = 0;  // the most particles touching one tile
    uint64_t listed = 0;      // particles walked from lists, summed over the tiles that did not overflow
};

class Particles {
public:
    static void declare_params(ParamRegistry& params);

    // particles.max and the volume's resolution and extent are read here (they size buffers).
    Particles(Context& ctx, const ParamRegistry& params, const Scene& scene);
    ~Particles();

    // The occlusion volume, for the cascades and the screen traces to bind (before add_passes).
    ParticleVolume& volume() { return volume_; }

    // Simulates the scene at t, keeps the nearest particles.max, sorts them farthest first,
    // writes them and the volume's placement into frame slot `slot`.
    void prepare_frame(uint32_t slot, double t_seconds, const glm::vec3& eye, const ParticleSettings& settings);

    // The pass that fills the volume; add before the cascade passes.
    PassDesc volume_pass();
    // Makes particle-light, particle-bin and particles (they read the SH cascades and the G-buffer) and adds
    // them; `enabled` says each frame whether the cone-traced image is the one shown.
    void add_draw_passes(PassGraph& graph, Cascades& cascades, GBuffer& gbuffer, FrameConstantsRing& frame_constants,
                         Image& radiance, std::function<bool()> enabled);

    // This frame's particles as uploaded (sorted), and their hash (particle_hash): the same
    // time and camera give the same hash.
    uint32_t count() const { return count_; }
    const std::vector<gpu::GpuParticle>& uploaded() const { return uploaded_; }
    const std::string& hash() const { return hash_; }
    uint32_t capacity() const { return capacity_; }
    // Per-vertex light of the last frame (count() * PARTICLE_VERTICES GpuParticleVertexLight).
    Buffer& vertex_light() { return vertex_light_; }
    // The tile lists of the last frame particle-bin ran in (waits for the queue; tiles 0 before
    // the draw passes are added). Their buffers: bin_counts() tiles uint, bin_lists() tiles x
    // capacity uint.
    ParticleBinStats read_bin_stats();
    Buffer& bin_counts() { return bin_counts_; }
    Buffer& bin_lists() { return bin_lists_; }
    // The probe (the SH lobe view's particle): from the next frame on, the billboard that frame
    // draws in front along `ray` (pick_particle) records its vertices' SH (nullopt: none).
    // read_probe, after that frame has finished, gives the billboard and its lit vertices, or
    // nullopt when the ray met no particle in it (or no frame since set_probe drew particles).
    void set_probe(std::optional<ParticleRay> ray) { probe_ray_ = ray; }
    std::optional<ParticlePick> read_probe();
    // The occlusion volume as the last prepared frame's particle-volume pass left it, with that
    // frame's placement, extinction in 1/m (waits for the device; call after the frame was
    // submitted). Empty, without reading the texture, when that frame had no particles.
    ParticleVolumeSnapshot volume_snapshot(uint64_t frame);

private:
    bool active() const { return settings_.enabled && count_ > 0; }

    Context& ctx_;
    const Scene& scene_;
    uint32_t capacity_;
    uint32_t resolution_;
    float max_extent_;
    ParticleSettings settings_;
    ParticleVolume volume_;
    gpu::ParticleVolumeConstants last_volume_{};  // the last prepare_frame()'s placement
    Buffer particles_;     // host-visible, kFramesInFlight * capacity GpuParticle (slot s from s * capacity)
    Buffer vertex_light_;  // device, capacity * PARTICLE_VERTICES GpuParticleVertexLight
    Buffer probe_;         // GpuParticleProbe
    uint32_t bin_capacity_;             // particles.bin_capacity
    uint32_t tiles_x_ = 0, tiles_y_ = 0;  // PARTICLE_TILE tiles over the radiance image
    Buffer bin_counts_;    // device, a uint a tile: the particles touching it (may exceed bin_capacity_)
    Buffer bin_lists_;     // device, bin_capacity_ uint a tile: their indices in the sorted list
    std::optional<ParticleRay> probe_ray_;
    std::optional<ParticleHit> probe_hit_;  // this frame's, when the ray meets a particle
    uint32_t serial_ = 0;
    bool probe_recorded_ = false;
    uint32_t count_ = 0, first_ = 0;
    std::vector<gpu::GpuParticle> uploaded_;
    std::string hash_;
    BindingTable volume_bindings_, light_bindings_, bin_bindings_, draw_bindings_;
    ComputePipeline volume_pipeline_, light_pipeline_, bin_pipeline_, draw_pipeline_;
    UniqueHandle<VkSampler> nearest_, linear_;
};

}  // namespace cs
