// The workbench's panels. Each draws one ImGui window at its place in the window layout
// (window_layout.h: s.panel_rects) and
// records the rects it drew into GuiState::rects for the layout sidecar.
#include <GL/gl.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/cascades/cascade_config.h"
#include "workbench/gui/gui_state.h"

namespace cs {

namespace {

constexpr double kTalkMemoryBytes = 600.0 * 1000.0 * 1000.0;  // the talk's 600 MB
const ImVec4 kRed(1.0f, 0.35f, 0.3f, 1.0f);
const ImVec4 kOrange(1.0f, 0.7f, 0.25f, 1.0f);
const ImVec4 kDim(0.6f, 0.6f, 0.6f, 1.0f);

// Fly camera: right-drag looks around, WASD moves, Q/E down/up, shift is 4x faster.
bool fly_camera(Camera& camera, bool hovered) {
    ImGuiIO& io = ImGui::GetIO();
    glm::vec3 forward = camera.target - camera.eye;
    const float distance = std::max(glm::length(forward), 1e-3f);
    forward /= distance;
    bool moved = false;
    if (hovered && ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f)) {
        const float yaw = -io.MouseDelta.x * 0.005f, pitch = -io.MouseDelta.y * 0.005f;
        float az = std::atan2(forward.x, -forward.z) - yaw;
        float el = std::clamp(std::asin(std::clamp(forward.y, -1.0f, 1.0f)) + pitch, -1.5f, 1.5f);
        forward = glm::vec3(std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el));
        moved = true;
    }
    // ImGui 1.86's GLFW backend indexes keys by GLFW key code, which is the letter's ASCII code.
    if (hovered && !io.WantTextInput) {
        const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
        glm::vec3 move(0.0f);
        if (ImGui::IsKeyDown('W')) move += forward;
        if (ImGui::IsKeyDown('S')) move -= forward;
        if (ImGui::IsKeyDown('D')) move += right;
        if (ImGui::IsKeyDown('A')) move -= right;
        if (ImGui::IsKeyDown('E')) move.y += 1.0f;
        if (ImGui::IsKeyDown('Q')) move.y -= 1.0f;
        if (glm::length(move) > 0.0f) {
            const float speed = (io.KeyShift ? 8.0f : 2.0f) * io.DeltaTime;  // m/s
            camera.eye += glm::normalize(move) * speed;
            moved = true;
        }
    }
    if (moved) camera.target = camera.eye + forward * distance;
    return moved;
}

struct GroupTotals {
    double ms[5] = {0, 0, 0, 0, 0};
    double gi_total = 0;  // the four GI groups
};

GroupTotals group_totals(const FrameReport& r) {
    GroupTotals t;
    for (const auto& p : r.passes) t.ms[int(p.group)] += p.gpu.median;
    for (int g = 0; g < 4; ++g) t.gi_total += t.ms[g];
    return t;
}

// A group uses more of the GI frame than the talk's share allows (5 points of slack).
bool over_share(const GroupTotals& t, BudgetGroup g) {
    if (g == BudgetGroup::Other || t.gi_total <= 0.0) return false;
    return t.ms[int(g)] / t.gi_total > budget_group_share(g) + 0.05;
}

}  // namespace

bool begin_panel(GuiState& s, const char* name) {
    const PanelRect& r = s.panel_rects.at(name);
    ImGui::SetNextWindowPos(ImVec2(r.x, r.y), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(r.w, r.h), ImGuiCond_Always);
    // NoBringToFrontOnFocus: the tiled panels never cover the split handles drawn after them.
    const bool open = ImGui::Begin(name, nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                      ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                                      ImGuiWindowFlags_NoBringToFrontOnFocus);
    const ImVec2 p = ImGui::GetWindowPos(), sz = ImGui::GetWindowSize();
    s.rects[name] = {p.x, p.y, sz.x, sz.y};
    // The enlarge / restore button at the right end of the title bar: drawn outside the content
    // region, so under a clip rect of the title bar and with the cursor put back afterwards.
    const bool enlarged = s.layout.enlarged == name;
    const char* label = enlarged ? "restore" : "enlarge";
    const float title_h = ImGui::GetFontSize() + ImGui::GetStyle().FramePadding.y * 2.0f;
    const float button_w = ImGui::CalcTextSize(label).x + ImGui::GetStyle().FramePadding.x * 2.0f;
    const ImVec2 cursor = ImGui::GetCursorScreenPos();
    ImGui::PushClipRect(p, ImVec2(p.x + sz.x, p.y + title_h), false);
    ImGui::SetCursorScreenPos(ImVec2(p.x + sz.x - button_w - 6.0f, p.y + (title_h - ImGui::GetFontSize()) * 0.5f));
    ImGui::PushID("title");
    if (ImGui::SmallButton(label)) toggle_enlarged(s, name);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(enlarged ? "back to the split layout (F11 or Esc)" : "this panel over the whole window (F11 over it)");
    ImGui::PopID();
    record_item_rect(s, std::string(name) + "/enlarge");
    ImGui::PopClipRect();
    ImGui::SetCursorScreenPos(cursor);
    return open;
}

void toggle_enlarged(GuiState& s, const std::string& name) {
    s.layout.enlarged = s.layout.enlarged == name ? "" : name;
    s.view_dirty = true;  // the 3D view image changes size
}

void draw_split_handles(GuiState& s) {
    constexpr float kThickness = 6.0f;
    ImGuiIO& io = ImGui::GetIO();
    for (const SplitHandle& h : split_handles(s.layout, io.DisplaySize.x, io.DisplaySize.y, kThickness)) {
        ImGui::SetNextWindowPos(ImVec2(h.bar.x, h.bar.y), ImGuiCond_Always);
        ImGui::SetNextWindowSize(ImVec2(h.bar.w, h.bar.h), ImGuiCond_Always);
        ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
        ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1, 1));
        ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
        const std::string id = std::string("##split-") + h.name;
        ImGui::Begin(id.c_str(), nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground |
                                              ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoNav |
                                              ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoFocusOnAppearing);
        ImGui::InvisibleButton("bar", ImVec2(h.bar.w, h.bar.h));
        record_item_rect(s, std::string("split/") + h.name);
        const bool active = ImGui::IsItemActive();
        if (active || ImGui::IsItemHovered()) {
            ImGui::SetMouseCursor(h.vertical ? ImGuiMouseCursor_ResizeEW : ImGuiMouseCursor_ResizeNS);
            ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(h.bar.x, h.bar.y), ImVec2(h.bar.x + h.bar.w, h.bar.y + h.bar.h),
                                                      IM_COL32(120, 160, 230, active ? 200 : 120));
        }
        if (active && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
            const float along = h.vertical ? io.MousePos.x : io.MousePos.y;
            if (float* v = split_value(s.layout, h.name)) {
                *v = std::clamp((along - h.region_start) / std::max(h.region_size, 1.0f), kMinSplit, kMaxSplit);
                s.view_dirty = true;
            }
        }
        ImGui::End();
        ImGui::PopStyleVar(3);
    }
}
void record_item_rect(GuiState& s, const std::string& name) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    s.rects[name] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

ImTextureID as_id(unsigned texture) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)); }


void upload_rgba_texture(unsigned& texture, int width, int height, const uint8_t* rgba, bool nearest) {
    if (!texture) glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, nearest ? GL_NEAREST : GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

void draw_viewport_panel(GuiState& s) {
    if (begin_panel(s, "Viewport")) {
        const FrameReport* r = s.report.get();
        WorkerControls& c = s.controls;
        // View, pause, step, size, trace scale on one row.
        ImGui::SetNextItemWidth(120);
        if (ImGui::BeginCombo("view", c.view.c_str())) {
            for (const auto& v : viewport_views()) {
                if (ImGui::Selectable(v.name, c.view == v.name)) {
                    c.view = v.name;
                    s.controls_dirty = true;
                }
                if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", v.description);
            }
            ImGui::EndCombo();
        }
        ImGui::SameLine();
        if (ImGui::Checkbox("pause", &c.paused)) s.controls_dirty = true;
        ImGui::SameLine();
        if (ImGui::Button("step") && s.worker) {
            if (!c.paused) {
                c.paused = true;
                s.controls_dirty = true;
            }
            s.worker->step();
        }
        ImGui::SameLine();
        static const char* sizes[] = {"160x90", "320x180", "480x270", "640x360"};
        char current[32];
        std::snprintf(current, sizeof(current), "%ux%u", c.width, c.height);
        ImGui::SetNextItemWidth(90);
        if (ImGui::BeginCombo("size", current)) {
            for (const char* sz : sizes)
                if (ImGui::Selectable(sz, std::string(sz) == current)) {
                    std::sscanf(sz, "%ux%u", &c.width, &c.height);
                    s.controls_dirty = true;
                }
            ImGui::EndCombo();
        }
        ImGui::SameLine();
        int scale = c.params.get_int("trace.scale");
        ImGui::SetNextItemWidth(70);
        if (ImGui::SliderInt("trace scale", &scale, 1, 8)) {
            (void)c.params.set("trace.scale", std::to_string(scale));
            s.controls_dirty = true;
        }

        const TimingStats ui = s.ui_ms.stats();
        ImGui::Text("UI %.1f ms (median %.1f, max %.1f)", s.last_ui_ms, ui.median, ui.max);
        if (r) {
            ImGui::SameLine();
            ImGui::Text("| GI frame %llu: %.0f ms on the worker, t=%.2f s", (unsigned long long)r->frames_total,
                        r->worker_ms, r->scene_time_s);
        } else {
            ImGui::SameLine();
            ImGui::TextColored(kDim, "| first GI frame on its way...");
        }
        if (!s.error.empty()) ImGui::TextColored(kRed, "%s", s.error.c_str());
        if (s.worker) {
            const std::string shader_error = s.worker->shader_error();
            if (!shader_error.empty()) {
                ImGui::TextColored(kRed, "shader compile error (the old pipelines keep running):");
                ImGui::PushTextWrapPos(0.0f);
                ImGui::TextColored(kRed, "%s", shader_error.c_str());
                ImGui::PopTextWrapPos();
            } else if (const std::string status = s.worker->shader_status(); !status.empty()) {
                ImGui::TextColored(kDim, "%s", status.c_str());
            }
        }

        draw_reference_status(s);
        // A capture's stored image, when the Capture panel asks for it, instead of the live frame.
        const bool from_capture = s.capture_in_viewport && s.capture && s.capture_texture;
        if (from_capture)
            ImGui::TextColored(kOrange, "capture frame %d: its stored image, not re-rendered (Capture panel)", s.capture_frame);
        if ((r && s.viewport_texture) || from_capture) {
            const uint32_t w = from_capture ? s.capture_image_w : r->width, h = from_capture ? s.capture_image_h : r->height;
            const ImVec2 avail = ImGui::GetContentRegionAvail();
            const float aspect = float(w) / float(std::max(h, 1u));
            ImVec2 size(avail.x, avail.x / aspect);
            if (size.y > avail.y) size = ImVec2(avail.y * aspect, avail.y);
            ImGui::Image(as_id(from_capture ? s.capture_texture : s.viewport_texture), size);
            record_item_rect(s, "viewport-image");
            const bool hovered = ImGui::IsItemHovered();
            if (fly_camera(c.camera, hovered)) s.controls_dirty = true;
            if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && s.worker) {
                // Picks are in full-resolution pixels of the render.
                const ImVec2 m = ImGui::GetMousePos(), a = ImGui::GetItemRectMin();
                const float fx = (m.x - a.x) / size.x, fy = (m.y - a.y) / size.y;
                s.worker->request_pick(uint32_t(std::clamp(fx, 0.0f, 0.999f) * float(c.width)),
                                       uint32_t(std::clamp(fy, 0.0f, 0.999f) * float(c.height)));
                s.user_picked = true;
                // The pick fills the cones and lobes tabs: show the cones unless the lobes are shown.
                if (s.view_tab != "lobes") s.view_tab = "cones";
                s.select_tab = true;
            }
            if (hovered) ImGui::SetTooltip("left click: pick the pixel's cones; right drag: look; WASD QE: fly");
        }
    }
    ImGui::End();
}

void draw_timings_panel(GuiState& s) {
    if (begin_panel(s, "Timings")) {
        const FrameReport* r = s.report.get();
        if (!r) {
            ImGui::TextColored(kDim, "no frame yet");
        } else {
            const GroupTotals totals = group_totals(*r);
            // Budget groups: ms against the talk's PS4 budget, share against the talk's share.
            if (ImGui::BeginTable("groups", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
                ImGui::TableSetupColumn("budget group", ImGuiTableColumnFlags_WidthFixed, 130);
                ImGui::TableSetupColumn("GPU ms (median) / talk's budget");
                ImGui::TableSetupColumn("share", ImGuiTableColumnFlags_WidthFixed, 110);
                ImGui::TableSetupColumn("talk", ImGuiTableColumnFlags_WidthFixed, 40);
                ImGui::TableHeadersRow();
                for (BudgetGroup g : kAllBudgetGroups) {
                    if (g == BudgetGroup::Other) continue;
                    const double ms = totals.ms[int(g)], budget = budget_group_ms(g);
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(budget_group_name(g));
                    ImGui::TableNextColumn();
                    char overlay[64];
                    std::snprintf(overlay, sizeof(overlay), "%.2f / %.1f ms (%.1fx)", ms, budget, ms / budget);
                    const bool over = ms > budget;
                    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, over ? ImVec4(0.8f, 0.2f, 0.2f, 1) : ImVec4(0.3f, 0.7f, 0.3f, 1));
                    ImGui::ProgressBar(float(std::min(ms / budget, 1.0)), ImVec2(-1, 0), overlay);
                    ImGui::PopStyleColor();
                    ImGui::TableNextColumn();
                    const double share = totals.gi_total > 0 ? ms / totals.gi_total : 0.0;
                    if (over_share(totals, g)) ImGui::TextColored(kOrange, "%.0f %% (over)", share * 100.0);
                    else ImGui::Text("%.0f %%", share * 100.0);
                    ImGui::TableNextColumn();
                    ImGui::Text("%.0f %%", budget_group_share(g) * 100.0);
                }
                ImGui::EndTable();
            }
            ImGui::TextColored(kDim, "GI frame %.1f ms (talk: 12 on a PS4). Red: over the ms budget; orange: over the share",
                               totals.gi_total);
            // Issue 13: achieved / roofline per traced pass, once measured (a button: it takes
            // the micro-passes and one counted frame on the worker).
            const std::shared_ptr<const RooflineReport> roofline = s.worker ? s.worker->roofline() : nullptr;
            if (s.worker && ImGui::SmallButton(roofline ? "measure roofline again" : "measure roofline"))
                s.worker->request_roofline();
            if (roofline) {
                ImGui::SameLine();
                ImGui::TextColored(kDim, "roofline %.1f M trilinear samples/s (%s), %.2f GB/s; samples counted in frame %llu",
                                   roofline->samples_per_s * 1e-6, roofline->volume.c_str(), roofline->bytes_per_s * 1e-9,
                                   (unsigned long long)roofline->frame);
            }
            // Per pass, the selected one plotted.
            if (ImGui::BeginTable("passes", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV,
                                  ImVec2(0, 150))) {
                ImGui::TableSetupScrollFreeze(0, 1);
                ImGui::TableSetupColumn("pass", ImGuiTableColumnFlags_WidthFixed, 160);
                ImGui::TableSetupColumn("group", ImGuiTableColumnFlags_WidthFixed, 110);
                ImGui::TableSetupColumn("GPU ms med/min/max");
                ImGui::TableSetupColumn("CPU ms med/min/max");
                ImGui::TableSetupColumn("n", ImGuiTableColumnFlags_WidthFixed, 30);
                ImGui::TableSetupColumn("achieved / roofline", ImGuiTableColumnFlags_WidthFixed, 150);
                ImGui::TableHeadersRow();
                for (size_t i = 0; i < r->passes.size(); ++i) {
                    const PassTiming& p = r->passes[i];
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    const bool flagged = p.gpu.count > 0 && (over_share(totals, p.group) ||
                                                             (p.group != BudgetGroup::Other && p.gpu.median > budget_group_ms(p.group)));
                    if (flagged) ImGui::PushStyleColor(ImGuiCol_Text, over_share(totals, p.group) ? kOrange : kRed);
                    if (p.gpu.count == 0) ImGui::PushStyleColor(ImGuiCol_Text, kDim);
                    if (ImGui::Selectable(p.name.c_str(), s.selected_pass == int(i), ImGuiSelectableFlags_SpanAllColumns))
                        s.selected_pass = s.selected_pass == int(i) ? -1 : int(i);
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(budget_group_name(p.group));
                    ImGui::TableNextColumn();
                    ImGui::Text("%.2f / %.2f / %.2f", p.gpu.median, p.gpu.min, p.gpu.max);
                    ImGui::TableNextColumn();
                    ImGui::Text("%.2f / %.2f / %.2f", p.cpu.median, p.cpu.min, p.cpu.max);
                    ImGui::TableNextColumn();
                    ImGui::Text("%zu", p.gpu.count);
                    ImGui::TableNextColumn();
                    // The counted frame's samples over the pass's median GPU ms, against the roofline.
                    if (roofline && p.gpu.median > 0 && roofline->samples.count(p.name)) {
                        const double rate = double(roofline->samples.at(p.name)) / (p.gpu.median * 1e-3);
                        ImGui::Text("%.1f / %.1f M/s (%.1f %%)", rate * 1e-6, roofline->samples_per_s * 1e-6,
                                    100.0 * rate / roofline->samples_per_s);
                    }
                    if (p.gpu.count == 0) ImGui::PopStyleColor();
                    if (flagged) ImGui::PopStyleColor();
                }
                ImGui::EndTable();
            }
            // History: the selected pass, or the sum of all passes per frame.
            std::vector<float> history;
            std::string label = "GI frame GPU ms";
            if (s.selected_pass >= 0 && size_t(s.selected_pass) < r->passes.size()) {
                history = r->passes[size_t(s.selected_pass)].gpu_history;
                label = r->passes[size_t(s.selected_pass)].name + " GPU ms";
            } else {
                history = r->frame_gpu_ms;
            }
            float hmax = 0.0f;
            for (float v : history) hmax = std::max(hmax, v);
            char overlay[96];
            std::snprintf(overlay, sizeof(overlay), "%s (max %.1f)", label.c_str(), hmax);
            ImGui::PlotLines("##history", history.data(), int(history.size()), 0, overlay, 0.0f, hmax * 1.1f + 1e-3f,
                             ImVec2(ImGui::GetContentRegionAvail().x, std::max(ImGui::GetContentRegionAvail().y, 40.0f)));
            record_item_rect(s, "timings-plot");
        }
    }
    ImGui::End();
}

void draw_parameters_panel(GuiState& s) {
    if (begin_panel(s, "Parameters")) {
        ParamRegistry& params = s.controls.params;
        if (ImGui::Button("reset all")) {
            params.reset_all();
            s.controls_dirty = true;
        }
        ImGui::SameLine();
        ImGui::TextColored(kDim, "* rebuilds the renderer");
        std::string group;
        bool group_open = false;
        for (const std::string& name : params.names()) {
            const std::string prefix = name.substr(0, name.find('.'));
            if (prefix != group) {
                group = prefix;
                group_open = ImGui::CollapsingHeader(group.c_str(), ImGuiTreeNodeFlags_DefaultOpen);
            }
            if (!group_open) continue;
            const ParamSpec& spec = params.spec(name);
            const bool is_live = params.spec(name).live;
            const std::string label = name.substr(name.find('.') + 1) + (is_live ? "" : "*");
            ImGui::PushID(name.c_str());
            bool changed = false;
            std::string text;
            ImGui::SetNextItemWidth(150);
            switch (spec.type) {
                case ParamType::Float: {
                    float v = float(params.get_float(name));
                    const bool bounded = spec.max - spec.min < 1e6;
                    if (bounded ? ImGui::SliderFloat(label.c_str(), &v, float(spec.min), float(spec.max))
                                : ImGui::InputFloat(label.c_str(), &v, 0.0f, 0.0f, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue)) {
                        changed = true;
                        text = std::to_string(std::clamp(double(v), spec.min, spec.max));
                    }
                    break;
                }
                case ParamType::Int: {
                    int v = params.get_int(name);
                    if (ImGui::SliderInt(label.c_str(), &v, int(spec.min), int(spec.max))) {
                        changed = true;
                        text = std::to_string(v);
                    }
                    break;
                }
                case ParamType::Bool: {
                    bool v = params.get_bool(name);
                    if (ImGui::Checkbox(label.c_str(), &v)) {
                        changed = true;
                        text = v ? "true" : "false";
                    }
                    break;
                }
                case ParamType::Choice: {
                    const std::string& v = params.get_choice(name);
                    if (ImGui::BeginCombo(label.c_str(), v.c_str())) {
                        for (const auto& choice : spec.choices)
                            if (ImGui::Selectable(choice.c_str(), choice == v)) {
                                changed = true;
                                text = choice;
                            }
                        ImGui::EndCombo();
                    }
                    break;
                }
            }
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s\n%s", name.c_str(), spec.description.c_str());
            if (changed) {
                if (auto st = params.set(name, text); !st) s.error = st.error().message;
                s.controls_dirty = true;
            }
            if (!params.is_default(name)) {
                ImGui::SameLine();
                if (ImGui::SmallButton("reset")) {
                    params.reset(name);
                    s.controls_dirty = true;
                }
            }
            ImGui::PopID();
        }
    }
    ImGui::End();
}

void draw_memory_panel(GuiState& s) {
    if (begin_panel(s, "Memory")) {
        const FrameReport* r = s.report.get();
        if (r) {
            const double total_mib = double(r->memory_total) / (1024.0 * 1024.0);
            char overlay[80];
            std::snprintf(overlay, sizeof(overlay), "%.1f MiB of the talk's 600 MB", total_mib);
            ImGui::ProgressBar(float(std::min(double(r->memory_total) / kTalkMemoryBytes, 1.0)), ImVec2(-1, 0), overlay);
            record_item_rect(s, "memory-total");
            std::vector<std::pair<uint64_t, std::string>> rows;
            for (const auto& [name, bytes] : r->memory) rows.push_back({bytes, name});
            std::sort(rows.rbegin(), rows.rend());
            if (ImGui::BeginTable("memory", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY)) {
                ImGui::TableSetupScrollFreeze(0, 1);
                ImGui::TableSetupColumn("resource");
                ImGui::TableSetupColumn("MiB", ImGuiTableColumnFlags_WidthFixed, 60);
                ImGui::TableHeadersRow();
                for (const auto& [bytes, name] : rows) {
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(name.c_str());
                    ImGui::TableNextColumn();
                    ImGui::Text("%.2f", double(bytes) / (1024.0 * 1024.0));
                }
                ImGui::EndTable();
            }
        }
    }
    ImGui::End();
}

}  // namespace cs
