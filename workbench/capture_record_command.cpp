// `conescope record`: renders a session headless and writes every frame's inputs and outputs
// to a capture (capture_commands.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "captures/capture_file.h"
#include "core/frame/renderer.h"
#include "workbench/camera_path.h"
#include "workbench/capture_command_common.h"
#include "workbench/capture_commands.h"
#include "workbench/capture_session.h"
#include "workbench/progress_line.h"

namespace cs {

namespace fs = std::filesystem;

namespace {

const std::string kCommand = "record";

int fail(const std::string& message, int code = 2) { return fail_capture_command(kCommand, message, code); }

// "FRAME:name=value" -> (frame, name, value).
struct ParamChange {
    int frame;
    std::string name, value;
};

Result<ParamChange> parse_set_at(const std::string& text, int frames) {
    const std::string where = "--set-at " + text;
    const size_t colon = text.find(':');
    const size_t eq = text.find('=', colon == std::string::npos ? 0 : colon);
    if (colon == std::string::npos || eq == std::string::npos || colon == 0 || eq == colon + 1)
        return make_error(where + ": expected FRAME:name=value, e.g. 8:trace.scale=2");
    int frame = -1;
    try {
        size_t used = 0;
        frame = std::stoi(text.substr(0, colon), &used);
        if (used != colon) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
        return make_error(where + ": '" + text.substr(0, colon) + "' is not a frame number");
    }
    if (frame < 0 || frame >= frames)
        return make_error(where + ": frame " + std::to_string(frame) + " is outside the recording's frames 0.." +
                          std::to_string(frames - 1));
    return ParamChange{frame, text.substr(colon + 1, eq - colon - 1), text.substr(eq + 1)};
}

// The checks the options alone decide, before a device is opened; fills `changes` from
// --set-at. 0 when they pass, else the exit code.
int check_record_options(const RecordOptions& o, std::vector<ParamChange>& changes) {
    if (o.output.empty()) return fail("-o FILE: the capture file to write is required");
    for (const auto& s : o.store)
        if (s != "final" && s != "passes" && s != "none") return fail("--store " + s + ": expected final, passes or none");
    if (!(o.tolerance >= 0 && o.tolerance < 1e6)) return fail("--tolerance: expected a relative RMSE >= 0");
    const fs::path out_path(o.output);
    const fs::path parent = out_path.parent_path().empty() ? fs::path(".") : out_path.parent_path();
    std::error_code ec;
    if (!fs::is_directory(parent, ec)) return fail("-o " + o.output + ": directory " + parent.string() + " does not exist");
    if (fs::exists(out_path, ec)) {
        if (!o.session.force) return fail("-o " + o.output + ": file exists; pass --force to overwrite it");
        if (fs::is_directory(out_path, ec)) return fail("-o " + o.output + ": is a directory");
    }
    for (const auto& text : o.set_at) {
        auto change = parse_set_at(text, o.session.frames);
        if (!change) return fail(change.error().message);
        changes.push_back(*change);
    }
    for (int f : o.cascade_frames)
        if (f < 0 || f >= o.session.frames)
            return fail("--cascade-frames " + std::to_string(f) + ": outside the recording's frames 0.." +
                        std::to_string(o.session.frames - 1));
    return 0;
}

// What of each frame goes into the file besides its hashes (--store, --cascades, --cascade-frames).
struct StoreChoice {
    bool final = false, passes = false;
    std::set<int> cascade_frames;  // the frames whose cascade textures are stored
};

StoreChoice store_choice_of(const RecordOptions& o) {
    StoreChoice c;
    c.final = std::find(o.store.begin(), o.store.end(), "final") != o.store.end();
    c.passes = std::find(o.store.begin(), o.store.end(), "passes") != o.store.end();
    c.cascade_frames.insert(o.cascade_frames.begin(), o.cascade_frames.end());
    if (!o.cascades.empty() && c.cascade_frames.empty()) c.cascade_frames.insert(o.session.frames - 1);
    return c;
}

std::vector<ImageSnapshot> stored_images(const RenderedFrame& rendered, const StoreChoice& store) {
    std::vector<ImageSnapshot> images;
    for (auto& [name, image] : rendered.images)
        if ((store.final && (name == "final" || name == "final-ldr")) || (store.passes && name.rfind("pass/", 0) == 0))
            images.push_back(image);
    return images;
}

// --cascades names textures the renderer has (or "all"). 0 when it does, else the exit code.
int check_cascade_names(const RecordOptions& o, const Session& session, Renderer& renderer) {
    if (o.cascades.empty()) return 0;
    if (int code = require_cascades(session, kCommand, "no cascade textures to store")) return code;
    const auto known = cascade_texture_names(renderer);
    for (const auto& name : o.cascades)
        if (name != "all" && std::find(known.begin(), known.end(), name) == known.end()) {
            std::string list;
            for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
            return fail("--cascades " + name + ": unknown texture (known: " + list + ", all)");
        }
    return 0;
}

// Frame f's inputs: its time, its camera and the --set-at changes applied before it.
CaptureFrame frame_inputs(int f, const std::vector<Camera>& cameras, const std::vector<ParamChange>& changes) {
    CaptureFrame inputs;
    inputs.frame = uint32_t(f);
    inputs.t_seconds = f * kFrameSeconds;
    inputs.camera = cameras[size_t(f)];
    for (const auto& c : changes)
        if (c.frame == f) inputs.param_changes[c.name] = c.value;
    return inputs;
}

// Renders every frame and writes it, with what `store` asks for, to a new capture with `header`.
int record_frames(const RecordOptions& o, Session& session, const CaptureHeader& header, const std::vector<Camera>& cameras,
                  const std::vector<ParamChange>& changes) {
    Context& ctx = *session.ctx;
    const StoreChoice store = store_choice_of(o);
    CaptureRenderer cr;
    auto new_renderer = [&](uint32_t first_frame) {
        cr.renderer.reset();  // one renderer's GPU memory at a time
        cr.renderer = std::make_unique<Renderer>(ctx, session.scene, session.params, session.size.width, session.size.height);
        cr.first_frame = first_frame;
    };
    new_renderer(0);
    if (int code = check_cascade_names(o, session, *cr.renderer)) return code;
    std::error_code ec;
    if (o.session.force && fs::exists(o.output, ec)) {
        // Asked to overwrite: the old capture and any journal it left go.
        for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(o.output + suffix, ec);
    }
    auto writer = CaptureWriter::create(o.output, header);
    if (!writer) return fail(writer.error().message);
    std::printf("recording %d frames to %s\n", o.session.frames, o.output.c_str());
    const auto started = std::chrono::steady_clock::now();
    for (int f = 0; f < o.session.frames; ++f) {
        const CaptureFrame inputs = frame_inputs(f, cameras, changes);
        auto rebuild = apply_param_changes(session.params, inputs);
        if (!rebuild) return fail(rebuild.error().message);
        if (*rebuild) {
            std::printf("  frame %d: a parameter that is not live changed: new renderer\n", f);
            new_renderer(uint32_t(f));
        }
        auto rendered = render_frame_for_capture(cr, inputs, true);
        if (!rendered) return fail(rendered.error().message);
        const std::vector<ImageSnapshot> images = stored_images(*rendered, store);
        std::vector<CaptureVolume> volumes;
        if (store.cascade_frames.count(f)) {
            auto v = cascade_volumes(*cr.renderer, o.cascades);
            if (!v) return fail(v.error().message);
            volumes = std::move(*v);
        }
        // A write that fails now (a full disk) is trouble on the way, not bad input: exit 1;
        // the frames before it are in the file.
        if (auto s = writer.value()->write_frame(rendered->frame, images, volumes); !s) return fail(s.error().message, 1);
        std::printf("  frame %d/%d: %.1f ms, %zu outputs hashed, %zu images and %zu volumes stored%s\n", f + 1,
                    o.session.frames, rendered->frame.cpu_frame_ms, rendered->frame.outputs.size(), images.size(),
                    volumes.size(), time_left(started, f + 1, o.session.frames).c_str());
        std::fflush(stdout);
    }
    if (auto s = writer.value()->finish(utc_now_iso8601()); !s) return fail(s.error().message, 1);
    return 0;
}

}  // namespace

int record_command(const RecordOptions& o) {
    std::vector<ParamChange> changes;
    if (int code = check_record_options(o, changes)) return code;

    Session session;
    if (int code = open_session(o.session, kCommand, session)) return code;
    // Parameter changes are checked against a copy before anything is written.
    {
        ParamRegistry probe = session.params;
        for (const auto& c : changes)
            if (auto s = probe.set(c.name, c.value); !s) return fail("--set-at " + s.error().message);
    }
    auto cameras = camera_path(o.camera_path, session.scene.camera, o.session.frames, kFrameSeconds);
    if (!cameras) return fail(cameras.error().message);
    Context& ctx = *session.ctx;

    // A scene file is always embedded (files change and move); a built-in scene is named.
    const bool builtin = is_builtin_scene_name(o.session.scene);
    const CaptureHeader header =
        make_capture_header(ctx, session.scene, capture_scene_source(o.session.scene), !builtin || o.embed_scene, session.params,
                            session.size.width, session.size.height, uint32_t(o.session.frames), o.camera_path, o.tolerance);
    if (int code = record_frames(o, session, header, *cameras, changes)) return code;

    std::error_code ec;
    std::printf("wrote %s (%ju bytes)\n", o.output.c_str(), uintmax_t(fs::file_size(o.output, ec)));
    if (ctx.validation_error_count() > 0)
        return fail(std::to_string(ctx.validation_error_count()) + " Vulkan validation error(s), printed above", 1);
    return 0;
}

}  // namespace cs
