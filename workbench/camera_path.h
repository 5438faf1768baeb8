// Camera paths for `record`: where the camera is on each frame, as a pure function of the
// frame number, so a recording's camera is reproducible from its flags (and is stored in the
// capture anyway).
//   static  the scene's camera on every frame
//   orbit   circles the scene camera's target at its distance and height, one turn per 12 s
//   walk    walks the scene camera forward (horizontally, towards the target) at 1.4 m/s
//   FILE    a JSON file {"frames": [{"eye": [x,y,z], "target": [x,y,z], "fov_y_deg": 60}, ...]},
//           one entry per frame (fov optional)
#pragma once

#include <string>
#include <vector>

#include "core/result.h"
#include "core/scene/scene.h"

namespace cs {

// Cameras for frames 0..frames-1 at `frame_seconds` apart, starting from `base`. Errors name
// --camera-path and, for a file, the file and the entry.
Result<std::vector<Camera>> camera_path(const std::string& spec, const Camera& base, int frames, double frame_seconds);

}  // namespace cs
