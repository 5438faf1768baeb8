// `conescope replay`: re-runs a capture's inputs; --check compares the outputs with the
// recorded ones, --update-reference re-records them on purpose (capture_commands.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "captures/capture_file.h"
#include "core/frame/renderer.h"
#include "core/output/image_writer.h"
#include "workbench/capture_command_common.h"
#include "workbench/capture_commands.h"
#include "workbench/capture_session.h"
#include "workbench/output_dir.h"
#include "workbench/progress_line.h"

namespace cs {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

const std::string kCommand = "replay";

int fail(const std::string& message, int code = 2) { return fail_capture_command(kCommand, message, code); }

bool same_device(const CaptureHeader& h, const DeviceInfo& d) {
    return h.device_name == d.name && h.driver == d.driver && h.api_version == d.api_version;
}

// One output's comparison with the recorded one.
struct OutputCheck {
    std::string name;
    bool matched = false;
    bool compared_by_metric = false;
    bool skipped = false;         // another device and no stored image: cannot be compared
    double relative_rmse = -1.0;  // when a stored image was there
    std::string note;
};

Result<OutputCheck> check_output(const CaptureReader& capture, uint32_t frame, const CaptureOutput& recorded,
                                 const RenderedFrame& replayed, bool same_dev) {
    OutputCheck c;
    c.name = recorded.name;
    auto it = replayed.images.find(recorded.name);
    auto hashed = std::find_if(replayed.frame.outputs.begin(), replayed.frame.outputs.end(),
                               [&](const CaptureOutput& o) { return o.name == recorded.name; });
    if (it == replayed.images.end() || hashed == replayed.frame.outputs.end()) {
        c.note = "not produced by this replay (the pass or image no longer exists)";
        return c;
    }
    const bool hash_equal = hashed->hash == recorded.hash;
    // The stored image (read from the file) is needed only to say by how much a hash differs,
    // or to compare by the metric on another device.
    bool have_image = false;
    if (!same_dev || !hash_equal) {
        auto stored = capture.image(frame, recorded.name);
        if (!stored) return stored.error();
        have_image = stored->has_value();
        if (have_image) c.relative_rmse = relative_rmse(it->second, **stored);
    }
    if (same_dev) {
        c.matched = hash_equal;
        if (!hash_equal)
            c.note = have_image ? "hash differs" : "hash differs (no stored image to say by how much; record with --store passes)";
        return c;
    }
    if (!have_image) {
        c.skipped = true;
        c.matched = true;
        c.note = "another device and no stored image: not compared";
        return c;
    }
    c.compared_by_metric = true;
    c.matched = c.relative_rmse <= capture.header().tolerance;
    if (!c.matched) c.note = "relative RMSE above the capture's tolerance";
    return c;
}

// "" when every capsule and moving object is where it was recorded (within 1e-5 m), else what differs.
std::string objects_difference(const std::vector<CaptureObject>& recorded, const std::vector<CaptureObject>& now) {
    if (recorded.size() != now.size())
        return std::to_string(now.size()) + " capsules and moving objects, the capture has " + std::to_string(recorded.size());
    for (size_t i = 0; i < recorded.size(); ++i) {
        const CaptureObject &a = recorded[i], &b = now[i];
        if (a.name != b.name || a.kind != b.kind || a.values.size() != b.values.size())
            return "object " + std::to_string(i) + " is " + b.kind + " '" + b.name + "', the capture has " + a.kind + " '" + a.name + "'";
        double worst = 0;
        for (size_t k = 0; k < a.values.size(); ++k) worst = std::max(worst, double(std::abs(a.values[k] - b.values[k])));
        if (worst > 1e-5) {
            char text[64];
            std::snprintf(text, sizeof text, " is off by up to %.4g m", worst);
            return b.kind + " '" + b.name + "'" + text;
        }
    }
    return "";
}

// --from and --to within the capture's frames, and --update-reference alone. 0 when they
// are, else the exit code.
int check_replay_range(const ReplayOptions& o, const CaptureReader& capture, int& from, int& to) {
    if (capture.frame_count() == 0) return fail(o.capture + ": the capture holds no complete frame");
    if (o.update_reference && (o.check || o.from || o.to))
        return fail("--update-reference re-records every frame; it cannot be combined with --check, --from or --to");
    const int last = int(capture.frame_count()) - 1;
    from = o.from.value_or(0), to = o.to.value_or(last);
    if (from < 0 || from > last) return fail("--from " + std::to_string(from) + ": the capture has frames 0.." + std::to_string(last));
    if (to < from || to > last)
        return fail("--to " + std::to_string(to) + ": expected a frame from " + std::to_string(from) + " to " + std::to_string(last));
    return 0;
}

// The recorded parameter values in a registry of this build's declarations.
Result<ParamRegistry> recorded_params(const ReplayOptions& o, const CaptureHeader& h) {
    ParamRegistry params;
    Renderer::declare_params(params);
    for (const auto& [name, value] : h.params) {
        if (!params.has(name))
            return make_error(o.capture + ": parameter '" + name + "' (recorded by conescope " + h.conescope_version +
                              ") is unknown to this conescope");
        if (auto s = params.set(name, value); !s) return make_error(o.capture + ": " + s.error().message);
    }
    return params;
}

void print_replay_plan(const ReplayOptions& o, const CaptureReader& capture, const Context& ctx, bool same_dev, int from, int to) {
    const CaptureHeader& h = capture.header();
    std::printf("capture %s: %s, %ux%u, %u frames, recorded %s on %s (%s)\n", o.capture.c_str(), h.scene_name.c_str(),
                h.width, h.height, capture.frame_count(), h.created_utc.c_str(), h.device_name.c_str(), h.driver.c_str());
    std::printf("replaying frames %d..%d on %s (%s): %s\n", from, to, ctx.info().name.c_str(), ctx.info().driver.c_str(),
                same_dev ? "same device and driver, outputs must hash equal"
                         : ("another device: outputs with stored images must be within relative RMSE " +
                            std::to_string(h.tolerance)).c_str());
    if (from > 0) std::printf("frames 0..%d run first to rebuild the temporal state (cascades), unchecked\n", from - 1);
}

// --update-reference writes the re-recorded capture beside the old one (`update_tmp`), with
// this run's provenance; it replaces the old file only once every frame is in.
Result<std::unique_ptr<CaptureWriter>> start_reference_update(const CaptureHeader& h, const Context& ctx,
                                                              const std::string& update_tmp) {
    std::error_code ec;
    fs::remove(update_tmp, ec);
    fs::remove(update_tmp + "-journal", ec);
    CaptureHeader updated = h;
    updated.conescope_version = conescope_version();
    updated.created_utc = utc_now_iso8601();
    const DeviceInfo& d = ctx.info();
    updated.device_name = d.name, updated.device_type = d.type, updated.driver = d.driver, updated.api_version = d.api_version;
    return CaptureWriter::create(update_tmp, updated);
}

// What the checked frames gave, for the timing table, the report and the verdict.
struct ReplayTally {
    std::vector<CaptureFrame> recorded_frames, replayed_frames;
    ordered_json report_frames = ordered_json::array();
    int mismatches = 0, skipped = 0, compared = 0;
};

// Frame f's outputs and moving objects against the recording: counts them in `tally`, prints
// each mismatch under --check and adds the frame to the report.
Status check_frame(const CaptureReader& capture, int f, const CaptureFrame& recorded, const RenderedFrame& rendered,
                   bool same_dev, bool print_mismatches, ReplayTally& tally) {
    ordered_json outputs = ordered_json::array();
    for (const auto& out : recorded.outputs) {
        auto checked = check_output(capture, uint32_t(f), out, rendered, same_dev);
        if (!checked) return checked.error();
        const OutputCheck& c = *checked;
        if (c.skipped) ++tally.skipped;
        else ++tally.compared;
        if (!c.matched) {
            ++tally.mismatches;
            if (print_mismatches) {
                std::printf("  MISMATCH frame %d %s: %s", f, c.name.c_str(), c.note.c_str());
                if (c.relative_rmse >= 0) std::printf(" (relative RMSE %.3g)", c.relative_rmse);
                std::printf("\n");
            }
        }
        outputs.push_back({{"name", c.name},
                           {"match", c.matched},
                           {"compared", c.skipped ? "no" : (c.compared_by_metric ? "relative-rmse" : "hash")},
                           {"relative_rmse", c.relative_rmse >= 0 ? ordered_json(c.relative_rmse) : ordered_json(nullptr)},
                           {"note", c.note}});
    }
    // The moving objects are a function of the scene and t: the same positions, or the
    // scene's animation has changed since the recording.
    const std::string objects = objects_difference(recorded.objects, rendered.frame.objects);
    if (!objects.empty()) {
        ++tally.mismatches;
        if (print_mismatches) std::printf("  MISMATCH frame %d objects: %s\n", f, objects.c_str());
    }
    tally.report_frames.push_back({{"frame", f},
                                   {"cpu_frame_ms", rendered.frame.cpu_frame_ms},
                                   {"objects_match", objects.empty()},
                                   {"outputs", outputs}});
    return ok_status();
}

// The same kinds of stored images and volumes as the reference had, from this run.
Status write_updated_frame(CaptureWriter& updater, const CaptureReader& capture, int f, const RenderedFrame& rendered,
                           Renderer& renderer) {
    std::vector<ImageSnapshot> images;
    auto names = capture.image_names(uint32_t(f));
    if (!names) return names.error();
    for (const auto& name : *names)
        if (auto it = rendered.images.find(name); it != rendered.images.end()) images.push_back(it->second);
    auto volume_names = capture.volume_names(uint32_t(f));
    if (!volume_names) return volume_names.error();
    auto volumes = cascade_volumes(renderer, *volume_names);
    if (!volumes) return volumes.error();
    return updater.write_frame(rendered.frame, images, *volumes);
}

// Frames 0..to with their recorded inputs; those before `from` only rebuild the temporal
// state. A parameter change that is not live starts a new renderer, as it did when recorded.
Status replay_frames(const ReplayOptions& o, const CaptureReader& capture, const Scene& scene, ParamRegistry& params,
                     Context& ctx, bool same_dev, int from, int to, CaptureWriter* updater, ReplayTally& tally) {
    const CaptureHeader& h = capture.header();
    CaptureRenderer cr;
    const auto started = std::chrono::steady_clock::now();
    for (int f = 0; f <= to; ++f) {
        const CaptureFrame& recorded = capture.frame(uint32_t(f));
        auto rebuild = apply_param_changes(params, recorded);
        if (!rebuild) return make_error(o.capture + ": " + rebuild.error().message);
        if (*rebuild || !cr.renderer) {
            cr.renderer.reset();
            cr.renderer = std::make_unique<Renderer>(ctx, scene, params, h.width, h.height);
            cr.first_frame = uint32_t(f);
        }
        auto rendered = render_frame_for_capture(cr, recorded, true);
        if (!rendered) return make_error(o.capture + ": " + rendered.error().message);
        if (f < from) continue;
        tally.recorded_frames.push_back(recorded);
        tally.replayed_frames.push_back(rendered->frame);
        if (updater)
            if (Status s = write_updated_frame(*updater, capture, f, *rendered, *cr.renderer); !s) return s;
        if (Status s = check_frame(capture, f, recorded, *rendered, same_dev, o.check, tally); !s) return s;
        std::printf("  frame %d (%d of %d): %.1f ms%s\n", f, f - from + 1, to - from + 1, rendered->frame.cpu_frame_ms,
                    time_left(started, f + 1, to + 1).c_str());
        std::fflush(stdout);
        if (!o.out.empty() && f == to) {
            if (auto s = write_exr(o.out + "/final.exr", rendered->images.at("final")); !s) return s;
            if (auto s = write_png(o.out + "/final.png", rendered->images.at("final-ldr")); !s) return s;
        }
    }
    return ok_status();
}

// Finishes the re-recorded capture and puts it in the old one's place (closed first).
Status replace_reference(const ReplayOptions& o, std::unique_ptr<CaptureWriter> updater, std::unique_ptr<CaptureReader>& old,
                         const std::string& update_tmp, const Context& ctx, int to) {
    if (auto s = updater->finish(utc_now_iso8601()); !s) return s;
    updater.reset();
    old.reset();  // close the old file before replacing it
    std::error_code ec;
    fs::rename(update_tmp, o.capture, ec);
    if (ec) return make_error(o.capture + ": cannot replace it with the updated reference (" + ec.message() + ")");
    std::printf("updated the reference outputs of %s: %d frames re-recorded on %s\n", o.capture.c_str(), to + 1,
                ctx.info().name.c_str());
    return ok_status();
}

Status write_replay_report(const ReplayOptions& o, const Context& ctx, bool same_dev, int from, int to,
                           const ReplayTally& tally, const ordered_json& timings) {
    ordered_json report{{"schema", "conescope-replay/1"},
                        {"capture", o.capture},
                        {"device", ctx.info().name},
                        {"driver", ctx.info().driver},
                        {"same_device", same_dev},
                        {"from", from},
                        {"to", to},
                        {"mismatches", tally.mismatches},
                        {"outputs_compared", tally.compared},
                        {"outputs_not_compared", tally.skipped},
                        {"frames", tally.report_frames},
                        {"timings", timings}};
    if (auto s = write_json_file(o.out + "/replay.json", report); !s) return s;
    std::printf("wrote %s/replay.json, final.exr, final.png\n", o.out.c_str());
    return ok_status();
}

// --check's exit code: 1 when an output differs from the capture (0 without --check).
int check_verdict(const ReplayOptions& o, const ReplayTally& tally) {
    if (!o.check) return 0;
    if (tally.mismatches > 0) {
        std::printf("check FAILED: %d of %d output(s) differ from the capture; if the change is intended, run\n"
                    "  conescope replay %s --update-reference\n",
                    tally.mismatches, tally.compared, o.capture.c_str());
        return 1;
    }
    std::printf("check passed: %d output(s) match%s\n", tally.compared,
                tally.skipped ? (", " + std::to_string(tally.skipped) + " not compared (another device, no stored image)").c_str()
                              : "");
    return 0;
}

}  // namespace

int replay_command(const ReplayOptions& o) {
    auto opened = CaptureReader::open(o.capture);
    if (!opened) return fail(opened.error().message);
    CaptureReader& capture = **opened;
    const CaptureHeader& h = capture.header();
    int from = 0, to = 0;
    if (int code = check_replay_range(o, capture, from, to)) return code;
    if (capture.recovered())
        std::printf("%s: the recording was interrupted; replaying its %u complete frame(s) (the file is left as it is)\n",
                    o.capture.c_str(), capture.frame_count());
    else if (h.finished_utc.empty())
        std::printf("%s: the recording did not finish; it holds %u of %u planned frames\n", o.capture.c_str(),
                    capture.frame_count(), h.frames_planned);

    auto scene = capture.scene();
    if (!scene) return fail(scene.error().message);
    // The renderers keep a reference to the parameters: they live as long as the replay.
    auto params = recorded_params(o, h);
    if (!params) return fail(params.error().message);
    if (!o.out.empty())
        if (auto s = prepare_output_dir(o.out, "--out", o.force); !s) return fail(s.error().message);

    auto ctx_result = Context::create({o.device, o.validate});
    if (!ctx_result) return fail(ctx_result.error().message, 1);
    Context& ctx = **ctx_result;
    const bool same_dev = same_device(h, ctx.info());
    print_replay_plan(o, capture, ctx, same_dev, from, to);

    std::unique_ptr<CaptureWriter> updater;
    const std::string update_tmp = o.capture + ".update-tmp";
    if (o.update_reference) {
        auto w = start_reference_update(h, ctx, update_tmp);
        if (!w) return fail(w.error().message);
        updater = std::move(*w);
    }
    ReplayTally tally;
    if (Status s = replay_frames(o, capture, *scene, *params, ctx, same_dev, from, to, updater.get(), tally); !s)
        return fail(s.error().message);
    const ordered_json timings = timing_table(tally.recorded_frames, tally.replayed_frames, "recorded", "replay");
    std::printf("(timings are reported as ratios and never fail a check)\n");

    if (updater)
        if (Status s = replace_reference(o, std::move(updater), *opened, update_tmp, ctx, to); !s) return fail(s.error().message);
    if (!o.out.empty())
        if (Status s = write_replay_report(o, ctx, same_dev, from, to, tally, timings); !s) return fail(s.error().message);
    if (ctx.validation_error_count() > 0)
        return fail(std::to_string(ctx.validation_error_count()) + " Vulkan validation error(s), printed above", 1);
    return check_verdict(o, tally);
}

}  // namespace cs
