// The GI frame on a worker thread, so the GUI keeps drawing while lavapipe spends 75+ ms on a
// frame and hundreds of ms on a cascade update. The worker owns every Vulkan object (Context,
// Renderer); the GUI hands it controls (parameters, camera, pause, size, debug view) under a
// mutex and gets back CPU data only: display pixels, timings, memory, cascade and cone
// snapshots. Parameters are copied whole at the start of a frame, so a frame never sees half
// an edit.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/cascades/cone_footprint.h"
#include "core/graph/timing.h"
#include "core/passes/occlusion_factors.h"
#include "core/passes/particle_probe.h"
#include "core/passes/specular_probe.h"
#include "core/passes/subsurface_probe.h"
#include "core/params.h"
#include "core/scene/scene.h"
#include "core/snapshot.h"
#include "core/vk/context.h"
#include "views/cascade_view.h"
#include "workbench/gui/viewport_views.h"

namespace cs {

struct PassTiming {
    std::string name;
    BudgetGroup group = BudgetGroup::Other;
    TimingStats gpu, cpu;           // ms over the kept history
    std::vector<float> gpu_history;  // ms, oldest first (last 120 frames)
};

// What one finished GI frame hands the GUI.
struct FrameReport {
    uint64_t frame = 0;          // frames rendered by this renderer
    uint64_t frames_total = 0;   // frames rendered by the worker since it started
    double scene_time_s = 0.0;
    double worker_ms = 0.0;      // wall time of the frame on the worker, readback included
    uint32_t width = 0, height = 0;
    std::string view;
    std::vector<uint8_t> rgba;   // the view's display pixels, top row first
    std::vector<PassTiming> passes;
    std::vector<float> frame_gpu_ms;  // GPU ms of every pass summed, per frame, oldest first (last 120)
    std::map<std::string, uint64_t> memory;
    uint64_t memory_total = 0;
    std::vector<int> updated_levels;
    std::vector<CascadeLevelBounds> level_bounds;  // placement of every level after this frame
    uint32_t validation_errors = 0;
    // The `reference` and `error` views only: the frame's camera and its linear final radiance
    // and irradiance, which the reference is measured against (workbench/gui/reference_view).
    Camera camera;
    ImageSnapshot final_linear, irradiance_linear;
};

struct WorkerControls {
    ParamRegistry params;
    Camera camera;
    bool paused = false;
    uint32_t width = 320, height = 180;
    std::string view = "final";
    uint64_t max_frames = 0;  // the worker stops rendering after this many frames (0: never); scripted runs
};

// A cone pick's result with the placement it was traced in, and the occlusion of its 16 cones
// factor by factor (P19-P21, re-evaluated on the CPU; core/passes/occlusion_factors.h) with
// the baked grid of the dynamic object at the pixel (whose grid holds it, else the nearest), for the SH lobe view.
struct ConePick {
    PixelCones cones;
    CascadePlacement placement;
    bool has_occlusion = false;  // false: the renderer has no occlusion passes (cone-traced shading off)
    PixelOcclusion occlusion;
    std::optional<DynamicVisibilityGrid> object;  // the nearest dynamic object's bake (none without one)
    glm::vec3 point_in_object{0.0f};              // the pixel's sample point in that object's space
    // The specular pass's march at the pixel, as the GPU recorded it (the distance tab's spheres),
    // from a frame rendered for the pick at the shown frame's time; or why there is none.
    std::optional<MarchTrace> march;
    std::string march_note;
    // The subsurface pass's march through a translucent object at the pixel, as the GPU recorded
    // it in the same frame (the SH lobe view's back-light samples); or why there is none.
    std::optional<SubsurfaceTrace> subsurface;
    std::string subsurface_note;
    // The particle the pixel shows in front (P22) and its billboard's lit vertices, from the
    // last frame (the SH lobe view's particle vertex); or why there is none.
    std::optional<ParticlePick> particle;
    std::string particle_note;
};

// The Timings panel's "measure roofline" (issue 13): the device's roofline
// (core/passes/roofline.h) and the 3D samples one counted frame of each traced pass took (its
// counting variant, in a frame of its own right after the micro-passes), so the panel shows
// each pass's achieved rate, samples over its median GPU ms, against the roofline. With the
// ctz schedule a cascade pass's count is of the levels that frame updated.
struct RooflineReport {
    double samples_per_s = 0.0;  // roofline-sample
    double bytes_per_s = 0.0;    // roofline-bandwidth
    std::string volume;
    uint64_t frame = 0;          // the counted frame (renderer's frame number)
    std::map<std::string, uint64_t> samples;  // by pass name
};

// The Record button's state, as the worker last left it.
struct RecordingStatus {
    bool active = false;
    std::string path;
    uint32_t frames = 0;   // frames written so far (or in the finished recording)
    std::string message;   // what happened last ("recorded 12 frames to ...", or why it stopped)
};

class RenderWorker {
public:
    // Takes the opened session's device and scene; starts the thread. `scene_source` is what a
    // capture records as the scene's source: "builtin:demo", "builtin:cornell" or the file's path.
    // A non-empty `record_path` starts recording with the first frame (scripted runs).
    RenderWorker(std::unique_ptr<Context> ctx, Scene scene, const WorkerControls& initial, std::string scene_source,
                 const std::string& record_path = "");
    ~RenderWorker();  // stops the thread and waits for the device

    // GUI side. Controls apply from the next frame on; a change of a parameter that is not
    // live (ParamSpec::live) or of the size rebuilds the renderer.
    void set_controls(const WorkerControls& controls);
    void step();  // one frame while paused
    // The latest finished frame (null before the first).
    std::shared_ptr<const FrameReport> latest() const;
    // Asks for a snapshot of one cascade texture (by CascadeTextures::inspectable() name), or
    // of several of one frame (the cascades view's opening candidates); cascade_volumes() gives
    // them once taken, in the order asked, and cascade_volume() the first.
    void request_cascade_volume(const std::string& texture) { request_cascade_volumes({texture}); }
    void request_cascade_volumes(std::vector<std::string> textures);
    std::vector<std::shared_ptr<const CascadeVolume>> cascade_volumes() const;
    std::shared_ptr<const CascadeVolume> cascade_volume() const;
    // The texture name kParticleVolumeTexture asks instead for the particles' occlusion volume
    // of the frame (with or without the cascades); particle_volume() gives it once taken.
    std::shared_ptr<const ParticleVolumeSnapshot> particle_volume() const;
    // Asks for the cones of pixel (x, y) of the render (full resolution).
    void request_pick(uint32_t x, uint32_t y);
    std::shared_ptr<const ConePick> pick() const;
    // Asks for the roofline and one counted frame (RooflineReport); roofline() gives it once taken.
    void request_roofline();
    std::shared_ptr<const RooflineReport> roofline() const;
    // A rebuild that failed, or other trouble worth showing ("" when none).
    std::string error() const;
    // Shader hot reload: the last compile error ("file:line: error: ..."; "" when the last
    // reload compiled), and what the last successful reload replaced.
    std::string shader_error() const;
    std::string shader_status() const;
    const Scene& scene() const { return scene_; }
    std::string device_name() const { return ctx_->info().name; }

    // Record button: from the next frame on, every frame the worker renders goes to a capture
    // at `path` (which must not exist), starting with a new renderer so the capture's frame 0
    // is a fresh start, as its replay will be. Frames are rendered alone and read back in
    // full, as `conescope record` does. A change of size or a shader reload ends the recording
    // (a replay could not follow them); a parameter change that is not live starts a new
    // renderer in both.
    void start_recording(const std::string& path);
    void stop_recording();
    RecordingStatus recording() const;

private:
    friend class RenderWorkerThread;  // run()'s loop, one function per job (render_worker.cpp)
    void run();
    Context* ctx() { return ctx_.get(); }

    std::unique_ptr<Context> ctx_;
    Scene scene_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    WorkerControls pending_;
    uint64_t pending_generation_ = 1;
    int steps_ = 0;
    bool stop_ = false;
    std::shared_ptr<const FrameReport> latest_;
    std::optional<std::vector<std::string>> volume_request_;
    std::vector<std::shared_ptr<const CascadeVolume>> volumes_;
    std::shared_ptr<const ParticleVolumeSnapshot> particle_volume_;
    std::optional<std::pair<uint32_t, uint32_t>> pick_request_;
    std::shared_ptr<const ConePick> pick_;
    bool roofline_request_ = false;
    std::shared_ptr<const RooflineReport> roofline_;
    std::string error_;
    std::string shader_error_, shader_status_;
    std::string scene_source_;
    std::optional<std::string> record_request_;
    bool stop_record_request_ = false;
    RecordingStatus recording_;
    std::thread thread_;
};

}  // namespace cs
