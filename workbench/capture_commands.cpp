#include "workbench/capture_commands.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "captures/capture_file.h"
#include "core/frame/renderer.h"
#include "core/graph/timing.h"
#include "core/output/image_writer.h"
#include "core/scene/probe_scenes.h"
#include "workbench/camera_path.h"
#include "workbench/capture_session.h"
#include "workbench/output_dir.h"

namespace cs {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

int fail(const std::string& command, const std::string& message, int code = 2) {
    std::fprintf(stderr, "conescope %s: %s\n", command.c_str(), message.c_str());
    return code;
}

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

bool same_device(const CaptureHeader& h, const DeviceInfo& d) {
    return h.device_name == d.name && h.driver == d.driver && h.api_version == d.api_version;
}

std::string format_ratio(double now, double then) {
    if (then <= 0) return "-";
    char text[32];
    std::snprintf(text, sizeof text, "%.2fx", now / then);
    return text;
}

// Per-pass median GPU ms over a set of frames.
std::map<std::string, std::vector<double>> gpu_ms_by_pass(const std::vector<CaptureFrame>& frames) {
    std::map<std::string, std::vector<double>> by_pass;
    for (const auto& f : frames)
        for (const auto& t : f.timings) by_pass[t.pass].push_back(t.gpu_ms);
    return by_pass;
}

// Pass order as the frames list them (pipeline order), for tables.
std::vector<std::string> pass_order(const std::vector<CaptureFrame>& frames) {
    std::vector<std::string> order;
    for (const auto& f : frames)
        for (const auto& t : f.timings)
            if (std::find(order.begin(), order.end(), t.pass) == order.end()) order.push_back(t.pass);
    return order;
}

// A table of per-pass median GPU ms, `before` against `after`, with the ratio after/before.
ordered_json timing_table(const std::vector<CaptureFrame>& before, const std::vector<CaptureFrame>& after,
                          const char* before_label, const char* after_label) {
    auto b = gpu_ms_by_pass(before), a = gpu_ms_by_pass(after);
    ordered_json rows = ordered_json::array();
    std::printf("\n%-26s %12s %12s %8s   (GPU ms, median over frames)\n", "pass", before_label, after_label, "ratio");
    double total_b = 0, total_a = 0;
    std::vector<std::string> order = pass_order(before);
    for (const auto& p : pass_order(after))
        if (std::find(order.begin(), order.end(), p) == order.end()) order.push_back(p);
    for (const auto& pass : order) {
        const double mb = b.count(pass) ? median_of(b[pass]) : 0.0, ma = a.count(pass) ? median_of(a[pass]) : 0.0;
        total_b += mb, total_a += ma;
        std::printf("%-26s %12.3f %12.3f %8s\n", pass.c_str(), mb, ma, format_ratio(ma, mb).c_str());
        rows.push_back({{"pass", pass}, {std::string(before_label) + "_gpu_ms", mb}, {std::string(after_label) + "_gpu_ms", ma},
                        {"ratio", mb > 0 ? ordered_json(ma / mb) : ordered_json(nullptr)}});
    }
    std::printf("%-26s %12.3f %12.3f %8s\n", "total", total_b, total_a, format_ratio(total_a, total_b).c_str());
    return rows;
}

Status write_json_file(const std::string& path, const ordered_json& j) { return write_text_file(path, j.dump(2) + "\n"); }

}  // namespace

// --- record ---

int record_command(const RecordOptions& o) {
    const std::string cmd = "record";
    if (o.output.empty()) return fail(cmd, "-o FILE: the capture file to write is required");
    for (const auto& s : o.store)
        if (s != "final" && s != "passes" && s != "none")
            return fail(cmd, "--store " + s + ": expected final, passes or none");
    if (!(o.tolerance >= 0 && o.tolerance < 1e6)) return fail(cmd, "--tolerance: expected a relative RMSE >= 0");
    const fs::path out_path(o.output);
    const fs::path parent = out_path.parent_path().empty() ? fs::path(".") : out_path.parent_path();
    std::error_code ec;
    if (!fs::is_directory(parent, ec)) return fail(cmd, "-o " + o.output + ": directory " + parent.string() + " does not exist");
    if (fs::exists(out_path, ec)) {
        if (!o.session.force) return fail(cmd, "-o " + o.output + ": file exists; pass --force to overwrite it");
        if (fs::is_directory(out_path, ec)) return fail(cmd, "-o " + o.output + ": is a directory");
    }
    std::vector<ParamChange> changes;
    for (const auto& text : o.set_at) {
        auto change = parse_set_at(text, o.session.frames);
        if (!change) return fail(cmd, change.error().message);
        changes.push_back(*change);
    }
    for (int f : o.cascade_frames)
        if (f < 0 || f >= o.session.frames)
            return fail(cmd, "--cascade-frames " + std::to_string(f) + ": outside the recording's frames 0.." +
                                 std::to_string(o.session.frames - 1));

    Session session;
    if (int code = open_session(o.session, cmd, session)) return code;
    // Parameter changes are checked against a copy before anything is written.
    {
        ParamRegistry probe = session.params;
        for (const auto& c : changes)
            if (auto s = probe.set(c.name, c.value); !s) return fail(cmd, "--set-at " + s.error().message);
    }
    auto cameras = camera_path(o.camera_path, session.scene.camera, o.session.frames, kFrameSeconds);
    if (!cameras) return fail(cmd, cameras.error().message);
    Context& ctx = *session.ctx;

    // A scene file is always embedded (files change and move); a built-in scene is named.
    const bool builtin = o.session.scene == "demo" || o.session.scene == "cornell";
    const CaptureHeader header = make_capture_header(
        ctx, session.scene, builtin ? "builtin:" + o.session.scene : (is_probe_scene_name(o.session.scene) ? o.session.scene : fs::absolute(o.session.scene).string()),
        !builtin || o.embed_scene, session.params, session.size.width, session.size.height, uint32_t(o.session.frames),
        o.camera_path, o.tolerance);

    const bool store_final = std::find(o.store.begin(), o.store.end(), "final") != o.store.end();
    const bool store_passes = std::find(o.store.begin(), o.store.end(), "passes") != o.store.end();
    std::set<int> cascade_frames(o.cascade_frames.begin(), o.cascade_frames.end());
    if (!o.cascades.empty() && cascade_frames.empty()) cascade_frames.insert(o.session.frames - 1);

    {
        CaptureRenderer cr;
        auto new_renderer = [&](uint32_t first_frame) {
            cr.renderer.reset();  // one renderer's GPU memory at a time
            cr.renderer = std::make_unique<Renderer>(ctx, session.scene, session.params, session.size.width, session.size.height);
            cr.first_frame = first_frame;
        };
        new_renderer(0);
        if (!o.cascades.empty()) {
            if (int code = require_cascades(session, cmd, "no cascade textures to store")) return code;
            const auto known = cascade_texture_names(*cr.renderer);
            for (const auto& name : o.cascades)
                if (name != "all" && std::find(known.begin(), known.end(), name) == known.end()) {
                    std::string list;
                    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
                    return fail(cmd, "--cascades " + name + ": unknown texture (known: " + list + ", all)");
                }
        }
        if (o.session.force && fs::exists(out_path, ec)) {
            // Asked to overwrite: the old capture and any journal it left go.
            for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(o.output + suffix, ec);
        }
        auto writer = CaptureWriter::create(o.output, header);
        if (!writer) return fail(cmd, writer.error().message);
        std::printf("recording %d frames to %s\n", o.session.frames, o.output.c_str());
        for (int f = 0; f < o.session.frames; ++f) {
            CaptureFrame inputs;
            inputs.frame = uint32_t(f);
            inputs.t_seconds = f * kFrameSeconds;
            inputs.camera = (*cameras)[size_t(f)];
            for (const auto& c : changes)
                if (c.frame == f) inputs.param_changes[c.name] = c.value;
            auto rebuild = apply_param_changes(session.params, inputs);
            if (!rebuild) return fail(cmd, rebuild.error().message);
            if (*rebuild) {
                std::printf("  frame %d: a parameter that is not live changed: new renderer\n", f);
                new_renderer(uint32_t(f));
            }
            auto rendered = render_frame_for_capture(cr, inputs, true);
            if (!rendered) return fail(cmd, rendered.error().message);
            std::vector<ImageSnapshot> images;
            for (auto& [name, image] : rendered->images)
                if ((store_final && (name == "final" || name == "final-ldr")) || (store_passes && name.rfind("pass/", 0) == 0))
                    images.push_back(image);
            std::vector<CaptureVolume> volumes;
            if (cascade_frames.count(f)) {
                auto v = cascade_volumes(*cr.renderer, o.cascades);
                if (!v) return fail(cmd, v.error().message);
                volumes = std::move(*v);
            }
            // A write that fails now (a full disk) is trouble on the way, not bad input: exit 1;
            // the frames before it are in the file.
            if (auto s = writer.value()->write_frame(rendered->frame, images, volumes); !s) return fail(cmd, s.error().message, 1);
            std::printf("  frame %d: %.1f ms, %zu outputs hashed, %zu images and %zu volumes stored\n", f,
                        rendered->frame.cpu_frame_ms, rendered->frame.outputs.size(), images.size(), volumes.size());
            std::fflush(stdout);
        }
        if (auto s = writer.value()->finish(utc_now_iso8601()); !s) return fail(cmd, s.error().message, 1);
    }
    std::printf("wrote %s (%ju bytes)\n", o.output.c_str(), uintmax_t(fs::file_size(o.output, ec)));
    if (ctx.validation_error_count() > 0)
        return fail(cmd, std::to_string(ctx.validation_error_count()) + " Vulkan validation error(s), printed above", 1);
    return 0;
}

// --- replay ---

namespace {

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

}  // namespace

int replay_command(const ReplayOptions& o) {
    const std::string cmd = "replay";
    auto opened = CaptureReader::open(o.capture);
    if (!opened) return fail(cmd, opened.error().message);
    CaptureReader& capture = **opened;
    const CaptureHeader& h = capture.header();
    if (capture.frame_count() == 0) return fail(cmd, o.capture + ": the capture holds no complete frame");
    if (o.update_reference && (o.check || o.from || o.to))
        return fail(cmd, "--update-reference re-records every frame; it cannot be combined with --check, --from or --to");
    const int last = int(capture.frame_count()) - 1;
    const int from = o.from.value_or(0), to = o.to.value_or(last);
    if (from < 0 || from > last) return fail(cmd, "--from " + std::to_string(from) + ": the capture has frames 0.." + std::to_string(last));
    if (to < from || to > last)
        return fail(cmd, "--to " + std::to_string(to) + ": expected a frame from " + std::to_string(from) + " to " + std::to_string(last));
    if (capture.recovered())
        std::printf("%s: the recording was interrupted; replaying its %u complete frame(s) (the file is left as it is)\n",
                    o.capture.c_str(), capture.frame_count());
    else if (h.finished_utc.empty())
        std::printf("%s: the recording did not finish; it holds %u of %u planned frames\n", o.capture.c_str(),
                    capture.frame_count(), h.frames_planned);

    auto scene = capture.scene();
    if (!scene) return fail(cmd, scene.error().message);
    ParamRegistry params;
    Renderer::declare_params(params);
    for (const auto& [name, value] : h.params) {
        if (!params.has(name))
            return fail(cmd, o.capture + ": parameter '" + name + "' (recorded by conescope " + h.conescope_version +
                                 ") is unknown to this conescope");
        if (auto s = params.set(name, value); !s) return fail(cmd, o.capture + ": " + s.error().message);
    }
    if (!o.out.empty())
        if (auto s = prepare_output_dir(o.out, "--out", o.force); !s) return fail(cmd, s.error().message);

    auto ctx_result = Context::create({o.device, o.validate});
    if (!ctx_result) return fail(cmd, ctx_result.error().message, 1);
    Context& ctx = **ctx_result;
    const bool same_dev = same_device(h, ctx.info());
    std::printf("capture %s: %s, %ux%u, %u frames, recorded %s on %s (%s)\n", o.capture.c_str(), h.scene_name.c_str(),
                h.width, h.height, capture.frame_count(), h.created_utc.c_str(), h.device_name.c_str(), h.driver.c_str());
    std::printf("replaying frames %d..%d on %s (%s): %s\n", from, to, ctx.info().name.c_str(), ctx.info().driver.c_str(),
                same_dev ? "same device and driver, outputs must hash equal"
                         : ("another device: outputs with stored images must be within relative RMSE " +
                            std::to_string(h.tolerance)).c_str());
    if (from > 0) std::printf("frames 0..%d run first to rebuild the temporal state (cascades), unchecked\n", from - 1);

    std::vector<CaptureFrame> recorded_frames, replayed_frames;
    ordered_json report_frames = ordered_json::array();
    int mismatches = 0, skipped = 0, compared = 0;
    std::unique_ptr<CaptureWriter> updater;
    const std::string update_tmp = o.capture + ".update-tmp";
    if (o.update_reference) {
        std::error_code ec;
        fs::remove(update_tmp, ec);
        fs::remove(update_tmp + "-journal", ec);
        CaptureHeader updated = h;
        updated.conescope_version = conescope_version();
        updated.created_utc = utc_now_iso8601();
        const DeviceInfo& d = ctx.info();
        updated.device_name = d.name, updated.device_type = d.type, updated.driver = d.driver, updated.api_version = d.api_version;
        auto w = CaptureWriter::create(update_tmp, updated);
        if (!w) return fail(cmd, w.error().message);
        updater = std::move(*w);
    }
    {
        CaptureRenderer cr;
        for (int f = 0; f <= to; ++f) {
            const CaptureFrame& recorded = capture.frame(uint32_t(f));
            auto rebuild = apply_param_changes(params, recorded);
            if (!rebuild) return fail(cmd, o.capture + ": " + rebuild.error().message);
            if (*rebuild || !cr.renderer) {
                cr.renderer.reset();
                cr.renderer = std::make_unique<Renderer>(ctx, *scene, params, h.width, h.height);
                cr.first_frame = uint32_t(f);
            }
            auto rendered = render_frame_for_capture(cr, recorded, true);
            if (!rendered) return fail(cmd, o.capture + ": " + rendered.error().message);
            if (f < from) continue;
            recorded_frames.push_back(recorded);
            replayed_frames.push_back(rendered->frame);
            if (updater) {
                // The same kinds of stored images and volumes as the reference had, from this run.
                std::vector<ImageSnapshot> images;
                auto names = capture.image_names(uint32_t(f));
                if (!names) return fail(cmd, names.error().message);
                for (const auto& name : *names)
                    if (auto it = rendered->images.find(name); it != rendered->images.end()) images.push_back(it->second);
                auto volume_names = capture.volume_names(uint32_t(f));
                if (!volume_names) return fail(cmd, volume_names.error().message);
                auto volumes = cascade_volumes(*cr.renderer, *volume_names);
                if (!volumes) return fail(cmd, volumes.error().message);
                if (auto s = updater->write_frame(rendered->frame, images, *volumes); !s) return fail(cmd, s.error().message);
            }
            ordered_json outputs = ordered_json::array();
            for (const auto& out : recorded.outputs) {
                auto checked = check_output(capture, uint32_t(f), out, *rendered, same_dev);
                if (!checked) return fail(cmd, checked.error().message);
                const OutputCheck& c = *checked;
                if (c.skipped) ++skipped;
                else ++compared;
                if (!c.matched) {
                    ++mismatches;
                    if (o.check) {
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
            const std::string objects = objects_difference(recorded.objects, rendered->frame.objects);
            if (!objects.empty()) {
                ++mismatches;
                if (o.check) std::printf("  MISMATCH frame %d objects: %s\n", f, objects.c_str());
            }
            report_frames.push_back({{"frame", f},
                                     {"cpu_frame_ms", rendered->frame.cpu_frame_ms},
                                     {"objects_match", objects.empty()},
                                     {"outputs", outputs}});
            std::printf("  frame %d: %.1f ms\n", f, rendered->frame.cpu_frame_ms);
            std::fflush(stdout);
            if (!o.out.empty() && f == to) {
                if (auto s = write_exr(o.out + "/final.exr", rendered->images.at("final")); !s) return fail(cmd, s.error().message);
                if (auto s = write_png(o.out + "/final.png", rendered->images.at("final-ldr")); !s) return fail(cmd, s.error().message);
            }
        }
    }
    const ordered_json timings = timing_table(recorded_frames, replayed_frames, "recorded", "replay");
    std::printf("(timings are reported as ratios and never fail a check)\n");

    if (updater) {
        if (auto s = updater->finish(utc_now_iso8601()); !s) return fail(cmd, s.error().message);
        updater.reset();
        opened->reset();  // close the old file before replacing it
        std::error_code ec;
        fs::rename(update_tmp, o.capture, ec);
        if (ec) return fail(cmd, o.capture + ": cannot replace it with the updated reference (" + ec.message() + ")");
        std::printf("updated the reference outputs of %s: %d frames re-recorded on %s\n", o.capture.c_str(), to + 1,
                    ctx.info().name.c_str());
    }
    if (!o.out.empty()) {
        ordered_json report{{"schema", "conescope-replay/1"},
                            {"capture", o.capture},
                            {"device", ctx.info().name},
                            {"driver", ctx.info().driver},
                            {"same_device", same_dev},
                            {"from", from},
                            {"to", to},
                            {"mismatches", mismatches},
                            {"outputs_compared", compared},
                            {"outputs_not_compared", skipped},
                            {"frames", report_frames},
                            {"timings", timings}};
        if (auto s = write_json_file(o.out + "/replay.json", report); !s) return fail(cmd, s.error().message);
        std::printf("wrote %s/replay.json, final.exr, final.png\n", o.out.c_str());
    }
    if (ctx.validation_error_count() > 0)
        return fail(cmd, std::to_string(ctx.validation_error_count()) + " Vulkan validation error(s), printed above", 1);
    if (o.check) {
        if (mismatches > 0) {
            std::printf("check FAILED: %d of %d output(s) differ from the capture; if the change is intended, run\n"
                        "  conescope replay %s --update-reference\n",
                        mismatches, compared, o.capture.c_str());
            return 1;
        }
        std::printf("check passed: %d output(s) match%s\n", compared,
                    skipped ? (", " + std::to_string(skipped) + " not compared (another device, no stored image)").c_str() : "");
    }
    return 0;
}

// --- compare ---

int compare_command(const CompareOptions& o) {
    const std::string cmd = "compare";
    if (int code = refuse_existing_file(o.json, "--json", o.force, cmd)) return code;
    auto a_result = CaptureReader::open(o.a);
    if (!a_result) return fail(cmd, a_result.error().message);
    auto b_result = CaptureReader::open(o.b);
    if (!b_result) return fail(cmd, b_result.error().message);
    const CaptureReader &a = **a_result, &b = **b_result;
    const CaptureHeader &ha = a.header(), &hb = b.header();
    for (const CaptureReader* c : {&a, &b})
        if (auto scene = c->scene(); !scene) return fail(cmd, scene.error().message);
    if (ha.scene_hash != hb.scene_hash)
        return fail(cmd, "not captures of the same inputs: the scenes differ (" + o.a + ": " + ha.scene_name + " " + ha.scene_hash +
                             ", " + o.b + ": " + hb.scene_name + " " + hb.scene_hash + ")");
    if (ha.width != hb.width || ha.height != hb.height)
        return fail(cmd, "not captures of the same inputs: sizes differ (" + std::to_string(ha.width) + "x" +
                             std::to_string(ha.height) + " and " + std::to_string(hb.width) + "x" + std::to_string(hb.height) + ")");
    const uint32_t frames = std::min(a.frame_count(), b.frame_count());
    if (frames == 0) return fail(cmd, "one of the captures holds no complete frame");
    std::printf("A %s: %u frames on %s, recorded %s\nB %s: %u frames on %s, recorded %s\n", o.a.c_str(), a.frame_count(),
                ha.device_name.c_str(), ha.created_utc.c_str(), o.b.c_str(), b.frame_count(), hb.device_name.c_str(),
                hb.created_utc.c_str());
    if (a.frame_count() != b.frame_count()) std::printf("comparing the first %u frames\n", frames);

    ordered_json param_diffs = ordered_json::array();
    for (const auto& [name, value] : ha.params) {
        auto it = hb.params.find(name);
        const std::string other = it == hb.params.end() ? "(absent)" : it->second;
        if (other != value) param_diffs.push_back({{"name", name}, {"a", value}, {"b", other}});
    }
    for (const auto& [name, value] : hb.params)
        if (!ha.params.count(name)) param_diffs.push_back({{"name", name}, {"a", "(absent)"}, {"b", value}});
    if (param_diffs.empty()) std::printf("parameters: the same\n");
    for (const auto& d : param_diffs)
        std::printf("parameter %s: A %s, B %s\n", d["name"].get<std::string>().c_str(), d["a"].get<std::string>().c_str(),
                    d["b"].get<std::string>().c_str());
    int camera_diffs = 0, change_diffs = 0;
    for (uint32_t f = 0; f < frames; ++f) {
        const Camera &ca = a.frame(f).camera, &cb = b.frame(f).camera;
        if (ca.eye != cb.eye || ca.target != cb.target || ca.fov_y_deg != cb.fov_y_deg) ++camera_diffs;
        if (a.frame(f).param_changes != b.frame(f).param_changes) ++change_diffs;
    }
    if (camera_diffs) std::printf("warning: the camera differs on %d frame(s); image differences include that\n", camera_diffs);
    if (change_diffs) std::printf("parameter changes by frame differ on %d frame(s)\n", change_diffs);

    std::vector<CaptureFrame> fa(a.frames().begin(), a.frames().begin() + frames), fb(b.frames().begin(), b.frames().begin() + frames);
    const ordered_json timings = timing_table(fa, fb, "A", "B");

    std::printf("\nimages (B against A):\n");
    ordered_json images = ordered_json::array();
    int equal = 0, differ = 0;
    for (uint32_t f = 0; f < frames; ++f) {
        for (const auto& oa : fa[f].outputs) {
            auto it = std::find_if(fb[f].outputs.begin(), fb[f].outputs.end(), [&](const auto& x) { return x.name == oa.name; });
            if (it == fb[f].outputs.end()) continue;
            if (it->hash == oa.hash) {
                ++equal;
                continue;
            }
            ++differ;
            ordered_json row{{"frame", f}, {"name", oa.name}, {"relative_rmse", nullptr}};
            auto ia = a.image(f, oa.name), ib = b.image(f, oa.name);
            if (!ia) return fail(cmd, ia.error().message);
            if (!ib) return fail(cmd, ib.error().message);
            if (ia->has_value() && ib->has_value()) {
                const double e = relative_rmse(**ib, **ia);
                row["relative_rmse"] = e;
                std::printf("  frame %u %-40s relative RMSE %.4g\n", f, oa.name.c_str(), e);
            } else {
                std::printf("  frame %u %-40s differs (hash only; no stored images to measure by how much)\n", f, oa.name.c_str());
            }
            images.push_back(row);
        }
    }
    std::printf("%d output(s) equal, %d differ\n", equal, differ);
    if (!o.json.empty()) {
        ordered_json report{{"schema", "conescope-compare/1"}, {"a", o.a}, {"b", o.b}, {"frames", frames},
                            {"param_differences", param_diffs}, {"camera_differences", camera_diffs},
                            {"timings", timings}, {"outputs_equal", equal}, {"outputs_differ", differ}, {"differences", images}};
        if (auto s = write_json_file(o.json, report); !s) return fail(cmd, s.error().message);
        std::printf("wrote %s\n", o.json.c_str());
    }
    return 0;
}

}  // namespace cs
