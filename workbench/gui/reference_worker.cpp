#include "workbench/gui/reference_worker.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>


namespace cs {

namespace {

bool same_camera(const Camera& a, const Camera& b) {
    return a.eye == b.eye && a.target == b.target && a.up == b.up && a.fov_y_deg == b.fov_y_deg &&
           a.near_m == b.near_m && a.far_m == b.far_m;
}

}  // namespace

ReferenceWorker::ReferenceWorker(Scene scene, uint32_t spp_target)
    : scene_(std::move(scene)), spp_target_(spp_target), thread_([this] { run(); }) {}

ReferenceWorker::~ReferenceWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
        cancel_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

bool ReferenceWorker::matches(const ReferenceView& v, const Camera& camera, uint32_t width, uint32_t height) {
    return v.width == width && v.height == height && same_camera(v.camera, camera);
}

void ReferenceWorker::request(const Camera& camera, uint32_t width, uint32_t height, double time_s, bool active) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool changed = !wanted_ || !matches(*wanted_, camera, width, height);
    if (changed) {
        ReferenceView v;
        v.camera = camera;
        v.width = width;
        v.height = height;
        v.time_s = time_s;
        wanted_ = v;
        cancel_ = true;  // the render in progress is for another view
    }
    if (active != active_ || changed) {
        if (!active) cancel_ = true;  // no view needs it: stop (it starts over when one does)
        active_ = active;
        wake_.notify_all();
    }
}

std::shared_ptr<const ReferenceView> ReferenceWorker::latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
}

std::string ReferenceWorker::error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
}

void ReferenceWorker::run() {
    // The lowest priority for this thread alone (Linux: a thread is a schedulable task).
    setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), 19);
    std::optional<ReferenceView> done_for;  // the view the last finished (or cancelled) render was for
    double built_time = -1.0;
    std::unique_ptr<ReferenceScene> built;
    for (;;) {
        ReferenceView want;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] {
                return stop_ || (active_ && wanted_ &&
                                 !(done_for && matches(*done_for, wanted_->camera, wanted_->width, wanted_->height)));
            });
            if (stop_) return;
            want = *wanted_;
            cancel_ = false;
        }
        if (!built || built_time != want.time_s) {
            auto b = ReferenceScene::build(scene_, want.time_s);
            if (!b) {
                std::lock_guard<std::mutex> lock(mutex_);
                error_ = b.error().message;
                done_for = want;
                continue;
            }
            built = std::move(b).value();
            built_time = want.time_s;
        }
        ReferenceSettings settings;
        settings.width = want.width;
        settings.height = want.height;
        settings.spp = spp_target_;
        settings.camera = want.camera;
        settings.time_seconds = want.time_s;
        settings.threads = 1;
        ReferenceAccumulator acc(want.width, want.height);
        ReferenceRenderer renderer(*built, settings);
        auto publish = [&](const ReferenceAccumulator& a, const ReferenceStats& stats) {
            auto view = std::make_shared<ReferenceView>(want);
            view->spp = stats.spp;
            view->spp_target = spp_target_;
            view->seconds = stats.seconds;
            view->rays_per_second = stats.rays_per_second();
            view->final = a.mean(ReferenceStage::Final);
            view->final_stderr = a.standard_error(ReferenceStage::Final);
            view->irradiance = a.mean(ReferenceStage::Irradiance);
            view->irradiance_stderr = a.standard_error(ReferenceStage::Irradiance);
            std::lock_guard<std::mutex> lock(mutex_);
            latest_ = std::move(view);
        };
        renderer.render(acc, publish, {}, 1.0, &cancel_);
        std::lock_guard<std::mutex> lock(mutex_);
        // Finished, or cancelled for another view: either way this one needs no more work
        // unless it is asked for again (then it starts over).
        done_for = cancel_ ? std::optional<ReferenceView>() : std::optional<ReferenceView>(want);
    }
}

}  // namespace cs
