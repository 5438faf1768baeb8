// The views rendered (an X server: ctest runs these under xvfb-run): what only a render shows,
// such as translucent surfaces blending in depth order.
#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <array>
#include <cstdint>
#include <vector>

#include "views/view.h"

namespace cs::test {
namespace {

// A view with nothing but what the test adds through View's own depth-sorted actor.
class SortedSurfacesView : public View {
public:
    const char* name() const override { return "sorted-surfaces"; }
    void add(vtkPolyData* surfaces) { add_depth_sorted(surfaces); }
    void look_from(double z) {
        vtkCamera* camera = renderer()->GetActiveCamera();
        camera->SetFocalPoint(0, 0, -0.5);
        camera->SetPosition(0, 0, z);
        camera->SetViewUp(0, 1, 0);
        renderer()->ResetCameraClippingRange();
    }
};

// Two 1 m squares facing z, half opaque: red at z = 0 and blue at z = -1, red's cells first.
vtkSmartPointer<vtkPolyData> two_squares() {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> cells;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(4);
    auto square = [&](double z, std::array<unsigned char, 4> rgba) {
        const vtkIdType a = points->InsertNextPoint(-0.5, -0.5, z), b = points->InsertNextPoint(0.5, -0.5, z),
                        c = points->InsertNextPoint(0.5, 0.5, z), d = points->InsertNextPoint(-0.5, 0.5, z);
        const vtkIdType t1[3] = {a, b, c}, t2[3] = {a, c, d};
        cells->InsertNextCell(3, t1);
        cells->InsertNextCell(3, t2);
        for (int i = 0; i < 2; ++i) colours->InsertNextTuple4(rgba[0], rgba[1], rgba[2], rgba[3]);
    };
    square(0.0, {255, 0, 0, 128});
    square(-1.0, {0, 0, 255, 128});
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetPolys(cells);
    poly->GetCellData()->SetScalars(colours);
    return poly;
}

std::array<int, 3> centre_pixel(const std::vector<uint8_t>& rgba, int w, int h) {
    const size_t i = (size_t(h / 2) * size_t(w) + size_t(w / 2)) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2]};
}

// The square nearer the camera is drawn over the other, from either side: in drawing order
// ("over", alpha 0.5 each) the nearer one gives half the colour and the farther a quarter. Blended
// in the cells' order instead, blue would win from +z (it is drawn last), red from -z.
TEST(ViewRender, TranslucentSurfacesBlendBackToFrontFromEitherSide) {
    SortedSurfacesView view;
    view.add(two_squares());
    std::vector<uint8_t> rgba;
    for (const double z : {4.0, -5.0}) {
        view.look_from(z);
        view.render(64, 64, rgba);
        const auto [r, g, b] = centre_pixel(rgba, 64, 64);
        const bool red_in_front = z > 0.0;
        SCOPED_TRACE("camera at z = " + std::to_string(z) + ": centre (" + std::to_string(r) + ", " + std::to_string(g) +
                     ", " + std::to_string(b) + ")");
        // Lit by the headlight head-on: the nearer colour about twice the farther.
        if (red_in_front) EXPECT_GT(r, b + 30);
        else EXPECT_GT(b, r + 30);
    }
}

}  // namespace
}  // namespace cs::test
