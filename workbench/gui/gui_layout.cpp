#include "workbench/gui/gui_layout.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace cs {

namespace {

nlohmann::ordered_json rect_json(const PanelRect& r) { return {{"x", r.x}, {"y", r.y}, {"w", r.w}, {"h", r.h}}; }

nlohmann::ordered_json legend_json(const ViewLegend& legend) {
    nlohmann::ordered_json entries = nlohmann::ordered_json::array();
    for (const LegendEntry& e : legend.entries) entries.push_back(e.label);
    return {{"entries", entries}, {"ramp", legend.ramp_label}, {"note", legend.note}};
}

nlohmann::ordered_json stats_json(const TimingStats& t) {
    return {{"median", t.median}, {"min", t.min}, {"max", t.max}, {"count", t.count}};
}

// A click on the cascades view, scripted: at the screen position of the first drawn voxel's
// centre (the view must have been rendered: it is the tab shown). Null when no drawn voxel is
// on screen.
nlohmann::ordered_json scripted_voxel_pick(GuiState& s) {
    const CascadeVolume& v = *s.shown_volume;
    const int l = s.cascade_settings.level, r = v.resolution;
    for (int i = 0; i < r * r * r; ++i) {
        const glm::ivec3 voxel(i % r, (i / r) % r, i / (r * r));
        const auto values = voxel_values(v, l, voxel);
        if (values.empty()) break;
        const glm::vec4 t = shown_value(values, s.cascade_settings.slot, s.cascade_settings.component);
        // The particle volume's one channel is its extinction; a cascade texture's, luminance.
        const bool particles = s.cascade_view.particle_volume() != nullptr;
        if ((particles ? t.r : 0.2126f * t.r + 0.7152f * t.g + 0.0722f * t.b) <= s.cascade_view.shown_threshold()) continue;
        const CascadeLevelBounds& b = v.levels[size_t(l)];
        const glm::vec3 c = b.min + (glm::vec3(voxel) + 0.5f) * b.voxel;
        const double world[3] = {c.x, c.y, c.z};
        int px = 0, py = 0;
        if (!s.cascade_view.screen_position(world, px, py)) continue;
        nlohmann::ordered_json pick = {{"pixel", {px, py}}, {"aimed_at", {voxel.x, voxel.y, voxel.z}}};
        if (auto picked = s.cascade_view.pick(px, py)) {
            const glm::vec4 value = shown_value(picked->values, s.cascade_settings.slot, s.cascade_settings.component);
            pick["level"] = picked->level;
            pick["voxel"] = {picked->voxel.x, picked->voxel.y, picked->voxel.z};
            pick["value"] = {value.r, value.g, value.b, value.a};
            // Where the picked voxel's centre and its neighbour's land: how far
            // the click may be from the centre (a voxel's size on screen).
            const double pc[3] = {picked->centre.x, picked->centre.y, picked->centre.z};
            const double pn[3] = {picked->centre.x + b.voxel, picked->centre.y, picked->centre.z};
            int cx = 0, cy = 0, nx = 0, ny = 0;
            s.cascade_view.screen_position(pc, cx, cy);
            s.cascade_view.screen_position(pn, nx, ny);
            pick["picked_centre_pixel"] = {cx, cy};
            pick["voxel_pixels"] = std::hypot(nx - cx, ny - cy);
            pick["threshold"] = s.cascade_view.shown_threshold();
        }
        s.make_gl_current();  // the pick rendered the view in VTK's own context
        return pick;
    }
    return nullptr;
}

// What the cone view showed, measured on its image (the cones tab was drawn): the image size,
// the cones' share of it and where every cone's axis ends on it.
nlohmann::ordered_json cone_view_json(GuiState& s, bool shown) {
    ConeView& view = s.cone_view;
    nlohmann::ordered_json j = {{"shown", shown},
                                {"image", {view.width(), view.height()}},
                                {"colouring", cone_colouring_name(view.colouring())},
                                {"hover", view.hover()},
                                {"only_cone", s.highlight_cone}};
    j["cone_coverage"] = view.cone_coverage(false);
    j["traced_cone_coverage"] = view.cone_coverage(true);
    s.make_gl_current();  // the coverage renders in VTK's own context
    nlohmann::ordered_json axes = nlohmann::ordered_json::array();
    for (const ConeView::ProjectedAxis& a : view.projected_axes())
        axes.push_back({{"direction", a.direction},
                        {"traced", view.cones().cones[size_t(a.direction)].weight > 0.0f},
                        {"apex", {a.x0, a.y0}},
                        {"end", {a.x1, a.y1}},
                        {"on_screen", a.on_screen},
                        {"array_visibility", view.occlusion()[size_t(a.direction)]}});
    j["axes"] = axes;
    nlohmann::ordered_json hovers = nlohmann::ordered_json::array();
    for (const auto& [cone, where] : s.cone_hovers) hovers.push_back({{"cone", cone}, {"in", where}});
    j["hovers"] = hovers;
    j["legend"] = legend_json(view.legend());
    j["framed"] = view.framed();
    return j;
}

// What the lobes view showed (the picked pixel's SH lobe and its 16 cones, or a dynamic object's
// baked grid), measured on its image, with every cone's factors as the table lists them.
nlohmann::ordered_json lobe_view_json(GuiState& s, bool shown) {
    ShLobeView& view = s.lobe_view;
    const PixelOcclusion& po = view.pixel();
    nlohmann::ordered_json j = {{"shown", shown},
                                {"image", {view.width(), view.height()}},
                                {"mode", ShLobeView::mode_name(view.mode())},
                                {"pixel", {po.x, po.y}},
                                {"texel", {po.texel_x, po.texel_y}},
                                {"array_applied", po.array_applied},
                                {"ssdo_pass_ran", po.ssdo_pass_ran},
                                {"ssdo_sh", {po.ssdo_sh.x, po.ssdo_sh.y, po.ssdo_sh.z, po.ssdo_sh.w}},
                                {"bent_normal", {po.cap_axis.x, po.cap_axis.y, po.cap_axis.z}},
                                {"cap_half_angle_deg", glm::degrees(view.cap_half_angle())},
                                {"capsules_near", po.capsules_near},
                                {"objects_near", po.objects_near}};
    j["lobe_coverage"] = view.lobe_coverage();
    j["cone_coverage"] = view.cone_coverage();
    s.make_gl_current();  // the coverage renders in VTK's own context
    // The cones drawn (pixel mode) with their colours, and every cone's factors (both modes).
    nlohmann::ordered_json cones = nlohmann::ordered_json::array();
    for (const ShLobeView::LobeCone& c : view.cones())
        cones.push_back({{"direction", c.direction}, {"visibility", c.visibility}, {"rgb", c.rgb}});
    j["cone_count"] = view.cones().size();
    j["cones"] = cones;
    nlohmann::ordered_json factors = nlohmann::ordered_json::array();
    for (size_t i = 0; i < po.cones.size(); ++i) {
        const ConeOcclusionFactors& f = po.cones[i];
        factors.push_back({{"direction", i}, {"ssdo", f.ssdo}, {"capsule", f.capsule}, {"dynamic", f.dynamic},
                           {"product", f.product()}, {"array", f.array}});
    }
    j["factors"] = factors;
    j["object"] = {{"available", view.has_object()}, {"stride", view.stride()}, {"drawn_lobes", view.drawn_glyphs()}};
    // P22: the particle in front at the pixel, its vertices' SH and irradiance.
    nlohmann::ordered_json particle = {{"available", view.has_particle()}, {"note", view.particle_note()}};
    if (const auto& p = view.particle()) {
        nlohmann::ordered_json vertices = nlohmann::ordered_json::array();
        for (const ParticleVertexProbe& v : p->vertices)
            vertices.push_back({{"position", {v.position.x, v.position.y, v.position.z}},
                                {"sh_luminance", {sh_luminance(v.sh).x, sh_luminance(v.sh).y, sh_luminance(v.sh).z,
                                                  sh_luminance(v.sh).w}},
                                {"irradiance", {v.irradiance.r, v.irradiance.g, v.irradiance.b}},
                                {"sun_visibility", v.sun_visibility}});
        particle["index"] = p->hit.index;
        particle["vertex"] = p->hit.vertex;
        particle["uv"] = {p->hit.u, p->hit.v};
        particle["centre"] = {p->centre.x, p->centre.y, p->centre.z};
        particle["half_size"] = p->half_size;
        particle["reference_irradiance"] = view.particle_reference();
        particle["vertices"] = vertices;
    }
    j["particle"] = particle;
    // P23: the back-light march at the pixel, sample by sample.
    nlohmann::ordered_json subsurface = {{"available", view.has_subsurface()}, {"note", view.subsurface_note()}};
    if (const auto& t = view.subsurface(); t && t->marched) {
        nlohmann::ordered_json samples = nlohmann::ordered_json::array();
        for (const SubsurfaceSample& m : t->samples)
            samples.push_back({{"point", {m.point.x, m.point.y, m.point.z}},
                               {"t", m.t},
                               {"level", m.level},
                               {"seen", {m.seen.r, m.seen.g, m.seen.b}},
                               {"coverage", m.coverage}});
        subsurface["origin"] = {t->origin.x, t->origin.y, t->origin.z};
        subsurface["direction"] = {t->direction.x, t->direction.y, t->direction.z};
        subsurface["thickness_m"] = t->thickness_m;
        subsurface["transmittance"] = t->transmittance;
        subsurface["translucency"] = t->translucency;
        subsurface["back"] = {t->back.r, t->back.g, t->back.b};
        subsurface["result"] = {t->result.r, t->result.g, t->result.b};
        subsurface["samples"] = samples;
        if (view.mode() == ShLobeView::Mode::Subsurface) subsurface["drawn_lobes"] = view.drawn_glyphs();
    }
    j["subsurface"] = subsurface;
    j["legend"] = legend_json(view.legend());
    j["framed"] = view.framed();
    return j;
}

// What the distance view showed: its settings, what it drew, and a pick aimed at the slice's
// middle voxel (what the click read there; null when that voxel is off screen).
nlohmann::ordered_json distance_view_json(GuiState& s, bool shown) {
    DistanceFieldView& view = s.distance_view;
    const DistanceFieldSettings& st = view.settings();
    nlohmann::ordered_json j = {{"shown", shown},
                                {"image", {view.width(), view.height()}},
                                {"level", st.level},
                                {"field", distance_field_name(st.field)},
                                {"iso", st.iso},
                                {"slice_axis", st.slice_axis},
                                {"slice_index", st.slice_index},
                                {"iso_points", view.iso_points()},
                                {"slice_points", view.slice_points()},
                                {"glyphs", view.glyph_count()},
                                {"distance_max", view.distance_max()}};
    nlohmann::ordered_json pick = nullptr;
    if (const CascadeVolume* v = view.volume(); v && st.level < v->level_count() && v->resolution > 0) {
        glm::ivec3 voxel(v->resolution / 2);
        voxel[st.slice_axis] = std::clamp(st.slice_index, 0, v->resolution - 1);
        const CascadeLevelBounds& b = v->levels[size_t(st.level)];
        const glm::vec3 c = b.min + (glm::vec3(voxel) + 0.5f) * b.voxel;
        const double world[3] = {c.x, c.y, c.z};
        int px = 0, py = 0;
        if (view.screen_position(world, px, py)) {
            pick = {{"pixel", {px, py}}, {"aimed_at", {voxel.x, voxel.y, voxel.z}},
                    {"aimed_value", distance_value(*v, st.level, st.field, voxel)}};
            if (auto p = view.pick(px, py)) {
                pick["voxel"] = {p->voxel.x, p->voxel.y, p->voxel.z};
                pick["geometry"] = p->geometry;
                pick["lights"] = p->lights;
            }
            s.make_gl_current();
        }
    }
    j["pick"] = pick;
    // The picked pixel's march (the specular pass's probe), as drawn: its steps and spheres, and
    // the first steps' points and distances (m) so a test can check them against the field.
    nlohmann::ordered_json march = nullptr;
    if (const auto& m = view.march()) {
        nlohmann::ordered_json steps = nlohmann::ordered_json::array();
        for (size_t i = 0; i < std::min<size_t>(m->steps.size(), 8); ++i) {
            const MarchStep& st_i = m->steps[i];
            steps.push_back({{"point", {st_i.point.x, st_i.point.y, st_i.point.z}},
                             {"distance_m", st_i.distance_m},
                             {"level", st_i.level},
                             {"t", st_i.t},
                             {"action", march_step_action_name(st_i.action)}});
        }
        march = {{"texel", {m->texel.x, m->texel.y}}, {"steps", m->steps.size()}, {"spheres", view.march_spheres()},
                 {"end", march_end_name(m->end)},     {"cones", m->cones},        {"hit_distance", m->hit_distance},
                 {"origin", {m->origin.x, m->origin.y, m->origin.z}},
                 {"direction", {m->direction.x, m->direction.y, m->direction.z}},
                 {"first_steps", steps}};
    } else if (s.shown_pick) {
        march = {{"note", s.shown_pick->march_note}};
    }
    j["march"] = march;
    j["legend"] = legend_json(view.legend());
    j["framed"] = view.framed();
    return j;
}

// A view of the tab not shown has not been drawn, or not since: rendered once at the image size
// of the tab shown, so what it would show on open there can be measured too. True when it has an image.
bool rendered_for_layout(GuiState& s, View& view, bool shown) {
    if (shown || view.width() > 0) return view.width() > 0;
    auto image = s.rects.find("view-image");
    if (image == s.rects.end()) return false;
    std::vector<uint8_t> pixels;
    view.render(int(image->second.w), int(image->second.h), pixels);
    s.make_gl_current();
    return true;
}

// What the cascades view showed, measured on its image (`shown`: its tab was drawn; else as
// rendered_for_layout left it), and the texture it opened on with why.
nlohmann::ordered_json cascade_view_json(GuiState& s, bool shown) {
    CascadeView& view = s.cascade_view;
    const CascadeViewSettings& st = view.settings();
    nlohmann::ordered_json j = {{"shown", shown},
                                {"image", {view.width(), view.height()}},
                                {"texture", view.volume() ? view.volume()->texture : ""},
                                {"level", st.level},
                                {"slot", st.slot},
                                {"all_levels", st.all_levels},
                                {"drawn_voxels", view.drawn_voxels()}};
    j["voxel_coverage"] = view.voxel_coverage();
    s.make_gl_current();
    // The particles' occlusion volume, when it is what the view shows (null otherwise).
    nlohmann::ordered_json particles = nullptr;
    if (const ParticleVolumeSnapshot* p = view.particle_volume()) {
        const glm::vec3 hi = p->max();
        particles = {{"empty", p->empty},
                     {"particles", p->particles},
                     {"frame", p->frame},
                     {"resolution", p->resolution},
                     {"voxel", p->voxel},
                     {"box_min", {p->origin.x, p->origin.y, p->origin.z}},
                     {"box_max", {hi.x, hi.y, hi.z}},
                     {"threshold", st.particle_threshold},
                     {"drawn_voxels", view.drawn_voxels()},
                     {"extinction_min", view.drawn_min()},
                     {"extinction_max", view.drawn_max()}};
        double total = 0.0;  // the volume's extinction integrated over it, m^2 (every voxel's times its volume)
        for (float t : p->extinction.texels) total += double(t);
        particles["extinction_integral_m2"] = total * double(p->voxel) * p->voxel * p->voxel;
    }
    j["particle_volume"] = particles;
    const OpeningChoice& opening = view.opening();
    if (opening.chosen >= 0) {
        nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
        for (const OpeningMeasure& m : opening.measures)
            candidates.push_back({{"texture", m.texture}, {"level", m.level}, {"slot", m.slot},
                                  {"drawn_voxels", m.drawn_voxels}, {"share", m.share}});
        j["opening"] = {{"texture", opening.measures[size_t(opening.chosen)].texture},
                        {"camera_level", opening.camera_level},
                        {"reason", opening.reason},
                        {"candidates", candidates}};
    } else {
        j["opening"] = nullptr;  // a texture asked for (--texture, the combo) or a capture's
    }
    j["legend"] = legend_json(view.legend());
    j["framed"] = view.framed();
    return j;
}

// The window layout in use and where it came from.
nlohmann::ordered_json window_layout_json(const GuiState& s) {
    return {{"path", s.layout_path},
            {"read", s.layout_read},
            {"message", s.layout_message},
            {"enlarged", s.layout.enlarged},
            {"splits", {{"columns", s.layout.columns}, {"left_rows", s.layout.left_rows}, {"right_rows", s.layout.right_rows},
                        {"bottom", s.layout.bottom}, {"memory", s.layout.memory}}},
            {"cone_table_open", s.layout.cone_table_open}};
}

// The reference views' measurements of the frame shown.
nlohmann::ordered_json reference_json(const GuiState& s) {
    nlohmann::ordered_json ref = {{"matches_frame", s.reference_matches}};
    if (s.shown_reference) ref["spp"] = s.shown_reference->spp;
    auto figures = [](const std::optional<ImageComparison>& c) {
        return c ? nlohmann::ordered_json{{"mean_ratio", c->mean_ratio}, {"relative_rmse", c->relative_rmse},
                                          {"matched_relative_rmse", c->matched_relative_rmse},
                                          {"noise_floor", c->noise_floor}}
                 : nlohmann::ordered_json(nullptr);
    };
    ref["final"] = figures(s.reference_final);
    ref["irradiance"] = figures(s.reference_irradiance);
    return ref;
}

}  // namespace

std::string layout_path_for(const std::string& screenshot) {
    std::filesystem::path p(screenshot);
    return (p.parent_path() / (p.stem().string() + ".layout.json")).string();
}

nlohmann::ordered_json rects_json(const GuiState& s) {
    nlohmann::ordered_json rects = nlohmann::ordered_json::object();
    for (const auto& [name, rect] : s.rects) rects[name] = rect_json(rect);
    return rects;
}

nlohmann::ordered_json scripted_layout(GuiState& s, const LayoutRun& run) {
    nlohmann::ordered_json layout;
    layout["schema"] = "conescope-gui-layout/1";
    layout["window"] = {{"w", kWindowWidth}, {"h", kWindowHeight}};
    layout["framebuffer"] = {{"w", run.framebuffer_w}, {"h", run.framebuffer_h}};
    layout["rects"] = rects_json(s);
    layout["viewport_view"] = s.controls.view;
    layout["view_tab"] = s.view_tab;
    layout["render_size"] = {{"w", s.controls.width}, {"h", s.controls.height}};
    layout["device"] = run.device;
    layout["gi_frames"] = s.report ? s.report->frames_total : 0;
    layout["gi_frame_worker_ms"] = s.report ? s.report->worker_ms : 0.0;
    layout["ui_frames"] = run.ui_frames;
    layout["ui_ms"] = stats_json(s.ui_ms.stats());
    layout["view_render_ms"] = s.view_render_ms;
    layout["window_layout"] = window_layout_json(s);
    nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
    for (const GuiState::ViewImageSize& v : s.view_image_sizes)
        sizes.push_back({{"w", v.w}, {"h", v.h}, {"tab", v.tab}, {"enlarged", v.enlarged}});
    layout["view_image_sizes"] = sizes;
    layout["camera_events"] = s.camera_events.empty() ? nlohmann::ordered_json::object() : nlohmann::ordered_json(s.camera_events);
    const bool views_shown = s.panel_rects.count("3D views") > 0;
    const bool cascades_shown = views_shown && s.view_tab == "cascades", cones_shown = views_shown && s.view_tab == "cones";
    if (views_shown && s.shown_volume && rendered_for_layout(s, s.cascade_view, cascades_shown))
        layout["cascade_view"] = cascade_view_json(s, cascades_shown);
    if (views_shown && s.shown_pick && s.shown_pick->cones.hit && rendered_for_layout(s, s.cone_view, cones_shown))
        layout["cone_view"] = cone_view_json(s, cones_shown);
    const bool lobes_shown = views_shown && s.view_tab == "lobes";
    if (views_shown && s.shown_pick && s.shown_pick->has_occlusion && s.shown_pick->occlusion.hit &&
        rendered_for_layout(s, s.lobe_view, lobes_shown))
        layout["lobe_view"] = lobe_view_json(s, lobes_shown);
    const bool distance_shown = views_shown && s.view_tab == "distance";
    if (views_shown && s.shown_distance && rendered_for_layout(s, s.distance_view, distance_shown))
        layout["distance_view"] = distance_view_json(s, distance_shown);
    if (views_shown && s.view_tab == "cascades" && s.shown_volume && !s.cascade_settings.as_volume)
        if (nlohmann::ordered_json pick = scripted_voxel_pick(s); !pick.is_null()) layout["voxel_pick"] = pick;
    if (s.capture) {
        nlohmann::ordered_json c = {{"path", run.capture_path}, {"frames", s.capture->frame_count()},
                                    {"frame", s.capture_frame},
                                    {"stored_image_in_viewport", s.capture_in_viewport},
                                    {"cascade_texture", s.capture_volume}, {"message", s.capture_message}};
        if (s.capture_in_viewport) c["image_size"] = {{"w", s.capture_image_w}, {"h", s.capture_image_h}};
        layout["capture"] = c;
    }
    const RecordingStatus rec = s.worker->recording();
    if (!rec.path.empty())
        layout["recording"] = {{"path", rec.path}, {"active", rec.active}, {"frames", rec.frames}, {"message", rec.message}};
    layout["cone_pick"] = s.shown_pick && s.shown_pick->cones.hit;
    layout["cone_picked_by"] = s.user_picked ? "click" : "script";
    const Camera& cam = s.controls.camera;
    layout["camera"] = {{"eye", {cam.eye.x, cam.eye.y, cam.eye.z}},
                        {"target", {cam.target.x, cam.target.y, cam.target.z}}};
    layout["scene_camera"] = {{"eye", {run.scene_camera.eye.x, run.scene_camera.eye.y, run.scene_camera.eye.z}},
                              {"target", {run.scene_camera.target.x, run.scene_camera.target.y, run.scene_camera.target.z}}};
    if (s.shown_pick) {
        const PixelCones& pc = s.shown_pick->cones;
        layout["cone_pixel"] = {pc.x, pc.y};
        layout["cone_start_level"] = pc.start_level;
        layout["cone_origin"] = {pc.origin.x, pc.origin.y, pc.origin.z};
    }
    if (shows_reference(s)) layout["reference"] = reference_json(s);
    layout["validation_errors"] = s.report ? s.report->validation_errors : 0;
    // The Shaders line of the status panel: the last hot reload's error or status.
    layout["shader_error"] = s.worker->shader_error();
    layout["shader_status"] = s.worker->shader_status();
    return layout;
}

}  // namespace cs
