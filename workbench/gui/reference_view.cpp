// The `reference` and `error` viewport views: the reference worker's progressive image of the
// frame shown, through the tonemap pass's own tone curve, or the frame's error against it; and
// the figures of the final image and the irradiance against it, above the image.
#include <cmath>

#include "core/params.h"
#include "core/passes/tonemap_pass.h"
#include "core/output/image_writer.h"
#include "shaders/shared/tone_curve.h"
#include "workbench/gui/gui_state.h"

namespace cs {

bool shows_reference(const GuiState& s) {
    const ViewportView* view = find_viewport_view(s.controls.view);
    return view && view->compared_with_reference;
}

namespace {

// Linear radiance -> display values exactly as pass `tonemap` does (exposure, tone curve),
// left linear for display_rgba8's sRGB encoding.
ImageSnapshot tonemapped(const ImageSnapshot& radiance, const ParamRegistry& params) {
    ImageSnapshot out = radiance;
    const TonemapSettings tonemap = TonemapSettings::read(params);
    const float exposure = tonemap.exposure;
    const uint32_t op = tonemap.operator_id;
    for (size_t p = 0; p < size_t(out.width) * out.height; ++p) {
        float* px = &out.pixels[4 * p];
        const glm::vec3 c = gpu::tone_curve(glm::vec3(px[0], px[1], px[2]) * exposure, op);
        px[0] = c.x;
        px[1] = c.y;
        px[2] = c.z;
        px[3] = 1.0f;
    }
    return out;
}

}  // namespace

bool update_reference_view(GuiState& s) {
    if (!s.reference) return false;
    const FrameReport* r = s.report.get();
    const bool active = shows_reference(s);
    if (r) s.reference->request(r->camera, r->width, r->height, r->scene_time_s, active);
    if (!active || !r) return false;
    auto latest = s.reference->latest();
    if (latest == s.shown_reference && s.report == s.reference_compared_to) return false;
    s.shown_reference = latest;
    s.reference_compared_to = s.report;
    s.reference_matches = latest && ReferenceWorker::matches(*latest, r->camera, r->width, r->height);
    s.reference_final.reset();
    s.reference_irradiance.reset();
    if (!s.reference_matches || r->final_linear.pixels.empty()) return false;  // the GI frame shows meanwhile

    const ReferenceView& ref = *latest;
    const std::vector<uint8_t> radiance_mask = coverage_mask(ref.final, false), surface_mask = coverage_mask(ref.final, true);
    s.reference_final = compare_to_reference(r->final_linear, ref.final, ref.final_stderr, radiance_mask);
    if (!r->irradiance_linear.pixels.empty() && r->irradiance_linear.width == ref.width)
        s.reference_irradiance = compare_to_reference(r->irradiance_linear, ref.irradiance, ref.irradiance_stderr, surface_mask);
    const std::vector<uint8_t> rgba =
        s.controls.view == "reference"
            ? display_rgba8(tonemapped(ref.final, s.controls.params))
            : display_rgba8(diverging_error_map(signed_relative_error(r->final_linear, ref.final, radiance_mask)));
    upload_rgba_texture(s.viewport_texture, int(ref.width), int(ref.height), rgba.data(), true);
    return true;
}

void draw_reference_status(GuiState& s) {
    if (!shows_reference(s) || !s.reference) return;
    const ImVec4 orange(1.0f, 0.6f, 0.2f, 1.0f);
    if (const std::string e = s.reference->error(); !e.empty()) {
        ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "reference: %s", e.c_str());
        return;
    }
    if (!s.shown_reference || !s.reference_matches) {
        ImGui::TextColored(orange, "reference: path tracing this camera (the GI frame shows until its first pass)...");
        return;
    }
    const ReferenceView& ref = *s.shown_reference;
    ImGui::Text("reference: %u / %u spp, %.1f s, %.2f M rays/s (t=%.2f s)", ref.spp, ref.spp_target, ref.seconds,
                ref.rays_per_second * 1e-6, ref.time_s);
    auto figures = [&](const char* name, const std::optional<ImageComparison>& c) {
        if (!c) return;
        ImGui::Text("%s: ratio %.3f, rel. RMSE %.3f, exposure-matched %.3f (reference noise %.3f)", name, c->mean_ratio,
                    c->relative_rmse, c->matched_relative_rmse, c->noise_floor);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("ratio: mean luminance ConeScope / reference; rel. RMSE: sqrt(sum |c - r|^2 / sum |r|^2);\n"
                              "exposure-matched: after the best overall scale; noise: the reference's own.\n"
                              "`conescope quality` measures every stage (direct, bounce-1, bounce-2 too).");
    };
    figures("final", s.reference_final);
    figures("irradiance", s.reference_irradiance);
}

}  // namespace cs
