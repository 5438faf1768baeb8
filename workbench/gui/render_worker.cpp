#include "workbench/gui/render_worker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/cascades/cascades.h"
#include "core/frame/renderer.h"
#include "core/output/image_writer.h"
#include "core/passes/screen_diffuse.h"
#include "core/snapshot.h"
#include "views/view.h"
#include "core/vk/shader_compiler.h"
#include "workbench/capture_session.h"
#include "workbench/session.h"
#include "workbench/shader_watcher.h"

namespace cs {

const std::vector<ViewportView>& viewport_views() {
    static const std::vector<ViewportView> views = {
        {"final", "tonemapped final image (pass tonemap)"},
        {"albedo", "G-buffer diffuse reflectance"},
        {"normal", "G-buffer world normal, xyz * 0.5 + 0.5"},
        {"depth", "G-buffer view distance, near bright, log scale"},
        {"emission", "G-buffer emitted radiance"},
        {"direct", "unshadowed direct light only: the final image with view.shading=preview-direct"},
        {"irradiance", "cone-traced irradiance (16 cones + sun), upscaled to full resolution; auto-exposed"},
        {"irradiance-low", "screen-trace output at 1/trace.scale resolution; auto-exposed"},
        {"bounce-1", "the first bounce alone: irradiance the cones gather from Direct Light (trace.debug_light=direct, "
                     "no sun or sky); auto-exposed"},
        {"bounce-2", "the second bounce alone: irradiance the cones gather from Bounce Light (trace.debug_light=bounce); "
                     "auto-exposed"},
        {"fail-mask", "upscale fail cases, traced again at full resolution (pass fail-trace)"},
        {"start-level", "the cascade level each pixel's cones start in (P17), level colours"},
        {"reference", "the Embree path-traced reference of this camera (progressive, lowest priority; restarts when the "
                      "camera or size changes), through the same tone curve"},
        {"error", "the final image against the reference: signed relative error of luminance, blue -100 %, white 0, "
                  "red +100 %"},
    };
    return views;
}

bool is_viewport_view(const std::string& name) {
    for (const auto& v : viewport_views())
        if (name == v.name) return true;
    return false;
}

namespace {

bool needs_rebuild(const ParamRegistry& now, const ParamRegistry& next) {
    for (const auto& name : next.names()) {
        if (next.spec(name).live) continue;
        if (now.value_text(name) != next.value_text(name)) return true;
    }
    return false;
}

// Irradiance is W/m^2, far above display range under a sun: scale so the 95th percentile of the
// luminance of pixels with geometry (alpha 1) shows at 0.8.
std::vector<uint8_t> auto_exposed_rgba(ImageSnapshot image) {
    std::vector<float> luminance;
    for (size_t i = 0; i + 3 < image.pixels.size(); i += 4)
        if (image.pixels[i + 3] > 0.0f)
            luminance.push_back(0.2126f * image.pixels[i] + 0.7152f * image.pixels[i + 1] + 0.0722f * image.pixels[i + 2]);
    if (!luminance.empty()) {
        auto p95 = luminance.begin() + long(luminance.size() * 95 / 100);
        std::nth_element(luminance.begin(), p95, luminance.end());
        const float scale = *p95 > 0.0f ? 0.8f / *p95 : 1.0f;
        for (size_t i = 0; i + 3 < image.pixels.size(); i += 4)
            for (size_t c = 0; c < 3; ++c) image.pixels[i + c] *= scale;
    }
    return display_rgba8(image);
}

std::vector<uint8_t> normal_rgba(const ImageSnapshot& n) {
    std::vector<uint8_t> out(size_t(n.width) * n.height * 4, 255);
    for (size_t i = 0; i < size_t(n.width) * n.height; ++i) {
        const bool geometry = n.pixels[i * 4 + 3] != 0.0f;
        for (int c = 0; c < 3; ++c)
            out[i * 4 + size_t(c)] = geometry ? uint8_t(std::clamp(n.pixels[i * 4 + size_t(c)] * 0.5f + 0.5f, 0.0f, 1.0f) * 255.0f) : 0;
    }
    return out;
}

std::vector<uint8_t> depth_rgba(const ImageSnapshot& d, const Camera& camera) {
    std::vector<uint8_t> out(size_t(d.width) * d.height * 4, 255);
    const float n = camera.near_m, f = camera.far_m;
    for (size_t i = 0; i < size_t(d.width) * d.height; ++i) {
        const float z = d.pixels[i];
        uint8_t v = 0;
        if (z < 1.0f) {
            const float distance = f * n / (f - z * (f - n));  // inverse of perspectiveRH_ZO's depth
            v = uint8_t(std::clamp(1.0f - std::log2(1.0f + distance) / std::log2(1.0f + f), 0.0f, 1.0f) * 255.0f);
        }
        out[i * 4] = out[i * 4 + 1] = out[i * 4 + 2] = v;
    }
    return out;
}

std::vector<uint8_t> start_level_rgba(const ImageSnapshot& depth, const ImageSnapshot& normal,
                                      const glm::mat4& inv_view_proj, const CascadePlacement& placement) {
    std::vector<uint8_t> out(size_t(depth.width) * depth.height * 4, 255);
    for (uint32_t y = 0; y < depth.height; ++y)
        for (uint32_t x = 0; x < depth.width; ++x) {
            const size_t i = size_t(y) * depth.width + x;
            double rgb[3] = {0, 0, 0};
            if (normal.pixels[i * 4 + 3] != 0.0f) {
                const glm::vec3 p = world_position_of_pixel(inv_view_proj, x, y, depth.width, depth.height, depth.pixels[i]);
                const int level = start_level_for(placement, p);
                if (level >= 0) level_colour(level, rgb);
            }
            for (int c = 0; c < 3; ++c) out[i * 4 + size_t(c)] = uint8_t(rgb[c] * 255.0);
        }
    return out;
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

void RenderWorker::request_cascade_volume(const std::string& texture) {
    {
        std::lock_guard lock(mutex_);
        volume_request_ = texture;
    }
    wake_.notify_all();
}

std::shared_ptr<const CascadeVolume> RenderWorker::cascade_volume() const {
    std::lock_guard lock(mutex_);
    return volume_;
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

void RenderWorker::run() {
    // The renderer keeps a reference to `params`: it lives as long as the loop.
    ParamRegistry params;
    WorkerControls controls;
    uint64_t applied_generation = 0;
    std::unique_ptr<Renderer> renderer;
    double time_s = 0.0;
    uint64_t frames_total = 0;
    auto set_error = [&](const std::string& e) {
        std::lock_guard lock(mutex_);
        error_ = e;
    };
    // Recording (the Record button): the capture, its next frame number, the capture frame the
    // current renderer started at, and the parameters as the last recorded frame had them.
    std::unique_ptr<CaptureWriter> capture;
    uint32_t capture_frame = 0, renderer_first_frame = 0;
    ParamRegistry recorded_params;
    auto end_recording = [&](const std::string& why) {
        if (!capture) return;
        Status finished = capture->finish(utc_now_iso8601());
        capture.reset();
        std::lock_guard lock(mutex_);
        recording_.active = false;
        recording_.message = !finished ? finished.error().message
                                       : "recorded " + std::to_string(capture_frame) + " frame(s) to " + recording_.path +
                                             (why.empty() ? "" : " (" + why + ")");
    };
    ShaderWatcher shaders(shader_source_dir());
    std::printf("gui: hot reload watching %s\n", shader_source_dir().c_str());
    std::fflush(stdout);  // scripted tests wait for this line before editing a shader
    auto last_shader_poll = std::chrono::steady_clock::now();

    for (;;) {
        bool render = false;
        bool refresh = false;  // controls changed: show them even while paused
        std::optional<std::string> volume_request, record_request;
        bool stop_record = false;
        bool size_changed = false;
        std::optional<std::pair<uint32_t, uint32_t>> pick_request;
        {
            std::unique_lock lock(mutex_);
            wake_.wait_for(lock, std::chrono::milliseconds(50), [&] {
                const bool more = pending_.max_frames == 0 || frames_total < pending_.max_frames;
                return stop_ || pending_generation_ != applied_generation || (more && (!pending_.paused || steps_ > 0)) ||
                       volume_request_ || pick_request_ || record_request_ || stop_record_request_;
            });
            if (stop_) break;
            if (pending_generation_ != applied_generation) {
                size_changed = pending_.width != controls.width || pending_.height != controls.height;
                const bool rebuild = !renderer || size_changed || needs_rebuild(params, pending_.params);
                controls = pending_;
                refresh = true;
                applied_generation = pending_generation_;
                if (rebuild && renderer) {
                    renderer.reset();  // its destructor waits for the device
                }
                params = controls.params;
                // "direct" is the final image of the preview-direct debug shading.
                if (controls.view == "direct") (void)params.set("view.shading", "preview-direct");
                // The bounce views are the irradiance gathered from one light texture (trace.debug_light).
                if (controls.view == "bounce-1") (void)params.set("trace.debug_light", "direct");
                if (controls.view == "bounce-2") (void)params.set("trace.debug_light", "bounce");
            }
            render = (!controls.paused || steps_ > 0) && (controls.max_frames == 0 || frames_total < controls.max_frames);
            if (steps_ > 0 && controls.paused) --steps_;
            volume_request = volume_request_;
            volume_request_.reset();
            record_request = record_request_;
            record_request_.reset();
            stop_record = stop_record_request_;
            stop_record_request_ = false;
            pick_request = pick_request_;
            pick_request_.reset();
        }
        bool shader_reloaded = false;
        // Hot reload: a saved shader that compiles gives a new renderer (its pipelines are made
        // from the new SPIR-V; the cascades refill); one that does not leaves this one running.
        if (std::chrono::steady_clock::now() - last_shader_poll > std::chrono::milliseconds(500)) {
            last_shader_poll = std::chrono::steady_clock::now();
            if (auto reload = shaders.poll()) {
                std::lock_guard lock(mutex_);
                shader_error_ = reload->error;
                if (reload->error.empty() && !reload->compiled.empty()) {
                    shader_status_ = "reloaded " + std::to_string(reload->compiled.size()) + " shader(s): " +
                                     reload->compiled.front() + (reload->compiled.size() > 1 ? ", ..." : "");
                    renderer.reset();
                    shader_reloaded = true;
                }
            }
        }
        if (capture && (stop_record || size_changed || shader_reloaded))
            end_recording(stop_record ? "" : size_changed ? "stopped: the render size changed" : "stopped: a shader was reloaded");
        if (record_request) {
            end_recording("");
            std::error_code ec;
            if (std::filesystem::exists(*record_request, ec)) {
                std::lock_guard lock(mutex_);
                recording_ = {false, *record_request, 0, *record_request + ": file exists; choose another name"};
            } else {
                // The default path is under out/; make the folder rather than refuse the click.
                if (const auto dir = std::filesystem::path(*record_request).parent_path(); !dir.empty())
                    std::filesystem::create_directories(dir, ec);
                const bool builtin = scene_source_.rfind("builtin:", 0) == 0;
                auto writer = CaptureWriter::create(
                    *record_request, make_capture_header(*ctx_, scene_, scene_source_, !builtin, params, controls.width,
                                                         controls.height, 0, "gui", 0.02));
                std::lock_guard lock(mutex_);
                if (!writer) {
                    recording_ = {false, *record_request, 0, writer.error().message};
                } else {
                    capture = std::move(*writer);
                    capture_frame = 0;
                    recorded_params = params;
                    renderer.reset();  // frame 0 of the capture is a fresh renderer's frame 0
                    recording_ = {true, *record_request, 0, "recording to " + *record_request};
                }
            }
        }
        if (!renderer) {
            renderer = std::make_unique<Renderer>(*ctx_, scene_, params, controls.width, controls.height);
            time_s = 0.0;
            render = true;  // a new renderer has no frame to show
            renderer_first_frame = capture_frame;
        }
        renderer->camera() = controls.camera;

        if (render || refresh) {
            const auto begin = std::chrono::steady_clock::now();
            if (render && capture) {
                // Recorded: the frame with its inputs, read back in full, one transaction.
                CaptureFrame inputs;
                inputs.frame = capture_frame;
                inputs.t_seconds = time_s;
                inputs.camera = controls.camera;
                inputs.param_changes = param_differences(recorded_params, params);
                recorded_params = params;
                auto rendered = render_frame_for_capture(*renderer, renderer_first_frame, inputs, true);
                Status written = rendered ? Status(ok_status()) : Status(rendered.error());
                if (rendered) {
                    std::vector<ImageSnapshot> images;
                    for (const char* name : {"final", "final-ldr"}) images.push_back(rendered->images.at(name));
                    written = capture->write_frame(rendered->frame, images, {});
                }
                if (!written) {
                    end_recording("stopped: " + written.error().message);
                } else {
                    ++capture_frame;
                    std::lock_guard lock(mutex_);
                    recording_.frames = capture_frame;
                }
                ++frames_total;
                time_s += kFrameSeconds;
            } else if (render) {
                renderer->render_frame(time_s);
                renderer->finish();  // the readback below needs the frame done
                ++frames_total;
                time_s += kFrameSeconds;
            }
            auto report = std::make_shared<FrameReport>();
            report->frame = renderer->graph().frames_submitted();
            report->frames_total = frames_total;
            report->scene_time_s = time_s - kFrameSeconds;
            report->width = renderer->width();
            report->height = renderer->height();
            report->view = controls.view;
            const std::string& v = controls.view;
            ScreenDiffuse* sd = renderer->screen_diffuse();
            if (v == "albedo") report->rgba = display_rgba8(snapshot_image(renderer->gbuffer().albedo));
            else if (v == "emission") report->rgba = display_rgba8(snapshot_image(renderer->gbuffer().emission));
            else if (v == "normal") report->rgba = normal_rgba(snapshot_image(renderer->gbuffer().normal));
            else if (v == "depth") report->rgba = depth_rgba(snapshot_image(renderer->gbuffer().depth), controls.camera);
            else if ((v == "irradiance" || v == "bounce-1" || v == "bounce-2") && sd)
                report->rgba = auto_exposed_rgba(snapshot_image(sd->irradiance()));
            else if (v == "fail-mask" && sd) report->rgba = display_rgba8(snapshot_image(sd->fail_mask()));
            else if (v == "start-level" && renderer->cascades())
                report->rgba = start_level_rgba(snapshot_image(renderer->gbuffer().depth),
                                                snapshot_image(renderer->gbuffer().normal),
                                                renderer->frame_constants(time_s, 0).inv_view_proj,
                                                CascadePlacement::from(renderer->cascades()->constants()));
            if (v == "irradiance-low" && sd) {
                ImageSnapshot low = snapshot_image(sd->low_irradiance());
                report->rgba = auto_exposed_rgba(low);
                report->width = low.width;
                report->height = low.height;
            }
            report->camera = controls.camera;
            if (v == "reference" || v == "error") {
                report->final_linear = snapshot_image(renderer->radiance());
                if (sd) report->irradiance_linear = snapshot_image(sd->irradiance());
            }
            if (report->rgba.empty()) {  // final, direct, reference, error, or a view this configuration lacks
                if (v != "final" && v != "direct" && v != "reference" && v != "error") set_error("view " + v + ": needs the cascades (cascades.enabled=true)");
                report->rgba = display_rgba8(snapshot_image(renderer->ldr()));
            }
            PassGraph& graph = renderer->graph();
            for (uint32_t i = 0; i < graph.passes().size(); ++i) {
                PassTiming t;
                t.name = graph.passes()[i].name;
                t.group = graph.passes()[i].group;
                t.gpu = graph.gpu_ms(i).stats();
                t.cpu = graph.cpu_ms(i).stats();
                std::vector<double> h = graph.gpu_ms(i).ordered();
                const size_t keep = std::min<size_t>(h.size(), 120);
                t.gpu_history.assign(h.end() - long(keep), h.end());
                report->passes.push_back(std::move(t));
            }
            const auto& records = graph.frame_records();
            for (size_t f = records.size() > 120 ? records.size() - 120 : 0; f < records.size(); ++f) {
                double ns = 0.0;
                for (const PassEvent& e : records[f].events) ns += e.gpu_end_ns - e.gpu_begin_ns;
                report->frame_gpu_ms.push_back(float(ns * 1e-6));
            }
            report->memory = ctx_->memory().snapshot();
            report->memory_total = ctx_->memory().total();
            if (Cascades* c = renderer->cascades()) {
                report->updated_levels = c->updated_levels();
                report->level_bounds = level_bounds_of(*c);
            }
            report->validation_errors = ctx_->validation_error_count();
            report->worker_ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
            std::lock_guard lock(mutex_);
            latest_ = std::move(report);
        }

        Cascades* cascades = renderer->cascades();
        if (volume_request) {
            if (!cascades) {
                set_error("cascades view: the cascades are off (cascades.enabled=false)");
            } else {
                auto volume = std::make_shared<CascadeVolume>();
                for (auto& [name, image] : cascades->textures().inspectable())
                    if (name == *volume_request) {
                        volume->texture = name;
                        volume->volume = snapshot_volume(*image);
                    }
                volume->resolution = cascades->config().resolution;
                volume->slots = volume->resolution > 0 ? int(volume->volume.width) / volume->resolution : 0;
                volume->levels = level_bounds_of(*cascades);
                volume->updated_levels = cascades->updated_levels();
                volume->frame = renderer->graph().frames_submitted();
                std::lock_guard lock(mutex_);
                volume_ = std::move(volume);
            }
        }
        if (pick_request) {
            if (!cascades) {
                set_error("cone view: the cascades are off (cascades.enabled=false)");
            } else {
                auto pick = std::make_shared<ConePick>();
                pick->placement = CascadePlacement::from(cascades->constants());
                const VolumeSnapshot precombined = snapshot_volume(cascades->textures().precombined);
                const VolumeSnapshot far = snapshot_volume(cascades->textures().far);
                ConeTraceSettings settings;
                settings.bias_voxels = float(params.get_float("trace.bias"));
                settings.near_far = params.get_bool("trace.near_far");
                pick->cones = pick_pixel_cones(pick->placement, settings, snapshot_image(renderer->gbuffer().depth),
                                               snapshot_image(renderer->gbuffer().normal),
                                               renderer->frame_constants(time_s, 0).inv_view_proj, pick_request->first,
                                               pick_request->second, &precombined, &far, scene_.sky.radiance);
                std::lock_guard lock(mutex_);
                pick_ = std::move(pick);
            }
        }
    }
    end_recording("the window closed");
    renderer.reset();
}

}  // namespace cs
