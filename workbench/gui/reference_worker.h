// The workbench's `reference` and `error` views: the Embree reference of what the viewport
// shows, path-traced progressively on a thread of its own at the lowest CPU priority (nice 19,
// one tracing thread), so the GI worker and the UI keep the cores they need. It restarts when
// the camera or the render size changes, and runs only while a view needs it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "core/reference/path_tracer.h"
#include "core/scene/scene.h"
#include "core/snapshot.h"

namespace cs {

struct ReferenceView {
    Camera camera;
    uint32_t width = 0, height = 0;
    double time_s = 0.0;  // scene time when this reference started (moving things stay there)
    uint32_t spp = 0, spp_target = 0;
    double seconds = 0.0, rays_per_second = 0.0;
    ImageSnapshot final, final_stderr, irradiance, irradiance_stderr;  // RGBA float, a = coverage (means)
};

class ReferenceWorker {
public:
    explicit ReferenceWorker(Scene scene, uint32_t spp_target = 1024);
    ~ReferenceWorker();

    // What the viewport shows now; a different camera or size restarts the reference (at the
    // scene time given). `active` false pauses it (no view needs it).
    void request(const Camera& camera, uint32_t width, uint32_t height, double time_s, bool active);
    // The latest whole pass (null before the first), and whether it is for `camera` and size.
    std::shared_ptr<const ReferenceView> latest() const;
    static bool matches(const ReferenceView& view, const Camera& camera, uint32_t width, uint32_t height);
    std::string error() const;

private:
    void run();

    Scene scene_;
    uint32_t spp_target_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<ReferenceView> wanted_;  // camera, size, time of the render wanted
    bool active_ = false, stop_ = false;
    std::atomic<bool> cancel_{false};
    std::shared_ptr<const ReferenceView> latest_;
    std::string error_;
    std::thread thread_;
};

}  // namespace cs
