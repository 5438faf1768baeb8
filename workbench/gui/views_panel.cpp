// The "3D views" panel: the VTK cascades and cone footprint views, rendered offscreen when
// their data, settings or camera change (not every UI frame: a render costs 5-120 ms on llvmpipe).
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "workbench/gui/gui_state.h"

namespace cs {

namespace {

const char* kFaces[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
const ImVec4 kDim(0.6f, 0.6f, 0.6f, 1.0f);

ImTextureID as_id(unsigned texture) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)); }

// Draws the view's image at `size`, re-rendering it first when dirty; orbit on left drag,
// dolly on the wheel. Returns the pixel clicked (no drag), or (-1, -1).
std::pair<int, int> view_image(GuiState& s, View& view, ImVec2 size) {
    const int w = std::max(int(size.x), 16), h = std::max(int(size.y), 16);
    if (w != s.view_width || h != s.view_height) s.view_dirty = true;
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
    if (!ImGui::IsItemHovered()) return clicked;
    ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) {
        view.orbit(-io.MouseDelta.x * 0.4, io.MouseDelta.y * 0.4);
        s.view_dirty = true;
    } else if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
        // A release without a drag past 2 px is a click (the drag delta stays 0 below that).
        const ImVec2 drag = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 2.0f);
        if (drag.x == 0.0f && drag.y == 0.0f) clicked = {int(io.MousePos.x - a.x), int(io.MousePos.y - a.y)};
    }
    if (io.MouseWheel != 0.0f) {
        view.dolly(io.MouseWheel > 0 ? 1.15 : 1.0 / 1.15);
        s.view_dirty = true;
    }
    ImGui::SetTooltip("left drag: orbit; wheel: zoom; click: %s", view.name() == std::string("cascades") ? "read a voxel" : "-");
    return clicked;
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
                s.worker->request_cascade_volume(t);
            }
        ImGui::EndCombo();
    }
    ImGui::SameLine();
    const int levels = vol ? vol->level_count() : 1;
    ImGui::SetNextItemWidth(80);
    changed |= ImGui::SliderInt("level", &st.level, 0, std::max(levels - 1, 0));
    ImGui::SameLine();
    const int slots = vol ? vol->slots : 6;
    char slot_name[16];
    if (slots == 6) std::snprintf(slot_name, sizeof(slot_name), "%s", kFaces[std::clamp(st.slot, 0, 5)]);
    else std::snprintf(slot_name, sizeof(slot_name), "dir-%02d", st.slot);
    ImGui::SetNextItemWidth(90);
    changed |= ImGui::SliderInt(slots == 6 ? "face" : "direction", &st.slot, 0, slots - 1, slot_name);
    ImGui::SameLine();
    int component = int(st.component);
    ImGui::SetNextItemWidth(90);
    if (ImGui::Combo("value", &component, "luminance\0r\0g\0b\0a\0")) {
        st.component = VoxelComponent(component);
        changed = true;
    }

    int mode = st.as_volume ? 1 : 0;
    changed |= ImGui::RadioButton("cubes", &mode, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("volume", &mode, 1);
    st.as_volume = mode == 1;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    changed |= ImGui::SliderFloat("threshold", &st.threshold, 0.0f, float(std::max(s.cascade_view.value_max(), 1e-3)), "%.3f",
                                  ImGuiSliderFlags_Logarithmic);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    int map = st.colour_map == "inferno" ? 1 : st.colour_map == "grey" ? 2 : 0;
    if (ImGui::Combo("colours", &map, "viridis\0inferno\0grey\0")) {
        st.colour_map = map == 1 ? "inferno" : map == 2 ? "grey" : "viridis";
        changed = true;
    }

    changed |= ImGui::Checkbox("slice", &st.slice);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(50);
    changed |= ImGui::Combo("axis", &st.slice_axis, "x\0y\0z\0");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    changed |= ImGui::SliderInt("index", &st.slice_index, 0, vol ? vol->resolution - 1 : 31);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("bounds", &st.show_bounds);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("mesh", &st.show_mesh);
    ImGui::SameLine();
    ImGui::Checkbox("live", &s.cascade_live);
    ImGui::SameLine();
    if (ImGui::Button("refresh")) s.worker->request_cascade_volume(s.cascade_texture);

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
    auto [px, py] = view_image(s, s.cascade_view, ImVec2(avail.x, avail.y - ImGui::GetTextLineHeightWithSpacing()));
    if (px >= 0) {
        if (auto v = s.cascade_view.pick(px, py)) {
            char text[256];
            int n = std::snprintf(text, sizeof(text), "level %d voxel (%d,%d,%d) at (%.2f,%.2f,%.2f):", v->level, v->voxel.x,
                                  v->voxel.y, v->voxel.z, v->centre.x, v->centre.y, v->centre.z);
            const size_t slot = size_t(std::clamp(st.slot, 0, int(v->values.size()) - 1));
            if (!v->values.empty())
                std::snprintf(text + n, sizeof(text) - size_t(n), " %s = (%.3f, %.3f, %.3f, %.3f)", slot_name,
                              v->values[slot].r, v->values[slot].g, v->values[slot].b, v->values[slot].a);
            s.picked_voxel_text = text;
        } else {
            s.picked_voxel_text = "no voxel there";
        }
        if (s.make_gl_current) s.make_gl_current();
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
    ImGui::SameLine();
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
    view_image(s, s.cone_view, ImVec2(ImGui::GetContentRegionAvail().x, 220));
    if (ImGui::BeginTable("cones", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV)) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("cone", ImGuiTableColumnFlags_WidthFixed, 36);
        ImGui::TableSetupColumn("weight", ImGuiTableColumnFlags_WidthFixed, 50);
        ImGui::TableSetupColumn("radiance rgb");
        ImGui::TableSetupColumn("occlusion", ImGuiTableColumnFlags_WidthFixed, 64);
        ImGui::TableSetupColumn("near samples", ImGuiTableColumnFlags_WidthFixed, 84);
        ImGui::TableSetupColumn("levels", ImGuiTableColumnFlags_WidthFixed, 70);
        ImGui::TableHeadersRow();
        for (const ConeFootprint& c : pc.cones) {
            ImGui::TableNextRow();
            if (c.weight <= 0.0f) ImGui::PushStyleColor(ImGuiCol_Text, kDim);
            ImGui::TableNextColumn();
            ImGui::Text("%d", c.direction);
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
            if (c.weight <= 0.0f) ImGui::PopStyleColor();
        }
        ImGui::EndTable();
    }
}

}  // namespace

void draw_views_panel(GuiState& s) {
    const PanelRect& r = panel_layout().at("3D views");
    ImGui::SetNextWindowPos(ImVec2(r.x, r.y), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(r.w, r.h), ImGuiCond_Always);
    if (ImGui::Begin("3D views", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                              ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
        const ImVec2 p = ImGui::GetWindowPos(), sz = ImGui::GetWindowSize();
        s.rects["3D views"] = {p.x, p.y, sz.x, sz.y};
        // New snapshots from the worker.
        if (auto volume = s.worker->cascade_volume(); volume && volume != s.last_worker_volume) {
            s.last_worker_volume = volume;
            s.capture_volume.clear();  // a live snapshot replaces a capture's
            s.shown_volume = volume;
            s.cascade_view.set_volume(volume);
            s.cascade_settings = s.cascade_view.settings();
            s.view_dirty = true;
        }
        if (auto pick = s.worker->pick(); pick && pick != s.shown_pick) {
            s.shown_pick = pick;
            s.cone_view.set_cones(pick->cones, pick->placement);
            s.view_dirty = true;
        }
        if (ImGui::BeginTabBar("views")) {
            for (const char* tab : {"cascades", "cones"}) {
                const bool force = s.select_tab && s.view_tab == tab;
                if (ImGui::BeginTabItem(tab, nullptr, force ? ImGuiTabItemFlags_SetSelected : 0)) {
                    if (s.view_tab != tab && !s.select_tab) {
                        s.view_tab = tab;
                        s.view_dirty = true;  // one texture serves both tabs
                    }
                    if (s.view_tab == tab) {
                        if (s.view_tab == std::string("cascades")) cascades_tab(s);
                        else cones_tab(s);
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
