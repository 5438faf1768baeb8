#include "workbench/gui/window_layout.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/output/image_writer.h"

namespace cs {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSchema = "conescope-gui-window/1";

struct SplitField {
    const char* name;
    float WindowLayout::*member;
};
constexpr SplitField kSplits[] = {{"columns", &WindowLayout::columns},
                                  {"left_rows", &WindowLayout::left_rows},
                                  {"right_rows", &WindowLayout::right_rows},
                                  {"bottom", &WindowLayout::bottom},
                                  {"memory", &WindowLayout::memory}};

// Whole pixels, so panels meet without gaps or overlaps.
float px(float v) { return std::round(v); }

}  // namespace

bool is_panel_name(const std::string& name) {
    return std::find(kPanelNames.begin(), kPanelNames.end(), name) != kPanelNames.end();
}

std::map<std::string, PanelRect> panel_rects(const WindowLayout& l, float width, float height) {
    if (is_panel_name(l.enlarged)) return {{l.enlarged, {0, 0, width, height}}};
    const float cx = px(width * l.columns);
    const float ly = px(height * l.left_rows), ry = px(height * l.right_rows);
    const float right_w = width - cx;
    const float bx = cx + px(right_w * l.bottom);
    const float bottom_h = height - ry;
    const float my = ry + px(bottom_h * l.memory);
    return {
        {"Viewport", {0, 0, cx, ly}},
        {"Timings", {0, ly, cx, height - ly}},
        {"3D views", {cx, 0, right_w, ry}},
        {"Parameters", {cx, ry, bx - cx, bottom_h}},
        {"Memory", {bx, ry, width - bx, my - ry}},
        {"Capture", {bx, my, width - bx, height - my}},
    };
}

std::vector<SplitHandle> split_handles(const WindowLayout& l, float width, float height, float t) {
    if (is_panel_name(l.enlarged)) return {};
    const auto r = panel_rects(l, width, height);
    const PanelRect &vp = r.at("Viewport"), &views = r.at("3D views"), &params = r.at("Parameters"), &mem = r.at("Memory");
    const float h = t * 0.5f;
    return {
        {"columns", {vp.w - h, 0, t, height}, true, 0, width},
        {"left_rows", {0, vp.h - h, vp.w, t}, false, 0, height},
        {"right_rows", {views.x, views.h - h, views.w, t}, false, 0, height},
        {"bottom", {mem.x - h, params.y, t, params.h}, true, params.x, views.w},
        {"memory", {mem.x, mem.y + mem.h - h, mem.w, t}, false, mem.y, params.h},
    };
}

float* split_value(WindowLayout& l, const std::string& name) {
    for (const SplitField& f : kSplits)
        if (name == f.name) return &(l.*f.member);
    return nullptr;
}

std::string default_layout_path() {
    // The XDG base directory rule: a relative XDG_CONFIG_HOME is invalid and ignored.
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    if (xdg && *xdg && fs::path(xdg).is_absolute()) return (fs::path(xdg) / "conescope" / "gui-layout.json").string();
    const char* home = std::getenv("HOME");
    if (home && *home) return (fs::path(home) / ".config" / "conescope" / "gui-layout.json").string();
    return "";
}

std::string layout_to_json(const WindowLayout& l) {
    nlohmann::ordered_json j;
    j["schema"] = kSchema;
    nlohmann::ordered_json splits;
    for (const SplitField& f : kSplits) splits[f.name] = l.*f.member;
    j["splits"] = splits;
    j["enlarged"] = l.enlarged;
    j["cone_table_open"] = l.cone_table_open;
    return j.dump(2) + "\n";
}

Result<WindowLayout> layout_from_json(const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return make_error("not valid JSON");
    if (!j.is_object()) return make_error("expected a JSON object");
    if (!j.contains("schema") || j["schema"] != kSchema)
        return make_error(std::string("schema is not ") + kSchema + (j.contains("schema") ? " (it is " + j["schema"].dump() + ")" : " (missing)"));
    WindowLayout l;
    if (j.contains("splits")) {
        const nlohmann::json& s = j["splits"];
        if (!s.is_object()) return make_error("'splits' must be an object");
        for (const auto& [key, value] : s.items()) {
            float* field = split_value(l, key);
            if (!field) return make_error("unknown split '" + key + "'");
            if (!value.is_number()) return make_error("split '" + key + "' must be a number");
            const double v = value.get<double>();
            if (!std::isfinite(v) || v < kMinSplit || v > kMaxSplit) {
                std::ostringstream msg;
                msg << "split '" << key << "' is " << value.dump() << ", outside " << kMinSplit << ".." << kMaxSplit;
                return make_error(msg.str());
            }
            *field = float(v);
        }
    }
    if (j.contains("enlarged")) {
        if (!j["enlarged"].is_string()) return make_error("'enlarged' must be a panel name or \"\"");
        l.enlarged = j["enlarged"].get<std::string>();
        if (!l.enlarged.empty() && !is_panel_name(l.enlarged)) {
            std::string known;
            for (const char* n : kPanelNames) known += std::string(known.empty() ? "" : ", ") + n;
            return make_error("'enlarged' is \"" + l.enlarged + "\", not a panel (" + known + ")");
        }
    }
    if (j.contains("cone_table_open")) {
        if (!j["cone_table_open"].is_boolean()) return make_error("'cone_table_open' must be true or false");
        l.cone_table_open = j["cone_table_open"].get<bool>();
    }
    return l;
}

Result<std::optional<WindowLayout>> read_layout_file(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return std::optional<WindowLayout>{};
    if (!fs::is_regular_file(path, ec)) return make_error("layout file " + path + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error("layout file " + path + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    auto layout = layout_from_json(text.str());
    if (!layout) return make_error("layout file " + path + ": " + layout.error().message);
    return std::optional<WindowLayout>(*layout);
}

Status write_layout_file(const std::string& path, const WindowLayout& layout) {
    std::error_code ec;
    const fs::path dir = fs::path(path).parent_path();
    if (!dir.empty()) fs::create_directories(dir, ec);
    if (ec) return make_error("layout file " + path + ": cannot make its folder (" + ec.message() + ")");
    if (auto st = write_text_file(path, layout_to_json(layout)); !st) return make_error("layout file " + st.error().message);
    return ok_status();
}

}  // namespace cs
