// `conescope compare`: per-pass timing ratios and image differences between two captures of
// the same inputs (capture_commands.h).
#include <algorithm>
#include <cstdio>

#include "captures/capture_file.h"
#include "workbench/capture_command_common.h"
#include "workbench/capture_commands.h"

namespace cs {

using nlohmann::ordered_json;

namespace {

const std::string kCommand = "compare";

int fail(const std::string& message, int code = 2) { return fail_capture_command(kCommand, message, code); }

// Captures of the same scene and size, so their images compare pixel for pixel. 0 when they
// are, else the exit code.
int check_same_inputs(const CompareOptions& o, const CaptureReader& a, const CaptureReader& b) {
    const CaptureHeader &ha = a.header(), &hb = b.header();
    for (const CaptureReader* c : {&a, &b})
        if (auto scene = c->scene(); !scene) return fail(scene.error().message);
    if (ha.scene_hash != hb.scene_hash)
        return fail("not captures of the same inputs: the scenes differ (" + o.a + ": " + ha.scene_name + " " + ha.scene_hash +
                    ", " + o.b + ": " + hb.scene_name + " " + hb.scene_hash + ")");
    if (ha.width != hb.width || ha.height != hb.height)
        return fail("not captures of the same inputs: sizes differ (" + std::to_string(ha.width) + "x" +
                    std::to_string(ha.height) + " and " + std::to_string(hb.width) + "x" + std::to_string(hb.height) + ")");
    return 0;
}

// The frame-0 parameter values that differ (or are in one capture only), printed and as JSON.
ordered_json parameter_differences(const CaptureHeader& ha, const CaptureHeader& hb) {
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
    return param_diffs;
}

// Warns of frames whose camera or parameter changes differ; returns how many cameras differ.
int warn_of_input_differences(const CaptureReader& a, const CaptureReader& b, uint32_t frames) {
    int camera_diffs = 0, change_diffs = 0;
    for (uint32_t f = 0; f < frames; ++f) {
        const Camera &ca = a.frame(f).camera, &cb = b.frame(f).camera;
        if (ca.eye != cb.eye || ca.target != cb.target || ca.fov_y_deg != cb.fov_y_deg) ++camera_diffs;
        if (a.frame(f).param_changes != b.frame(f).param_changes) ++change_diffs;
    }
    if (camera_diffs) std::printf("warning: the camera differs on %d frame(s); image differences include that\n", camera_diffs);
    if (change_diffs) std::printf("parameter changes by frame differ on %d frame(s)\n", change_diffs);
    return camera_diffs;
}

struct ImageDifferences {
    int equal = 0, differ = 0;
    ordered_json rows = ordered_json::array();  // the outputs that differ, measured where both stored the image
};

// The outputs both captures have, B against A: equal hashes, or by how much they differ.
Result<ImageDifferences> image_differences(const CaptureReader& a, const CaptureReader& b, const std::vector<CaptureFrame>& fa,
                                           const std::vector<CaptureFrame>& fb, uint32_t frames) {
    std::printf("\nimages (B against A):\n");
    ImageDifferences d;
    for (uint32_t f = 0; f < frames; ++f) {
        for (const auto& oa : fa[f].outputs) {
            auto it = std::find_if(fb[f].outputs.begin(), fb[f].outputs.end(), [&](const auto& x) { return x.name == oa.name; });
            if (it == fb[f].outputs.end()) continue;
            if (it->hash == oa.hash) {
                ++d.equal;
                continue;
            }
            ++d.differ;
            ordered_json row{{"frame", f}, {"name", oa.name}, {"relative_rmse", nullptr}};
            auto ia = a.image(f, oa.name), ib = b.image(f, oa.name);
            if (!ia) return ia.error();
            if (!ib) return ib.error();
            if (ia->has_value() && ib->has_value()) {
                const double e = relative_rmse(**ib, **ia);
                row["relative_rmse"] = e;
                std::printf("  frame %u %-40s relative RMSE %.4g\n", f, oa.name.c_str(), e);
            } else {
                std::printf("  frame %u %-40s differs (hash only; no stored images to measure by how much)\n", f, oa.name.c_str());
            }
            d.rows.push_back(row);
        }
    }
    std::printf("%d output(s) equal, %d differ\n", d.equal, d.differ);
    return d;
}

}  // namespace

int compare_command(const CompareOptions& o) {
    if (int code = refuse_existing_file(o.json, "--json", o.force, kCommand)) return code;
    auto a_result = CaptureReader::open(o.a);
    if (!a_result) return fail(a_result.error().message);
    auto b_result = CaptureReader::open(o.b);
    if (!b_result) return fail(b_result.error().message);
    const CaptureReader &a = **a_result, &b = **b_result;
    const CaptureHeader &ha = a.header(), &hb = b.header();
    if (int code = check_same_inputs(o, a, b)) return code;
    const uint32_t frames = std::min(a.frame_count(), b.frame_count());
    if (frames == 0) return fail("one of the captures holds no complete frame");
    std::printf("A %s: %u frames on %s, recorded %s\nB %s: %u frames on %s, recorded %s\n", o.a.c_str(), a.frame_count(),
                ha.device_name.c_str(), ha.created_utc.c_str(), o.b.c_str(), b.frame_count(), hb.device_name.c_str(),
                hb.created_utc.c_str());
    if (a.frame_count() != b.frame_count()) std::printf("comparing the first %u frames\n", frames);

    const ordered_json param_diffs = parameter_differences(ha, hb);
    const int camera_diffs = warn_of_input_differences(a, b, frames);
    std::vector<CaptureFrame> fa(a.frames().begin(), a.frames().begin() + frames), fb(b.frames().begin(), b.frames().begin() + frames);
    const ordered_json timings = timing_table(fa, fb, "A", "B");
    auto images = image_differences(a, b, fa, fb, frames);
    if (!images) return fail(images.error().message);
    if (!o.json.empty()) {
        ordered_json report{{"schema", "conescope-compare/1"}, {"a", o.a}, {"b", o.b}, {"frames", frames},
                            {"param_differences", param_diffs}, {"camera_differences", camera_diffs},
                            {"timings", timings}, {"outputs_equal", images->equal}, {"outputs_differ", images->differ},
                            {"differences", images->rows}};
        if (auto s = write_json_file(o.json, report); !s) return fail(s.error().message);
        std::printf("wrote %s\n", o.json.c_str());
    }
    return 0;
}

}  // namespace cs
