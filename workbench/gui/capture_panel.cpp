// The Capture panel: the Record button (the worker records what the user does, frame by frame,
// as `conescope record` would) and an open capture, read-only: scrub its frames, see a frame's
// stored image in the viewport and its stored cascade textures in the cascades view, with its
// recorded timings, without re-running anything.
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "workbench/gui/capture_panel.h"
#include "workbench/gui/gui_state.h"

namespace cs {

namespace {

const ImVec4 kRed(1.0f, 0.35f, 0.3f, 1.0f);
const ImVec4 kDim(0.6f, 0.6f, 0.6f, 1.0f);

std::vector<uint8_t> to_rgba8(const ImageSnapshot& im) {
    // final-ldr is sRGB already; a linear image (final) is clamped and encoded for display.
    std::vector<uint8_t> out(size_t(im.width) * im.height * 4, 255);
    for (size_t p = 0; p < size_t(im.width) * im.height; ++p)
        for (uint32_t c = 0; c < std::min(im.channels, 3u); ++c) {
            float v = std::clamp(im.pixels[p * im.channels + c], 0.0f, 1.0f);
            if (!im.srgb_encoded) v = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
            out[p * 4 + c] = uint8_t(std::lround(v * 255.0f));
        }
    return out;
}

}  // namespace

Result<CascadeVolume> cascade_volume_from_capture(const CaptureVolume& stored, const CaptureFrame& frame) {
    CascadeVolume v;
    v.texture = stored.texture;
    v.volume = stored.volume;
    v.frame = frame.frame;
    v.updated_levels = frame.cascade_levels;
    try {
        const nlohmann::json levels = nlohmann::json::parse(stored.levels_json);
        for (const auto& l : levels) {
            const auto& o = l.at("origin");
            v.levels.push_back({glm::vec3(o.at(0).get<float>(), o.at(1).get<float>(), o.at(2).get<float>()),
                                l.at("voxel_size").get<float>(), l.at("filled").get<bool>()});
            v.resolution = l.at("resolution").get<int>();
        }
    } catch (const std::exception& e) {
        return make_error("stored " + stored.texture + ": levels_json: " + e.what());
    }
    if (v.resolution <= 0 || v.levels.empty() || stored.volume.width % uint32_t(v.resolution) != 0 ||
        stored.volume.height != uint32_t(v.resolution) * v.levels.size() || stored.volume.depth != uint32_t(v.resolution))
        return make_error("stored " + stored.texture + ": its size does not match its levels");
    v.slots = int(stored.volume.width) / v.resolution;
    return v;
}

Status open_capture(GuiState& s, const std::string& path) {
    auto reader = CaptureReader::open(path);
    if (!reader) return reader.error();
    if ((*reader)->frame_count() == 0) return make_error(path + ": the capture holds no complete frame");
    s.capture = std::move(*reader);
    std::snprintf(s.open_path, sizeof s.open_path, "%s", path.c_str());
    s.capture_frame = 0;
    s.capture_texture_frame = -1;
    s.capture_volume.clear();
    s.capture_message = s.capture->recovered() ? "the recording was interrupted; its complete frames are shown" : "";
    return ok_status();
}

Status show_capture_frame(GuiState& s, int frame, const std::string& volume_texture) {
    if (!s.capture) return make_error("no capture is open");
    if (frame < 0 || frame >= int(s.capture->frame_count()))
        return make_error("frame " + std::to_string(frame) + ": the capture has frames 0.." +
                          std::to_string(s.capture->frame_count() - 1));
    s.capture_frame = frame;
    // The stored display image if there is one, else the stored linear final image.
    std::optional<ImageSnapshot> image;
    for (const char* name : {"final-ldr", "final"}) {
        auto stored = s.capture->image(uint32_t(frame), name);
        if (!stored) return stored.error();
        if (stored->has_value()) {
            image = std::move(**stored);
            break;
        }
    }
    if (image) {
        const std::vector<uint8_t> rgba = to_rgba8(*image);
        upload_rgba_texture(s.capture_texture, int(image->width), int(image->height), rgba.data(), true);
        s.capture_image_w = image->width, s.capture_image_h = image->height;
        s.capture_texture_frame = frame;
    } else {
        s.capture_texture_frame = -1;
        s.capture_in_viewport = false;
    }
    if (!volume_texture.empty()) {
        auto stored = s.capture->volume(uint32_t(frame), volume_texture);
        if (!stored) return stored.error();
        if (!stored->has_value())
            return make_error("frame " + std::to_string(frame) + " stores no cascade texture '" + volume_texture + "'");
        auto volume = cascade_volume_from_capture(**stored, s.capture->frame(uint32_t(frame)));
        if (!volume) return volume.error();
        s.shown_volume = std::make_shared<const CascadeVolume>(std::move(*volume));
        s.cascade_view.set_volume(s.shown_volume);
        s.cascade_settings = s.cascade_view.settings();
        s.cascade_texture = volume_texture;
        s.capture_volume = volume_texture;
        s.view_tab = "cascades";
        s.select_tab = true;
        s.view_dirty = true;
    }
    return ok_status();
}

void draw_capture_panel(GuiState& s) {
    if (begin_panel(s, "Capture")) {
        // Record.
        const RecordingStatus rec = s.worker ? s.worker->recording() : RecordingStatus{};
        ImGui::SetNextItemWidth(180);
        ImGui::InputText("##record", s.record_path, sizeof s.record_path, rec.active ? ImGuiInputTextFlags_ReadOnly : 0);
        ImGui::SameLine();
        if (!rec.active) {
            if (ImGui::Button("Record") && s.worker) s.worker->start_recording(s.record_path);
        } else if (ImGui::Button("Stop")) {
            s.worker->stop_recording();
        }
        record_item_rect(s, "capture-record");
        if (rec.active)
            ImGui::TextColored(kRed, "REC %u frame(s) to %s", rec.frames, rec.path.c_str());
        else if (!rec.message.empty())
            ImGui::TextColored(kDim, "%s", rec.message.c_str());

        // Open and scrub.
        ImGui::SetNextItemWidth(180);
        ImGui::InputText("##open", s.open_path, sizeof s.open_path);
        ImGui::SameLine();
        if (ImGui::Button("Open")) {
            if (auto st = open_capture(s, s.open_path); !st) s.capture_message = st.error().message;
            else if (auto shown = show_capture_frame(s, 0, ""); !shown) s.capture_message = shown.error().message;
        }
        if (!s.capture_message.empty()) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::TextColored(s.capture ? kDim : kRed, "%s", s.capture_message.c_str());
            ImGui::PopTextWrapPos();
        }
        if (s.capture) {
            const CaptureHeader& h = s.capture->header();
            ImGui::TextColored(kDim, "%s %ux%u, %u frames%s", h.scene_name.c_str(), h.width, h.height, s.capture->frame_count(),
                               h.finished_utc.empty() ? " (unfinished)" : "");
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("recorded %s on %s (%s)", h.created_utc.c_str(), h.device_name.c_str(), h.driver.c_str());
            int frame = s.capture_frame;
            ImGui::SetNextItemWidth(-1);
            if (ImGui::SliderInt("##frame", &frame, 0, int(s.capture->frame_count()) - 1, "frame %d")) {
                if (auto st = show_capture_frame(s, frame, ""); !st) s.capture_message = st.error().message;
            }
            record_item_rect(s, "capture-frame");
            const CaptureFrame& f = s.capture->frame(uint32_t(s.capture_frame));
            double gpu = 0;
            for (const auto& t : f.timings) gpu += t.gpu_ms;
            std::string changes;
            for (const auto& [name, value] : f.param_changes) changes += (changes.empty() ? " " : ", ") + name + "=" + value;
            ImGui::Text("t=%.2f s, GPU %.1f ms as recorded", f.t_seconds, gpu);
            if (ImGui::IsItemHovered()) {
                ImGui::BeginTooltip();
                for (const auto& t : f.timings) ImGui::Text("%-22s %8.3f ms", t.pass.c_str(), t.gpu_ms);
                ImGui::EndTooltip();
            }
            if (!changes.empty()) ImGui::TextColored(kDim, "set%s", changes.c_str());
            if (s.capture_texture_frame == s.capture_frame)
                ImGui::Checkbox("stored image in the viewport", &s.capture_in_viewport);
            else
                ImGui::TextColored(kDim, "no stored image on this frame");
            auto volumes = s.capture->volume_names(uint32_t(s.capture_frame));
            if (volumes && !volumes->empty()) {
                ImGui::TextColored(kDim, "cascades:");
                for (const auto& name : *volumes) {
                    ImGui::SameLine();
                    if (ImGui::SmallButton(name.c_str()))
                        if (auto st = show_capture_frame(s, s.capture_frame, name); !st) s.capture_message = st.error().message;
                    if (ImGui::IsItemHovered()) ImGui::SetTooltip("show this stored cascade texture in the cascades view");
                }
            }
        }
    }
    ImGui::End();
}

}  // namespace cs
