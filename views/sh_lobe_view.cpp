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

#include "shaders/shared/sh_visibility_cpp.h"

namespace cs {

namespace {

const std::array<double, 3> kCapColour = {1.0, 0.55, 0.1};  // the SSDO's visibility cone
const std::array<double, 3> kNormalColour = {1.0, 0.2, 0.9};
const std::array<double, 3> kPlaneColour = {0.75, 0.75, 0.8};
const std::array<double, 3> kBelowHorizon = {0.35, 0.35, 0.4};

// A cone wholly below the horizon has weight 0 (the passes skip it, the trace does not run it).
bool below_horizon(const glm::vec3& axis, const glm::vec3& normal, float cos_cone) {
    return glm::dot(axis, normal) <= -cos_cone;
}

}  // namespace

vtkSmartPointer<vtkPolyData> make_sh_lobe(const glm::vec4& sh, const glm::vec3& centre, float scale, int theta, int phi) {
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
        const float v = shv::sh2_eval(sh, d);
        const glm::vec3 q = centre + d * (scale * std::max(v, 0.0f));
        points->SetPoint(i, q.x, q.y, q.z);
        direction->InsertNextTuple3(d.x, d.y, d.z);
        value->InsertNextValue(v);
        const std::array<double, 3> rgb = ramp_colour(kViridis, v);
        colour->InsertNextTuple3(rgb[0] * 255.0 + 0.5, rgb[1] * 255.0 + 0.5, rgb[2] * 255.0 + 0.5);
    }
    lobe->GetPointData()->AddArray(direction);
    lobe->GetPointData()->AddArray(value);
    lobe->GetPointData()->SetScalars(colour);
    return lobe;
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
    if (count == 0) return vtkSmartPointer<vtkPolyData>::New();
    all->Update();
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->DeepCopy(all->GetOutput());
    return out;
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

void ShLobeView::set_mode(Mode mode) {
    if (mode == Mode::Object && !has_grid_) mode = Mode::Pixel;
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

}  // namespace cs
