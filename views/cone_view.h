// The cone footprint view: the 16 diffuse cones of one picked pixel in 3D, each at its axis and
// aperture from the cone origin, a sphere at every sample sized by its footprint and coloured
// by the level it sampled, a ring where the near part ends (P18 near/far split), and the
// boxes of the levels the cones crossed. Input: core's PixelCones (a CPU re-evaluation of the
// screen trace's step rules, core/cascades/cone_footprint.h).
#pragma once

#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <vector>

#include "core/cascades/cone_footprint.h"
#include "views/view.h"

class vtkPolyData;
class vtkActor;

namespace cs {

// One cone as drawn: apex at the cone origin, opening along `axis` with radius / length equal
// to the cone's tan(half aperture).
struct ConeGlyph {
    int direction = 0;
    glm::vec3 apex{0.0f};
    glm::vec3 axis{0.0f};
    float length = 0.0f;  // m: to the near/far split (the drawn part)
    float radius = 0.0f;  // m: at `length`
    bool traced = false;  // weight > 0: the screen trace runs this cone
};

// The 16 cones of `cones` (traced or not), in direction order.
std::vector<ConeGlyph> cone_glyphs(const PixelCones& cones);

// Sample points of every traced cone (near part, and far part when `with_far`), with point
// arrays "diameter" (m), "level", "direction" and "far" (0/1).
vtkSmartPointer<vtkPolyData> make_cone_samples(const PixelCones& cones, bool with_far);

class ConeView : public View {
public:
    ConeView();
    ~ConeView() override;
    const char* name() const override { return "cones"; }

    void set_cones(const PixelCones& cones, const CascadePlacement& placement);
    const PixelCones& cones() const { return cones_; }
    void show_far(bool show);
    // Only this cone (-1: all).
    void highlight(int direction);
    void reset_camera() override;

private:
    void rebuild();
    PixelCones cones_;
    CascadePlacement placement_;
    bool show_far_ = false;
    int highlight_ = -1;
    std::vector<vtkSmartPointer<vtkActor>> actors_;
};

}  // namespace cs
