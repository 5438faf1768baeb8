#include "workbench/gui/gui_command.h"

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/cascades/cascade_export.h"
#include "core/output/image_writer.h"
#include "core/scene/probe_scenes.h"
#include "core/vk/context.h"
#include "workbench/gui/capture_panel.h"
#include "workbench/gui/gui_state.h"

namespace cs {

namespace fs = std::filesystem;

namespace {

// The UI draws at most this often: on 2 cores a UI spinning flat out takes a core from the GI frame.
constexpr double kUiFramePeriodMs = 33.0;
// A scripted run lasts at least this long, so the shader watcher (which polls every 0.5 s) sees
// a shader saved just after start even when the frames are fast (a GPU): the hot reload test.
constexpr double kScriptMinimumS = 2.0;
// A scripted run that has not finished by then has hung.
constexpr double kScriptTimeoutS = 600.0;

std::string glfw_error;
void on_glfw_error(int code, const char* message) { glfw_error = std::to_string(code) + ": " + message; }

int bad_input(const std::string& message) {
    std::fprintf(stderr, "conescope gui: %s\n", message.c_str());
    return 2;
}

std::string known_views() {
    std::string list;
    for (const auto& v : viewport_views()) list += std::string(list.empty() ? "" : ", ") + v.name;
    return list + ", cascades, cones";
}

nlohmann::ordered_json rect_json(const PanelRect& r) { return {{"x", r.x}, {"y", r.y}, {"w", r.w}, {"h", r.h}}; }

nlohmann::ordered_json stats_json(const TimingStats& t) {
    return {{"median", t.median}, {"min", t.min}, {"max", t.max}, {"count", t.count}};
}

}  // namespace

std::string layout_path_for(const std::string& screenshot) {
    fs::path p(screenshot);
    return (p.parent_path() / (p.stem().string() + ".layout.json")).string();
}

void add_gui_flags(CLI::App& cmd, GuiOptions& o) {
    o.session.out = "";  // the GUI writes no output directory
    o.session.size = "320x180";  // small: on lavapipe the screen passes cost tens of ms here, not hundreds
    add_session_flags(cmd, o.session);
    cmd.get_option("--frames")->description("scripted run: render N GI frames, fill the views, (screenshot,) exit");
    cmd.get_option("--size")->description("render size WIDTHxHEIGHT (the window is 1280x800)");
    cmd.add_option("--screenshot", o.screenshot,
                   "scripted run: write a PNG of the whole window, and its panel layout as NAME.layout.json");
    cmd.add_option("--view", o.view, "viewport view (" + known_views() + "; the last two pick the 3D view tab)")
        ->capture_default_str();
    cmd.add_option("--texture", o.texture, "cascade texture the cascades view shows")->capture_default_str();
    cmd.add_option("--cascade-mode", o.cascade_mode, "cascades view: cubes or volume")->capture_default_str();
    cmd.add_option("--pick", o.pick, "scripted run: the render pixel X,Y whose cones the cone view shows (default: the centre)");
    cmd.add_option("--record", o.record, "record the session to this capture file from the first frame (the Record button)");
    cmd.add_option("--capture", o.capture, "open this capture in the Capture panel (read-only)");
    cmd.add_option("--capture-frame", o.capture_frame,
                   "with --capture: the frame to show (its stored image in the viewport, stored cascades in the view)");
}

int gui_command(GuiOptions o, const CLI::App* cmd) {
    o.scripted = cmd && cmd->get_option("--frames")->count() > 0;
    const bool view_3d = o.view == "cascades" || o.view == "cones";
    if (!view_3d && !is_viewport_view(o.view)) return bad_input("--view " + o.view + ": unknown view (known: " + known_views() + ")");
    const auto& textures = cascade_texture_names();
    if (std::find(textures.begin(), textures.end(), o.texture) == textures.end()) {
        std::string known;
        for (const auto& t : textures) known += (known.empty() ? "" : ", ") + t;
        return bad_input("--texture " + o.texture + ": unknown cascade texture (known: " + known + ")");
    }
    if (o.cascade_mode != "cubes" && o.cascade_mode != "volume")
        return bad_input("--cascade-mode " + o.cascade_mode + ": expected cubes or volume");
    if (!o.screenshot.empty()) {
        if (!o.scripted) return bad_input("--screenshot " + o.screenshot + ": needs --frames N (a scripted run)");
        if (fs::path(o.screenshot).extension() != ".png")
            return bad_input("--screenshot " + o.screenshot + ": expected a .png file name");
        const fs::path dir = fs::path(o.screenshot).parent_path();
        if (!dir.empty() && !fs::is_directory(dir))
            return bad_input("--screenshot " + o.screenshot + ": directory " + dir.string() + " does not exist");
        if (int code = refuse_existing_file(o.screenshot, "--screenshot", o.session.force, "gui")) return code;
        if (int code = refuse_existing_file(layout_path_for(o.screenshot), "--screenshot (its layout sidecar)",
                                            o.session.force, "gui"))
            return code;
    }

    if (!o.record.empty()) {
        const fs::path dir = fs::path(o.record).parent_path();
        if (!dir.empty() && !fs::is_directory(dir))
            return bad_input("--record " + o.record + ": directory " + dir.string() + " does not exist");
        if (int code = refuse_existing_file(o.record, "--record", o.session.force, "gui")) return code;
        if (fs::exists(o.record)) fs::remove(o.record);  // --force: asked to overwrite it
    }
    if (cmd && cmd->get_option("--capture-frame")->count() > 0 && o.capture.empty())
        return bad_input("--capture-frame: needs --capture FILE");
    if (!o.capture.empty()) {
        auto reader = CaptureReader::open(o.capture);
        if (!reader) return bad_input(reader.error().message);
        if (o.capture_frame < 0 || o.capture_frame >= int((*reader)->frame_count()))
            return bad_input("--capture-frame " + std::to_string(o.capture_frame) + ": " + o.capture + " has frames 0.." +
                             std::to_string(int((*reader)->frame_count()) - 1));
    }

    Session session;
    o.session.frame_count_used = o.scripted;
    if (int code = open_session(o.session, "gui", session)) return code;
    uint32_t pick_x = session.size.width / 2, pick_y = session.size.height / 2;
    if (!o.pick.empty()) {
        char rest = 0;
        if (std::sscanf(o.pick.c_str(), "%u,%u%c", &pick_x, &pick_y, &rest) != 2 || pick_x >= session.size.width ||
            pick_y >= session.size.height)
            return bad_input("--pick " + o.pick + ": expected X,Y of a pixel of the " + std::to_string(session.size.width) +
                             "x" + std::to_string(session.size.height) + " render");
        if (!o.scripted) return bad_input("--pick " + o.pick + ": needs --frames N (a scripted run)");
    }

    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        const char* display = std::getenv("DISPLAY");
        std::fprintf(stderr,
                     "conescope gui: cannot open a window (%s; DISPLAY is %s). Run it on a desktop, or under a "
                     "virtual X server: `xvfb-run -a conescope gui`; `conescope run` renders headless.\n",
                     glfw_error.c_str(), display && *display ? display : "unset");
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);  // the panels have a fixed layout (no docking in ImGui 1.86)
    GLFWwindow* window = glfwCreateWindow(kWindowWidth, kWindowHeight, ("ConeScope - " + session.scene.name).c_str(),
                                          nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "conescope gui: cannot create an OpenGL 3.3 window (%s)\n", glfw_error.c_str());
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(0);  // pacing is ours (kUiFramePeriodMs); Xvfb has no vsync anyway

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    pin_loaded_libraries();  // the GL driver, for LeakSanitizer (core/vk/context.h)

    int exit_code = 0;
    std::string scripted_error;
    nlohmann::ordered_json layout;
    {
        auto state = std::make_unique<GuiState>();
        GuiState& s = *state;
        s.make_gl_current = [window] { glfwMakeContextCurrent(window); };
        {
            // Record's default file: out/gui-<UTC time>.capture, a new name each session.
            std::string stamp = utc_now_iso8601();
            stamp.erase(std::remove(stamp.begin(), stamp.end(), ':'), stamp.end());
            std::snprintf(s.record_path, sizeof s.record_path, "out/gui-%s.capture", stamp.c_str());
        }
        s.controls.params = session.params;
        s.controls.camera = session.scene.camera;
        s.controls.width = session.size.width;
        s.controls.height = session.size.height;
        s.controls.view = view_3d ? "final" : o.view;
        s.controls.max_frames = o.scripted ? uint64_t(o.session.frames) : 0;
        s.view_tab = o.view == "cones" ? "cones" : "cascades";
        s.cascade_texture = o.texture;
        s.cascade_settings.as_volume = o.cascade_mode == "volume";
        s.cascade_view.set_settings(s.cascade_settings);
        const SceneTriangles mesh = scene_triangles(session.scene, 0.0);
        s.cascade_view.set_scene_mesh(mesh);
        s.cone_view.set_scene_mesh(mesh);
        s.cone_view.show_scene_mesh(true);
        const std::string device = session.ctx->info().name;
        const Camera scene_camera = session.scene.camera;
        const bool builtin = o.session.scene == "demo" || o.session.scene == "cornell";
        RenderWorker worker(std::move(session.ctx), session.scene, s.controls,
                            builtin ? "builtin:" + o.session.scene : (is_probe_scene_name(o.session.scene) ? o.session.scene : fs::absolute(o.session.scene).string()), o.record);
        s.worker = &worker;
        ReferenceWorker reference(session.scene);
        s.reference = &reference;
        if (!o.capture.empty()) {
            Status shown = open_capture(s, o.capture);
            if (shown) {
                auto volumes = s.capture->volume_names(uint32_t(o.capture_frame));
                shown = volumes ? show_capture_frame(s, o.capture_frame, volumes->empty() ? "" : volumes->front())
                                : Status(volumes.error());
            }
            if (!shown) s.capture_message = shown.error().message;
            s.capture_in_viewport = s.capture_texture_frame == o.capture_frame;
        }

        enum class Script { Frames, Views, Settle, Done } phase = Script::Frames;
        int settle_frames = 0;
        uint64_t ui_frames = 0;
        const auto started = std::chrono::steady_clock::now();
        auto seconds_since_start = [&] {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        };
        bool requested_initial_volume = false;
        while (!glfwWindowShouldClose(window)) {
            const auto frame_begin = std::chrono::steady_clock::now();
            glfwPollEvents();

            if (auto r = worker.latest(); r && r != s.report) {
                if (!s.report) {
                    std::printf("gui: first frame shown\n");
                    std::fflush(stdout);  // input tests wait for this line before clicking
                }
                s.report = r;
                upload_rgba_texture(s.viewport_texture, int(r->width), int(r->height), r->rgba.data(), true);
                s.reference_compared_to.reset();  // the reference views redraw over the new frame
                if (!r->level_bounds.empty() && s.capture_volume.empty()) {  // a capture's volume has its own
                    s.cascade_view.set_level_bounds(r->level_bounds, r->updated_levels);
                    if (s.view_tab == "cascades") s.view_dirty = true;
                }
                if (!requested_initial_volume && !o.scripted) {
                    worker.request_cascade_volume(s.cascade_texture);
                    requested_initial_volume = true;
                }
                if (s.cascade_live && seconds_since_start() - s.cascade_requested_at > 1.0) {
                    worker.request_cascade_volume(s.cascade_texture);
                    s.cascade_requested_at = seconds_since_start();
                }
            }
            update_reference_view(s);
            const std::string worker_error = worker.error();
            if (!worker_error.empty()) s.error = worker_error;

            if (o.scripted) {
                if (phase == Script::Frames && s.report && s.report->frames_total >= uint64_t(o.session.frames)) {
                    // Fill both 3D views: the cascades' texture and the centre pixel's (or --pick's)
                    // cones, unless a click in the viewport picked a pixel already.
                    if (s.capture_volume.empty()) worker.request_cascade_volume(s.cascade_texture);  // else the capture's
                    if (!s.user_picked) worker.request_pick(pick_x, pick_y);
                    phase = Script::Views;
                } else if (phase == Script::Views) {
                    const bool cascades_on = s.controls.params.get_bool("cascades.enabled");
                    if (!cascades_on || (s.shown_volume && s.shown_pick && !s.view_dirty)) phase = Script::Settle;
                } else if (phase == Script::Settle && ++settle_frames >= 3 && seconds_since_start() > kScriptMinimumS &&
                           (!shows_reference(s) || s.reference_final)) {  // the reference views wait for its first pass
                    phase = Script::Done;  // this frame is the screenshot
                }
                if (seconds_since_start() > kScriptTimeoutS) {
                    scripted_error = "the scripted run did not finish in " + std::to_string(int(kScriptTimeoutS)) + " s";
                    break;
                }
            }

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            s.rects.clear();
            draw_viewport_panel(s);
            draw_timings_panel(s);
            draw_views_panel(s);
            draw_parameters_panel(s);
            draw_memory_panel(s);
            draw_capture_panel(s);
            ImGui::Render();
            if (s.controls_dirty) {
                worker.set_controls(s.controls);
                s.controls_dirty = false;
            }

            int fb_w = 0, fb_h = 0;
            glfwGetFramebufferSize(window, &fb_w, &fb_h);
            glViewport(0, 0, fb_w, fb_h);
            glClearColor(0.05f, 0.05f, 0.06f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            ++ui_frames;

            if (phase == Script::Done) {
                if (!o.screenshot.empty()) {
                    // The back buffer as a person would see it after the swap.
                    std::vector<uint8_t> rgba(size_t(fb_w) * size_t(fb_h) * 4);
                    glReadBuffer(GL_BACK);
                    glPixelStorei(GL_PACK_ALIGNMENT, 1);
                    glReadPixels(0, 0, fb_w, fb_h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
                    ImageSnapshot shot;
                    shot.name = "window";
                    shot.width = uint32_t(fb_w);
                    shot.height = uint32_t(fb_h);
                    shot.channels = 4;
                    shot.srgb_encoded = true;
                    shot.pixels.resize(rgba.size());
                    for (int y = 0; y < fb_h; ++y)  // GL reads bottom-up
                        for (size_t i = 0; i < size_t(fb_w) * 4; ++i)
                            shot.pixels[size_t(y) * size_t(fb_w) * 4 + i] =
                                i % 4 == 3 ? 1.0f : float(rgba[size_t(fb_h - 1 - y) * size_t(fb_w) * 4 + i]) / 255.0f;
                    if (auto st = write_png(o.screenshot, shot); !st) {
                        std::fprintf(stderr, "conescope gui: --screenshot %s\n", st.error().message.c_str());
                        exit_code = 2;
                    }
                }
                layout["schema"] = "conescope-gui-layout/1";
                layout["window"] = {{"w", kWindowWidth}, {"h", kWindowHeight}};
                layout["framebuffer"] = {{"w", fb_w}, {"h", fb_h}};
                nlohmann::ordered_json panels;
                for (const auto& [name, rect] : s.rects) panels[name] = rect_json(rect);
                layout["rects"] = panels;
                layout["viewport_view"] = s.controls.view;
                layout["view_tab"] = s.view_tab;
                layout["render_size"] = {{"w", s.controls.width}, {"h", s.controls.height}};
                layout["device"] = device;
                layout["gi_frames"] = s.report ? s.report->frames_total : 0;
                layout["gi_frame_worker_ms"] = s.report ? s.report->worker_ms : 0.0;
                layout["ui_frames"] = ui_frames;
                layout["ui_ms"] = stats_json(s.ui_ms.stats());
                layout["view_render_ms"] = s.view_render_ms;
                // A click on the cascades view, scripted: at the screen position of the first drawn
                // voxel's centre (the view must have been rendered: it is the tab shown).
                if (s.view_tab == "cascades" && s.shown_volume && !s.cascade_settings.as_volume) {
                    const CascadeVolume& v = *s.shown_volume;
                    const int l = s.cascade_settings.level, r = v.resolution;
                    for (int i = 0; i < r * r * r; ++i) {
                        const glm::ivec3 voxel(i % r, (i / r) % r, i / (r * r));
                        const auto values = voxel_values(v, l, voxel);
                        if (values.empty()) break;
                        const glm::vec4& t = values[size_t(s.cascade_settings.slot)];
                        if (0.2126f * t.r + 0.7152f * t.g + 0.0722f * t.b <= s.cascade_settings.threshold) continue;
                        const CascadeLevelBounds& b = v.levels[size_t(l)];
                        const glm::vec3 c = b.min + (glm::vec3(voxel) + 0.5f) * b.voxel;
                        const double world[3] = {c.x, c.y, c.z};
                        int px = 0, py = 0;
                        if (!s.cascade_view.screen_position(world, px, py)) continue;
                        nlohmann::ordered_json pick = {{"pixel", {px, py}}, {"aimed_at", {voxel.x, voxel.y, voxel.z}}};
                        if (auto picked = s.cascade_view.pick(px, py)) {
                            const glm::vec4 value = picked->values[size_t(s.cascade_settings.slot)];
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
                            pick["threshold"] = s.cascade_settings.threshold;
                        }
                        layout["voxel_pick"] = pick;
                        glfwMakeContextCurrent(window);
                        break;
                    }
                }
                if (s.capture) {
                    nlohmann::ordered_json c = {{"path", o.capture}, {"frames", s.capture->frame_count()},
                                                {"frame", s.capture_frame},
                                                {"stored_image_in_viewport", s.capture_in_viewport},
                                                {"cascade_texture", s.capture_volume}, {"message", s.capture_message}};
                    if (s.capture_in_viewport) c["image_size"] = {{"w", s.capture_image_w}, {"h", s.capture_image_h}};
                    layout["capture"] = c;
                }
                const RecordingStatus rec = worker.recording();
                if (!rec.path.empty())
                    layout["recording"] = {{"path", rec.path}, {"active", rec.active}, {"frames", rec.frames}, {"message", rec.message}};
                layout["cone_pick"] = s.shown_pick && s.shown_pick->cones.hit;
                layout["cone_picked_by"] = s.user_picked ? "click" : "script";
                const Camera& cam = s.controls.camera;
                layout["camera"] = {{"eye", {cam.eye.x, cam.eye.y, cam.eye.z}},
                                    {"target", {cam.target.x, cam.target.y, cam.target.z}}};
                layout["scene_camera"] = {{"eye", {scene_camera.eye.x, scene_camera.eye.y, scene_camera.eye.z}},
                                          {"target", {scene_camera.target.x, scene_camera.target.y, scene_camera.target.z}}};
                if (s.shown_pick) {
                    const PixelCones& pc = s.shown_pick->cones;
                    layout["cone_pixel"] = {pc.x, pc.y};
                    layout["cone_start_level"] = pc.start_level;
                    layout["cone_origin"] = {pc.origin.x, pc.origin.y, pc.origin.z};
                }
                if (shows_reference(s)) {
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
                    layout["reference"] = ref;
                }
                layout["validation_errors"] = s.report ? s.report->validation_errors : 0;
                glfwSwapBuffers(window);
                break;
            }
            glfwSwapBuffers(window);

            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_begin).count();
            s.last_ui_ms = ms;
            s.ui_ms.add(ms);
            if (ms < kUiFramePeriodMs)
                std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(kUiFramePeriodMs - ms));
        }
        const TimingStats ui = s.ui_ms.stats();
        std::printf("gui: %llu UI frames, UI frame %.1f ms median (min %.1f, max %.1f), last 3D view render %.1f ms, "
                    "last GI frame %.1f ms on the worker\n",
                    (unsigned long long)ui_frames, ui.median, ui.min, ui.max, s.view_render_ms,
                    s.report ? s.report->worker_ms : 0.0);
        if (s.report && s.report->validation_errors > 0) {
            std::fprintf(stderr, "conescope gui: %u Vulkan validation error(s), printed above\n", s.report->validation_errors);
            exit_code = 1;
        }
        if (glfwGetCurrentContext() != window) glfwMakeContextCurrent(window);
        if (s.viewport_texture) glDeleteTextures(1, &s.viewport_texture);
        if (s.view_texture) glDeleteTextures(1, &s.view_texture);
        s.worker = nullptr;
        state.reset();  // the views' VTK windows, while X and the GL context are still up
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();

    if (!scripted_error.empty()) {
        std::fprintf(stderr, "conescope gui: %s\n", scripted_error.c_str());
        return 1;
    }
    if (!o.screenshot.empty() && exit_code == 0) {
        if (auto st = write_text_file(layout_path_for(o.screenshot), layout.dump(2) + "\n"); !st) {
            std::fprintf(stderr, "conescope gui: %s\n", st.error().message.c_str());
            return 2;
        }
        std::printf("wrote:\n  %s\n  %s\n", o.screenshot.c_str(), layout_path_for(o.screenshot).c_str());
    }
    return exit_code;
}

}  // namespace cs
