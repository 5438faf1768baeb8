#include "workbench/gui/viewport_views.h"

#include <algorithm>
#include <cmath>

#include "core/cascades/cascades.h"
#include "core/cascades/cone_footprint.h"
#include "core/frame/renderer.h"
#include "core/output/image_writer.h"
#include "core/passes/screen_diffuse.h"
#include "core/passes/screen_occlusion.h"
#include "core/passes/specular.h"
#include "core/passes/subsurface.h"
#include "core/snapshot.h"
#include "views/view.h"
#include "shaders/shared/sh_visibility_cpp.h"

namespace cs {


namespace {

// Irradiance is W/m^2, far above display range under a sun: scale so the 95th percentile of the
// luminance of pixels with geometry (alpha 1) shows at 0.8.
// `lit_only`: expose on the pixels with light (rgb not 0) rather than those with alpha, for the
// rgb-only images (B10G11R11: the specular and subsurface light, alpha 1 everywhere).
std::vector<uint8_t> auto_exposed_rgba(ImageSnapshot image, bool lit_only = false) {
    std::vector<float> luminance;
    for (size_t i = 0; i + 3 < image.pixels.size(); i += 4) {
        const float y = 0.2126f * image.pixels[i] + 0.7152f * image.pixels[i + 1] + 0.0722f * image.pixels[i + 2];
        if (lit_only ? y > 0.0f : image.pixels[i + 3] > 0.0f) luminance.push_back(y);
    }
    if (!luminance.empty()) {
        auto p95 = luminance.begin() + long(luminance.size() * 95 / 100);
        std::nth_element(luminance.begin(), p95, luminance.end());
        const float scale = *p95 > 0.0f ? 0.8f / *p95 : 1.0f;
        for (size_t i = 0; i + 3 < image.pixels.size(); i += 4)
            for (size_t c = 0; c < 3; ++c) image.pixels[i + c] *= scale;
    }
    return display_rgba8(image);
}

std::vector<uint8_t> normal_rgba(const ImageSnapshot& n) {
    std::vector<uint8_t> out(size_t(n.width) * n.height * 4, 255);
    for (size_t i = 0; i < size_t(n.width) * n.height; ++i) {
        const bool geometry = n.pixels[i * 4 + 3] != 0.0f;
        for (int c = 0; c < 3; ++c)
            out[i * 4 + size_t(c)] = geometry ? uint8_t(std::clamp(n.pixels[i * 4 + size_t(c)] * 0.5f + 0.5f, 0.0f, 1.0f) * 255.0f) : 0;
    }
    return out;
}

std::vector<uint8_t> depth_rgba(const ImageSnapshot& d, const Camera& camera) {
    std::vector<uint8_t> out(size_t(d.width) * d.height * 4, 255);
    const float n = camera.near_m, f = camera.far_m;
    for (size_t i = 0; i < size_t(d.width) * d.height; ++i) {
        const float z = d.pixels[i];
        uint8_t v = 0;
        if (z < 1.0f) {
            const float distance = f * n / (f - z * (f - n));  // inverse of perspectiveRH_ZO's depth
            v = uint8_t(std::clamp(1.0f - std::log2(1.0f + distance) / std::log2(1.0f + f), 0.0f, 1.0f) * 255.0f);
        }
        out[i * 4] = out[i * 4 + 1] = out[i * 4 + 2] = v;
    }
    return out;
}

std::vector<uint8_t> start_level_rgba(const ImageSnapshot& depth, const ImageSnapshot& normal,
                                      const glm::mat4& inv_view_proj, const CascadePlacement& placement) {
    std::vector<uint8_t> out(size_t(depth.width) * depth.height * 4, 255);
    for (uint32_t y = 0; y < depth.height; ++y)
        for (uint32_t x = 0; x < depth.width; ++x) {
            const size_t i = size_t(y) * depth.width + x;
            double rgb[3] = {0, 0, 0};
            if (normal.pixels[i * 4 + 3] != 0.0f) {
                const glm::vec3 p = world_position_of_pixel(inv_view_proj, x, y, depth.width, depth.height, depth.pixels[i]);
                const int level = start_level_for(placement, p);
                if (level >= 0) level_colour(level, rgb);
            }
            for (int c = 0; c < 3; ++c) out[i * 4 + size_t(c)] = uint8_t(rgb[c] * 255.0);
        }
    return out;
}

// One channel of the G-buffer's material attachment as grey (0 black, 1 white); black where no
// geometry (the normal's w 0), so the sky does not read as roughness 0. (The material's alpha
// is the translucency since P23, so it cannot say where geometry is.)
std::vector<uint8_t> material_channel_rgba(const ImageSnapshot& m, const ImageSnapshot& normal, size_t channel) {
    std::vector<uint8_t> out(size_t(m.width) * m.height * 4, 255);
    for (size_t i = 0; i < size_t(m.width) * m.height; ++i) {
        const bool geometry = normal.pixels[i * 4 + 3] != 0.0f;
        const float value = geometry ? std::clamp(m.pixels[i * 4 + channel], 0.0f, 1.0f) : 0.0f;
        out[i * 4] = out[i * 4 + 1] = out[i * 4 + 2] = uint8_t(value * 255.0f + 0.5f);
    }
    return out;
}

DisplayImage material_channel_display(const ViewSource& v, size_t channel) {
    return {material_channel_rgba(snapshot_image(v.renderer.gbuffer().material),
                                  snapshot_image(v.renderer.gbuffer().normal), channel)};
}
DisplayImage roughness_display(const ViewSource& v) { return material_channel_display(v, 0); }
DisplayImage metalness_display(const ViewSource& v) { return material_channel_display(v, 1); }
DisplayImage translucency_display(const ViewSource& v) { return material_channel_display(v, 3); }

// P23's subsurface image: the light through translucent surfaces from their back; auto-exposed.
// Shown opaque: the pass's alpha is the transmittance, not coverage, and as alpha it let the
// panel's grey through where the pass adds nothing. Without the pass (a scene with no translucent
// material) it adds nothing anywhere: black, not the final image.
DisplayImage subsurface_display(const ViewSource& v) {
    SubsurfacePass* pass = v.renderer.subsurface();
    std::vector<uint8_t> rgba;
    if (pass && SubsurfacePass::scene_is_translucent(v.renderer.scene())) {
        rgba = auto_exposed_rgba(snapshot_image(pass->radiance()), true);
    } else {  // no pass, or one that never runs (its image is 1 x 1)
        const ImageDesc& d = v.renderer.radiance().desc();
        rgba.assign(size_t(d.width) * d.height * 4, 0);
    }
    for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
    return {rgba};
}

// P24's specular images (1/specular.scale), shown at their own size.
DisplayImage specular_display(const ViewSource& v) {
    SpecularImages* images = v.renderer.specular_images();
    if (!images) return {};
    ImageSnapshot radiance = snapshot_image(images->radiance);
    return {auto_exposed_rgba(radiance, true), radiance.width, radiance.height};
}

// A heat map of one channel of the specular march image: black 0 .. blue .. red .. yellow at
// `full`; pixels without a specular lobe dark grey; `sky_colour` for the values below 0 (a hit
// distance of -1, the sky; -2, out of steps: magenta).
DisplayImage specular_march_display(const ViewSource& v, size_t channel, float full) {
    SpecularImages* images = v.renderer.specular_images();
    if (!images) return {};
    const ImageSnapshot march = snapshot_image(images->march);
    std::vector<uint8_t> out(size_t(march.width) * march.height * 4, 255);
    for (size_t i = 0; i < size_t(march.width) * march.height; ++i) {
        uint8_t* o = &out[i * 4];
        const float value = march.pixels[i * 4 + channel];
        if (march.pixels[i * 4 + 3] == 0.0f) {
            o[0] = o[1] = o[2] = 40;
        } else if (value == -1.0f) {
            o[0] = 90, o[1] = 140, o[2] = 220;  // the sky
        } else if (value < -1.5f) {
            o[0] = 255, o[1] = 0, o[2] = 255;  // out of steps
        } else {
            const float t = std::clamp(value / full, 0.0f, 1.0f);
            o[0] = uint8_t(255.0f * std::clamp(2.0f * t, 0.0f, 1.0f));
            o[1] = uint8_t(255.0f * std::clamp(2.0f * t - 1.0f, 0.0f, 1.0f));
            o[2] = uint8_t(255.0f * std::clamp(1.0f - 2.0f * std::abs(t - 0.25f), 0.0f, 1.0f));
        }
    }
    return {out, march.width, march.height};
}
DisplayImage specular_steps_display(const ViewSource& v) {
    const float steps = v.renderer.specular() ? float(v.renderer.specular()->settings().steps) : 64.0f;
    return specular_march_display(v, 0, steps);
}
DisplayImage specular_hit_distance_display(const ViewSource& v) {
    const float reach = v.renderer.cascades() ? 0.5f * v.renderer.cascades()->config().level_extent(0) : 2.0f;
    return specular_march_display(v, 1, reach);
}

DisplayImage albedo_display(const ViewSource& v) { return {display_rgba8(snapshot_image(v.renderer.gbuffer().albedo))}; }
DisplayImage emission_display(const ViewSource& v) { return {display_rgba8(snapshot_image(v.renderer.gbuffer().emission))}; }
DisplayImage normal_display(const ViewSource& v) { return {normal_rgba(snapshot_image(v.renderer.gbuffer().normal))}; }
DisplayImage depth_display(const ViewSource& v) { return {depth_rgba(snapshot_image(v.renderer.gbuffer().depth), v.camera)}; }

DisplayImage irradiance_display(const ViewSource& v) {
    ScreenDiffuse* sd = v.renderer.screen_diffuse();
    return sd ? DisplayImage{auto_exposed_rgba(snapshot_image(sd->irradiance()))} : DisplayImage{};
}

DisplayImage low_irradiance_display(const ViewSource& v) {
    ScreenDiffuse* sd = v.renderer.screen_diffuse();
    if (!sd) return {};
    ImageSnapshot low = snapshot_image(sd->low_irradiance());
    return {auto_exposed_rgba(low), low.width, low.height};
}

// The upscale's fail cases (R8: 1 a fail) magenta on black.
DisplayImage fail_mask_display(const ViewSource& v) {
    ScreenDiffuse* sd = v.renderer.screen_diffuse();
    if (!sd) return {};
    const ImageSnapshot mask = snapshot_image(sd->fail_mask());
    std::vector<uint8_t> out(size_t(mask.width) * mask.height * 4, 255);
    for (uint32_t y = 0; y < mask.height; ++y)
        for (uint32_t x = 0; x < mask.width; ++x) {
            uint8_t* o = &out[(size_t(y) * mask.width + x) * 4];
            const bool fail = mask.at(x, y, 0) > 0.5f;
            o[0] = o[2] = fail ? 255 : 0;
            o[1] = 0;
        }
    return {out, mask.width, mask.height};
}

DisplayImage start_level_display(const ViewSource& v) {
    Renderer& r = v.renderer;
    if (!r.cascades()) return {};
    return {start_level_rgba(snapshot_image(r.gbuffer().depth), snapshot_image(r.gbuffer().normal),
                             r.frame_constants(v.time_s, 0).inv_view_proj, CascadePlacement::from(r.cascades()->constants()))};
}

// The SSDO's visible fraction of the hemisphere (Y00 / Y0 / 2 pi), grey: white open, black closed.
DisplayImage ssdo_visibility_display(const ViewSource& v) {
    ScreenOcclusion* o = v.renderer.screen_occlusion();
    if (!o) return {};
    const ImageSnapshot sh = snapshot_image(o->ssdo_visibility());
    std::vector<uint8_t> out(size_t(sh.width) * sh.height * 4, 255);
    for (size_t i = 0; i < size_t(sh.width) * sh.height; ++i) {
        const glm::vec4 c(sh.pixels[i * 4], sh.pixels[i * 4 + 1], sh.pixels[i * 4 + 2], sh.pixels[i * 4 + 3]);
        const float open = std::clamp(shv::sh2_visible_solid_angle(c) / (2.0f * shv::SHV_PI), 0.0f, 1.0f);
        out[i * 4] = out[i * 4 + 1] = out[i * 4 + 2] = uint8_t(open * 255.0f);
    }
    return {out, sh.width, sh.height};
}

// The SSDO's bent normal (the axis of its visibility cap), xyz * 0.5 + 0.5; black without geometry.
DisplayImage bent_normal_display(const ViewSource& v) {
    ScreenOcclusion* o = v.renderer.screen_occlusion();
    if (!o) return {};
    const ImageSnapshot sh = snapshot_image(o->ssdo_visibility());
    std::vector<uint8_t> out(size_t(sh.width) * sh.height * 4, 255);
    for (size_t i = 0; i < size_t(sh.width) * sh.height; ++i) {
        const glm::vec4 c(sh.pixels[i * 4], sh.pixels[i * 4 + 1], sh.pixels[i * 4 + 2], sh.pixels[i * 4 + 3]);
        const glm::vec3 linear(c.w, c.y, c.z);
        const bool any = c.x > 0.0f && glm::length(linear) > 1e-6f;
        const glm::vec3 axis = any ? glm::normalize(linear) : glm::vec3(-1.0f);
        for (int k = 0; k < 3; ++k) out[i * 4 + size_t(k)] = uint8_t(std::clamp(axis[k] * 0.5f + 0.5f, 0.0f, 1.0f) * 255.0f);
    }
    return {out, sh.width, sh.height};
}

// The 16-deep occlusion array as a 4x4 mosaic, tile i = trace direction i (row-major from the
// top left), each tile the layer at a quarter of the array's width and height; white is open.
// All white while no occlusion is on (the array is then neither written nor applied).
DisplayImage occlusion_display(const ViewSource& v) {
    ScreenOcclusion* o = v.renderer.screen_occlusion();
    if (!o) return {};
    const uint32_t w = o->occlusion().desc().width, h = o->occlusion().desc().height;
    const uint32_t tw = std::max(1u, w / 4), th = std::max(1u, h / 4);
    std::vector<uint8_t> out(size_t(tw) * 4 * th * 4 * 4, 255);
    if (!o->settings().any()) return {out, tw * 4, th * 4};
    const ImageSnapshot layers = snapshot_image_layers(o->occlusion());
    for (uint32_t layer = 0; layer < ScreenOcclusion::kLayers; ++layer)
        for (uint32_t y = 0; y < th; ++y)
            for (uint32_t x = 0; x < tw; ++x) {
                const uint32_t sx = std::min(w - 1, x * 4 + 2), sy = std::min(h - 1, y * 4 + 2);
                const uint8_t value = uint8_t(std::clamp(layers.at(sx, sy, layer), 0.0f, 1.0f) * 255.0f);
                const size_t ox = (layer % 4) * tw + x, oy = (layer / 4) * th + y;
                const size_t i = (oy * tw * 4 + ox) * 4;
                out[i] = out[i + 1] = out[i + 2] = value;
            }
    return {out, tw * 4, th * 4};
}

// P25's start bias per texel of the occlusion array, grey from the smaller of trace.bias and
// ssdo.bias_flat (black) to the larger (white); dark blue without geometry. The rule is the
// shaders' own (sh_visibility.glsl's curvature_bias_voxels, as screen_trace.glsl's
// pixel_bias_voxels applies it) with the curvature bias on; trace.bias everywhere with it off.
DisplayImage curvature_bias_display(const ViewSource& v) {
    ScreenOcclusion* o = v.renderer.screen_occlusion();
    ScreenDiffuse* sd = v.renderer.screen_diffuse();
    if (!o || !sd) return {};
    const ScreenOcclusionSettings& st = o->settings();
    const float bias = sd->settings().bias_voxels;
    const float flat = std::max(st.bias_flat_voxels, bias);
    const float lo = std::min(bias, flat), hi = std::max(bias, flat);
    const ImageSnapshot metric = snapshot_image_layers(o->curvature());
    const ImageSnapshot normal = snapshot_image(v.renderer.gbuffer().normal);
    const uint32_t scale = o->scale();
    std::vector<uint8_t> out(size_t(metric.width) * metric.height * 4, 255);
    for (uint32_t y = 0; y < metric.height; ++y)
        for (uint32_t x = 0; x < metric.width; ++x) {
            // The G-buffer pixel the texel was computed at (ssdo.comp): sky there is black.
            const uint32_t sx = std::min(x * scale + scale / 2, normal.width - 1);
            const uint32_t sy = std::min(y * scale + scale / 2, normal.height - 1);
            const float k = metric.at(x, y, 0);
            const float b = st.curvature_bias ? shv::curvature_bias_voxels(bias, st.bias_flat_voxels, st.curvature_full, k) : bias;
            const size_t i = (size_t(y) * metric.width + x) * 4;
            if (normal.at(sx, sy, 3) == 0.0f) {  // sky: dark blue, so it is not read as trace.bias
                out[i] = 20, out[i + 1] = 30, out[i + 2] = 70;
                continue;
            }
            const float shown = hi > lo ? (b - lo) / (hi - lo) : 0.0f;
            out[i] = out[i + 1] = out[i + 2] = uint8_t(std::clamp(shown, 0.0f, 1.0f) * 255.0f + 0.5f);
        }
    return {out, metric.width, metric.height};
}

// P23's screen-space thickness per texel of the occlusion array, grey: black 0, white
// 2 ssdo.radius (thick, or no way out of the object within the radius); dark blue without
// geometry.
DisplayImage thickness_display(const ViewSource& v) {
    ScreenOcclusion* o = v.renderer.screen_occlusion();
    if (!o) return {};
    const float full = 2.0f * o->settings().ssdo_radius_m;
    const ImageSnapshot thickness = snapshot_image(o->thickness());
    const ImageSnapshot normal = snapshot_image(v.renderer.gbuffer().normal);
    const uint32_t scale = o->scale();
    std::vector<uint8_t> out(size_t(thickness.width) * thickness.height * 4, 255);
    for (uint32_t y = 0; y < thickness.height; ++y)
        for (uint32_t x = 0; x < thickness.width; ++x) {
            const uint32_t sx = std::min(x * scale + scale / 2, normal.width - 1);
            const uint32_t sy = std::min(y * scale + scale / 2, normal.height - 1);
            const size_t i = (size_t(y) * thickness.width + x) * 4;
            if (normal.at(sx, sy, 3) == 0.0f) {  // sky
                out[i] = 20, out[i + 1] = 30, out[i + 2] = 70;
                continue;
            }
            const float shown = std::clamp(thickness.at(x, y, 0) / full, 0.0f, 1.0f);
            out[i] = out[i + 1] = out[i + 2] = uint8_t(shown * 255.0f + 0.5f);
        }
    return {out, thickness.width, thickness.height};
}

// One row per view; everything else about views derives from it.
const ViewDefinition kViews[] = {
    {{"final", "tonemapped final image (pass tonemap)"}},
    {{"albedo", "G-buffer diffuse reflectance"}, nullptr, nullptr, albedo_display},
    {{"normal", "G-buffer world normal, xyz * 0.5 + 0.5"}, nullptr, nullptr, normal_display},
    {{"depth", "G-buffer view distance, near bright, log scale"}, nullptr, nullptr, depth_display},
    {{"emission", "G-buffer emitted radiance"}, nullptr, nullptr, emission_display},
    {{"roughness", "G-buffer perceptual roughness as grey: black 0 (mirror), white 1; black without geometry"},
     nullptr, nullptr, roughness_display},
    {{"metalness", "G-buffer metalness as grey: black 0 (dielectric), white 1 (metal); black without geometry"},
     nullptr, nullptr, metalness_display},
    {{"translucency", "P23: G-buffer translucency as grey: black 0 (opaque), white 1; black without geometry"},
     nullptr, nullptr, translucency_display},
    {{"subsurface", "P23: the light the subsurface pass adds through translucent surfaces (the back's light from "
                    "the SH cascades, frosted by exp(-thickness / subsurface.mfp)); black where opaque, or for a scene "
                    "with no translucent material; auto-exposed"},
     nullptr, nullptr, subsurface_display},
    {{"specular", "P24: the reflected light the specular pass adds (the march through the distance fields and SH "
                  "cascades, times the lobe's albedo, plus the lights' highlights), at 1/specular.scale; auto-exposed"},
     nullptr, nullptr, specular_display},
    {{"specular-steps", "P24: sphere-tracing steps per pixel, all cones, heat map black 0 .. yellow specular.steps; "
                        "dark grey: no specular lobe; sets specular.march_image=true"},
     "specular.march_image", "true", specular_steps_display},
    {{"specular-hit-distance", "P24: distance to what the first cone met, heat map black 0 .. yellow half level 0's "
                               "extent; blue: the sky, magenta: out of steps, dark grey: no specular lobe; sets "
                               "specular.march_image=true"},
     "specular.march_image", "true", specular_hit_distance_display},
    // P22: the particle pass's own outputs, through particles.view (the final image otherwise
    // unchanged; a frame without particles shows it as is).
    {{"particles", "P22: the particles alone over black, lit and blended as in the final image "
                   "(particles.view=alone)"},
     "particles.view", "alone"},
    {{"particle-lighting", "P22: the per-vertex SH irradiance of the particles (isotropic, plus the shadowed sun) / pi, "
                           "interpolated across each billboard, over black (particles.view=lighting)"},
     "particles.view", "lighting"},
    // The final image of the preview-direct debug shading.
    {{"direct", "unshadowed direct light only: the final image with view.shading=preview-direct"},
     "view.shading", "preview-direct"},
    {{"irradiance", "cone-traced irradiance (16 cones + sun), upscaled to full resolution; auto-exposed"},
     nullptr, nullptr, irradiance_display},
    {{"irradiance-low", "screen-trace output at 1/trace.scale resolution; auto-exposed"},
     nullptr, nullptr, low_irradiance_display},
    // The bounce views are the irradiance gathered from one light texture (trace.debug_light).
    {{"lights", "the direct light alone: irradiance from the sun, point lights and emitters through their shadow "
                "cones and the sky through the 16 cones' occlusion, no bounce (trace.debug_light=lights); auto-exposed"},
     "trace.debug_light", "lights", irradiance_display},
    {{"bounce-1", "the first bounce alone: irradiance the cones gather from Direct Light (trace.debug_light=direct, "
                  "no sun or sky); auto-exposed"},
     "trace.debug_light", "direct", irradiance_display},
    {{"bounce-2", "the second bounce alone: irradiance the cones gather from Bounce Light (trace.debug_light=bounce); "
                  "auto-exposed"},
     "trace.debug_light", "bounce", irradiance_display},
    {{"fail-mask", "upscale fail cases, traced again at full resolution (pass fail-trace) unless the frame has more "
                   "than the fail list holds (trace.fail_list_fraction)"}, nullptr, nullptr,
     fail_mask_display},
    {{"start-level", "the cascade level each pixel's cones start in (P17), level colours"}, nullptr, nullptr,
     start_level_display},
    // The SSDO views switch SSDO on in the worker's parameters, so they show it even while the
    // final image has it off.
    {{"ssdo-visibility", "P19: the SSDO's visible fraction of the hemisphere (white open, black closed), at the "
                         "occlusion array's resolution; sets ssdo.enabled=true"},
     "ssdo.enabled", "true", ssdo_visibility_display},
    {{"bent-normal", "P19: the SSDO's bent normal, the axis of its visibility cone, xyz * 0.5 + 0.5; sets "
                     "ssdo.enabled=true"},
     "ssdo.enabled", "true", bent_normal_display},
    {{"occlusion", "P19-P21: the 16-deep occlusion array as a 4x4 mosaic, tile i = trace direction i, white open; "
                   "all white while ssdo.enabled, capsules.occlusion and dynamic.occlusion are all off"},
     nullptr, nullptr, occlusion_display},
    {{"curvature-bias", "P25: the cones' start bias per pixel from the SSDO curvature metric, at the occlusion array's "
                        "resolution: black trace.bias (curved, occluded, a depth step), white ssdo.bias_flat (flat), grey "
                        "between; dark blue on the sky; sets ssdo.curvature_bias=true"},
     "ssdo.curvature_bias", "true", curvature_bias_display},
    {{"ssdo-thickness", "P23: the SSDO's screen-space thickness, the width of the object at each pixel that the "
                        "depth buffer shows a way out of, at the occlusion array's resolution: black 0, white "
                        "2 ssdo.radius (thick); dark blue on the sky; sets ssdo.thickness=true"},
     "ssdo.thickness", "true", thickness_display},
    {{"thickness", "P23: the thickness the subsurface look frosts by (the SSDO's screen-space thickness, the same "
                   "image as ssdo-thickness): black 0, white 2 ssdo.radius (thick); dark blue on the sky; sets "
                   "ssdo.thickness=true"},
     "ssdo.thickness", "true", thickness_display},
    {{"reference", "the Embree path-traced reference of this camera (progressive, lowest priority; restarts when the "
                   "camera or size changes), through the same tone curve", true}},
    {{"error", "the final image against the reference: signed relative error of luminance, blue -100 %, white 0, "
               "red +100 %", true}},
};

}  // namespace

const ViewDefinition* find_view_definition(const std::string& name) {
    for (const auto& d : kViews)
        if (name == d.view.name) return &d;
    return nullptr;
}

const std::vector<ViewportView>& viewport_views() {
    static const std::vector<ViewportView> views = [] {
        std::vector<ViewportView> out;
        for (const auto& d : kViews) out.push_back(d.view);
        return out;
    }();
    return views;
}

const ViewportView* find_viewport_view(const std::string& name) {
    const ViewDefinition* d = find_view_definition(name);
    return d ? &d->view : nullptr;
}

bool is_viewport_view(const std::string& name) { return find_viewport_view(name) != nullptr; }

}  // namespace cs
