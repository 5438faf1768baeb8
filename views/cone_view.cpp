#include "views/cone_view.h"

#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCamera.h>
#include <vtkConeSource.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3D.h>
#include <vtkIntArray.h>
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
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace cs {

namespace {

// Sample spheres at this fraction of the footprint diameter (and under half the gap to the next
// sample): consecutive samples are about half a footprint apart, so full-size spheres merged
// into one tube.
constexpr float kSampleSphereScale = 0.3f;
// The scene is drawn within this many bundle reaches of the origin (a box of that half size).
constexpr float kContextReach = 1.6f;

float luminance(const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// Longest drawn cone: the bundle's reach from the origin.
float bundle_reach(const PixelCones& pc) {
    float reach = 0.0f;
    for (const ConeGlyph& g : cone_glyphs(pc)) reach = std::max(reach, std::hypot(g.length, g.radius));
    return reach;
}

}  // namespace

const char* cone_colouring_name(ConeColouring c) {
    switch (c) {
        case ConeColouring::Level: return "level";
        case ConeColouring::Radiance: return "radiance";
        case ConeColouring::Visibility: return "visibility";
        case ConeColouring::Occlusion: return "occlusion";
    }
    return "?";
}

std::vector<ConeGlyph> cone_glyphs(const PixelCones& pc) {
    std::vector<ConeGlyph> out;
    if (!pc.hit) return out;
    for (const ConeFootprint& c : pc.cones) {
        ConeGlyph g;
        g.direction = c.direction;
        g.apex = pc.origin;
        g.axis = c.axis;
        g.traced = c.weight > 0.0f;
        // Untraced cones have no split of their own: draw them as long as the traced ones.
        float length = c.split_distance;
        if (!g.traced)
            for (const ConeFootprint& o : pc.cones) length = std::max(length, o.split_distance);
        g.length = length;
        g.radius = length * c.tan_half;
        out.push_back(g);
    }
    return out;
}

vtkSmartPointer<vtkPolyData> make_cone_samples(const PixelCones& pc, bool with_far) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> diameter;
    diameter->SetName("diameter");
    vtkNew<vtkIntArray> level, direction, far;
    level->SetName("level");
    direction->SetName("direction");
    far->SetName("far");
    if (pc.hit)
        for (const ConeFootprint& c : pc.cones)
            for (const ConeSample& s : c.samples) {
                if (s.far && !with_far) continue;
                points->InsertNextPoint(s.position.x, s.position.y, s.position.z);
                diameter->InsertNextValue(s.diameter);
                level->InsertNextValue(s.level);
                direction->InsertNextValue(c.direction);
                far->InsertNextValue(s.far ? 1 : 0);
            }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->GetPointData()->AddArray(diameter);
    poly->GetPointData()->AddArray(level);
    poly->GetPointData()->AddArray(direction);
    poly->GetPointData()->AddArray(far);
    return poly;
}

ConeView::ConeView() { occlusion_.fill(1.0f); }

void ConeView::set_occlusion(const std::array<float, CASCADE_DIRECTIONS>& visibility) {
    occlusion_ = visibility;
    rebuild();
}
ConeView::~ConeView() = default;

void ConeView::set_cones(const PixelCones& cones, const CascadePlacement& placement) {
    cones_ = cones;
    placement_ = placement;
    rebuild();
    reset_camera();
}

void ConeView::show_far(bool show) {
    show_far_ = show;
    rebuild();
}

void ConeView::highlight(int direction) {
    highlight_ = direction;
    rebuild();
}

void ConeView::set_hover(int direction) {
    if (direction == hover_) return;
    hover_ = direction;
    rebuild();
}

void ConeView::set_colouring(ConeColouring c) {
    colouring_ = c;
    rebuild();
}

void ConeView::set_context_mesh(const SceneTriangles& mesh) {
    context_mesh_ = mesh;
    show_scene_mesh(false);  // the view draws its own, clipped copy
    rebuild();
}

void ConeView::reset_camera() {
    View::reset_camera();
    if (!cones_.hit) return;
    const float reach = bundle_reach(cones_);
    glm::vec3 t1, t2;
    tangent_frame(cones_.normal, t1, t2);
    // From 40 degrees above the surface, off every axis of the tangent frame: no two of the 16
    // axes line up along the view direction, and the hemisphere reads as a dome.
    const glm::vec3 from = cones_.normal * 0.64f + t1 * 0.66f + t2 * 0.39f;
    // Fit the axis ends (and their numbers just past them) and the origin; the cones' rims may
    // leave the image, their axes may not.
    std::vector<glm::vec3> points = {cones_.origin};
    for (const ConeGlyph& g : cone_glyphs(cones_)) points.push_back(g.apex + g.axis * (g.length + reach * 0.1f));
    frame_points(points, from, cones_.normal, 0.04f);
}

ViewLegend ConeView::legend() const {
    ViewLegend l;
    switch (colouring_) {
        case ConeColouring::Level:
            for (int level : levels_shown_) {
                LegendEntry e;
                e.label = "level " + std::to_string(level);
                level_colour(level, e.rgb.data());
                l.entries.push_back(e);
            }
            break;
        case ConeColouring::Radiance:
            l.ramp_label = "radiance (luminance): cone's total, sample's pre-combined";
            l.ramp.assign(std::begin(kInferno), std::end(kInferno));
            l.ramp_max = ramp_max_;
            break;
        case ConeColouring::Visibility:
            l.ramp_label = "visibility: cone's 1 - near occlusion, sample's 1 - alpha";
            l.ramp.assign(std::begin(kViridis), std::end(kViridis));
            break;
        case ConeColouring::Occlusion:
            l.ramp_label = "occlusion array: the cone's visibility at the pixel (P19-P21), samples by 1 - alpha";
            l.ramp.assign(std::begin(kViridis), std::end(kViridis));
            break;
    }
    l.entries.push_back({"cone (traced), its axis and number", {0.75, 0.8, 0.9}});
    l.entries.push_back({"not traced (faces away)", {0.35, 0.35, 0.4}});
    l.entries.push_back({"near/far split", {1, 1, 1}});
    l.entries.push_back({"normal, hemisphere", {1.0, 0.2, 0.9}});
    if (colouring_ == ConeColouring::Level) l.entries.push_back({"level boxes: level colours", {0.6, 0.6, 0.6}});
    if (!context_mesh_.triangles.empty()) l.entries.push_back({"scene nearby (its albedo)", {0.7, 0.7, 0.7}});
    return l;
}

std::vector<ConeView::ProjectedAxis> ConeView::projected_axes() {
    std::vector<ProjectedAxis> out;
    for (const ConeGlyph& g : cone_glyphs(cones_)) {
        ProjectedAxis a;
        a.direction = g.direction;
        const glm::vec3 end = g.apex + g.axis * g.length;
        const double p0[3] = {g.apex.x, g.apex.y, g.apex.z}, p1[3] = {end.x, end.y, end.z};
        const bool start_on = screen_position(p0, a.x0, a.y0);
        a.on_screen = screen_position(p1, a.x1, a.y1) && start_on;
        out.push_back(a);
    }
    return out;
}

int ConeView::cone_at(int x, int y, float max_pixels) {
    int best = -1;
    float best_d = max_pixels;
    for (const ProjectedAxis& a : projected_axes()) {
        if (!a.on_screen || (highlight_ >= 0 && a.direction != highlight_)) continue;
        const glm::vec2 p{float(x), float(y)}, s0{float(a.x0), float(a.y0)}, s1{float(a.x1), float(a.y1)};
        const glm::vec2 d = s1 - s0;
        const float len2 = glm::dot(d, d);
        // Only the outer 70 % of the axis: near the apex every cone passes through the same pixels.
        const float t = len2 > 0.0f ? std::clamp(glm::dot(p - s0, d) / len2, 0.3f, 1.0f) : 0.0f;
        const float dist = glm::length(p - (s0 + d * t));
        if (dist < best_d) {
            best_d = dist;
            best = a.direction;
        }
    }
    return best;
}

double ConeView::cone_coverage(bool traced_only) {
    std::vector<vtkProp*> props;
    for (size_t i = 0; i < cone_actors_.size(); ++i)
        if (!traced_only || cone_traced_[i]) props.push_back(cone_actors_[i]);
    return coverage_of(props);
}

void ConeView::rebuild() {
    vtkRenderer* ren = renderer();
    for (auto& a : actors_) ren->RemoveViewProp(a);
    actors_.clear();
    cone_actors_.clear();
    cone_traced_.clear();
    levels_shown_.clear();
    auto add_poly = [&](vtkPolyData* poly, vtkAlgorithmOutput* port, const std::array<double, 3>& rgb, double opacity) {
        vtkSmartPointer<vtkActor> actor = make_actor(poly, port, rgb, opacity);
        ren->AddActor(actor);
        actors_.push_back(actor);
        return actor.Get();
    };
    auto add = [&](vtkAlgorithmOutput* port, const std::array<double, 3>& rgb, double opacity) {
        return add_poly(nullptr, port, rgb, opacity);
    };
    if (!cones_.hit) return;
    const float reach = bundle_reach(cones_);

    // Colours of the radiance ramp: up to the brightest cone or sample shown.
    ramp_max_ = 1e-6;
    for (const ConeFootprint& c : cones_.cones) {
        if (c.weight <= 0.0f) continue;
        ramp_max_ = std::max(ramp_max_, double(luminance(c.radiance)));
        for (const ConeSample& s : c.samples)
            if (!s.far || show_far_) ramp_max_ = std::max(ramp_max_, double(luminance(glm::vec3(s.value))));
    }
    auto cone_colour = [&](const ConeFootprint& c) -> std::array<double, 3> {
        switch (colouring_) {
            case ConeColouring::Radiance: return ramp_colour(kInferno, luminance(c.radiance) / ramp_max_);
            case ConeColouring::Visibility: return ramp_colour(kViridis, 1.0 - c.occlusion);
            case ConeColouring::Occlusion: return ramp_colour(kViridis, occlusion_[size_t(c.direction)]);
            case ConeColouring::Level: break;
        }
        return {0.75, 0.8, 0.9};
    };

    // Every translucent surface (the cones, the scene around them) in one depth-sorted actor,
    // so overlapping ones blend back to front from wherever the camera is.
    TranslucentSurfaces translucent;
    for (const ConeGlyph& g : cone_glyphs(cones_)) {
        const ConeFootprint& c = cones_.cones[size_t(g.direction)];
        const bool focus = highlight_ < 0 || highlight_ == g.direction;
        const bool hovered = hover_ == g.direction;
        const std::array<double, 3> colour = g.traced ? cone_colour(c) : std::array<double, 3>{0.35, 0.35, 0.4};
        const double opacity = hovered ? 0.6 : !focus ? 0.04 : g.traced ? 0.3 : 0.1;
        add_cone_surface(translucent, g.apex, g.axis, g.length, g.radius, colour, opacity);
        // The cone alone, hidden: what cone_coverage() measures (the view draws the sorted copy).
        vtkActor* cone_actor = add_poly(make_cone_solid(g.apex, g.axis, g.length, g.radius, 32), nullptr, colour, 1.0);
        cone_actor->VisibilityOff();
        cone_actors_.push_back(cone_actor);
        cone_traced_.push_back(g.traced);
        if (!focus && !hovered) continue;

        // The axis, and the cone's number just past its end: the table's row.
        const glm::vec3 end = g.apex + g.axis * g.length;
        vtkNew<vtkLineSource> axis;
        axis->SetPoint1(g.apex.x, g.apex.y, g.apex.z);
        axis->SetPoint2(end.x, end.y, end.z);
        // Halfway to white: a cone coloured dark (no radiance, no visibility) keeps a visible axis.
        std::array<double, 3> axis_colour = colour;
        for (double& c : axis_colour) c = hovered ? 1.0 : 0.5 * c + 0.5;
        vtkActor* axis_actor = add(axis->GetOutputPort(), axis_colour, g.traced ? 1.0 : 0.6);
        axis_actor->GetProperty()->SetLineWidth(hovered ? 4.0f : g.traced ? 2.0f : 1.0f);
        axis_actor->GetProperty()->LightingOff();
        auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
        const glm::vec3 at = g.apex + g.axis * (g.length + reach * 0.06f);
        label->SetPosition(at.x, at.y, at.z);
        label->SetInput(std::to_string(g.direction).c_str());
        label->GetTextProperty()->SetFontSize(hovered ? 18 : 13);
        label->GetTextProperty()->SetBold(hovered);
        label->GetTextProperty()->SetJustificationToCentered();
        label->GetTextProperty()->SetVerticalJustificationToCentered();
        const std::array<double, 3> text = g.traced ? std::array<double, 3>{1, 1, 1} : std::array<double, 3>{0.55, 0.55, 0.6};
        label->GetTextProperty()->SetColor(text[0], text[1], text[2]);
        label->PickableOff();
        ren->AddActor(label);
        actors_.push_back(label);
        if (!g.traced) continue;
        // The near/far split: a ring across the cone where the far-cone texture takes over.
        vtkNew<vtkRegularPolygonSource> ring;
        ring->SetNumberOfSides(32);
        ring->GeneratePolygonOff();
        ring->SetCenter(end.x, end.y, end.z);
        ring->SetNormal(g.axis.x, g.axis.y, g.axis.z);
        ring->SetRadius(g.radius);
        vtkActor* ring_actor = add(ring->GetOutputPort(), {1, 1, 1}, hovered ? 1.0 : 0.5);
        ring_actor->GetProperty()->LightingOff();
    }

    // Sample spheres, one glyph pass per colour group: per level (level colouring), else one
    // pass per sample with its value's colour.
    vtkSmartPointer<vtkPolyData> samples = make_cone_samples(cones_, show_far_);
    std::set<int> levels_used;
    for (const ConeFootprint& c : cones_.cones)
        for (const ConeSample& s : c.samples)
            if ((!s.far || show_far_) && (highlight_ < 0 || highlight_ == c.direction)) levels_used.insert(s.level);
    levels_shown_.assign(levels_used.begin(), levels_used.end());
    auto spheres = [&](const std::vector<glm::vec3>& at, const std::vector<float>& diameter, const std::array<double, 3>& rgb) {
        vtkNew<vtkPoints> pts;
        vtkNew<vtkFloatArray> scale;
        scale->SetName("diameter");
        for (size_t i = 0; i < at.size(); ++i) {
            pts->InsertNextPoint(at[i].x, at[i].y, at[i].z);
            scale->InsertNextValue(diameter[i]);
        }
        vtkNew<vtkPolyData> subset;
        subset->SetPoints(pts);
        subset->GetPointData()->SetScalars(scale);
        vtkNew<vtkSphereSource> sphere;
        sphere->SetRadius(0.5);  // unit diameter, scaled per sample
        sphere->SetThetaResolution(10);
        sphere->SetPhiResolution(6);
        vtkNew<vtkGlyph3D> glyphs;
        glyphs->SetInputData(subset);
        glyphs->SetSourceConnection(sphere->GetOutputPort());
        glyphs->SetScaleModeToScaleByScalar();
        glyphs->SetScaleFactor(1.0);
        glyphs->OrientOff();
        add(glyphs->GetOutputPort(), rgb, 1.0);
    };
    // A sample's sphere: kSampleSphereScale of its footprint, but never more than 45 % of the
    // gap to its neighbours along the cone (coarse levels step far apart and have big footprints).
    auto sphere_diameter = [&](const ConeFootprint& c, size_t i) {
        float gap = 1e30f;
        if (i > 0) gap = std::min(gap, c.samples[i].distance - c.samples[i - 1].distance);
        if (i + 1 < c.samples.size()) gap = std::min(gap, c.samples[i + 1].distance - c.samples[i].distance);
        return std::min(c.samples[i].diameter * kSampleSphereScale, gap < 1e29f ? 0.45f * gap : 1e30f);
    };
    for (const ConeFootprint& c : cones_.cones) {
        if (highlight_ >= 0 && highlight_ != c.direction) continue;
        if (colouring_ == ConeColouring::Level) continue;
        for (size_t i = 0; i < c.samples.size(); ++i) {
            const ConeSample& s = c.samples[i];
            if (s.far && !show_far_) continue;
            const std::array<double, 3> rgb = colouring_ == ConeColouring::Radiance
                                                  ? ramp_colour(kInferno, luminance(glm::vec3(s.value)) / ramp_max_)
                                                  : ramp_colour(kViridis, 1.0 - s.value.a);
            spheres({s.position}, {sphere_diameter(c, i)}, rgb);
        }
    }
    for (int l : levels_used) {
        std::array<double, 3> rgb{};
        level_colour(l, rgb.data());
        if (colouring_ == ConeColouring::Level) {
            std::vector<glm::vec3> at;
            std::vector<float> diameter;
            for (const ConeFootprint& c : cones_.cones) {
                if (highlight_ >= 0 && highlight_ != c.direction) continue;
                for (size_t i = 0; i < c.samples.size(); ++i) {
                    const ConeSample& s = c.samples[i];
                    if (s.level == l && (!s.far || show_far_)) {
                        at.push_back(s.position);
                        diameter.push_back(sphere_diameter(c, i));
                    }
                }
            }
            if (!at.empty()) spheres(at, diameter, rgb);
        }
        // That level's box, for where the cones switched level.
        if (l < placement_.count) {
            vtkNew<vtkOutlineSource> outline;
            const glm::vec3 lo = placement_.level_min(l), hi = placement_.level_max(l);
            outline->SetBounds(lo.x, hi.x, lo.y, hi.y, lo.z, hi.z);
            vtkActor* box = add(outline->GetOutputPort(), rgb, 1.0);
            box->GetProperty()->SetLineWidth(2.0f);
            box->GetProperty()->LightingOff();
        }
    }

    // The surface normal (an arrow half the reach long) and the hemisphere around it.
    const std::array<double, 3> magenta = {1.0, 0.2, 0.9};
    const glm::vec3 n = cones_.normal;
    vtkNew<vtkLineSource> shaft;
    const glm::vec3 shaft_end = cones_.position + n * (reach * 0.45f);
    shaft->SetPoint1(cones_.position.x, cones_.position.y, cones_.position.z);
    shaft->SetPoint2(shaft_end.x, shaft_end.y, shaft_end.z);
    vtkActor* shaft_actor = add(shaft->GetOutputPort(), magenta, 1.0);
    shaft_actor->GetProperty()->SetLineWidth(3.0f);
    shaft_actor->GetProperty()->LightingOff();
    vtkNew<vtkConeSource> head;
    head->SetHeight(reach * 0.1);
    head->SetRadius(reach * 0.035);
    head->SetResolution(16);
    const glm::vec3 head_centre = cones_.position + n * (reach * 0.5f);
    head->SetCenter(head_centre.x, head_centre.y, head_centre.z);
    head->SetDirection(n.x, n.y, n.z);
    add(head->GetOutputPort(), magenta, 1.0);
    {
        // vtkSphereSource's phi runs from +z: phi 0..90 is the upper half, turned onto the normal.
        vtkNew<vtkSphereSource> dome;
        dome->SetRadius(reach * 0.8);
        dome->SetThetaResolution(16);
        dome->SetPhiResolution(8);
        dome->SetStartPhi(0.0);
        dome->SetEndPhi(90.0);
        glm::vec3 t1, t2;
        tangent_frame(n, t1, t2);
        vtkNew<vtkTransform> to_normal;
        to_normal->PostMultiply();
        const double m[16] = {t1.x, t2.x, n.x, cones_.origin.x, t1.y, t2.y, n.y, cones_.origin.y,
                              t1.z, t2.z, n.z, cones_.origin.z, 0,    0,    0,   1};
        to_normal->SetMatrix(m);
        vtkNew<vtkTransformPolyDataFilter> placed;
        placed->SetInputConnection(dome->GetOutputPort());
        placed->SetTransform(to_normal);
        vtkActor* dome_actor = add(placed->GetOutputPort(), magenta, 0.22);
        dome_actor->GetProperty()->SetRepresentationToWireframe();
        dome_actor->GetProperty()->LightingOff();
    }

    // The scene around the origin, clipped to a box, for the surface the cones start from; cut
    // into pieces a quarter of the bundle's reach across, for the depth sort.
    if (!context_mesh_.triangles.empty()) {
        const glm::vec3 half(reach * kContextReach);
        const SceneTriangles near = subdivide_triangles(
            clip_triangles_to_box(context_mesh_, cones_.origin - half, cones_.origin + half), reach * 0.25f);
        for (size_t t = 0; t * 3 + 2 < near.triangles.size(); ++t) {
            const glm::vec3 albedo = glm::clamp(near.albedo[t], glm::vec3(0.0f), glm::vec3(1.0f));
            translucent.triangle(near.points[near.triangles[t * 3]], near.points[near.triangles[t * 3 + 1]],
                                 near.points[near.triangles[t * 3 + 2]], {albedo.r, albedo.g, albedo.b}, 0.55);
        }
    }
    actors_.push_back(add_depth_sorted(translucent.poly()));
    ren->ResetCameraClippingRange();
}

}  // namespace cs
