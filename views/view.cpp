#include "views/view.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "core/cascades/cascade_export.h"

namespace cs {

View::View() {
    renderer_ = vtkSmartPointer<vtkRenderer>::New();
    renderer_->SetBackground(0.08, 0.09, 0.11);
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
    if (width != width_ || height != height_) window_->SetSize(width, height);
    width_ = width;
    height_ = height;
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
    renderer_->GetActiveCamera()->SetViewUp(0, 1, 0);
    renderer_->ResetCamera();
}

void View::set_scene_mesh(const SceneTriangles& mesh) {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(make_triangle_mesh(mesh));
    mesh_actor_->SetMapper(mapper);
}

void View::show_scene_mesh(bool show) { mesh_actor_->SetVisibility(show && mesh_actor_->GetMapper() ? 1 : 0); }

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

}  // namespace cs
