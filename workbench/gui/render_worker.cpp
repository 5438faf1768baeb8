#include "workbench/gui/render_worker.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/passes/particles.h"
#include "core/passes/roofline.h"
#include "core/cascades/cascade_config.h"
#include "core/cascades/cascades.h"
#include "core/frame/renderer.h"
#include "core/graph/binding_table.h"
#include "core/output/image_writer.h"
#include "core/passes/screen_diffuse.h"
#include "core/passes/screen_occlusion.h"
#include "core/passes/particles.h"
#include "core/passes/specular.h"
#include "core/passes/subsurface.h"
#include "core/snapshot.h"
#include "core/vk/shader_compiler.h"
#include "workbench/capture_session.h"
#include "workbench/session.h"
#include "workbench/shader_watcher.h"

namespace cs {

namespace {

bool needs_rebuild(const ParamRegistry& now, const ParamRegistry& next) {
    for (const auto& name : next.names()) {
        if (next.spec(name).live) continue;
        if (now.value_text(name) != next.value_text(name)) return true;
    }
    return false;
}

std::vector<CascadeLevelBounds> level_bounds_of(Cascades& cascades) {
    std::vector<CascadeLevelBounds> out;
    const gpu::CascadeConstants& c = cascades.constants();
    for (int l = 0; l < cascades.config().count; ++l)
        out.push_back({glm::vec3(c.levels[l].origin_voxel), c.levels[l].origin_voxel.w, cascades.levels()[size_t(l)].filled});
    return out;
}

}  // namespace

RenderWorker::RenderWorker(std::unique_ptr<Context> ctx, Scene scene, const WorkerControls& initial,
                           std::string scene_source, const std::string& record_path)
    : ctx_(std::move(ctx)), scene_(std::move(scene)), pending_(initial), scene_source_(std::move(scene_source)) {
    if (!record_path.empty()) record_request_ = record_path;
    thread_ = std::thread([this] { run(); });
}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void RenderWorker::set_controls(const WorkerControls& controls) {
    {
        std::lock_guard lock(mutex_);
        pending_ = controls;
        ++pending_generation_;
    }
    wake_.notify_all();
}

void RenderWorker::step() {
    {
        std::lock_guard lock(mutex_);
        ++steps_;
    }
    wake_.notify_all();
}

std::shared_ptr<const FrameReport> RenderWorker::latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
}

void RenderWorker::request_cascade_volumes(std::vector<std::string> textures) {
    {
        std::lock_guard lock(mutex_);
        volume_request_ = std::move(textures);
    }
    wake_.notify_all();
}

std::vector<std::shared_ptr<const CascadeVolume>> RenderWorker::cascade_volumes() const {
    std::lock_guard lock(mutex_);
    return volumes_;
}

std::shared_ptr<const CascadeVolume> RenderWorker::cascade_volume() const {
    std::lock_guard lock(mutex_);
    return volumes_.empty() ? nullptr : volumes_.front();
}

std::shared_ptr<const ParticleVolumeSnapshot> RenderWorker::particle_volume() const {
    std::lock_guard lock(mutex_);
    return particle_volume_;
}

void RenderWorker::request_pick(uint32_t x, uint32_t y) {
    {
        std::lock_guard lock(mutex_);
        pick_request_ = std::make_pair(x, y);
    }
    wake_.notify_all();
}

std::shared_ptr<const ConePick> RenderWorker::pick() const {
    std::lock_guard lock(mutex_);
    return pick_;
}

void RenderWorker::request_roofline() {
    {
        std::lock_guard lock(mutex_);
        roofline_request_ = true;
    }
    wake_.notify_all();
}

std::shared_ptr<const RooflineReport> RenderWorker::roofline() const {
    std::lock_guard lock(mutex_);
    return roofline_;
}

void RenderWorker::start_recording(const std::string& path) {
    {
        std::lock_guard lock(mutex_);
        record_request_ = path;
    }
    wake_.notify_all();
}

void RenderWorker::stop_recording() {
    {
        std::lock_guard lock(mutex_);
        stop_record_request_ = true;
    }
    wake_.notify_all();
}

RecordingStatus RenderWorker::recording() const {
    std::lock_guard lock(mutex_);
    return recording_;
}

std::string RenderWorker::error() const {
    std::lock_guard lock(mutex_);
    return error_;
}

std::string RenderWorker::shader_error() const {
    std::lock_guard lock(mutex_);
    return shader_error_;
}

std::string RenderWorker::shader_status() const {
    std::lock_guard lock(mutex_);
    return shader_status_;
}

// The worker thread: run()'s loop and the state only it touches. Each turn takes the GUI's
// requests, polls the shaders, starts or ends a recording, makes a renderer when there is
// none, renders (or records) a frame, reports it, and answers snapshot and pick requests.
class RenderWorkerThread {
public:
    explicit RenderWorkerThread(RenderWorker& worker) : w_(worker), shaders_(shader_source_dir()) {}
    void run();

private:
    // What the GUI asked for since the last turn.
    struct Requests {
        bool stop = false;
        bool render = false;
        bool refresh = false;  // controls changed: show them even while paused
        bool size_changed = false;
        std::optional<std::vector<std::string>> volume;
        std::optional<std::string> record;
        bool stop_record = false;
        std::optional<std::pair<uint32_t, uint32_t>> pick;
        bool roofline = false;
    };

    Requests take_requests();
    void apply_controls(Requests& requests);
    bool poll_shader_reload();
    void update_recording(const Requests& requests, bool shader_reloaded);
    void begin_recording(const std::string& path);
    void end_recording(const std::string& why);
    void ensure_renderer(Requests& requests);
    void render_frame(bool render);
    void record_frame();
    void report_frame(std::chrono::steady_clock::time_point begin);
    void add_view_image(FrameReport& report);
    void add_timings(FrameReport& report);
    void add_device_state(FrameReport& report);
    void take_volume_snapshots(const std::vector<std::string>& textures);
    void take_pick(uint32_t x, uint32_t y);
    void take_probes(uint32_t x, uint32_t y, const ImageSnapshot& depth, ConePick& pick);
    void take_roofline();
    void take_occlusion(ScreenOcclusion& o, const ImageSnapshot& depth, const ImageSnapshot& normal, const glm::mat4& inv_view_proj,
                        uint32_t x, uint32_t y, ConePick& pick);
    void set_error(const std::string& e);

    RenderWorker& w_;
    // The renderer keeps a reference to `params_`: it lives as long as the loop.
    ParamRegistry params_;
    WorkerControls controls_;
    uint64_t applied_generation_ = 0;
    std::unique_ptr<Renderer> renderer_;
    double time_s_ = 0.0;
    uint64_t frames_total_ = 0;
    // Recording (the Record button): the capture, its next frame number, the capture frame the
    // current renderer started at, and the parameters as the last recorded frame had them.
    std::unique_ptr<CaptureWriter> capture_;
    uint32_t capture_frame_ = 0, renderer_first_frame_ = 0;
    ParamRegistry recorded_params_;
    ShaderWatcher shaders_;
    std::vector<std::pair<std::string, Spirv>> reverts_;  // the last reload's previous SPIR-V
    std::chrono::steady_clock::time_point last_shader_poll_;
};

void RenderWorkerThread::set_error(const std::string& e) {
    std::lock_guard lock(w_.mutex_);
    w_.error_ = e;
}

// Waits (at most 50 ms, so the shaders are polled) for something to do, then takes the GUI's
// controls and requests under the lock, so a frame never sees half an edit.
RenderWorkerThread::Requests RenderWorkerThread::take_requests() {
    Requests r;
    std::unique_lock lock(w_.mutex_);
    w_.wake_.wait_for(lock, std::chrono::milliseconds(50), [&] {
        const bool more = w_.pending_.max_frames == 0 || frames_total_ < w_.pending_.max_frames;
        return w_.stop_ || w_.pending_generation_ != applied_generation_ || (more && (!w_.pending_.paused || w_.steps_ > 0)) ||
               w_.volume_request_ || w_.pick_request_ || w_.record_request_ || w_.stop_record_request_ ||
               w_.roofline_request_;
    });
    if (w_.stop_) {
        r.stop = true;
        return r;
    }
    if (w_.pending_generation_ != applied_generation_) apply_controls(r);
    r.render = (!controls_.paused || w_.steps_ > 0) && (controls_.max_frames == 0 || frames_total_ < controls_.max_frames);
    if (w_.steps_ > 0 && controls_.paused) --w_.steps_;
    r.volume = w_.volume_request_;
    w_.volume_request_.reset();
    r.record = w_.record_request_;
    w_.record_request_.reset();
    r.stop_record = w_.stop_record_request_;
    w_.stop_record_request_ = false;
    r.pick = w_.pick_request_;
    w_.pick_request_.reset();
    r.roofline = w_.roofline_request_;
    w_.roofline_request_ = false;
    return r;
}

// The GUI's new controls (the caller holds the lock). A new size, or a change of a parameter
// that is not live, drops the renderer; the view's own parameter goes into the worker's copy.
void RenderWorkerThread::apply_controls(Requests& r) {
    const WorkerControls& pending = w_.pending_;
    r.size_changed = pending.width != controls_.width || pending.height != controls_.height;
    const bool rebuild = !renderer_ || r.size_changed || needs_rebuild(params_, pending.params);
    controls_ = pending;
    r.refresh = true;
    applied_generation_ = w_.pending_generation_;
    if (rebuild && renderer_) {
        renderer_.reset();  // its destructor waits for the device
    }
    params_ = controls_.params;
    if (const ViewDefinition* view = find_view_definition(controls_.view); view && view->param)
        (void)params_.set(view->param, view->param_value);
}

// Hot reload: a saved shader that compiles gives a new renderer (its pipelines are made from
// the new SPIR-V; the cascades refill); one that does not leaves this one running. True when
// the renderer was dropped for a reload.
bool RenderWorkerThread::poll_shader_reload() {
    if (std::chrono::steady_clock::now() - last_shader_poll_ <= std::chrono::milliseconds(500)) return false;
    last_shader_poll_ = std::chrono::steady_clock::now();
    auto reload = shaders_.poll();
    if (!reload) return false;
    std::lock_guard lock(w_.mutex_);
    w_.shader_error_ = reload->error;
    if (!reload->error.empty() || reload->compiled.empty()) return false;
    w_.shader_status_ = "reloaded " + std::to_string(reload->compiled.size()) + " shader(s): " + reload->compiled.front() +
                        (reload->compiled.size() > 1 ? ", ..." : "");
    reverts_ = std::move(reload->previous);
    renderer_.reset();
    return true;
}

// A change of size or a shader reload ends a recording: a replay could not follow them.
void RenderWorkerThread::update_recording(const Requests& r, bool shader_reloaded) {
    if (capture_ && (r.stop_record || r.size_changed || shader_reloaded))
        end_recording(r.stop_record ? "" : r.size_changed ? "stopped: the render size changed" : "stopped: a shader was reloaded");
    if (r.record) begin_recording(*r.record);
}

void RenderWorkerThread::begin_recording(const std::string& path) {
    end_recording("");
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
        std::lock_guard lock(w_.mutex_);
        w_.recording_ = {false, path, 0, path + ": file exists; choose another name"};
        return;
    }
    // The default path is under out/; make the folder rather than refuse the click.
    if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) std::filesystem::create_directories(dir, ec);
    const bool builtin = w_.scene_source_.rfind("builtin:", 0) == 0;
    auto writer = CaptureWriter::create(path, make_capture_header(*w_.ctx_, w_.scene_, w_.scene_source_, !builtin, params_,
                                                                  controls_.width, controls_.height, 0, "gui", 0.02));
    std::lock_guard lock(w_.mutex_);
    if (!writer) {
        w_.recording_ = {false, path, 0, writer.error().message};
        return;
    }
    capture_ = std::move(*writer);
    capture_frame_ = 0;
    recorded_params_ = params_;
    renderer_.reset();  // frame 0 of the capture is a fresh renderer's frame 0
    w_.recording_ = {true, path, 0, "recording to " + path};
}

void RenderWorkerThread::end_recording(const std::string& why) {
    if (!capture_) return;
    Status finished = capture_->finish(utc_now_iso8601());
    capture_.reset();
    std::lock_guard lock(w_.mutex_);
    w_.recording_.active = false;
    w_.recording_.message = !finished ? finished.error().message
                                      : "recorded " + std::to_string(capture_frame_) + " frame(s) to " + w_.recording_.path +
                                            (why.empty() ? "" : " (" + why + ")");
}

// A new renderer (after a rebuild, a reload or a recording's start) restarts the scene time
// and renders at once: it has no frame to show.
void RenderWorkerThread::ensure_renderer(Requests& r) {
    if (!renderer_) {
        try {
            renderer_ = std::make_unique<Renderer>(*w_.ctx_, w_.scene_, params_, controls_.width, controls_.height);
        } catch (const SetupError& e) {
            // A reloaded shader compiled but a pass refuses it (its binding table disagrees):
            // back to the shaders before the reload, and the message in the Shaders line.
            if (reverts_.empty()) throw;  // the build's own shaders: a programming error
            for (auto& [file, code] : reverts_) set_spirv_override(file, std::move(code));
            reverts_.clear();
            {
                std::lock_guard lock(w_.mutex_);
                w_.shader_error_ = std::string(e.what()) + " (the shaders before the reload are kept)";
                w_.shader_status_.clear();
            }
            renderer_ = std::make_unique<Renderer>(*w_.ctx_, w_.scene_, params_, controls_.width, controls_.height);
        }
        reverts_.clear();
        time_s_ = 0.0;
        r.render = true;
        renderer_first_frame_ = capture_frame_;
    }
    renderer_->camera() = controls_.camera;
}

void RenderWorkerThread::render_frame(bool render) {
    if (render && capture_) {
        record_frame();
        ++frames_total_;
        time_s_ += kFrameSeconds;
    } else if (render) {
        renderer_->render_frame(time_s_);
        renderer_->finish();  // the readback in report_frame needs the frame done
        ++frames_total_;
        time_s_ += kFrameSeconds;
    }
}

// Recorded: the frame with its inputs, read back in full, one transaction.
void RenderWorkerThread::record_frame() {
    CaptureFrame inputs;
    inputs.frame = capture_frame_;
    inputs.t_seconds = time_s_;
    inputs.camera = controls_.camera;
    inputs.param_changes = param_differences(recorded_params_, params_);
    recorded_params_ = params_;
    auto rendered = render_frame_for_capture(*renderer_, renderer_first_frame_, inputs, true);
    Status written = rendered ? Status(ok_status()) : Status(rendered.error());
    if (rendered) {
        std::vector<ImageSnapshot> images;
        for (const char* name : {"final", "final-ldr"}) images.push_back(rendered->images.at(name));
        written = capture_->write_frame(rendered->frame, images, {});
    }
    if (!written) {
        end_recording("stopped: " + written.error().message);
    } else {
        ++capture_frame_;
        std::lock_guard lock(w_.mutex_);
        w_.recording_.frames = capture_frame_;
    }
}

// What the GUI shows of the frame just rendered (or of the last one, with new controls).
void RenderWorkerThread::report_frame(std::chrono::steady_clock::time_point begin) {
    auto report = std::make_shared<FrameReport>();
    report->frame = renderer_->graph().frames_submitted();
    report->frames_total = frames_total_;
    report->scene_time_s = time_s_ - kFrameSeconds;
    report->width = renderer_->width();
    report->height = renderer_->height();
    report->view = controls_.view;
    add_view_image(*report);
    add_timings(*report);
    add_device_state(*report);
    report->worker_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
    std::lock_guard lock(w_.mutex_);
    w_.latest_ = std::move(report);
}

// The view's display pixels, as kViews makes them; the final image where the view needs what
// this configuration lacks.
void RenderWorkerThread::add_view_image(FrameReport& report) {
    const std::string& v = controls_.view;
    const ViewDefinition* view = find_view_definition(v);
    if (view && view->display) {
        DisplayImage image = view->display(ViewSource{*renderer_, controls_.camera, time_s_});
        report.rgba = std::move(image.rgba);
        if (image.width) report.width = image.width, report.height = image.height;
    }
    report.camera = controls_.camera;
    if (view && view->view.compared_with_reference) {
        report.final_linear = snapshot_image(renderer_->radiance());
        if (ScreenDiffuse* sd = renderer_->screen_diffuse()) report.irradiance_linear = snapshot_image(sd->irradiance());
    }
    if (report.rgba.empty()) {
        if (!view || view->display) set_error("view " + v + ": needs the cascades (cascades.enabled=true)");
        report.rgba = display_rgba8(snapshot_image(renderer_->ldr()));
    }
}

// Every pass's GPU and CPU ms over the graph's history, and the GI frame's GPU ms: the last
// 120 frames of each, for the plots.
void RenderWorkerThread::add_timings(FrameReport& report) {
    PassGraph& graph = renderer_->graph();
    for (uint32_t i = 0; i < graph.passes().size(); ++i) {
        PassTiming t;
        t.name = graph.passes()[i].name;
        t.group = graph.passes()[i].group;
        t.gpu = graph.gpu_ms(i).stats();
        t.cpu = graph.cpu_ms(i).stats();
        std::vector<double> h = graph.gpu_ms(i).ordered();
        const size_t keep = std::min<size_t>(h.size(), 120);
        t.gpu_history.assign(h.end() - long(keep), h.end());
        report.passes.push_back(std::move(t));
    }
    const auto& records = graph.frame_records();
    for (size_t f = records.size() > 120 ? records.size() - 120 : 0; f < records.size(); ++f) {
        double ns = 0.0;
        for (const PassEvent& e : records[f].events) ns += e.gpu_end_ns - e.gpu_begin_ns;
        report.frame_gpu_ms.push_back(float(ns * 1e-6));
    }
}

void RenderWorkerThread::add_device_state(FrameReport& report) {
    report.memory = w_.ctx_->memory().snapshot();
    report.memory_total = w_.ctx_->memory().total();
    if (Cascades* c = renderer_->cascades()) {
        report.updated_levels = c->updated_levels();
        report.level_bounds = level_bounds_of(*c);
    }
    report.validation_errors = w_.ctx_->validation_error_count();
}

// Snapshots of cascade textures of this frame, each with the placement of every level, for the
// cascades view; or the particles' occlusion volume, which the cascades view can show instead.
void RenderWorkerThread::take_volume_snapshots(const std::vector<std::string>& textures) {
    if (textures.size() == 1 && textures.front() == kParticleVolumeTexture) {
        auto particles = std::make_shared<const ParticleVolumeSnapshot>(
            renderer_->particles().volume_snapshot(renderer_->graph().frames_submitted()));
        std::lock_guard lock(w_.mutex_);
        w_.particle_volume_ = std::move(particles);
        return;
    }
    Cascades* cascades = renderer_->cascades();
    if (!cascades) {
        set_error("cascades view: the cascades are off (cascades.enabled=false)");
        return;
    }
    std::vector<std::shared_ptr<const CascadeVolume>> volumes;
    for (const std::string& texture : textures) {
        auto volume = std::make_shared<CascadeVolume>();
        for (auto& [name, image] : cascades->textures().inspectable())
            if (name == texture) {
                volume->texture = name;
                volume->volume = snapshot_volume(*image);
            }
        volume->resolution = cascades->config().resolution;
        volume->slots = volume->resolution > 0 ? int(volume->volume.width) / volume->resolution : 0;
        volume->levels = level_bounds_of(*cascades);
        volume->updated_levels = cascades->updated_levels();
        volume->frame = renderer_->graph().frames_submitted();
        volumes.push_back(std::move(volume));
    }
    std::lock_guard lock(w_.mutex_);
    w_.volumes_ = std::move(volumes);
}

// The cones of render pixel (x, y), traced on the CPU through the current cascades, for the cone
// view; and their occlusion factors there, for the SH lobe view.
void RenderWorkerThread::take_pick(uint32_t x, uint32_t y) {
    auto pick = std::make_shared<ConePick>();
    const ImageSnapshot depth = snapshot_image(renderer_->gbuffer().depth);
    const ImageSnapshot normal = snapshot_image(renderer_->gbuffer().normal);
    const glm::mat4 inv_view_proj = renderer_->frame_constants(time_s_, 0).inv_view_proj;
    if (ScreenOcclusion* o = renderer_->screen_occlusion()) take_occlusion(*o, depth, normal, inv_view_proj, x, y, *pick);
    Cascades* cascades = renderer_->cascades();
    if (!cascades) {
        set_error("cone view: the cascades are off (cascades.enabled=false)");
        std::lock_guard lock(w_.mutex_);
        w_.pick_ = std::move(pick);  // no cones (hit false); the lobe view still has the occlusion
        return;
    }
    pick->placement = CascadePlacement::from(cascades->constants());
    const VolumeSnapshot precombined = snapshot_volume(cascades->textures().precombined);
    const VolumeSnapshot far = snapshot_volume(cascades->textures().far);
    ConeTraceSettings settings;
    settings.bias_voxels = float(params_.get_float("trace.bias"));
    settings.near_far = params_.get_bool("trace.near_far");
    pick->cones = pick_pixel_cones(pick->placement, settings, depth, normal, inv_view_proj, x, y, &precombined, &far,
                                   w_.scene_.sky.radiance);
    take_probes(x, y, depth, *pick);
    std::lock_guard lock(w_.mutex_);
    w_.pick_ = std::move(pick);
}

// What the passes' probes record at pixel (x, y), in one more frame at the shown frame's time
// (the cascades update a level further in it; the viewport keeps showing the frame before): the
// specular pass's march (the distance tab's spheres), the subsurface pass's march and
// particle-light's SH at the particle in front (the SH lobe view's back light and particle). Not
// while recording: a frame outside the capture would make its replay differ.
void RenderWorkerThread::take_probes(uint32_t x, uint32_t y, const ImageSnapshot& depth, ConePick& pick) {
    SpecularPass* specular = renderer_->specular();
    const bool marches = specular && specular->settings().enabled;
    SubsurfacePass* subsurface = renderer_->subsurface();
    const bool translucent = subsurface && subsurface->runs();
    Particles& particles = renderer_->particles();
    const bool particles_live = particles.count() > 0;
    if (!marches) pick.march_note = "no march: specular is off";
    if (!translucent)
        pick.subsurface_note = !subsurface || !SubsurfacePass::scene_is_translucent(w_.scene_)
                                   ? "no back-light march: the scene has no translucent material"
                                   : "no back-light march: subsurface is off";
    if (!particles_live) pick.particle_note = "no particle: none drawn this frame (or particles.enabled false)";
    if (!marches && !translucent && !particles_live) return;
    if (capture_) {
        const char* why = " while recording (it needs a frame of its own)";
        if (marches) pick.march_note = std::string("no march") + why;
        if (translucent) pick.subsurface_note = std::string("no back-light march") + why;
        if (particles_live) pick.particle_note = std::string("no particle probe") + why;
        return;
    }
    const double t = std::max(time_s_ - kFrameSeconds, 0.0);  // time_s_ is already the next frame's
    if (marches) specular->set_probe(glm::uvec2(x, y));
    if (translucent) subsurface->set_probe(glm::uvec2(x, y));
    if (particles_live) {
        const gpu::FrameConstants f = renderer_->frame_constants(t, 0);
        const auto world_at = [&](float z) {
            return world_position_of_pixel(f.inv_view_proj, x, y, depth.width, depth.height, z);
        };
        ParticleRay ray;
        ray.view = f.view;
        ray.eye = glm::vec3(f.camera_position);
        ray.direction = glm::normalize(world_at(1.0f) - ray.eye);
        const float z = depth.at(x, y, 0);
        ray.scene_t = z < 1.0f ? glm::length(world_at(z) - ray.eye) : std::numeric_limits<float>::infinity();
        particles.set_probe(ray);
    }
    renderer_->render_frame(t);
    renderer_->finish();
    if (marches) {
        pick.march = specular->read_probe();
        specular->set_probe(std::nullopt);
        if (!pick.march) pick.march_note = "no march: the pass did not run for this pixel";
    }
    if (translucent) {
        pick.subsurface = subsurface->read_probe();
        subsurface->set_probe(std::nullopt);
        if (!pick.subsurface) pick.subsurface_note = "no back-light march: the pass did not run for this pixel";
        else if (!pick.subsurface->marched) pick.subsurface_note = "no back-light march: the pixel is opaque (or the sky)";
    }
    if (particles_live) {
        pick.particle = particles.read_probe();
        particles.set_probe(std::nullopt);
        if (!pick.particle) pick.particle_note = "no particle in front of this pixel";
    }
}

// The occlusion array, the SSDO's SH and the capsules and dynamic objects as the last frame
// placed them (at its scene time), re-evaluated at pixel (x, y).
void RenderWorkerThread::take_occlusion(ScreenOcclusion& o, const ImageSnapshot& depth, const ImageSnapshot& normal,
                                        const glm::mat4& inv_view_proj, uint32_t x, uint32_t y, ConePick& pick) {
    const double t = std::max(time_s_ - kFrameSeconds, 0.0);  // time_s_ is already the next frame's
    const ImageSnapshot sh = snapshot_image(o.ssdo_visibility());
    const ImageSnapshot layers = snapshot_image_layers(o.occlusion());
    OcclusionFrame f;
    f.depth = &depth;
    f.normal = &normal;
    f.ssdo_sh = &sh;
    f.occlusion = &layers;
    f.inv_view_proj = inv_view_proj;
    f.scale = o.scale();
    f.settings = o.settings();
    for (const Capsule& c : w_.scene_.capsules) {
        CapsuleAt at;
        c.endpoints_at(t, at.a, at.b);
        at.radius = c.radius;
        f.capsules.push_back(at);
    }
    // Every baked object (the pass takes the 16 nearest the camera; scenes here have fewer).
    for (size_t g = 0; g < o.dynamic_grids().size(); ++g)
        f.objects.push_back(
            {&o.dynamic_grids()[g], glm::inverse(w_.scene_.meshes[o.dynamic_meshes()[g]].path.transform_at(t))});
    const auto& directions = cascade_directions();
    std::copy(directions.begin(), directions.end(), f.directions.begin());
    f.cos_cone = kConeCosHalf;
    pick.occlusion = pick_pixel_occlusion(f, x, y);
    pick.has_occlusion = true;
    if (pick.occlusion.nearest_object >= 0) {
        const DynamicObjectAt& nearest = f.objects[size_t(pick.occlusion.nearest_object)];
        pick.object = *nearest.grid;
        pick.point_in_object = glm::vec3(nearest.world_to_object * glm::vec4(pick.occlusion.position, 1.0f));
    }
}

void RenderWorkerThread::run() {
    std::printf("gui: hot reload watching %s\n", shader_source_dir().c_str());
    std::fflush(stdout);  // scripted tests wait for this line before editing a shader
    last_shader_poll_ = std::chrono::steady_clock::now();
    for (;;) {
        Requests requests = take_requests();
        if (requests.stop) break;
        const bool shader_reloaded = poll_shader_reload();
        update_recording(requests, shader_reloaded);
        ensure_renderer(requests);
        if (requests.render || requests.refresh) {
            const auto begin = std::chrono::steady_clock::now();
            render_frame(requests.render);
            report_frame(begin);
        }
        if (requests.volume) take_volume_snapshots(*requests.volume);
        if (requests.pick) take_pick(requests.pick->first, requests.pick->second);
        if (requests.roofline) take_roofline();
    }
    end_recording("the window closed");
    renderer_.reset();
}

// The micro-passes, then one frame of the renderer with its counting variants (not reported:
// its timings would be the counting pipelines').
void RenderWorkerThread::take_roofline() {
    if (!renderer_ || !renderer_->cascades()) return;
    renderer_->finish();
    const Roofline roof = measure_roofline(*w_.ctx(), renderer_->cascades()->config(), RooflineSettings{});
    auto report = std::make_shared<RooflineReport>();
    report->samples_per_s = roof.samples_per_s;
    report->bytes_per_s = roof.bytes_per_s;
    report->volume = roof.volume;
    renderer_->set_fetch_counting(true);
    const std::map<std::string, uint64_t> before = renderer_->read_fetch_counts();
    renderer_->render_frame(time_s_);
    renderer_->finish();
    const std::map<std::string, uint64_t> after = renderer_->read_fetch_counts();
    renderer_->set_fetch_counting(false);
    report->frame = renderer_->graph().frames_submitted();
    for (const auto& [name, n] : after) report->samples[name] = n - before.at(name);
    std::lock_guard lock(w_.mutex_);
    w_.roofline_ = std::move(report);
}

void RenderWorker::run() { RenderWorkerThread(*this).run(); }

}  // namespace cs
