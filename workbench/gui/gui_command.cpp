#include "workbench/gui/gui_command.h"

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/cascades/cascade_export.h"
#include "core/output/image_writer.h"
#include "core/vk/context.h"
#include "workbench/capture_session.h"
#include "workbench/gui/capture_panel.h"
#include "workbench/gui/gui_layout.h"
#include "workbench/gui/gui_state.h"
#include "workbench/gui/window_layout.h"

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
    return list + ", cascades, cones, lobes, distance";
}

bool is_3d_view(const std::string& view) {
    return view == "cascades" || view == "cones" || view == "lobes" || view == "distance";
}

// --screenshot: a .png in an existing folder, in a scripted run; it and its sidecar new (or --force).
int check_screenshot_option(const GuiOptions& o) {
    if (o.screenshot.empty()) return 0;
    if (!o.scripted) return bad_input("--screenshot " + o.screenshot + ": needs --frames N (a scripted run)");
    if (fs::path(o.screenshot).extension() != ".png") return bad_input("--screenshot " + o.screenshot + ": expected a .png file name");
    const fs::path dir = fs::path(o.screenshot).parent_path();
    if (!dir.empty() && !fs::is_directory(dir))
        return bad_input("--screenshot " + o.screenshot + ": directory " + dir.string() + " does not exist");
    if (int code = refuse_existing_file(o.screenshot, "--screenshot", o.session.force, "gui")) return code;
    return refuse_existing_file(layout_path_for(o.screenshot), "--screenshot (its layout sidecar)", o.session.force, "gui");
}

// The checks the options alone decide, before a device or a window is opened. 0 when they
// pass, else the exit code. --record --force removes the old capture here.
int check_gui_options(const GuiOptions& o, const CLI::App* cmd) {
    if (!is_3d_view(o.view) && !is_viewport_view(o.view))
        return bad_input("--view " + o.view + ": unknown view (known: " + known_views() + ")");
    const auto& textures = cascade_texture_names();
    if (o.texture != "auto" && o.texture != kParticleVolumeTexture &&
        std::find(textures.begin(), textures.end(), o.texture) == textures.end()) {
        std::string known = "auto";
        for (const auto& t : textures) known += ", " + t;
        known += std::string(", ") + kParticleVolumeTexture;
        return bad_input("--texture " + o.texture + ": unknown cascade texture (known: " + known + ")");
    }
    if (o.cascade_mode != "cubes" && o.cascade_mode != "volume")
        return bad_input("--cascade-mode " + o.cascade_mode + ": expected cubes or volume");
    if (o.cone_colour != "level" && o.cone_colour != "radiance" && o.cone_colour != "visibility" && o.cone_colour != "occlusion")
        return bad_input("--cone-colour " + o.cone_colour + ": expected level, radiance, visibility or occlusion");
    if (o.lobe_mode != "pixel" && o.lobe_mode != "object" && o.lobe_mode != "particle" && o.lobe_mode != "subsurface")
        return bad_input("--lobe-mode " + o.lobe_mode + ": expected pixel, object, particle or subsurface");
    if (int code = check_screenshot_option(o)) return code;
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
    return 0;
}

// --pick X,Y: a pixel of the render, in a scripted run (default: the centre). 0 when it is
// one, else the exit code.
int parse_pick(const GuiOptions& o, const Session& session, uint32_t& pick_x, uint32_t& pick_y) {
    pick_x = session.size.width / 2, pick_y = session.size.height / 2;
    if (o.pick.empty()) return 0;
    char rest = 0;
    if (std::sscanf(o.pick.c_str(), "%u,%u%c", &pick_x, &pick_y, &rest) != 2 || pick_x >= session.size.width ||
        pick_y >= session.size.height)
        return bad_input("--pick " + o.pick + ": expected X,Y of a pixel of the " + std::to_string(session.size.width) + "x" +
                         std::to_string(session.size.height) + " render");
    if (!o.scripted) return bad_input("--pick " + o.pick + ": needs --frames N (a scripted run)");
    return 0;
}

// The 1280x800 window with its GL 3.3 context current and ImGui on it; null (the reason
// printed) when there is no display.
GLFWwindow* open_window(const std::string& title) {
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        const char* display = std::getenv("DISPLAY");
        std::fprintf(stderr,
                     "conescope gui: cannot open a window (%s; DISPLAY is %s). Run it on a desktop, or under a "
                     "virtual X server: `xvfb-run -a conescope gui`; `conescope run` renders headless.\n",
                     glfw_error.c_str(), display && *display ? display : "unset");
        return nullptr;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);  // the panels have a fixed layout (no docking in ImGui 1.86)
    GLFWwindow* window = glfwCreateWindow(kWindowWidth, kWindowHeight, title.c_str(), nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "conescope gui: cannot create an OpenGL 3.3 window (%s)\n", glfw_error.c_str());
        glfwTerminate();
        return nullptr;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(0);  // pacing is ours (kUiFramePeriodMs); Xvfb has no vsync anyway

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is ours (window_layout.h), not ImGui's ini
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    pin_loaded_libraries();  // the GL driver, for LeakSanitizer (core/vk/context.h)
    return window;
}

void close_window(GLFWwindow* window) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
}

// The GUI's first controls and 3D view settings, from the session and the options.
void init_gui_state(GuiState& s, GLFWwindow* window, const Session& session, const GuiOptions& o) {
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
    s.controls.view = is_3d_view(o.view) ? "final" : o.view;
    s.controls.max_frames = o.scripted ? uint64_t(o.session.frames) : 0;
    s.view_tab = o.view == "cones" || o.view == "lobes" || o.view == "distance" ? o.view : "cascades";
    s.cascade_texture = o.texture;
    s.cascade_settings.as_volume = o.cascade_mode == "volume";
    s.cascade_settings.all_levels = o.all_levels;
    s.cone_view.set_colouring(o.cone_colour == "radiance"     ? ConeColouring::Radiance
                              : o.cone_colour == "visibility" ? ConeColouring::Visibility
                              : o.cone_colour == "occlusion"  ? ConeColouring::Occlusion
                                                              : ConeColouring::Level);
    for (ShLobeView::Mode m : {ShLobeView::Mode::Object, ShLobeView::Mode::Particle, ShLobeView::Mode::Subsurface})
        if (o.lobe_mode == ShLobeView::mode_name(m)) s.lobe_mode_wanted = m;
    s.frame_march_wanted = o.view == "distance" && !o.pick.empty();  // --pick on the distance tab: show its march
    s.cascade_view.set_settings(s.cascade_settings);
    const SceneTriangles mesh = scene_triangles(session.scene, 0.0);
    s.cascade_view.set_scene_mesh(mesh);
    s.cone_view.set_context_mesh(mesh);
    s.distance_view.set_scene_mesh(mesh);
}

// --capture: the capture in the Capture panel, its --capture-frame shown.
void show_capture_option(GuiState& s, const GuiOptions& o) {
    Status shown = open_capture(s, o.capture);
    if (shown) {
        auto volumes = s.capture->volume_names(uint32_t(o.capture_frame));
        shown = volumes ? show_capture_frame(s, o.capture_frame, volumes->empty() ? "" : volumes->front()) : Status(volumes.error());
    }
    if (!shown) s.capture_message = shown.error().message;
    s.capture_in_viewport = s.capture_texture_frame == o.capture_frame;
}

// The scripted run's phases: the GI frames, then both 3D views filled, then a few UI frames to
// settle; the frame that reaches Done is the screenshot.
enum class Script { Frames, Views, Settle, Done };

// What one UI frame does besides drawing: shows the worker's latest frame, keeps the live
// cascade snapshot coming and moves a scripted run on.
class WindowLoop {
public:
    WindowLoop(GuiState& s, RenderWorker& worker, const GuiOptions& o, uint32_t pick_x, uint32_t pick_y)
        : s_(s), worker_(worker), o_(o), pick_x_(pick_x), pick_y_(pick_y) {}

    double seconds_since_start() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    }

    void show_latest_frame() {
        auto r = worker_.latest();
        if (!r || r == s_.report) return;
        if (!s_.report) {
            std::printf("gui: first frame shown\n");
            std::fflush(stdout);  // input tests wait for this line before clicking
        }
        s_.report = r;
        upload_rgba_texture(s_.viewport_texture, int(r->width), int(r->height), r->rgba.data(), true);
        s_.reference_compared_to.reset();  // the reference views redraw over the new frame
        if (!r->level_bounds.empty() && s_.capture_volume.empty()) {  // a capture's volume has its own
            s_.cascade_view.set_level_bounds(r->level_bounds, r->updated_levels);
            if (s_.view_tab == "cascades") s_.view_dirty = true;
        }
        if (!requested_initial_volume_ && !o_.scripted) {
            request_cascade_snapshot(s_);
            requested_initial_volume_ = true;
        }
        if (s_.cascade_live && seconds_since_start() - s_.cascade_requested_at > 1.0) {
            request_cascade_snapshot(s_);
            s_.cascade_requested_at = seconds_since_start();
        }
    }

    // Moves a scripted run to its next phase when this one is done. False when it has run
    // past kScriptTimeoutS.
    bool advance_script() {
        if (phase_ == Script::Frames && s_.report && s_.report->frames_total >= uint64_t(o_.session.frames)) {
            // Fill both 3D views: the cascades' texture and the centre pixel's (or --pick's)
            // cones, unless a click in the viewport picked a pixel already.
            if (s_.capture_volume.empty()) request_cascade_snapshot(s_);  // else the capture's
            if (!s_.user_picked) worker_.request_pick(pick_x_, pick_y_);
            phase_ = Script::Views;
        } else if (phase_ == Script::Views) {
            const bool cascades_on = s_.controls.params.get_bool("cascades.enabled");
            const bool volume_in = s_.view_tab == "distance" ? s_.shown_distance != nullptr : s_.shown_volume != nullptr;
            if (!cascades_on || (volume_in && s_.shown_pick && !s_.view_dirty)) {
                phase_ = Script::Settle;
                settle_started_ = seconds_since_start();
                std::printf("gui: views filled\n");
                // Where the panels, images, tabs and buttons are (last frame's), for input scripts.
                std::printf("gui: rects %s\n", rects_json(s_).dump().c_str());
                std::fflush(stdout);  // input tests wait for this line before hovering the views
            }
        } else if (phase_ == Script::Settle && ++settle_frames_ >= 3 && seconds_since_start() > kScriptMinimumS &&
                   seconds_since_start() - settle_started_ >= o_.linger_s &&
                   (!shows_reference(s_) || s_.reference_final)) {  // the reference views wait for its first pass
            phase_ = Script::Done;  // this frame is the screenshot
        }
        return seconds_since_start() <= kScriptTimeoutS;
    }

    bool script_done() const { return phase_ == Script::Done; }

private:
    GuiState& s_;
    RenderWorker& worker_;
    const GuiOptions& o_;
    const uint32_t pick_x_, pick_y_;
    const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
    Script phase_ = Script::Frames;
    int settle_frames_ = 0;
    double settle_started_ = 0.0;
    bool requested_initial_volume_ = false;
};

// F11 enlarges the panel under the mouse to the whole window or restores the split layout;
// Esc restores it. (ImGui 1.86's GLFW backend indexes keys by GLFW key code.)
void layout_keys(GuiState& s) {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false) && !s.layout.enlarged.empty()) toggle_enlarged(s, s.layout.enlarged);
    if (!ImGui::IsKeyPressed(GLFW_KEY_F11, false)) return;
    for (const auto& [name, r] : s.panel_rects)
        if (io.MousePos.x >= r.x && io.MousePos.y >= r.y && io.MousePos.x < r.x + r.w && io.MousePos.y < r.y + r.h) {
            toggle_enlarged(s, name);
            return;
        }
}

// Every panel shown (all, or the enlarged one), the split handles, and the controls they
// changed handed to the worker.
void draw_panels(GuiState& s, RenderWorker& worker) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    s.rects.clear();
    layout_keys(s);
    s.panel_rects = panel_rects(s.layout, float(kWindowWidth), float(kWindowHeight));
    take_view_snapshots(s);
    const std::pair<const char*, void (*)(GuiState&)> panels[] = {
        {"Viewport", draw_viewport_panel},     {"Timings", draw_timings_panel}, {"3D views", draw_views_panel},
        {"Parameters", draw_parameters_panel}, {"Memory", draw_memory_panel},   {"Capture", draw_capture_panel}};
    // A change to a VTK view (new cones, a hover, a setting) can release its props' graphics
    // resources, which makes VTK's own GL context current: the window's again before each panel
    // (they upload textures) and before ImGui draws (seen: a crash in the GL driver on a hover).
    for (const auto& [name, draw] : panels)
        if (s.panel_rects.count(name)) {
            s.make_gl_current();
            draw(s);
        }
    draw_split_handles(s);
    s.make_gl_current();
    ImGui::Render();
    if (s.controls_dirty) {
        worker.set_controls(s.controls);
        s.controls_dirty = false;
    }
}

// The window layout the GUI starts with: the layout file's, or the default one (with a
// message, printed, when the file is damaged or has wrong values).
struct StartLayout {
    WindowLayout layout;
    std::string path;
    bool read = false;
    std::string message;
};

StartLayout read_window_layout() {
    StartLayout start;
    start.path = default_layout_path();
    if (start.path.empty()) {
        start.message = "no layout file (neither XDG_CONFIG_HOME nor HOME is set): the layout is not remembered";
        return start;
    }
    auto read = read_layout_file(start.path);
    if (!read) {
        start.message = read.error().message + "; ignored: the default layout is used (and written there on exit)";
        std::fprintf(stderr, "conescope gui: %s\n", start.message.c_str());
    } else if (read->has_value()) {
        start.layout = **read;
        start.read = true;
    }
    return start;
}

// The back buffer as a person would see it after the swap, top row first.
ImageSnapshot window_image(int fb_w, int fb_h) {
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
    return shot;
}

// What the window loop leaves for gui_command to write once the window is closed.
struct WindowResult {
    int exit_code = 0;
    std::string scripted_error;  // why a scripted run stopped before its screenshot
    nlohmann::ordered_json layout;
};

// Runs the window until it is closed or a scripted run has taken its screenshot.
WindowResult run_window(GLFWwindow* window, Session& session, const GuiOptions& o, const StartLayout& start_layout,
                        uint32_t pick_x, uint32_t pick_y) {
    WindowResult result;
    auto state = std::make_unique<GuiState>();
    GuiState& s = *state;
    init_gui_state(s, window, session, o);
    s.layout = start_layout.layout;
    s.layout_path = start_layout.path;
    s.layout_read = start_layout.read;
    s.layout_message = start_layout.message;
    const std::string device = session.ctx->info().name;
    const Camera scene_camera = session.scene.camera;
    RenderWorker worker(std::move(session.ctx), session.scene, s.controls, capture_scene_source(o.session.scene), o.record);
    s.worker = &worker;
    ReferenceWorker reference(session.scene);
    s.reference = &reference;
    if (!o.capture.empty()) show_capture_option(s, o);

    WindowLoop loop(s, worker, o, pick_x, pick_y);
    uint64_t ui_frames = 0;
    while (!glfwWindowShouldClose(window)) {
        const auto frame_begin = std::chrono::steady_clock::now();
        glfwPollEvents();
        loop.show_latest_frame();
        update_reference_view(s);
        const std::string worker_error = worker.error();
        if (!worker_error.empty()) s.error = worker_error;
        if (o.scripted && !loop.advance_script()) {
            result.scripted_error = "the scripted run did not finish in " + std::to_string(int(kScriptTimeoutS)) + " s";
            break;
        }
        draw_panels(s, worker);

        int fb_w = 0, fb_h = 0;
        glfwGetFramebufferSize(window, &fb_w, &fb_h);
        glViewport(0, 0, fb_w, fb_h);
        glClearColor(0.05f, 0.05f, 0.06f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        ++ui_frames;

        if (loop.script_done()) {
            if (!o.screenshot.empty())
                if (auto st = write_png(o.screenshot, window_image(fb_w, fb_h)); !st) {
                    std::fprintf(stderr, "conescope gui: --screenshot %s\n", st.error().message.c_str());
                    result.exit_code = 2;
                }
            result.layout = scripted_layout(s, {fb_w, fb_h, device, ui_frames, o.capture, scene_camera});
            glfwSwapBuffers(window);
            break;
        }
        glfwSwapBuffers(window);

        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_begin).count();
        s.last_ui_ms = ms;
        s.ui_ms.add(ms);
        if (ms < kUiFramePeriodMs) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(kUiFramePeriodMs - ms));
    }
    const TimingStats ui = s.ui_ms.stats();
    std::printf("gui: %llu UI frames, UI frame %.1f ms median (min %.1f, max %.1f), last 3D view render %.1f ms, "
                "last GI frame %.1f ms on the worker\n",
                (unsigned long long)ui_frames, ui.median, ui.min, ui.max, s.view_render_ms, s.report ? s.report->worker_ms : 0.0);
    if (s.report && s.report->validation_errors > 0) {
        std::fprintf(stderr, "conescope gui: %u Vulkan validation error(s), printed above\n", s.report->validation_errors);
        result.exit_code = 1;
    }
    if (!s.layout_path.empty()) {
        if (auto st = write_layout_file(s.layout_path, s.layout); !st)
            std::fprintf(stderr, "conescope gui: %s (the layout is not remembered)\n", st.error().message.c_str());
    }
    if (glfwGetCurrentContext() != window) glfwMakeContextCurrent(window);
    if (s.viewport_texture) glDeleteTextures(1, &s.viewport_texture);
    if (s.view_texture) glDeleteTextures(1, &s.view_texture);
    s.worker = nullptr;
    state.reset();  // the views' VTK windows, while X and the GL context are still up
    return result;
}

}  // namespace

void add_gui_flags(CLI::App& cmd, GuiOptions& o) {
    o.session.out = "";  // the GUI writes no output directory
    o.session.size = "320x180";  // small: on lavapipe the screen passes cost tens of ms here, not hundreds
    add_session_flags(cmd, o.session);
    cmd.get_option("--frames")->description("scripted run: render N GI frames, fill the views, (screenshot,) exit");
    cmd.get_option("--size")->description("render size WIDTHxHEIGHT (the window is 1280x800)");
    cmd.add_option("--screenshot", o.screenshot,
                   "scripted run: write a PNG of the whole window, and its panel layout as NAME.layout.json");
    cmd.add_option("--view", o.view, "viewport view (" + known_views() + "; the last four pick the 3D view tab)")
        ->capture_default_str();
    cmd.add_option("--texture", o.texture,
                   "cascade texture the cascades view shows (auto: of occupancy and the light textures, the one that shows "
                   "the most at the camera's level; particle-volume: the particles' occlusion volume, P22)")
        ->capture_default_str();
    cmd.add_option("--cascade-mode", o.cascade_mode, "cascades view: cubes or volume")->capture_default_str();
    cmd.add_flag("--all-levels", o.all_levels, "cascades view: every level nested, each at its own voxel size (cubes)");
    cmd.add_option("--lobe-mode", o.lobe_mode,
                   "lobes view: the picked pixel's SH lobe and cones (pixel), the baked SH grid of the dynamic object "
                   "at it (object: whose grid holds the pixel's point, else the nearest), the SH irradiance at the "
                   "vertices of the particle in front of it (particle, P22), or the subsurface march's samples through "
                   "it (subsurface, P23)")
        ->capture_default_str();
    cmd.add_option("--cone-colour", o.cone_colour, "cone view: colour by level, radiance, visibility (1 - near occlusion) or occlusion (the occlusion array, P19-P21)")->capture_default_str();
    cmd.add_option("--pick", o.pick, "scripted run: the render pixel X,Y whose cones the cone view shows and whose specular march the distance "
                   "view draws (default: the centre; with --view distance the view frames the march)");
    cmd.add_option("--linger", o.linger_s,
                   "scripted run: keep drawing this many seconds after the views are filled, before the screenshot "
                   "(for input scripts; \"gui: views filled\" is printed then)");
    cmd.add_option("--record", o.record, "record the session to this capture file from the first frame (the Record button)");
    cmd.add_option("--capture", o.capture, "open this capture in the Capture panel (read-only)");
    cmd.add_option("--capture-frame", o.capture_frame,
                   "with --capture: the frame to show (its stored image in the viewport, stored cascades in the view)");
}

int gui_command(GuiOptions o, const CLI::App* cmd) {
    o.scripted = cmd && cmd->get_option("--frames")->count() > 0;
    if (int code = check_gui_options(o, cmd)) return code;
    // Before the device and the window, so a damaged layout file is reported even without a display.
    const StartLayout start_layout = read_window_layout();

    Session session;
    o.session.frame_count_used = o.scripted;
    if (int code = open_session(o.session, "gui", session)) return code;
    uint32_t pick_x = 0, pick_y = 0;
    if (int code = parse_pick(o, session, pick_x, pick_y)) return code;

    GLFWwindow* window = open_window("ConeScope - " + session.scene.name);
    if (!window) return 1;
    const WindowResult result = run_window(window, session, o, start_layout, pick_x, pick_y);
    close_window(window);

    if (!result.scripted_error.empty()) {
        std::fprintf(stderr, "conescope gui: %s\n", result.scripted_error.c_str());
        return 1;
    }
    if (!o.screenshot.empty() && result.exit_code == 0) {
        if (auto st = write_text_file(layout_path_for(o.screenshot), result.layout.dump(2) + "\n"); !st) {
            std::fprintf(stderr, "conescope gui: %s\n", st.error().message.c_str());
            return 2;
        }
        std::printf("wrote:\n  %s\n  %s\n", o.screenshot.c_str(), layout_path_for(o.screenshot).c_str());
    }
    return result.exit_code;
}

}  // namespace cs
