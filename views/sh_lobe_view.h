// The SH lobe view: what occludes the 16 cones at one picked pixel (P19-P21), in the pixel's
// own unit frame (the surface point at the origin, world axes, 1 = one SH unit):
//   - the SSDO's 2-band SH visibility as a lobe surface r(d) = max(0, SH(d)): a sphere source
//     deformed per vertex, coloured by the value (an open hemisphere's lobe peaks at 1.25 along
//     the normal: the second band's ringing);
//   - its visibility cone: axis the bent normal, half-angle acos of sh2_visibility_cap's cosine
//     (shaders/shared/sh_visibility.glsl, the pass's own conversion);
//   - the 16 trace cones at their axes (cascade_directions) and half-angle acos(kConeCosHalf),
//     each coloured by its visibility in the occlusion array there (the passes' product) and
//     numbered as the GUI's factor table;
//   - the normal and the tangent plane.
// Or, in the object mode, a dynamic object's baked SH visibility grid (P21) in its own space:
// a lobe per texel of a coarse subsample (every `stride`-th texel along each axis), each the
// same deformed sphere at the texel's centre, so an occluder shows as shrunken lobes leaning
// away from it (interior texels, V = 0, draw nothing). vtkGlyph3D copies one source; lobes
// differ per texel, so they are appended into one polydata instead.
// Or, in the particle mode (P22), the picked particle's billboard in world space: at each of its
// PARTICLE_GRID^2 vertices the irradiance lobe E(n) that particle-light's L1 SH of the incoming
// radiance gives a surface of normal n there (sh2_irradiance), radius relative to the billboard's
// brightest isotropic irradiance, so a uniform sky draws equal spheres; the picked vertex ringed.
// Or, in the subsurface mode (P23), the picked pixel's back-light march in world space: the view
// ray through the object from the visible surface to the back face the thickness places, and at
// each sample the lobe of the light the voxels there send out (the SH the pass read, luminance,
// relative to the samples' largest mean); samples that show nothing to the far side (coverage 0,
// adding nothing to the pixel) drawn as grey dots.
// Input: core's PixelOcclusion (core/passes/occlusion_factors.h), DynamicVisibilityGrid,
// ParticlePick (core/passes/particle_probe.h) and SubsurfaceTrace (core/passes/subsurface_probe.h).
#pragma once

#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <array>
#include <string>
#include <functional>
#include <optional>
#include <vector>

#include "core/passes/occlusion_factors.h"
#include "core/passes/particle_probe.h"
#include "core/passes/subsurface_probe.h"
#include "views/view.h"

class vtkActor;
class vtkPolyData;
class vtkProp;

namespace cs {

// A sphere source of `theta` x `phi` resolution around `centre`, each vertex moved along its
// direction d to centre + d * scale * max(0, SH(d)). Point arrays: "direction" (d, 3
// components), "value" (SH(d), signed), and RGB scalars "colour" (viridis of the value, 0..1).
vtkSmartPointer<vtkPolyData> make_sh_lobe(const glm::vec4& sh, const glm::vec3& centre, float scale, int theta = 32,
                                          int phi = 24);
// The same for any function of direction (make_sh_lobe is value = SH(d)), coloured by value /
// colour_max.
vtkSmartPointer<vtkPolyData> make_direction_lobe(const std::function<float(const glm::vec3&)>& value,
                                                 const glm::vec3& centre, float scale, int theta, int phi,
                                                 float colour_max = 1.0f);
// The particle and subsurface modes' colour range, 0 .. kRelativeLobeColourMax of the reference:
// an even light (1) is mid-ramp, so both a brighter and a darker side show.
inline constexpr float kRelativeLobeColourMax = 2.0f;

// The particle mode's lobes: one per vertex of the picked billboard, r(n) = scale E(n) / E_ref
// with E(n) = sh2_irradiance of the vertex's luminance SH, E_ref the largest isotropic irradiance
// pi Y0 c0 over the vertices, scale kParticleLobeScale of the gap between vertices.
inline constexpr float kParticleLobeScale = 0.4f;
vtkSmartPointer<vtkPolyData> make_particle_lobes(const ParticlePick& pick, float* reference = nullptr);
// The subsurface mode's lobes: one per sample that shows something to the far side (coverage >
// 0), r(w) = scale lum(P(w)) / P_ref, P the SH read there (rgb premultiplied), P_ref the
// largest mean luminance Y0 lum(c0) over those samples, scale kSubsurfaceLobeScale of the gap
// between samples. `drawn`: the lobes drawn.
inline constexpr float kSubsurfaceLobeScale = 0.4f;
vtkSmartPointer<vtkPolyData> make_subsurface_lobes(const SubsurfaceTrace& trace, int* drawn = nullptr);

// The baked grid's lobes (see the top), in object space: every `stride`-th texel from stride / 2
// along each axis, each lobe scaled so an open sphere's (SH = 1 everywhere) is kGridLobeScale of
// the gap between drawn texels (small enough to see the inner lobes between the outer ones).
// `drawn` gets the number of texels drawn.
inline constexpr float kGridLobeScale = 0.3f;
vtkSmartPointer<vtkPolyData> make_grid_lobes(const DynamicVisibilityGrid& grid, int stride, int* drawn = nullptr);

class ShLobeView : public View {
public:
    ShLobeView();
    ~ShLobeView() override;
    const char* name() const override { return "lobes"; }

    // The pixel's SH and cones: rebuilt and framed.
    void set_pixel(const PixelOcclusion& occlusion);
    const PixelOcclusion& pixel() const { return pixel_; }
    // A dynamic object's grid for the object mode (null: none; the view keeps a copy), its name
    // and the sample point in its object space (drawn as a marker when inside the grid).
    void set_object(const DynamicVisibilityGrid* grid, const glm::vec3& point_in_object);
    bool has_object() const { return has_grid_; }
    // The pick's particle and back-light march (nullopt: none; `note` says why).
    void set_particle(const std::optional<ParticlePick>& particle, const std::string& note);
    void set_subsurface(const std::optional<SubsurfaceTrace>& trace, const std::string& note);
    bool has_particle() const { return particle_.has_value(); }
    bool has_subsurface() const { return subsurface_ && subsurface_->marched; }
    const std::optional<ParticlePick>& particle() const { return particle_; }
    const std::optional<SubsurfaceTrace>& subsurface() const { return subsurface_; }
    const std::string& particle_note() const { return particle_note_; }
    const std::string& subsurface_note() const { return subsurface_note_; }
    enum class Mode { Pixel, Object, Particle, Subsurface };
    static const char* mode_name(Mode m);  // "pixel", "object", "particle", "subsurface"
    void set_mode(Mode mode);
    Mode mode() const { return mode_; }
    void set_stride(int stride);  // object mode: every stride-th texel (1..8)
    int stride() const { return stride_; }
    int drawn_glyphs() const { return drawn_glyphs_; }  // object: texels; particle: vertices; subsurface: samples shown
    float particle_reference() const { return particle_reference_; }  // particle mode: E_ref, W/m^2

    void reset_camera() override;
    ViewLegend legend() const override;

    // One trace cone as drawn (pixel mode): its direction, axis, the array's visibility and the
    // colour that maps it.
    struct LobeCone {
        int direction = 0;
        glm::vec3 axis{0.0f};
        float visibility = 1.0f;
        std::array<double, 3> rgb{};
    };
    const std::vector<LobeCone>& cones() const { return cones_; }
    // The visibility cone as drawn: its half-angle, radians (0 when there is no pixel).
    float cap_half_angle() const { return cap_half_angle_; }
    // After a render: the share of the image the lobe surface (or the object's lobes) and the
    // 16 cones cover on their own (View::coverage_of).
    double lobe_coverage();
    double cone_coverage();

    // Unit frame lengths: the cones are drawn this long (just past an open lobe's 1.25 peak, so the
    // lobe fills as much of the image as the cones allow).
    static constexpr float kConeLength = 1.35f;

private:
    void rebuild();
    bool mode_available(Mode m) const;
    vtkActor* keep(vtkSmartPointer<vtkActor> actor);  // added to the renderer, removed at the next rebuild
    void rebuild_particle();
    void rebuild_subsurface();
    PixelOcclusion pixel_;
    std::optional<ParticlePick> particle_;
    std::optional<SubsurfaceTrace> subsurface_;
    std::string particle_note_, subsurface_note_;
    DynamicVisibilityGrid grid_;
    bool has_grid_ = false;
    glm::vec3 point_in_object_{0.0f};
    Mode mode_ = Mode::Pixel;
    int stride_ = 3;
    int drawn_glyphs_ = 0;
    float cap_half_angle_ = 0.0f;
    float particle_reference_ = 0.0f;  // the particle mode's E_ref (W/m^2)
    std::vector<LobeCone> cones_;
    std::vector<vtkSmartPointer<vtkProp>> actors_;
    vtkSmartPointer<vtkActor> lobe_actor_;
    std::vector<vtkSmartPointer<vtkActor>> cone_actors_;  // hidden solids, for cone_coverage
};

}  // namespace cs
