// What `run`, `export` (and later `bench`, `record`) share: the flags that pick a scene, a
// camera, parameters, a size, an output directory and a device, checked in that order before
// the device starts, and the opened session they give.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/scene/scene.h"
#include "core/vk/context.h"
#include "workbench/cli_values.h"

namespace CLI {
class App;
}

namespace cs {

struct SessionOptions {
    std::string scene = "demo";
    int frames = 16;
    std::string size = "640x360";
    std::optional<std::string> eye, target;
    std::optional<double> fov_deg;
    std::vector<std::string> sets;  // name=value
    std::string out = "out/run";  // empty: the command writes no output directory (no --out flag)
    int device = -1;
    bool validate = false;
    bool force = false;
    bool frame_count_used = true;  // false: the command renders until closed (an interactive gui)
    // Parameters a command has beside the renderer's (e.g. `bench`'s roofline.*), declared
    // before the scene's and --set's values are applied, so --set checks them the same way.
    std::function<void(ParamRegistry&)> declare_more_params;
};

// Adds the shared flags to a subcommand (set `options.out` and `frames` defaults first).
void add_session_flags(CLI::App& command, SessionOptions& options);

struct Session {
    Scene scene;
    ParamRegistry params;
    Size2D size;
    std::unique_ptr<Context> ctx;
};

// Loads a scene by name or path and applies the --eye, --target and --fov flags to its camera;
// errors name the flag or the file.
Status load_scene_with_camera(const std::string& name, const std::optional<std::string>& eye,
                              const std::optional<std::string>& target, std::optional<double> fov_deg, Scene& scene);

// Checks every flag, loads the scene, applies its params then --set, prepares the output
// directory and opens the device. Returns 0 and fills `session`, or the exit code (2: bad
// input, 1: no usable device) after printing "conescope <command>: <what is wrong>".
int open_session(const SessionOptions& options, const std::string& command, Session& session);

// Refuses (exit code 2, message naming the flag) to overwrite an existing file unless --force.
int refuse_existing_file(const std::string& path, const std::string& flag, bool force, const std::string& command);
// Refuses (exit code 2) a session whose parameters turn the cascades off, for commands that need them.
int require_cascades(const Session& session, const std::string& command, const std::string& what_for);

// Seconds of scene time between two frames: runs are on a fixed 30 Hz timeline so the same
// flags give the same frames whatever the device's speed.
inline constexpr double kFrameSeconds = 1.0 / 30.0;

}  // namespace cs
