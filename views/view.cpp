#include "views/view.h"

#include <vtkActor.h>
#include <vtkMapper.h>
#include <vtkPropCollection.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkConeSource.h>
#include <vtkDepthSortPolyData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderStepsPass.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "core/cascades/cascade_export.h"

namespace cs {

View::View() {
    renderer_ = vtkSmartPointer<vtkRenderer>::New();
    renderer_->SetBackground(0.08, 0.09, 0.11);
    // VTK 9.1 draws translucent geometry through its order-independent pass when depth peeling
    // is off, and on llvmpipe that pass turns overlapping translucent surfaces black (seen: the
    // cone view's spheres); depth peeling is right but costs 1.8 s a render at 1264x685 there.
    // The plain render steps blend translucent geometry in drawing order instead: colours right,
    // overlaps not sorted.
    vtkNew<vtkRenderStepsPass> steps;
    renderer_->SetPass(steps);
    mesh_actor_ = vtkSmartPointer<vtkActor>::New();
    mesh_actor_->PickableOff();  // picks go to the view's own data, through the walls
    mesh_actor_->GetProperty()->SetOpacity(0.25);
    mesh_actor_->VisibilityOff();
    renderer_->AddActor(mesh_actor_);
}

View::~View() = default;

vtkRenderer* View::renderer() { return renderer_; }

void View::render(int width, int height, std::vector<uint8_t>& rgba) {
    const auto begin = std::chrono::steady_clock::now();
    width = std::max(width, 16);
    height = std::max(height, 16);
    if (!window_) {
        window_ = vtkSmartPointer<vtkRenderWindow>::New();
        window_->SetOffScreenRendering(1);
        window_->SetMultiSamples(0);  // 8x MSAA costs several times the frame on llvmpipe
        window_->AddRenderer(renderer_);
    }
    const bool resized = width != width_ || height != height_;
    if (resized) window_->SetSize(width, height);
    width_ = width;
    height_ = height;
    if (resized && framed_) reset_camera();  // the framing depends on the image's aspect
    window_->Render();
    rgba.resize(size_t(width) * size_t(height) * 4);
    // VTK reads bottom-up; the GUI wants the top row first.
    unsigned char* pixels = window_->GetRGBACharPixelData(0, 0, width - 1, height - 1, 0);
    for (int y = 0; y < height; ++y)
        std::memcpy(&rgba[size_t(y) * size_t(width) * 4], pixels + size_t(height - 1 - y) * size_t(width) * 4,
                    size_t(width) * 4);
    delete[] pixels;
    last_render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
}

void View::orbit(double azimuth_deg, double elevation_deg) {
    vtkCamera* camera = renderer_->GetActiveCamera();
    camera->Azimuth(azimuth_deg);
    camera->Elevation(elevation_deg);
    camera->OrthogonalizeViewUp();
    renderer_->ResetCameraClippingRange();
}

void View::dolly(double factor) {
    renderer_->GetActiveCamera()->Dolly(factor);
    renderer_->ResetCameraClippingRange();
}

void View::reset_camera() {
    framed_ = true;
    renderer_->GetActiveCamera()->SetViewUp(0, 1, 0);
    renderer_->ResetCamera();
}

void View::set_scene_mesh(const SceneTriangles& mesh) {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(make_triangle_mesh(mesh));
    mesh_actor_->SetMapper(mapper);
}

void View::show_scene_mesh(bool show) { mesh_actor_->SetVisibility(show && mesh_actor_->GetMapper() ? 1 : 0); }

double View::coverage_of(const std::vector<vtkProp*>& props) {
    if (!window_ || width_ <= 0 || height_ <= 0) return 0.0;
    struct Saved {
        vtkActor* actor;
        double colour[3], opacity;
        int lighting, edges, scalars;
    };
    std::vector<std::pair<vtkProp*, int>> visibility;
    vtkPropCollection* all = renderer_->GetViewProps();
    all->InitTraversal();
    while (vtkProp* p = all->GetNextProp()) {
        visibility.push_back({p, p->GetVisibility()});
        p->VisibilityOff();
    }
    std::vector<Saved> saved;
    for (vtkProp* p : props) {
        p->VisibilityOn();
        if (auto* a = vtkActor::SafeDownCast(p)) {
            Saved s{a, {}, a->GetProperty()->GetOpacity(), a->GetProperty()->GetLighting() ? 1 : 0,
                    a->GetProperty()->GetEdgeVisibility(), a->GetMapper() ? a->GetMapper()->GetScalarVisibility() : 0};
            a->GetProperty()->GetColor(s.colour);
            saved.push_back(s);
            a->GetProperty()->SetColor(1, 1, 1);
            a->GetProperty()->SetOpacity(1.0);
            a->GetProperty()->LightingOff();
            a->GetProperty()->EdgeVisibilityOff();
            if (a->GetMapper()) a->GetMapper()->ScalarVisibilityOff();
        }
    }
    double background[3];
    renderer_->GetBackground(background);
    renderer_->SetBackground(0, 0, 0);
    window_->Render();
    unsigned char* pixels = window_->GetRGBACharPixelData(0, 0, width_ - 1, height_ - 1, 0);
    size_t covered = 0;
    for (size_t i = 0; i < size_t(width_) * size_t(height_); ++i) covered += pixels[i * 4] > 127 ? 1 : 0;
    delete[] pixels;
    renderer_->SetBackground(background);
    for (const Saved& s : saved) {
        s.actor->GetProperty()->SetColor(s.colour[0], s.colour[1], s.colour[2]);
        s.actor->GetProperty()->SetOpacity(s.opacity);
        s.actor->GetProperty()->SetLighting(s.lighting != 0);
        s.actor->GetProperty()->SetEdgeVisibility(s.edges);
        if (s.actor->GetMapper()) s.actor->GetMapper()->SetScalarVisibility(s.scalars);
    }
    for (auto& [p, v] : visibility) p->SetVisibility(v);
    return double(covered) / (double(width_) * double(height_));
}

void View::frame_sphere(const glm::vec3& centre, float radius, const glm::vec3& from, const glm::vec3& up) {
    vtkCamera* camera = renderer_->GetActiveCamera();
    const double aspect = height_ > 0 ? double(width_) / double(height_) : 1.6;
    // The vertical view angle covers the height; on a tall image the width is the smaller side.
    const double half = glm::radians(camera->GetViewAngle() * 0.5);
    const double half_small = aspect >= 1.0 ? half : std::atan(std::tan(half) * aspect);
    const double distance = double(radius) / std::sin(half_small);
    const glm::vec3 dir = glm::normalize(from);
    const glm::vec3 eye = centre + dir * float(distance);
    camera->SetFocalPoint(centre.x, centre.y, centre.z);
    camera->SetPosition(eye.x, eye.y, eye.z);
    camera->SetViewUp(up.x, up.y, up.z);
    camera->OrthogonalizeViewUp();
    renderer_->ResetCameraClippingRange();
}

void View::frame_points(const std::vector<glm::vec3>& points, const glm::vec3& from, const glm::vec3& up, float margin) {
    if (points.empty()) return;
    vtkCamera* camera = renderer_->GetActiveCamera();
    const glm::vec3 dir = glm::normalize(from);
    const glm::vec3 right = glm::normalize(glm::cross(up, dir));
    const glm::vec3 true_up = glm::cross(dir, right);
    const double aspect = height_ > 0 ? double(width_) / double(height_) : 1.6;
    const double tan_y = std::tan(glm::radians(camera->GetViewAngle() * 0.5)) * (1.0 - margin);
    const double tan_x = tan_y * aspect;
    // Centre on the points across the view, then back off until the outermost fits.
    glm::vec3 centre(0.0f);
    float lo_x = 1e30f, hi_x = -1e30f, lo_y = 1e30f, hi_y = -1e30f;
    for (const glm::vec3& p : points) {
        lo_x = std::min(lo_x, glm::dot(p, right));
        hi_x = std::max(hi_x, glm::dot(p, right));
        lo_y = std::min(lo_y, glm::dot(p, true_up));
        hi_y = std::max(hi_y, glm::dot(p, true_up));
        centre += p;
    }
    centre /= float(points.size());
    centre += right * ((lo_x + hi_x) * 0.5f - glm::dot(centre, right)) + true_up * ((lo_y + hi_y) * 0.5f - glm::dot(centre, true_up));
    double distance = 1e-3;
    for (const glm::vec3& p : points) {
        const glm::vec3 q = p - centre;
        // The point's depth from the eye is distance - dot(q, dir): |x| <= tan_x * depth.
        distance = std::max(distance, std::abs(double(glm::dot(q, right))) / tan_x + double(glm::dot(q, dir)));
        distance = std::max(distance, std::abs(double(glm::dot(q, true_up))) / tan_y + double(glm::dot(q, dir)));
    }
    const glm::vec3 eye = centre + dir * float(distance);
    camera->SetFocalPoint(centre.x, centre.y, centre.z);
    camera->SetPosition(eye.x, eye.y, eye.z);
    camera->SetViewUp(true_up.x, true_up.y, true_up.z);
    renderer_->ResetCameraClippingRange();
}

vtkActor* View::add_depth_sorted(vtkPolyData* surfaces) {
    vtkNew<vtkDepthSortPolyData> sort;
    sort->SetInputData(surfaces);
    sort->SetCamera(renderer_->GetActiveCamera());  // re-sorts when the camera has moved (its MTime)
    sort->SetDirectionToBackToFront();
    sort->SetDepthSortModeToBoundsCenter();
    sort->SortScalarsOff();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(sort->GetOutputPort());
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToDirectScalars();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->PickableOff();
    sort->SetProp3D(actor);
    renderer_->AddActor(actor);
    return actor;  // the renderer holds it
}

bool View::pick_world(int x, int y, double world[3], double normal[3]) {
    if (!window_ || x < 0 || y < 0 || x >= width_ || y >= height_) return false;
    vtkNew<vtkCellPicker> picker;
    picker->SetTolerance(0.0005);
    if (!picker->Pick(x, height_ - 1 - y, 0, renderer_) || picker->GetCellId() < 0) return false;
    picker->GetPickPosition(world);
    picker->GetPickNormal(normal);
    return true;
}

bool View::screen_position(const double p[3], int& x, int& y) {
    if (!window_) return false;
    renderer_->SetWorldPoint(p[0], p[1], p[2], 1.0);
    renderer_->WorldToDisplay();
    double d[3];
    renderer_->GetDisplayPoint(d);
    x = int(d[0]);
    y = height_ - 1 - int(d[1]);  // VTK's display y is bottom-up
    return d[2] >= 0.0 && d[2] <= 1.0 && x >= 0 && y >= 0 && x < width_ && y < height_;
}

const std::array<double, 3> kInferno[5] = {
    {0.001, 0.000, 0.014}, {0.341, 0.062, 0.429}, {0.735, 0.216, 0.330}, {0.978, 0.557, 0.035}, {0.988, 0.998, 0.645}};
const std::array<double, 3> kViridis[5] = {
    {0.267, 0.005, 0.329}, {0.229, 0.322, 0.546}, {0.128, 0.567, 0.551}, {0.369, 0.789, 0.383}, {0.993, 0.906, 0.144}};

std::array<double, 3> ramp_colour(const std::array<double, 3>* stops, double t) {
    t = std::clamp(t, 0.0, 1.0) * 4.0;
    const int i = std::min(int(t), 3);
    const double f = t - i;
    std::array<double, 3> c{};
    for (int k = 0; k < 3; ++k) c[size_t(k)] = stops[i][size_t(k)] * (1.0 - f) + stops[i + 1][size_t(k)] * f;
    return c;
}

void tangent_frame(const glm::vec3& n, glm::vec3& t1, glm::vec3& t2) {
    const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    t1 = glm::normalize(glm::cross(helper, n));
    t2 = glm::cross(n, t1);
}

TranslucentSurfaces::TranslucentSurfaces()
    : points(vtkSmartPointer<vtkPoints>::New()), cells(vtkSmartPointer<vtkCellArray>::New()),
      colours(vtkSmartPointer<vtkUnsignedCharArray>::New()) {
    colours->SetName("colour");
    colours->SetNumberOfComponents(4);
}

void TranslucentSurfaces::triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const std::array<double, 3>& rgb,
                                   double opacity) {
    const vtkIdType ids[3] = {points->InsertNextPoint(a.x, a.y, a.z), points->InsertNextPoint(b.x, b.y, b.z),
                              points->InsertNextPoint(c.x, c.y, c.z)};
    cells->InsertNextCell(3, ids);
    auto byte = [](double v) { return std::clamp(v, 0.0, 1.0) * 255.0 + 0.5; };
    colours->InsertNextTuple4(byte(rgb[0]), byte(rgb[1]), byte(rgb[2]), byte(opacity));
}

vtkSmartPointer<vtkPolyData> TranslucentSurfaces::poly() {
    auto p = vtkSmartPointer<vtkPolyData>::New();
    p->SetPoints(points);
    p->SetPolys(cells);
    p->GetCellData()->SetScalars(colours);
    return p;
}

void add_cone_surface(TranslucentSurfaces& out, const glm::vec3& apex, const glm::vec3& axis, float length, float radius,
                      const std::array<double, 3>& rgb, double opacity, int segments, int around) {
    const glm::vec3 a = glm::normalize(axis);
    glm::vec3 u, v;
    tangent_frame(a, u, v);
    auto at = [&](int band, int k) {
        const float t = float(band) / float(segments);
        const float phi = 6.2831853f * float(k) / float(around);
        return apex + a * (length * t) + (u * std::cos(phi) + v * std::sin(phi)) * (radius * t);
    };
    for (int band = 0; band < segments; ++band)
        for (int k = 0; k < around; ++k) {
            const glm::vec3 p00 = at(band, k), p01 = at(band, k + 1), p10 = at(band + 1, k), p11 = at(band + 1, k + 1);
            if (band > 0) out.triangle(p00, p10, p11, rgb, opacity);
            out.triangle(p00, p11, p01, rgb, opacity);
        }
}

vtkSmartPointer<vtkActor> make_actor(vtkPolyData* poly, vtkAlgorithmOutput* port, const std::array<double, 3>& rgb,
                                     double opacity, bool direct_scalars) {
    vtkNew<vtkPolyDataMapper> mapper;
    if (poly) mapper->SetInputData(poly);
    else mapper->SetInputConnection(port);
    mapper->SetScalarVisibility(direct_scalars);
    if (direct_scalars) mapper->SetColorModeToDirectScalars();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
    actor->GetProperty()->SetOpacity(opacity);
    actor->PickableOff();
    return actor;
}

vtkSmartPointer<vtkPolyData> make_cone_solid(const glm::vec3& apex, const glm::vec3& axis, float length, float radius,
                                             int resolution) {
    vtkNew<vtkConeSource> cone;
    cone->SetResolution(resolution);
    cone->CappingOff();
    cone->SetHeight(length);
    cone->SetRadius(radius);
    // vtkConeSource puts its apex at centre + direction * height / 2: point it back at the apex.
    const glm::vec3 centre = apex + axis * (length * 0.5f);
    cone->SetCenter(centre.x, centre.y, centre.z);
    cone->SetDirection(-axis.x, -axis.y, -axis.z);
    cone->Update();
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->ShallowCopy(cone->GetOutput());
    return out;
}

void level_colour(int level, double rgb[3]) {
    // Distinct hues, level 0 warm to the top level cool (Tableau 10).
    static const double palette[8][3] = {{0.89, 0.10, 0.11}, {1.00, 0.50, 0.00}, {0.99, 0.85, 0.20},
                                         {0.30, 0.69, 0.29}, {0.12, 0.71, 0.81}, {0.22, 0.49, 0.72},
                                         {0.60, 0.31, 0.64}, {0.85, 0.85, 0.85}};
    const double* c = palette[std::clamp(level, 0, 7)];
    rgb[0] = c[0];
    rgb[1] = c[1];
    rgb[2] = c[2];
}

vtkSmartPointer<vtkPolyData> make_triangle_mesh(const SceneTriangles& mesh) {
    vtkNew<vtkPoints> points;
    points->SetNumberOfPoints(vtkIdType(mesh.points.size()));
    for (size_t i = 0; i < mesh.points.size(); ++i)
        points->SetPoint(vtkIdType(i), mesh.points[i].x, mesh.points[i].y, mesh.points[i].z);
    vtkNew<vtkCellArray> cells;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetName("albedo");
    colours->SetNumberOfComponents(3);
    for (size_t t = 0; t * 3 + 2 < mesh.triangles.size(); ++t) {
        const vtkIdType ids[3] = {mesh.triangles[t * 3], mesh.triangles[t * 3 + 1], mesh.triangles[t * 3 + 2]};
        cells->InsertNextCell(3, ids);
        const glm::vec3 a = t < mesh.albedo.size() ? mesh.albedo[t] : glm::vec3(0.7f);
        colours->InsertNextTuple3(std::clamp(a.r, 0.0f, 1.0f) * 255.0, std::clamp(a.g, 0.0f, 1.0f) * 255.0,
                                  std::clamp(a.b, 0.0f, 1.0f) * 255.0);
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetPolys(cells);
    poly->GetCellData()->SetScalars(colours);
    return poly;
}

SceneTriangles clip_triangles_to_box(const SceneTriangles& mesh, const glm::vec3& lo, const glm::vec3& hi) {
    SceneTriangles out;
    std::vector<glm::vec3> polygon, next;
    for (size_t t = 0; t * 3 + 2 < mesh.triangles.size(); ++t) {
        polygon = {mesh.points[mesh.triangles[t * 3]], mesh.points[mesh.triangles[t * 3 + 1]],
                   mesh.points[mesh.triangles[t * 3 + 2]]};
        // Sutherland-Hodgman against each of the six planes: keep the side inside the box.
        for (int plane = 0; plane < 6 && !polygon.empty(); ++plane) {
            const int axis = plane / 2;
            const bool is_max = plane % 2 == 1;
            const float bound = is_max ? hi[axis] : lo[axis];
            auto inside = [&](const glm::vec3& p) { return is_max ? p[axis] <= bound : p[axis] >= bound; };
            next.clear();
            for (size_t i = 0; i < polygon.size(); ++i) {
                const glm::vec3& a = polygon[i];
                const glm::vec3& b = polygon[(i + 1) % polygon.size()];
                if (inside(a)) next.push_back(a);
                if (inside(a) != inside(b)) {
                    const float f = (bound - a[axis]) / (b[axis] - a[axis]);
                    next.push_back(a + (b - a) * f);
                }
            }
            polygon.swap(next);
        }
        if (polygon.size() < 3) continue;
        const uint32_t base = uint32_t(out.points.size());
        out.points.insert(out.points.end(), polygon.begin(), polygon.end());
        const glm::vec3 albedo = t < mesh.albedo.size() ? mesh.albedo[t] : glm::vec3(0.7f);
        for (uint32_t i = 1; i + 1 < polygon.size(); ++i) {
            out.triangles.insert(out.triangles.end(), {base, base + i, base + i + 1});
            out.albedo.push_back(albedo);
        }
    }
    return out;
}

SceneTriangles subdivide_triangles(const SceneTriangles& mesh, float max_edge) {
    SceneTriangles out;
    struct Tri {
        glm::vec3 p[3];
        int depth;
    };
    std::vector<Tri> stack;
    for (size_t t = 0; t * 3 + 2 < mesh.triangles.size(); ++t) {
        const glm::vec3 albedo = t < mesh.albedo.size() ? mesh.albedo[t] : glm::vec3(0.7f);
        stack.push_back({{mesh.points[mesh.triangles[t * 3]], mesh.points[mesh.triangles[t * 3 + 1]],
                          mesh.points[mesh.triangles[t * 3 + 2]]}, 0});
        while (!stack.empty()) {
            const Tri tri = stack.back();
            stack.pop_back();
            int longest = 0;
            float length = 0.0f;
            for (int e = 0; e < 3; ++e) {
                const float l = glm::length(tri.p[(e + 1) % 3] - tri.p[e]);
                if (l > length) {
                    length = l;
                    longest = e;
                }
            }
            // 16 halvings at most (65536 pieces of one triangle): bounded whatever the input.
            if (length <= max_edge || tri.depth >= 16) {
                const uint32_t base = uint32_t(out.points.size());
                out.points.insert(out.points.end(), {tri.p[0], tri.p[1], tri.p[2]});
                out.triangles.insert(out.triangles.end(), {base, base + 1, base + 2});
                out.albedo.push_back(albedo);
                continue;
            }
            const glm::vec3 a = tri.p[longest], b = tri.p[(longest + 1) % 3], c = tri.p[(longest + 2) % 3];
            const glm::vec3 m = (a + b) * 0.5f;
            stack.push_back({{a, m, c}, tri.depth + 1});
            stack.push_back({{m, b, c}, tri.depth + 1});
        }
    }
    return out;
}

}  // namespace cs
