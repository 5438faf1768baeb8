// The "3D views" panel: the VTK cascades and cone footprint views, rendered offscreen when
// their data, settings or camera change (not every UI frame: a render costs 5-120 ms on llvmpipe).
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/cascades/cascade_config.h"
#include "workbench/gui/gui_state.h"

namespace cs {

namespace {

const ImVec4 kDim(0.6f, 0.6f, 0.6f, 1.0f);

ImTextureID as_id(unsigned texture) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)); }

// Draws the view's image at `size`, re-rendering it first when dirty; orbit on left drag,
// dolly on the wheel. Returns the pixel clicked (no drag), or (-1, -1); `hovered` gets the
// pixel under the mouse, or (-1, -1).
std::pair<int, int> view_image(GuiState& s, View& view, ImVec2 size, std::pair<int, int>* hovered = nullptr) {
    const int w = std::max(int(size.x), 16), h = std::max(int(size.y), 16);
    if (w != s.view_width || h != s.view_height) {
        s.view_dirty = true;
        s.view_image_sizes.push_back({w, h, view.name(), s.layout.enlarged});
    }
    if (s.view_dirty) {
        view.render(w, h, s.view_pixels);
        s.view_render_ms = view.last_render_ms();
        if (s.make_gl_current) s.make_gl_current();
        upload_rgba_texture(s.view_texture, w, h, s.view_pixels.data(), false);
        s.view_width = w;
        s.view_height = h;
        s.view_dirty = false;
    }
    ImGui::Image(as_id(s.view_texture), ImVec2(float(w), float(h)));
    const ImVec2 a = ImGui::GetItemRectMin();
    s.rects["view-image"] = {a.x, a.y, float(w), float(h)};
    std::pair<int, int> clicked{-1, -1};
    if (hovered) *hovered = {-1, -1};
    if (!ImGui::IsItemHovered()) return clicked;
    ImGuiIO& io = ImGui::GetIO();
    if (hovered) *hovered = {int(io.MousePos.x - a.x), int(io.MousePos.y - a.y)};
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) {
        view.orbit(-io.MouseDelta.x * 0.4, io.MouseDelta.y * 0.4);
        view.release_framing();
        ++s.camera_events[view.name()]["orbit"];
        s.view_dirty = true;
    } else if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
        // A release without a drag past 2 px is a click (the drag delta stays 0 below that).
        const ImVec2 drag = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 2.0f);
        if (drag.x == 0.0f && drag.y == 0.0f) clicked = {int(io.MousePos.x - a.x), int(io.MousePos.y - a.y)};
    }
    if (io.MouseWheel != 0.0f) {
        view.dolly(io.MouseWheel > 0 ? 1.15 : 1.0 / 1.15);
        view.release_framing();
        ++s.camera_events[view.name()]["zoom"];
        s.view_dirty = true;
    }
    const std::string name = view.name();
    ImGui::SetTooltip("left drag: orbit; wheel: zoom%s",
                      name == "cascades" || name == "distance" ? "; click: read a voxel" : name == "cones" ? "; click: show only that cone (again: all)" : "");
    return clicked;
}

// Before a widget `width` wide: on the same line when it fits, else on the next.
void flow(float width) {
    ImGui::SameLine();
    if (ImGui::GetCursorPosX() + width > ImGui::GetWindowContentRegionMax().x) ImGui::NewLine();
}
float labelled_width(float item, const char* label) {
    return item + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
}
float checkbox_width(const char* label) { return labelled_width(ImGui::GetFrameHeight(), label); }
float button_width(const char* label) { return ImGui::CalcTextSize(label).x + ImGui::GetStyle().FramePadding.x * 2.0f; }

ImU32 to_u32(const std::array<double, 3>& c) {
    return ImGui::ColorConvertFloat4ToU32(ImVec4(float(c[0]), float(c[1]), float(c[2]), 1.0f));
}

// The view's legend: its colour ramp (a bar with its range) and every named colour, wrapping at
// `width` (the image's). Every colour a 3D view draws has an entry here.
void draw_legend(const ViewLegend& legend, float width) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float line = ImGui::GetTextLineHeight();
    const float right = ImGui::GetCursorScreenPos().x + width;
    bool first = true;
    auto place = [&](float width) {
        if (!first) {
            ImGui::SameLine(0.0f, 14.0f);
            if (ImGui::GetCursorScreenPos().x + width > right) ImGui::NewLine();
        }
        first = false;
    };
    if (!legend.ramp.empty()) {
        char range[64];
        std::snprintf(range, sizeof(range), "%.3g", legend.ramp_min);
        const float bar = 110.0f;
        const float width = ImGui::CalcTextSize(range).x + bar + 200.0f;
        place(width);
        ImGui::TextUnformatted(range);
        ImGui::SameLine();
        const ImVec2 p = ImGui::GetCursorScreenPos();
        const size_t n = legend.ramp.size();
        for (size_t i = 0; i + 1 < n; ++i) {
            const float x0 = p.x + bar * float(i) / float(n - 1), x1 = p.x + bar * float(i + 1) / float(n - 1);
            const ImU32 c0 = to_u32(legend.ramp[i]), c1 = to_u32(legend.ramp[i + 1]);
            draw->AddRectFilledMultiColor(ImVec2(x0, p.y + 2), ImVec2(x1, p.y + line - 2), c0, c1, c1, c0);
        }
        ImGui::Dummy(ImVec2(bar, line));
        ImGui::SameLine();
        ImGui::Text("%.3g %s", legend.ramp_max, legend.ramp_label.c_str());
    }
    for (const LegendEntry& e : legend.entries) {
        place(line + 4.0f + ImGui::CalcTextSize(e.label.c_str()).x);
        const ImVec2 p = ImGui::GetCursorScreenPos();
        draw->AddRectFilled(ImVec2(p.x, p.y + 2), ImVec2(p.x + line - 4, p.y + line - 2), to_u32(e.rgb));
        ImGui::Dummy(ImVec2(line - 2, line));
        ImGui::SameLine(0.0f, 4.0f);
        ImGui::TextUnformatted(e.label.c_str());
    }
    if (!legend.note.empty()) {
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + width);
        ImGui::TextColored(kDim, "%s", legend.note.c_str());
        ImGui::PopTextWrapPos();
    }
}

// The height draw_legend will take at `width` (an estimate of its line wrapping, for sizing the
// image above it).
float legend_height(const ViewLegend& legend, float width) {
    float x = 0.0f;
    int lines = 1;
    const float line = ImGui::GetTextLineHeight();
    auto place = [&](float w) {
        if (x > 0.0f && x + 14.0f + w > width) {
            ++lines;
            x = 0.0f;
        }
        x += (x > 0.0f ? 14.0f : 0.0f) + w;
    };
    if (!legend.ramp.empty()) place(110.0f + 230.0f + ImGui::CalcTextSize(legend.ramp_label.c_str()).x);
    for (const LegendEntry& e : legend.entries) place(line + 4.0f + ImGui::CalcTextSize(e.label.c_str()).x);
    if (!legend.note.empty())
        lines += int(std::ceil(ImGui::CalcTextSize(legend.note.c_str()).x / std::max(width, 1.0f) + 0.05f));
    return float(lines) * ImGui::GetTextLineHeightWithSpacing();
}

void cascades_tab(GuiState& s) {
    CascadeViewSettings st = s.cascade_settings;
    bool changed = false;
    const CascadeVolume* vol = s.shown_volume.get();
    ImGui::SetNextItemWidth(120);
    if (ImGui::BeginCombo("texture", s.cascade_texture.c_str())) {
        for (const std::string& t : cascade_texture_names())
            if (ImGui::Selectable(t.c_str(), s.cascade_texture == t)) {
                s.cascade_texture = t;
                request_cascade_snapshot(s);
            }
        // Not a cascade texture: the particles' occlusion volume (P22), in the same world space.
        ImGui::Separator();
        if (ImGui::Selectable(kParticleVolumeTexture, s.cascade_texture == kParticleVolumeTexture)) {
            s.cascade_texture = kParticleVolumeTexture;
            request_cascade_snapshot(s);
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("the particles' dynamic occlusion volume (pass particle-volume): extinction in 1/m");
        ImGui::EndCombo();
    }
    const bool particles = s.cascade_view.particle_volume() != nullptr;
    const int levels = vol ? vol->level_count() : 1;
    const int slots = vol ? vol->slots : 6;
    const std::string slot_name = st.slot == kEverySlot ? "largest" : cascade_slot_name(slots, st.slot);
    if (!particles) {  // one level, one value: nothing to choose
        ImGui::SameLine();
        ImGui::SetNextItemWidth(80);
        changed |= ImGui::SliderInt("level", &st.level, 0, std::max(levels - 1, 0));
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90);
        const char* slot_label = slots == 6 ? "face" : slots == 16 ? "direction" : slots == 4 ? "SH coefficient" : "slot";
        changed |= ImGui::SliderInt(slot_label, &st.slot, kEverySlot, slots - 1, slot_name.c_str());
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("one face (direction), or at the far left the largest of them all: every voxel any face shows");
        ImGui::SameLine();
        int component = int(st.component);
        ImGui::SetNextItemWidth(90);
        if (ImGui::Combo("value", &component, "luminance\0r\0g\0b\0a\0")) {
            st.component = VoxelComponent(component);
            changed = true;
        }
    }

    int mode = st.as_volume ? 1 : 0;
    changed |= ImGui::RadioButton("cubes", &mode, 0);
    flow(checkbox_width("volume"));
    changed |= ImGui::RadioButton("volume", &mode, 1);
    st.as_volume = mode == 1;
    flow(labelled_width(110, "threshold"));
    ImGui::SetNextItemWidth(110);
    if (particles) {
        changed |= ImGui::SliderFloat("threshold", &st.particle_threshold, 0.0f,
                                      float(std::max(s.cascade_view.value_max(), 1e-2)), "%.4f 1/m", ImGuiSliderFlags_Logarithmic);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("particle volume voxels at or below this extinction are not drawn");
    } else {
        changed |= ImGui::SliderFloat("threshold", &st.threshold, 0.0f, float(std::max(s.cascade_view.value_max(), 1e-3)),
                                      "%.3f", ImGuiSliderFlags_Logarithmic);
    }
    flow(labelled_width(80, "colours"));
    ImGui::SetNextItemWidth(80);
    int map = st.colour_map == "inferno" ? 1 : st.colour_map == "grey" ? 2 : 0;
    if (ImGui::Combo("colours", &map, "viridis\0inferno\0grey\0")) {
        st.colour_map = map == 1 ? "inferno" : map == 2 ? "grey" : "viridis";
        changed = true;
    }
    flow(checkbox_width("slice"));
    changed |= ImGui::Checkbox("slice", &st.slice);
    flow(labelled_width(50, "axis"));
    ImGui::SetNextItemWidth(50);
    changed |= ImGui::Combo("axis", &st.slice_axis, "x\0y\0z\0");
    flow(labelled_width(90, "index"));
    ImGui::SetNextItemWidth(90);
    changed |= ImGui::SliderInt("index", &st.slice_index, 0, vol ? vol->resolution - 1 : 31);
    flow(checkbox_width("bounds"));
    changed |= ImGui::Checkbox("bounds", &st.show_bounds);
    flow(checkbox_width("mesh"));
    changed |= ImGui::Checkbox("mesh", &st.show_mesh);
    flow(checkbox_width("camera"));
    changed |= ImGui::Checkbox("camera", &st.show_camera);
    flow(checkbox_width("all levels"));
    changed |= ImGui::Checkbox("all levels", &st.all_levels);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("every filled level nested, each at its own voxel size (cubes only)");
    flow(checkbox_width("live"));
    ImGui::Checkbox("live", &s.cascade_live);
    flow(button_width("refresh"));
    if (ImGui::Button("refresh")) request_cascade_snapshot(s);
    flow(button_width("reset camera"));
    if (ImGui::Button("reset camera")) {
        s.cascade_view.reset_camera();
        ++s.camera_events[s.cascade_view.name()]["reset"];
        s.view_dirty = true;
    }
    record_item_rect(s, std::string(s.cascade_view.name()) + "/reset-camera");

    if (changed) {
        s.cascade_settings = st;
        s.cascade_view.set_settings(st);
        s.view_dirty = true;
    }
    if (!vol) {
        ImGui::TextColored(kDim, "waiting for a cascade snapshot...");
        return;
    }
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const ViewLegend legend = s.cascade_view.legend();
    const float below = ImGui::GetTextLineHeightWithSpacing() + legend_height(legend, avail.x);
    auto [px, py] = view_image(s, s.cascade_view, ImVec2(avail.x, avail.y - below));
    draw_legend(legend, avail.x);
    if (px >= 0) {
        if (auto v = s.cascade_view.pick(px, py); v && particles) {
            char text[256];
            std::snprintf(text, sizeof(text), "particle voxel (%d,%d,%d) at (%.2f,%.2f,%.2f): extinction %.4g 1/m", v->voxel.x,
                          v->voxel.y, v->voxel.z, v->centre.x, v->centre.y, v->centre.z, v->values.empty() ? 0.0 : v->values[0].r);
            s.picked_voxel_text = text;
        } else if (v) {
            char text[256];
            int n = std::snprintf(text, sizeof(text), "level %d voxel (%d,%d,%d) at (%.2f,%.2f,%.2f):", v->level, v->voxel.x,
                                  v->voxel.y, v->voxel.z, v->centre.x, v->centre.y, v->centre.z);
            const glm::vec4 value = shown_value(v->values, st.slot, st.component);
            if (!v->values.empty())
                std::snprintf(text + n, sizeof(text) - size_t(n), " %s = (%.3f, %.3f, %.3f, %.3f)", slot_name.c_str(), value.r,
                              value.g, value.b, value.a);
            s.picked_voxel_text = text;
        } else {
            s.picked_voxel_text = "no voxel there";
        }
        if (s.make_gl_current) s.make_gl_current();
    }
    if (particles) {
        ImGui::Text("%s | %s of frame %llu, render %.0f ms",
                    s.picked_voxel_text.empty() ? "click a voxel to read it" : s.picked_voxel_text.c_str(),
                    vol->texture.c_str(), (unsigned long long)vol->frame, s.view_render_ms);
        return;
    }
    ImGui::Text("%s | %s of frame %llu, render %.0f ms | frame %llu updated (white):",
                s.picked_voxel_text.empty() ? "click a voxel to read it" : s.picked_voxel_text.c_str(),
                vol->texture.c_str(), (unsigned long long)vol->frame, s.view_render_ms,
                (unsigned long long)(s.report ? s.report->frames_total : 0));
    for (int l : s.report ? s.report->updated_levels : vol->updated_levels) {
        ImGui::SameLine();
        ImGui::Text("%d", l);
    }
}

// The cone table: one row per cone, the hovered cone's row highlighted (hovered here or in the
// view); returns the cone whose row the mouse is over (-1 none). A click on a row shows only that cone.
int cone_table(GuiState& s, const PixelCones& pc, ImVec2 size) {
    int row_hovered = -1;
    if (!ImGui::BeginTable("cones", 7, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV, size))
        return row_hovered;
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("cone", ImGuiTableColumnFlags_WidthFixed, 36);
    ImGui::TableSetupColumn("weight", ImGuiTableColumnFlags_WidthFixed, 50);
    ImGui::TableSetupColumn("radiance rgb");
    ImGui::TableSetupColumn("occlusion", ImGuiTableColumnFlags_WidthFixed, 64);
    ImGui::TableSetupColumn("near samples", ImGuiTableColumnFlags_WidthFixed, 84);
    ImGui::TableSetupColumn("levels", ImGuiTableColumnFlags_WidthFixed, 70);
    ImGui::TableSetupColumn("array vis", ImGuiTableColumnFlags_WidthFixed, 60);
    ImGui::TableHeadersRow();
    const int hover = s.cone_view.hover();
    for (const ConeFootprint& c : pc.cones) {
        ImGui::TableNextRow();
        if (c.direction == hover) ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg1, IM_COL32(90, 110, 170, 200));
        if (c.weight <= 0.0f) ImGui::PushStyleColor(ImGuiCol_Text, kDim);
        ImGui::TableNextColumn();
        char label[16];
        std::snprintf(label, sizeof(label), "%d", c.direction);
        if (ImGui::Selectable(label, s.highlight_cone == c.direction, ImGuiSelectableFlags_SpanAllColumns)) {
            s.highlight_cone = s.highlight_cone == c.direction ? -1 : c.direction;
            s.cone_view.highlight(s.highlight_cone);
            s.view_dirty = true;
        }
        if (ImGui::IsItemHovered()) row_hovered = c.direction;
        record_item_rect(s, "cone-row-" + std::to_string(c.direction));
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", pc.weight_sum > 0 ? c.weight / pc.weight_sum : 0.0f);
        ImGui::TableNextColumn();
        if (c.weight > 0) ImGui::Text("%.3f %.3f %.3f%s", c.radiance.r, c.radiance.g, c.radiance.b, c.escaped ? " sky" : "");
        else ImGui::TextUnformatted("not traced (faces away)");
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", c.occlusion);
        int near = 0, lo = 99, hi = -1;
        for (const ConeSample& smp : c.samples) {
            if (smp.far) continue;
            ++near;
            lo = std::min(lo, smp.level);
            hi = std::max(hi, smp.level);
        }
        ImGui::TableNextColumn();
        ImGui::Text("%d", near);
        ImGui::TableNextColumn();
        if (hi >= 0) ImGui::Text("%d..%d", lo, hi);
        // The occlusion array's visibility of this cone at the pixel (P19-P21; 1 = open).
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", s.cone_view.occlusion()[size_t(c.direction)]);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("the occlusion array at the pixel (P19-P21): the lobes tab lists its factors");
        if (c.weight <= 0.0f) ImGui::PopStyleColor();
    }
    ImGui::EndTable();
    return row_hovered;
}

void cones_tab(GuiState& s) {
    const ConePick* pick = s.shown_pick.get();
    if (ImGui::Checkbox("far part", &s.show_far)) {
        s.cone_view.show_far(s.show_far);
        s.view_dirty = true;
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    if (ImGui::SliderInt("only cone", &s.highlight_cone, -1, 15, s.highlight_cone < 0 ? "all" : "%d")) {
        s.cone_view.highlight(s.highlight_cone);
        s.view_dirty = true;
    }
    flow(labelled_width(100, "colour by"));
    int colouring = int(s.cone_view.colouring());
    ImGui::SetNextItemWidth(100);
    if (ImGui::Combo("colour by", &colouring, "level\0radiance\0visibility\0occlusion\0")) {
        s.cone_view.set_colouring(ConeColouring(colouring));
        s.view_dirty = true;
    }
    flow(button_width("reset camera"));
    if (ImGui::Button("reset camera")) {
        s.cone_view.reset_camera();
        ++s.camera_events[s.cone_view.name()]["reset"];
        s.view_dirty = true;
    }
    record_item_rect(s, std::string(s.cone_view.name()) + "/reset-camera");
    if (!pick) {
        ImGui::TextColored(kDim, "click a pixel in the viewport");
        return;
    }
    const PixelCones& pc = pick->cones;
    if (!pc.hit) {
        ImGui::Text("pixel (%u, %u): no geometry (sky)", pc.x, pc.y);
        return;
    }
    ImGui::Text("pixel (%u,%u) start level %d, origin (%.2f,%.2f,%.2f), render %.0f ms", pc.x, pc.y, pc.start_level,
                pc.origin.x, pc.origin.y, pc.origin.z, s.view_render_ms);

    // The image with its legend, and the table below it (or beside it in a wide panel); the
    // table folds away to give the image the room.
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    // Beside only while open: folded, its header goes under the image (to open it again).
    const bool beside = avail.x >= 1000.0f && s.layout.cone_table_open;
    const float table_w = beside ? 470.0f : avail.x;
    const float image_w = beside ? avail.x - table_w - 8.0f : avail.x;
    const ViewLegend legend = s.cone_view.legend();
    const float header_h = ImGui::GetFrameHeightWithSpacing();
    // Below the image the table shows a few rows (it scrolls); folded, the image has it all.
    const float table_h = s.layout.cone_table_open && !beside ? std::min(avail.y * 0.32f, 17.5f * ImGui::GetFrameHeight()) : 0.0f;
    const float image_h = avail.y - legend_height(legend, image_w) - (beside ? 0.0f : header_h + table_h);
    ImGui::BeginGroup();
    std::pair<int, int> hovered;
    auto [cx, cy] = view_image(s, s.cone_view, ImVec2(image_w, image_h), &hovered);
    const int view_hover = hovered.first >= 0 ? s.cone_view.cone_at(hovered.first, hovered.second) : -1;
    if (cx >= 0) {
        const int clicked = s.cone_view.cone_at(cx, cy);
        s.highlight_cone = clicked < 0 || clicked == s.highlight_cone ? -1 : clicked;
        s.cone_view.highlight(s.highlight_cone);
        s.view_dirty = true;
    }
    draw_legend(legend, image_w);
    ImGui::EndGroup();
    if (beside) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::SetNextItemOpen(s.layout.cone_table_open, ImGuiCond_Always);
    s.layout.cone_table_open = ImGui::CollapsingHeader("cone table");
    record_item_rect(s, "cone-table-header");
    int row_hover = -1;
    if (s.layout.cone_table_open)
        row_hover = cone_table(s, pc, ImVec2(beside ? table_w : avail.x, beside ? avail.y - header_h : table_h));
    ImGui::EndGroup();
    // Hovering a cone in the view lights its row; hovering a row lights its cone (last frame's row).
    const int hover = view_hover >= 0 ? view_hover : s.table_hover_cone;
    s.table_hover_cone = row_hover;
    if (hover != s.cone_view.hover()) {
        s.cone_view.set_hover(hover);
        s.view_dirty = true;
        if (hover >= 0) s.cone_hovers.push_back({hover, view_hover >= 0 ? "view" : "table"});
    }
}


// The factor table of the lobes tab: per cone, SSDO x capsule x dynamic as re-evaluated on the
// CPU (core/passes/occlusion_factors.h), their product, and what the pass left in the array.
void factor_table(const PixelOcclusion& po, ImVec2 size) {
    if (!ImGui::BeginTable("factors", 7, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV, size))
        return;
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("cone", ImGuiTableColumnFlags_WidthFixed, 36);
    ImGui::TableSetupColumn("cos to n", ImGuiTableColumnFlags_WidthFixed, 60);
    for (const char* c : {"ssdo", "capsule", "dynamic", "product", "array"})
        ImGui::TableSetupColumn(c, ImGuiTableColumnFlags_WidthFixed, 60);
    ImGui::TableHeadersRow();
    for (size_t i = 0; i < po.cones.size(); ++i) {
        const ConeOcclusionFactors& f = po.cones[i];
        const float cosine = glm::dot(po.directions[i], po.normal);
        const bool below = cosine <= -po.cos_cone;
        ImGui::TableNextRow();
        if (below) ImGui::PushStyleColor(ImGuiCol_Text, kDim);
        ImGui::TableNextColumn();
        ImGui::Text("%zu", i);
        ImGui::TableNextColumn();
        ImGui::Text("%+.2f", cosine);
        for (float v : {f.ssdo, f.capsule, f.dynamic, f.product(), f.array}) {
            ImGui::TableNextColumn();
            ImGui::Text("%.3f", v);
        }
        if (below) ImGui::PopStyleColor();
    }
    ImGui::EndTable();
}

void lobes_tab(GuiState& s) {
    ShLobeView& view = s.lobe_view;
    const ConePick* pick = s.shown_pick.get();
    int mode = int(view.mode());
    bool changed = ImGui::RadioButton("pixel", &mode, int(ShLobeView::Mode::Pixel));
    const auto choice = [&](const char* label, ShLobeView::Mode m, bool available, const char* tooltip, const std::string& why) {
        flow(checkbox_width(label));
        if (!available) ImGui::BeginDisabled();
        changed |= ImGui::RadioButton(label, &mode, int(m));
        if (!available) ImGui::EndDisabled();
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", available ? tooltip : why.c_str());
    };
    choice("dynamic object", ShLobeView::Mode::Object, view.has_object(),
           "the baked SH visibility grid (P21) of the dynamic object at the picked pixel (whose grid holds it)",
           "the scene has no dynamic object");
    choice("particle", ShLobeView::Mode::Particle, view.has_particle(),
           "P22: the SH irradiance at the vertices of the particle the picked pixel shows in front",
           view.particle_note().empty() ? "no particle at the picked pixel" : view.particle_note());
    choice("back light", ShLobeView::Mode::Subsurface, view.has_subsurface(),
           "P23: the subsurface march through the picked translucent pixel, and the SH it read at each sample",
           view.subsurface_note().empty() ? "no back-light march at the picked pixel" : view.subsurface_note());
    if (changed) {
        view.set_mode(ShLobeView::Mode(mode));
        s.view_dirty = true;
    }
    if (view.mode() == ShLobeView::Mode::Object) {
        flow(labelled_width(80, "texels"));
        int stride = view.stride();
        ImGui::SetNextItemWidth(80);
        if (ImGui::SliderInt("texels", &stride, 1, 8, "every %d")) {
            view.set_stride(stride);
            s.view_dirty = true;
        }
    }
    flow(button_width("reset camera"));
    if (ImGui::Button("reset camera")) {
        view.reset_camera();
        ++s.camera_events[view.name()]["reset"];
        s.view_dirty = true;
    }
    record_item_rect(s, std::string(view.name()) + "/reset-camera");
    if (!pick) {
        ImGui::TextColored(kDim, "click a pixel in the viewport");
        return;
    }
    if (view.mode() == ShLobeView::Mode::Particle || view.mode() == ShLobeView::Mode::Subsurface) {
        const ImVec2 avail = ImGui::GetContentRegionAvail();
        const ViewLegend legend = view.legend();
        view_image(s, view, ImVec2(avail.x, avail.y - legend_height(legend, avail.x)));
        draw_legend(legend, avail.x);
        return;
    }
    if (!pick->has_occlusion) {
        ImGui::TextColored(kDim, "no occlusion passes in this renderer (view.shading is not cone-traced)");
        return;
    }
    const PixelOcclusion& po = pick->occlusion;
    if (!po.hit) {
        ImGui::Text("pixel (%u, %u): no geometry (sky)", po.x, po.y);
        return;
    }
    ImGui::Text("pixel (%u,%u), array texel (%u,%u); render %.0f ms", po.x, po.y, po.texel_x, po.texel_y, s.view_render_ms);
    ImGui::Text("bent normal (%.2f,%.2f,%.2f), its cone %.1f deg; near: %d capsule(s), %d object(s)",
                po.cap_axis.x, po.cap_axis.y, po.cap_axis.z, glm::degrees(view.cap_half_angle()), po.capsules_near,
                po.objects_near);
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const bool table = view.mode() == ShLobeView::Mode::Pixel;
    // The table beside the image in a wide panel, else under it (a few rows; it scrolls).
    const bool beside = table && avail.x >= 900.0f;
    const float table_w = beside ? 430.0f : avail.x;
    const float image_w = beside ? avail.x - table_w - 8.0f : avail.x;
    const ViewLegend legend = view.legend();
    const float table_h = table && !beside ? std::min(avail.y * 0.3f, 17.5f * ImGui::GetFrameHeight()) : 0.0f;
    const float image_h = avail.y - legend_height(legend, image_w) - table_h;
    ImGui::BeginGroup();
    view_image(s, view, ImVec2(image_w, image_h));
    draw_legend(legend, image_w);
    ImGui::EndGroup();
    if (!table) return;
    if (beside) ImGui::SameLine();
    factor_table(po, ImVec2(table_w, beside ? avail.y : table_h));
    record_item_rect(s, "lobes/factor-table");
}

// The distance tab: one level's jump-flood distance field (P24), as an isosurface, a slice
// coloured by distance with its gradient, and a click that reads both fields at a voxel.
void distance_tab(GuiState& s) {
    DistanceFieldSettings st = s.distance_view.settings();
    const CascadeVolume* vol = s.shown_distance.get();
    bool changed = false;
    const int levels = vol ? vol->level_count() : 1;
    const int r = vol ? vol->resolution : 32;
    ImGui::SetNextItemWidth(80);
    changed |= ImGui::SliderInt("level", &st.level, 0, std::max(levels - 1, 0));
    flow(labelled_width(90, "field"));
    ImGui::SetNextItemWidth(90);
    int field = st.field == DistanceField::Lights ? 1 : 0;
    if (ImGui::Combo("field", &field, "geometry\0lights\0")) {
        st.field = field == 1 ? DistanceField::Lights : DistanceField::Geometry;
        changed = true;
    }
    flow(checkbox_width("iso"));
    changed |= ImGui::Checkbox("iso", &st.show_iso);
    flow(labelled_width(110, "distance"));
    ImGui::SetNextItemWidth(110);
    changed |= ImGui::SliderFloat("distance", &st.iso, 0.5f, float(r), "%.1f vox");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the isosurface's distance, in voxels of the level");
    flow(checkbox_width("slice"));
    changed |= ImGui::Checkbox("slice", &st.show_slice);
    flow(labelled_width(50, "axis"));
    ImGui::SetNextItemWidth(50);
    changed |= ImGui::Combo("axis", &st.slice_axis, "x\0y\0z\0");
    flow(labelled_width(90, "index"));
    ImGui::SetNextItemWidth(90);
    changed |= ImGui::SliderInt("index", &st.slice_index, 0, r - 1);
    flow(checkbox_width("glyphs"));
    changed |= ImGui::Checkbox("glyphs", &st.glyphs);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the field's gradient on the slice, every few voxels (away from the nearest seed)");
    flow(labelled_width(70, "every"));
    ImGui::SetNextItemWidth(70);
    changed |= ImGui::SliderInt("every", &st.glyph_stride, 1, 8);
    flow(checkbox_width("mesh"));
    changed |= ImGui::Checkbox("mesh", &st.show_mesh);
    flow(button_width("refresh"));
    if (ImGui::Button("refresh")) request_distance_snapshot(s);
    flow(button_width("reset camera"));
    if (ImGui::Button("reset camera")) {
        s.distance_view.frame_level();
        ++s.camera_events[s.distance_view.name()]["reset"];
        s.view_dirty = true;
    }
    record_item_rect(s, std::string(s.distance_view.name()) + "/reset-camera");
    if (s.distance_view.march()) {
        flow(button_width("frame march"));
        if (ImGui::Button("frame march")) {
            s.distance_view.frame_march();
            ++s.camera_events[s.distance_view.name()]["frame-march"];
            s.view_dirty = true;
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("frame the picked pixel's reflected march (its spheres) from the side");
        record_item_rect(s, std::string(s.distance_view.name()) + "/frame-march");
    }
    if (changed) {
        s.distance_settings = st;
        s.distance_view.set_settings(st);
        s.view_dirty = true;
    }
    if (!vol) {
        ImGui::TextColored(kDim, "waiting for a snapshot of the distance texture...");
        return;
    }
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const ViewLegend legend = s.distance_view.legend();
    const int text_lines = s.shown_pick ? 2 : 1;  // the pick's voxel, and the picked pixel's march
    const float below = text_lines * ImGui::GetTextLineHeightWithSpacing() + legend_height(legend, avail.x);
    auto [px, py] = view_image(s, s.distance_view, ImVec2(avail.x, avail.y - below));
    draw_legend(legend, avail.x);
    if (px >= 0) {
        if (auto p = s.distance_view.pick(px, py)) {
            char text[200];
            std::snprintf(text, sizeof(text), "level %d voxel (%d,%d,%d) at (%.2f,%.2f,%.2f): geometry %.2f, lights %.2f voxels",
                          p->level, p->voxel.x, p->voxel.y, p->voxel.z, p->centre.x, p->centre.y, p->centre.z, p->geometry,
                          p->lights);
            s.picked_distance_text = text;
        } else {
            s.picked_distance_text = "no voxel there";
        }
        if (s.make_gl_current) s.make_gl_current();
    }
    if (const ConePick* pick = s.shown_pick.get()) {
        if (const auto& m = s.distance_view.march()) {
            char hit[32] = "none";
            if (m->hit_distance >= 0.0f) std::snprintf(hit, sizeof(hit), "%.2f m", double(m->hit_distance));
            ImGui::Text("march of pixel (%u, %u): %zu steps, ended: %s, first hit %s", pick->cones.x, pick->cones.y,
                        m->steps.size(), march_end_name(m->end), hit);
        } else {
            ImGui::TextColored(kDim, "%s", pick->march_note.empty() ? "no march at the picked pixel" : pick->march_note.c_str());
        }
    }
    ImGui::Text("%s | distance of frame %llu, render %.0f ms",
                s.picked_distance_text.empty() ? "click the slice or surface to read a voxel" : s.picked_distance_text.c_str(),
                (unsigned long long)vol->frame, s.view_render_ms);
}

}  // namespace

void request_distance_snapshot(GuiState& s) {
    s.distance_wanted = true;
    s.worker->request_cascade_volume("distance");
}

void request_cascade_snapshot(GuiState& s) {
    // One snapshot slot serves both volume tabs: the distance tab asks for its own texture.
    if (s.view_tab == "distance") {
        request_distance_snapshot(s);
        return;
    }
    s.distance_wanted = false;  // this request replaces the distance tab's (one slot)
    if (s.cascade_texture == "auto") s.worker->request_cascade_volumes(cascade_opening_candidates());
    else s.worker->request_cascade_volume(s.cascade_texture);
}

void take_view_snapshots(GuiState& s) {
    // The render camera in the cascades view (drawn there; it also picks the level it opens on),
    // at most 4 times a second while flying: each change re-renders the view (30-100 ms).
    const Camera& cam = s.controls.camera;
    const bool moved = cam.eye != s.cascade_camera_eye || cam.target != s.cascade_camera_target;
    if (!s.cascade_camera_set || (moved && ImGui::GetTime() - s.cascade_camera_at > 0.25)) {
        s.cascade_camera_at = ImGui::GetTime();
        s.cascade_camera_eye = cam.eye;
        s.cascade_camera_target = cam.target;
        s.cascade_camera_set = true;
        s.cascade_view.set_camera(cam.eye, cam.target);
        if (s.view_tab == "cascades") s.view_dirty = true;
    }
    if (auto volumes = s.worker->cascade_volumes(); !volumes.empty() && volumes.front() != s.last_worker_volume &&
                                                   s.distance_wanted && volumes.size() == 1 && volumes.front()->texture == "distance") {
        s.last_worker_volume = volumes.front();
        s.distance_wanted = false;
        s.shown_distance = volumes.front();
        s.distance_view.set_volume(s.shown_distance);
        s.distance_settings = s.distance_view.settings();
        s.view_dirty = true;
    }
    if (auto volumes = s.worker->cascade_volumes(); !volumes.empty() && volumes.front() != s.last_worker_volume) {
        s.last_worker_volume = volumes.front();
        s.capture_volume.clear();  // a live snapshot replaces a capture's
        if (volumes.size() > 1) {
            // The opening candidates (`auto`): the one that shows the most, from now on the texture asked for.
            const auto begin = std::chrono::steady_clock::now();
            const int chosen = s.cascade_view.open_on_most_shown(volumes);
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
            s.shown_volume = volumes[size_t(std::max(chosen, 0))];
            s.cascade_texture = s.shown_volume->texture;
            std::printf("gui: cascades view %s (measured and built in %.0f ms)\n", s.cascade_view.opening().reason.c_str(), ms);
            std::fflush(stdout);
        } else {
            s.shown_volume = volumes.front();
            s.cascade_view.set_volume(volumes.front());
        }
        s.cascade_settings = s.cascade_view.settings();
        s.view_dirty = true;
    }
    if (auto particles = s.worker->particle_volume(); particles && particles != s.last_particle_volume) {
        s.last_particle_volume = particles;
        s.capture_volume.clear();  // a live snapshot replaces a capture's
        s.cascade_view.set_particle_volume(particles);
        s.shown_volume = s.cascade_view.shared_volume();
        s.cascade_texture = kParticleVolumeTexture;
        s.cascade_settings = s.cascade_view.settings();
        s.view_dirty = true;
        std::printf("gui: cascades view shows the %s\n", s.cascade_view.legend().note.c_str());
        std::fflush(stdout);
    }
    if (auto pick = s.worker->pick(); pick && pick != s.shown_pick) {
        s.shown_pick = pick;
        s.cone_view.set_cones(pick->cones, pick->placement);
        std::array<float, CASCADE_DIRECTIONS> array_visibility;
        for (size_t i = 0; i < array_visibility.size(); ++i) array_visibility[i] = pick->occlusion.cones[i].array;
        s.cone_view.set_occlusion(array_visibility);
        s.lobe_view.set_pixel(pick->occlusion);
        s.lobe_view.set_object(pick->object ? &*pick->object : nullptr, pick->point_in_object);
        s.distance_view.set_march(pick->march);
        if (s.frame_march_wanted && s.distance_view.frame_march()) s.frame_march_wanted = false;
        s.lobe_view.set_particle(pick->particle, pick->particle_note);
        s.lobe_view.set_subsurface(pick->subsurface, pick->subsurface_note);
        if (s.lobe_mode_wanted) {  // --lobe-mode: once the pick has what it names
            s.lobe_view.set_mode(*s.lobe_mode_wanted);
            if (s.lobe_view.mode() == *s.lobe_mode_wanted) s.lobe_mode_wanted.reset();
        }
        s.view_dirty = true;
    }
}

void draw_views_panel(GuiState& s) {
    if (begin_panel(s, "3D views")) {
        if (ImGui::BeginTabBar("views")) {
            for (const char* tab : {"cascades", "cones", "lobes", "distance"}) {
                const bool force = s.select_tab && s.view_tab == tab;
                const bool open = ImGui::BeginTabItem(tab, nullptr, force ? ImGuiTabItemFlags_SetSelected : 0);
                record_item_rect(s, std::string("tab/") + tab);
                if (open) {
                    if (s.view_tab != tab && !s.select_tab) {
                        s.view_tab = tab;
                        s.view_dirty = true;  // one texture serves both tabs
                        if (s.view_tab == "distance" && !s.shown_distance) request_distance_snapshot(s);
                        if (s.view_tab == "cascades" && !s.shown_volume) request_cascade_snapshot(s);
                    }
                    if (s.view_tab == tab) {
                        if (s.view_tab == std::string("cascades")) cascades_tab(s);
                        else if (s.view_tab == std::string("cones")) cones_tab(s);
                        else if (s.view_tab == std::string("lobes")) lobes_tab(s);
                        else distance_tab(s);
                    }
                    ImGui::EndTabItem();
                }
            }
            s.select_tab = false;
            ImGui::EndTabBar();
        }
    }
    ImGui::End();
}

}  // namespace cs
