#include "workbench/capture_command_common.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "core/graph/timing.h"
#include "core/output/image_writer.h"

namespace cs {

using nlohmann::ordered_json;

int fail_capture_command(const std::string& command, const std::string& message, int code) {
    std::fprintf(stderr, "conescope %s: %s\n", command.c_str(), message.c_str());
    return code;
}

namespace {

std::string format_ratio(double now, double then) {
    if (then <= 0) return "-";
    char text[32];
    std::snprintf(text, sizeof text, "%.2fx", now / then);
    return text;
}

// Every frame's GPU ms of each pass (the table shows their median).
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

}  // namespace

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

}  // namespace cs
