// The cone footprint view: the 16 diffuse cones of one picked pixel in 3D. Each cone is drawn
// translucent at its axis and aperture from the cone origin, with its axis as a line and its
// number at the axis end, so each of the 16 can be told apart; a small sphere marks every
// sample (30 % of the footprint diameter the level was chosen for, so consecutive samples do
// not merge: the cone's own cross-section there is the footprint); a ring where the near part
// ends (P18 near/far split); the boxes of the levels the samples used; the surface normal, the
// hemisphere around it, and the scene mesh clipped to a box around the origin for context.
// Colours by level, by radiance or by visibility, each with its legend. Input: core's
// PixelCones (a CPU re-evaluation of the screen trace's step rules, core/cascades/cone_footprint.h).
#pragma once

#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <array>
#include <vector>

#include "core/cascades/cascade_export.h"
#include "core/cascades/cone_footprint.h"
#include "views/view.h"

class vtkPolyData;
class vtkActor;
class vtkProp;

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

// What the cones and their samples are coloured by.
// Occlusion: the cone's visibility in the 16-deep occlusion array at the pixel (P19-P21's
// product, set_occlusion; 1 = open).
enum class ConeColouring { Level, Radiance, Visibility, Occlusion };
const char* cone_colouring_name(ConeColouring c);

class ConeView : public View {
public:
    ConeView();
    ~ConeView() override;
    const char* name() const override { return "cones"; }

    // New cones: rebuilt and framed (reset_camera).
    void set_cones(const PixelCones& cones, const CascadePlacement& placement);
    const PixelCones& cones() const { return cones_; }
    // Each cone's visibility in the occlusion array at the picked pixel (P19-P21), for the
    // Occlusion colouring and the table; all 1 until set. Rebuilds.
    void set_occlusion(const std::array<float, CASCADE_DIRECTIONS>& visibility);
    const std::array<float, CASCADE_DIRECTIONS>& occlusion() const { return occlusion_; }
    void show_far(bool show);
    // Only this cone (-1: all).
    void highlight(int direction);
    // This cone drawn brighter, its axis thicker (-1: none): the GUI's hover, in the view or the table.
    void set_hover(int direction);
    int hover() const { return hover_; }
    void set_colouring(ConeColouring c);
    ConeColouring colouring() const { return colouring_; }
    // The scene for context: kept, drawn clipped to a box around the cone origin.
    void set_context_mesh(const SceneTriangles& mesh);
    // Frames the whole bundle (all 16 cones, their ends in the image) from obliquely above the
    // surface, so the hemisphere reads as a dome and the cones fan out.
    void reset_camera() override;
    ViewLegend legend() const override;

    // After a render: where each cone's axis begins and ends in the image (pixels, top-left
    // origin); false for an end outside the image. In direction order, traced or not.
    struct ProjectedAxis {
        int direction = 0;
        int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        bool on_screen = false;
    };
    std::vector<ProjectedAxis> projected_axes();
    // The cone nearest pixel (x, y) of the last render, within `max_pixels` of its projected
    // axis; -1 when none.
    int cone_at(int x, int y, float max_pixels = 10.0f);
    // Fraction of the last render's pixels covered by the cone surfaces (all 16; `traced_only`:
    // the traced ones), measured by rendering them alone (View::coverage_of).
    double cone_coverage(bool traced_only = false);

private:
    void rebuild();
    PixelCones cones_;
    CascadePlacement placement_;
    SceneTriangles context_mesh_;
    bool show_far_ = false;
    int highlight_ = -1;
    int hover_ = -1;
    ConeColouring colouring_ = ConeColouring::Level;
    double ramp_max_ = 1.0;  // of the radiance colouring
    std::array<float, CASCADE_DIRECTIONS> occlusion_;  // the array's visibility per cone
    std::vector<vtkSmartPointer<vtkProp>> actors_;  // everything rebuild() added
    std::vector<vtkSmartPointer<vtkActor>> cone_actors_;  // one per cone, in direction order
    std::vector<bool> cone_traced_;
    std::vector<int> levels_shown_;
};

}  // namespace cs
