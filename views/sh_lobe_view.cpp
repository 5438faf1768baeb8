#include "views/sh_lobe_view.h"

#include <vtkActor.h>
#include <vtkAppendPolyData.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkFloatArray.h>
#include <vtkLineSource.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shaders/shared/sh_visibility_cpp.h"

namespace cs {

namespace {

const std::array<double, 3> kCapColour = {1.0, 0.55, 0.1};  // the SSDO's visibility cone
const std::array<double, 3> kNormalColour = {1.0, 0.2, 0.9};
const std::array<double, 3> kPlaneColour = {0.75, 0.75, 0.8};
const std::array<double, 3> kBelowHorizon = {0.35, 0.35, 0.4};
const std::array<double, 3> kMarchColour = {0.95, 0.2, 0.95};  // the distance view's march

// A cone wholly below the horizon has weight 0 (the passes skip it, the trace does not run it).
bool below_horizon(const glm::vec3& axis, const glm::vec3& normal, float cos_cone) {
    return glm::dot(axis, normal) <= -cos_cone;
}

}  // namespace

vtkSmartPointer<vtkPolyData> make_direction_lobe(const std::function<float(const glm::vec3&)>& value_of,
                                                 const glm::vec3& centre, float scale, int theta, int phi,
                                                 float colour_max) {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(1.0);
    sphere->SetThetaResolution(theta);
    sphere->SetPhiResolution(phi);
    sphere->Update();
    auto lobe = vtkSmartPointer<vtkPolyData>::New();
    lobe->DeepCopy(sphere->GetOutput());
    lobe->GetPointData()->SetNormals(nullptr);  // the sphere's normals are wrong once deformed
    vtkPoints* points = lobe->GetPoints();
    vtkNew<vtkFloatArray> direction, value;
    direction->SetName("direction");
    direction->SetNumberOfComponents(3);
    value->SetName("value");
    vtkNew<vtkUnsignedCharArray> colour;
    colour->SetName("colour");
    colour->SetNumberOfComponents(3);
    for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
        double p[3];
        points->GetPoint(i, p);
        const glm::vec3 d = glm::normalize(glm::vec3(float(p[0]), float(p[1]), float(p[2])));
        const float v = value_of(d);
        const glm::vec3 q = centre + d * (scale * std::max(v, 0.0f));
        points->SetPoint(i, q.x, q.y, q.z);
        direction->InsertNextTuple3(d.x, d.y, d.z);
        value->InsertNextValue(v);
        const std::array<double, 3> rgb = ramp_colour(kViridis, v / colour_max);
        colour->InsertNextTuple3(rgb[0] * 255.0 + 0.5, rgb[1] * 255.0 + 0.5, rgb[2] * 255.0 + 0.5);
    }
    lobe->GetPointData()->AddArray(direction);
    lobe->GetPointData()->AddArray(value);
    lobe->GetPointData()->SetScalars(colour);
    return lobe;
}

vtkSmartPointer<vtkPolyData> make_sh_lobe(const glm::vec4& sh, const glm::vec3& centre, float scale, int theta, int phi) {
    return make_direction_lobe([&](const glm::vec3& d) { return shv::sh2_eval(sh, d); }, centre, scale, theta, phi);
}

namespace {

vtkSmartPointer<vtkPolyData> append_all(vtkAppendPolyData* all, int count) {
    if (count == 0) return vtkSmartPointer<vtkPolyData>::New();
    all->Update();
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->DeepCopy(all->GetOutput());
    return out;
}

}  // namespace

vtkSmartPointer<vtkPolyData> make_particle_lobes(const ParticlePick& pick, float* reference) {
    float e_ref = 0.0f;
    std::array<glm::vec4, PARTICLE_VERTICES> sh;
    for (int i = 0; i < PARTICLE_VERTICES; ++i) {
        sh[size_t(i)] = sh_luminance(pick.vertices[size_t(i)].sh);
        e_ref = std::max(e_ref, shv::SHV_PI * shv::SH_Y0 * sh[size_t(i)].x);
    }
    if (reference) *reference = e_ref;
    const float gap = 2.0f * pick.half_size / float(PARTICLE_GRID - 1);
    const float scale = kParticleLobeScale * gap;
    vtkNew<vtkAppendPolyData> all;
    for (int i = 0; i < PARTICLE_VERTICES; ++i) {
        const glm::vec4 c = sh[size_t(i)];
        all->AddInputData(make_direction_lobe(
            [&](const glm::vec3& n) { return e_ref > 0.0f ? shv::sh2_irradiance(c, n) / e_ref : 0.0f; },
            pick.vertices[size_t(i)].position, scale, 20, 14, kRelativeLobeColourMax));
    }
    return append_all(all, PARTICLE_VERTICES);
}

vtkSmartPointer<vtkPolyData> make_subsurface_lobes(const SubsurfaceTrace& trace, int* drawn) {
    float p_ref = 0.0f;
    std::vector<glm::vec4> lum;
    for (const SubsurfaceSample& s : trace.samples) {
        std::array<glm::vec4, 3> channels;  // per channel, the four coefficients
        for (int k = 0; k < 4; ++k)
            for (int ch = 0; ch < 3; ++ch) channels[size_t(ch)][k] = s.sh[k][ch];
        const glm::vec4 c = sh_luminance(channels);
        lum.push_back(c);
        if (s.coverage > 0.0f) p_ref = std::max(p_ref, shv::SH_Y0 * c.x);
    }
    const float gap = trace.samples.empty() ? 1.0f : trace.thickness_m / float(trace.samples.size());
    const float scale = kSubsurfaceLobeScale * gap;
    vtkNew<vtkAppendPolyData> all;
    int count = 0;
    for (size_t i = 0; i < trace.samples.size(); ++i) {
        if (trace.samples[i].coverage <= 0.0f || p_ref <= 0.0f) continue;
        const glm::vec4 c = lum[i];
        all->AddInputData(make_direction_lobe([&](const glm::vec3& w) { return shv::sh2_eval(c, w) / p_ref; },
                                              trace.samples[i].point, scale, 20, 14, kRelativeLobeColourMax));
        ++count;
    }
    if (drawn) *drawn = count;
    return append_all(all, count);
}

vtkSmartPointer<vtkPolyData> make_grid_lobes(const DynamicVisibilityGrid& grid, int stride, int* drawn) {
    stride = std::max(stride, 1);
    const glm::vec3 texel = grid.texel_size();
    const float scale = kGridLobeScale * float(stride) * std::min(texel.x, std::min(texel.y, texel.z));
    vtkNew<vtkAppendPolyData> all;
    int count = 0;
    const uint32_t first = uint32_t(stride / 2), step = uint32_t(stride);
    for (uint32_t k = first; k < grid.resolution; k += step)
        for (uint32_t j = first; j < grid.resolution; j += step)
            for (uint32_t i = first; i < grid.resolution; i += step) {
                all->AddInputData(make_sh_lobe(grid.at(i, j, k), grid.texel_centre(i, j, k), scale, 12, 8));
                ++count;
            }
    if (drawn) *drawn = count;
    return append_all(all, count);
}

ShLobeView::ShLobeView() = default;
ShLobeView::~ShLobeView() = default;

void ShLobeView::set_pixel(const PixelOcclusion& occlusion) {
    pixel_ = occlusion;
    rebuild();
    reset_camera();
}

void ShLobeView::set_object(const DynamicVisibilityGrid* grid, const glm::vec3& point_in_object) {
    has_grid_ = grid != nullptr;
    if (grid) grid_ = *grid;
    point_in_object_ = point_in_object;
    if (!has_grid_) mode_ = Mode::Pixel;
    rebuild();
    if (mode_ == Mode::Object) reset_camera();
}

const char* ShLobeView::mode_name(Mode m) {
    switch (m) {
        case Mode::Pixel: return "pixel";
        case Mode::Object: return "object";
        case Mode::Particle: return "particle";
        case Mode::Subsurface: return "subsurface";
    }
    return "pixel";
}

bool ShLobeView::mode_available(Mode m) const {
    switch (m) {
        case Mode::Pixel: return true;
        case Mode::Object: return has_grid_;
        case Mode::Particle: return has_particle();
        case Mode::Subsurface: return has_subsurface();
    }
    return false;
}

void ShLobeView::set_particle(const std::optional<ParticlePick>& particle, const std::string& note) {
    particle_ = particle;
    particle_note_ = note;
    if (mode_ == Mode::Particle) {
        if (!has_particle()) mode_ = Mode::Pixel;
        rebuild();
        reset_camera();
    }
}

void ShLobeView::set_subsurface(const std::optional<SubsurfaceTrace>& trace, const std::string& note) {
    subsurface_ = trace;
    subsurface_note_ = note;
    if (mode_ == Mode::Subsurface) {
        if (!has_subsurface()) mode_ = Mode::Pixel;
        rebuild();
        reset_camera();
    }
}

void ShLobeView::set_mode(Mode mode) {
    if (!mode_available(mode)) mode = Mode::Pixel;
    if (mode == mode_) return;
    mode_ = mode;
    rebuild();
    reset_camera();
}

void ShLobeView::set_stride(int stride) {
    stride_ = std::clamp(stride, 1, 8);
    rebuild();
}

void ShLobeView::reset_camera() {
    View::reset_camera();
    if (mode_ == Mode::Object && has_grid_) {
        std::vector<glm::vec3> corners;
        for (int c = 0; c < 8; ++c)
            corners.push_back({c & 1 ? grid_.box.max.x : grid_.box.min.x, c & 2 ? grid_.box.max.y : grid_.box.min.y,
                               c & 4 ? grid_.box.max.z : grid_.box.min.z});
        frame_points(corners, glm::vec3(0.9f, 0.7f, 1.3f), glm::vec3(0, 1, 0), 0.03f);
        return;
    }
    if (mode_ == Mode::Particle && particle_) {
        // Facing the billboard, from a little above and to the right, so the lobes' depth shows.
        const ParticlePick& p = *particle_;
        const glm::vec3 towards_eye = glm::cross(p.right, p.up);
        std::vector<glm::vec3> points;
        const float reach = p.half_size * (1.0f + kParticleLobeScale * 2.0f);
        for (int c = 0; c < 4; ++c)
            points.push_back(p.centre + (c & 1 ? reach : -reach) * p.right + (c & 2 ? reach : -reach) * p.up);
        frame_points(points, towards_eye * 0.9f + p.right * 0.3f + p.up * 0.35f, p.up, 0.04f);
        return;
    }
    if (mode_ == Mode::Subsurface && has_subsurface()) {
        // From the side of the march, a little towards the eye: the ray runs across the image.
        const SubsurfaceTrace& t = *subsurface_;
        glm::vec3 side = glm::cross(t.direction, glm::vec3(0, 1, 0));
        if (glm::length(side) < 0.1f) side = glm::cross(t.direction, glm::vec3(1, 0, 0));
        side = glm::normalize(side);
        const glm::vec3 up = glm::normalize(glm::cross(side, t.direction));
        const float reach = std::max(t.thickness_m, 1e-3f) * (1.0f + kSubsurfaceLobeScale);
        std::vector<glm::vec3> points = {t.origin - t.direction * (0.15f * reach), t.origin + t.direction * reach,
                                         t.origin + up * (0.3f * reach), t.origin - up * (0.3f * reach)};
        frame_points(points, side - t.direction * 0.35f + up * 0.25f, up, 0.05f);
        return;
    }
    if (!pixel_.hit) return;
    // As the cone view: from 40 degrees above the surface, off every axis of the tangent frame.
    glm::vec3 t1, t2;
    tangent_frame(pixel_.normal, t1, t2);
    const glm::vec3 from = pixel_.normal * 0.64f + t1 * 0.66f + t2 * 0.39f;
    std::vector<glm::vec3> points = {glm::vec3(0.0f)};
    for (const LobeCone& c : cones_) points.push_back(c.axis * (kConeLength * 1.1f));
    frame_points(points, from, pixel_.normal, 0.04f);
}

ViewLegend ShLobeView::legend() const {
    ViewLegend l;
    l.ramp.assign(std::begin(kViridis), std::end(kViridis));
    if (mode_ == Mode::Object) {
        l.ramp_label = "SH visibility of the object's bake, per direction (lobe radius = colour)";
        l.entries.push_back({"the grid's box (object space)", {0.8, 0.8, 0.8}});
        l.entries.push_back({"the picked point", kNormalColour});
        l.note = "every " + std::to_string(stride_) + " texels of " + std::to_string(grid_.resolution) + " per axis: " +
                 std::to_string(drawn_glyphs_) + " lobes of mesh '" + grid_.mesh_name +
                 "'; an open sphere's lobe is 0.3 of the gap between lobes; texels inside the mesh (V = 0) draw nothing";
        return l;
    }
    if (mode_ == Mode::Particle && particle_) {
        const ParticlePick& p = *particle_;
        const ParticleVertexProbe& v = p.vertices[size_t(p.hit.vertex)];
        char note[320];
        std::snprintf(note, sizeof note,
                      "particle %d, vertex %d of %d (ringed): isotropic irradiance (%.3g, %.3g, %.3g) W/m^2, sun "
                      "visibility %.2f; each lobe E(n) / %.3g W/m^2 (the billboard's brightest isotropic); opacity %.2f",
                      p.hit.index, p.hit.vertex, PARTICLE_VERTICES, v.irradiance.r, v.irradiance.g, v.irradiance.b,
                      v.sun_visibility, particle_reference_, p.opacity);
        l.ramp_max = kRelativeLobeColourMax;
        l.ramp_label = "SH irradiance E(n) of a surface facing n at each billboard vertex (sun excepted), relative";
        l.entries.push_back({"billboard (camera-facing puff)", {0.8, 0.8, 0.8}});
        l.entries.push_back({"the picked vertex", kNormalColour});
        l.note = note;
        return l;
    }
    if (mode_ == Mode::Subsurface && has_subsurface()) {
        const SubsurfaceTrace& t = *subsurface_;
        char note[320];
        std::snprintf(note, sizeof note,
                      "%zu samples through %.3f m (%d show light to the far side): back light (%.3g, %.3g, %.3g), "
                      "exp(-thickness / mfp) %.2f, translucency %.2f, adds (%.3g, %.3g, %.3g)",
                      t.samples.size(), t.thickness_m, drawn_glyphs_, t.back.r, t.back.g, t.back.b, t.transmittance,
                      t.translucency, t.result.r, t.result.g, t.result.b);
        l.ramp_max = kRelativeLobeColourMax;
        l.ramp_label = "light the voxels at each sample send out, by direction (luminance, relative)";
        l.entries.push_back({"the view ray through the object", kMarchColour});
        l.entries.push_back({"the visible surface", kNormalColour});
        l.entries.push_back({"sample that shows nothing to the far side", kBelowHorizon});
        l.note = note;
        return l;
    }
    l.ramp_label = "visibility: cones by the occlusion array, lobe by SH(direction)";
    l.entries.push_back({"SSDO visibility cone (bent normal, its aperture)", kCapColour});
    l.entries.push_back({"normal", kNormalColour});
    l.entries.push_back({"tangent plane", kPlaneColour});
    l.entries.push_back({"below the horizon (weight 0)", kBelowHorizon});
    const ScreenOcclusionSettings& st = pixel_.settings;
    auto on = [](bool b) { return b ? "on" : "off"; };
    l.note = std::string("unit frame at the pixel (lobe radius max(0, SH)); ssdo ") + on(st.ssdo) + ", capsules " +
             on(st.capsules) + ", dynamic " + on(st.dynamic) +
             (pixel_.array_applied ? "" : ": the array is not applied, every cone is open") +
             (pixel_.ssdo_pass_ran ? "" : "; the ssdo pass did not run: the lobe is the open hemisphere's");
    return l;
}

double ShLobeView::lobe_coverage() { return lobe_actor_ ? coverage_of({lobe_actor_.Get()}) : 0.0; }

double ShLobeView::cone_coverage() {
    std::vector<vtkProp*> props;
    for (auto& a : cone_actors_) props.push_back(a);
    return coverage_of(props);
}

void ShLobeView::rebuild() {
    vtkRenderer* ren = renderer();
    for (auto& a : actors_) ren->RemoveViewProp(a);
    actors_.clear();
    cone_actors_.clear();
    cones_.clear();
    lobe_actor_ = nullptr;
    cap_half_angle_ = pixel_.hit ? std::acos(std::clamp(pixel_.cap_cos_half, -1.0f, 1.0f)) : 0.0f;
    drawn_glyphs_ = 0;
    auto add_poly = [&](vtkPolyData* poly, vtkAlgorithmOutput* port, const std::array<double, 3>& rgb, double opacity,
                        bool scalars) {
        vtkSmartPointer<vtkActor> actor = make_actor(poly, port, rgb, opacity, scalars);
        ren->AddActor(actor);
        actors_.push_back(actor);
        return actor;
    };
    auto line = [&](const glm::vec3& a, const glm::vec3& b, const std::array<double, 3>& rgb, float width) {
        vtkNew<vtkLineSource> l;
        l->SetPoint1(a.x, a.y, a.z);
        l->SetPoint2(b.x, b.y, b.z);
        vtkActor* actor = add_poly(nullptr, l->GetOutputPort(), rgb, 1.0, false);
        actor->GetProperty()->SetLineWidth(width);
        actor->GetProperty()->LightingOff();
    };

    if (mode_ == Mode::Object && has_grid_) {
        vtkSmartPointer<vtkPolyData> lobes = make_grid_lobes(grid_, stride_, &drawn_glyphs_);
        lobe_actor_ = add_poly(lobes, nullptr, {1, 1, 1}, 1.0, true);
        vtkNew<vtkOutlineSource> box;
        box->SetBounds(grid_.box.min.x, grid_.box.max.x, grid_.box.min.y, grid_.box.max.y, grid_.box.min.z, grid_.box.max.z);
        add_poly(nullptr, box->GetOutputPort(), {0.8, 0.8, 0.8}, 1.0, false)->GetProperty()->LightingOff();
        const glm::vec3 p = point_in_object_;
        if (glm::all(glm::greaterThanEqual(p, grid_.box.min)) && glm::all(glm::lessThanEqual(p, grid_.box.max))) {
            vtkNew<vtkSphereSource> marker;
            marker->SetCenter(p.x, p.y, p.z);
            marker->SetRadius(0.3 * std::min(grid_.texel_size().x, grid_.texel_size().z));
            add_poly(nullptr, marker->GetOutputPort(), kNormalColour, 1.0, false);
        }
        ren->ResetCameraClippingRange();
        return;
    }
    if (mode_ == Mode::Particle && particle_) {
        rebuild_particle();
        return;
    }
    if (mode_ == Mode::Subsurface && has_subsurface()) {
        rebuild_subsurface();
        return;
    }
    if (!pixel_.hit) return;

    const glm::vec3 origin(0.0f), n = pixel_.normal;
    lobe_actor_ = add_poly(make_sh_lobe(pixel_.ssdo_sh, origin, 1.0f), nullptr, {1, 1, 1}, 1.0, true);

    TranslucentSurfaces translucent;
    const float cone_half = std::acos(std::clamp(pixel_.cos_cone, -1.0f, 1.0f));
    for (size_t i = 0; i < pixel_.directions.size(); ++i) {
        LobeCone c;
        c.direction = int(i);
        c.axis = glm::normalize(pixel_.directions[i]);
        c.visibility = pixel_.cones[i].array;
        const bool below = below_horizon(c.axis, n, pixel_.cos_cone);
        c.rgb = below ? kBelowHorizon : ramp_colour(kViridis, c.visibility);
        cones_.push_back(c);
        const float radius = kConeLength * std::tan(cone_half);
        add_cone_surface(translucent, origin, c.axis, kConeLength, radius, c.rgb, below ? 0.05 : 0.14);  // faint: the lobe inside shows
        // The cone alone, hidden: what cone_coverage() measures (the view draws the sorted copy).
        vtkActor* solid_actor = add_poly(make_cone_solid(origin, c.axis, kConeLength, radius, 24), nullptr, c.rgb, 1.0, false);
        solid_actor->VisibilityOff();
        cone_actors_.push_back(solid_actor);
        std::array<double, 3> axis_colour = c.rgb;
        for (double& v : axis_colour) v = 0.5 * v + 0.5;  // a dark (closed) cone keeps a visible axis
        line(origin, c.axis * kConeLength, axis_colour, below ? 1.0f : 2.0f);
        auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
        const glm::vec3 at = c.axis * (kConeLength * 1.07f);
        label->SetPosition(at.x, at.y, at.z);
        label->SetInput(std::to_string(i).c_str());
        label->GetTextProperty()->SetFontSize(13);
        label->GetTextProperty()->SetJustificationToCentered();
        label->GetTextProperty()->SetVerticalJustificationToCentered();
        const double grey = below ? 0.55 : 1.0;
        label->GetTextProperty()->SetColor(grey, grey, below ? 0.6 : 1.0);
        label->PickableOff();
        ren->AddActor(label);
        actors_.push_back(label);
    }

    // The SSDO's visibility cone: the shipped conversion's axis and aperture, as a cone of slant
    // 1.2 (inside the trace cones' reach) with its rim.
    const float slant = 1.2f;
    const glm::vec3 bent = glm::normalize(pixel_.cap_axis);
    add_cone_surface(translucent, origin, bent, slant * std::cos(cap_half_angle_), slant * std::sin(cap_half_angle_), kCapColour,
                     0.22);
    line(origin, bent * slant, kCapColour, 4.0f);
    {
        vtkNew<vtkRegularPolygonSource> rim;
        rim->SetNumberOfSides(48);
        rim->GeneratePolygonOff();
        const glm::vec3 c = bent * (slant * std::cos(cap_half_angle_));
        rim->SetCenter(c.x, c.y, c.z);
        rim->SetNormal(bent.x, bent.y, bent.z);
        rim->SetRadius(slant * std::sin(cap_half_angle_));
        vtkActor* rim_actor = add_poly(nullptr, rim->GetOutputPort(), kCapColour, 1.0, false);
        rim_actor->GetProperty()->SetLineWidth(2.0f);
        rim_actor->GetProperty()->LightingOff();
    }

    // The normal and the tangent plane (a disc in rings, short cells for the depth sort).
    line(origin, n * kConeLength, kNormalColour, 4.0f);  // past an open lobe's 1.25 peak
    glm::vec3 t1, t2;
    tangent_frame(n, t1, t2);
    const int rings = 6, around = 36;
    const float plane_radius = 1.5f;
    for (int r = 0; r < rings; ++r)
        for (int k = 0; k < around; ++k) {
            auto at = [&](int ring, int step) {
                const float phi = 6.2831853f * float(step) / float(around);
                return (t1 * std::cos(phi) + t2 * std::sin(phi)) * (plane_radius * float(ring) / float(rings));
            };
            if (r > 0) translucent.triangle(at(r, k), at(r + 1, k), at(r + 1, k + 1), kPlaneColour, 0.3);
            translucent.triangle(at(r, k), at(r + 1, k + 1), at(r, k + 1), kPlaneColour, 0.3);
        }
    actors_.push_back(add_depth_sorted(translucent.poly()));
    ren->ResetCameraClippingRange();
}

vtkActor* ShLobeView::keep(vtkSmartPointer<vtkActor> actor) {
    renderer()->AddActor(actor);
    actors_.push_back(actor);
    return actor;
}

void ShLobeView::rebuild_particle() {
    vtkRenderer* ren = renderer();
    const ParticlePick& p = *particle_;
    lobe_actor_ = keep(make_actor(make_particle_lobes(p, &particle_reference_), nullptr, {1, 1, 1}, 1.0, true));
    drawn_glyphs_ = PARTICLE_VERTICES;
    const glm::vec3 n = glm::cross(p.right, p.up);
    const auto circle = [&](const glm::vec3& centre, float radius, int sides, const std::array<double, 3>& rgb,
                            float width) {
        vtkNew<vtkRegularPolygonSource> c;
        c->SetNumberOfSides(sides);
        c->GeneratePolygonOff();
        c->SetCenter(centre.x, centre.y, centre.z);
        c->SetNormal(n.x, n.y, n.z);
        c->SetRadius(radius);
        vtkActor* actor = keep(make_actor(nullptr, c->GetOutputPort(), rgb, 1.0, false));
        actor->GetProperty()->SetLineWidth(width);
        actor->GetProperty()->LightingOff();
    };
    circle(p.centre, p.half_size, 48, {0.8, 0.8, 0.8}, 1.0f);  // the puff's edge
    circle(p.vertices[size_t(p.hit.vertex)].position,            // around the picked vertex
           p.half_size * (kParticleLobeScale + 0.1f) * 2.0f / float(PARTICLE_GRID - 1), 32, kNormalColour, 3.0f);
    ren->ResetCameraClippingRange();
}

void ShLobeView::rebuild_subsurface() {
    vtkRenderer* ren = renderer();
    const SubsurfaceTrace& t = *subsurface_;
    lobe_actor_ = keep(make_actor(make_subsurface_lobes(t, &drawn_glyphs_), nullptr, {1, 1, 1}, 1.0, true));
    const auto add = [&](vtkAlgorithmOutput* port, const std::array<double, 3>& rgb) {
        return keep(make_actor(nullptr, port, rgb, 1.0, false));
    };
    vtkNew<vtkLineSource> ray;  // from a little in front of the surface to the back face
    const glm::vec3 a = t.origin - t.direction * (0.1f * t.thickness_m), b = t.origin + t.direction * t.thickness_m;
    ray->SetPoint1(a.x, a.y, a.z);
    ray->SetPoint2(b.x, b.y, b.z);
    vtkActor* ray_actor = add(ray->GetOutputPort(), kMarchColour);
    ray_actor->GetProperty()->SetLineWidth(3.0f);
    ray_actor->GetProperty()->LightingOff();
    const float gap = t.samples.empty() ? t.thickness_m : t.thickness_m / float(t.samples.size());
    vtkNew<vtkSphereSource> surface;
    surface->SetCenter(t.origin.x, t.origin.y, t.origin.z);
    surface->SetRadius(0.08 * gap);
    add(surface->GetOutputPort(), kNormalColour);
    for (const SubsurfaceSample& s : t.samples) {
        if (s.coverage > 0.0f) continue;
        vtkNew<vtkSphereSource> dot;
        dot->SetCenter(s.point.x, s.point.y, s.point.z);
        dot->SetRadius(0.06 * gap);
        add(dot->GetOutputPort(), kBelowHorizon);
    }
    ren->ResetCameraClippingRange();
}

}  // namespace cs
