// A 3D view of the workbench: a VTK scene built from core's CPU snapshots (never Vulkan
// handles), rendered offscreen and handed to the GUI as RGBA8 pixels. Building a view's data
// (vtkImageData, vtkPolyData) needs no display, so tests check it without rendering; only
// render() and pick() need an X server (Debian's VTK is X11 only).
//
// Each kind of view (cascades, cone footprints; later SH lobes and distance fields) derives
// from View, takes its own snapshot struct and adds its actors to renderer().
#pragma once

#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

class vtkRenderer;
class vtkRenderWindow;
class vtkActor;
class vtkPolyData;
class vtkProp;
class vtkAlgorithmOutput;
class vtkPoints;
class vtkCellArray;
class vtkUnsignedCharArray;

namespace cs {

struct SceneTriangles;

// What a view's colours mean, for the GUI to draw beside its image: every colour a view uses
// has an entry (the rule for every 3D view). Entries are named colours (levels, the camera,
// the normal); a ramp is a continuous map from `ramp_min` to `ramp_max` of `ramp_label`.
struct LegendEntry {
    std::string label;
    std::array<double, 3> rgb{};
};
struct ViewLegend {
    std::vector<LegendEntry> entries;
    std::string ramp_label;  // "" when the view has no continuous colour map
    std::vector<std::array<double, 3>> ramp;  // evenly spaced from ramp_min to ramp_max
    double ramp_min = 0.0, ramp_max = 1.0;
    std::string note;  // a line under the legend: why the view shows what it does ("" none)
};

class View {
public:
    View();
    virtual ~View();
    View(const View&) = delete;
    View& operator=(const View&) = delete;

    // Stable kebab-case name ("cascades", "cones"): the GUI's tab and --view key on it.
    virtual const char* name() const = 0;

    // Renders at width x height; `rgba` gets the pixels, top row first. Makes VTK's own GL
    // context current: a caller with another context must make its own current again.
    void render(int width, int height, std::vector<uint8_t>& rgba);
    // Milliseconds the last render() took (the GUI shows each view's cost).
    double last_render_ms() const { return last_render_ms_; }

    // Camera: orbit about the focal point (degrees), dolly (factor > 1 moves closer).
    void orbit(double azimuth_deg, double elevation_deg);
    void dolly(double factor);
    // Back to the view's framing on open (every view frames its data; the GUI's "reset camera").
    // Until the user moves the camera (release_framing()), a render at a new size frames again,
    // so a view stays framed when its panel is enlarged or a split is dragged.
    virtual void reset_camera();
    void release_framing() { framed_ = false; }
    // The camera is the view's framing (no orbit or zoom since the last reset_camera()).
    bool framed() const { return framed_; }
    // Every colour the view draws, named (see ViewLegend).
    virtual ViewLegend legend() const { return {}; }

    // Pixel (top-left origin) of the last render where world point p lands; false when it is
    // behind the camera or outside the image, or before the first render.
    bool screen_position(const double p[3], int& x, int& y);

    // The scene's triangles for context (drawn translucent).
    void set_scene_mesh(const SceneTriangles& mesh);
    void show_scene_mesh(bool show);

    // Size of the last render (0 before the first).
    int width() const { return width_; }
    int height() const { return height_; }

protected:
    vtkRenderer* renderer();
    // Fraction of the last render's pixels that `props` cover, on their own (every other prop
    // hidden, these drawn opaque white without lighting), at the same size and camera. For the
    // GUI tests' measures of what a view shows; 0 before the first render. Leaves the view as it was.
    double coverage_of(const std::vector<vtkProp*>& props);
    // Points the camera at `centre` from direction `from` (towards the camera), `up` as view-up,
    // at the distance where a sphere of `radius` fills the smaller side of the image.
    void frame_sphere(const glm::vec3& centre, float radius, const glm::vec3& from, const glm::vec3& up);
    // Looks along -`from` (`up` as view-up) at the points, centred on them and as close as keeps
    // every one inside the image with `margin` (a fraction of each side) to spare, for the
    // image's aspect (the last render's, 1.6 before the first).
    void frame_points(const std::vector<glm::vec3>& points, const glm::vec3& from, const glm::vec3& up, float margin);

    // One actor for translucent surfaces that must blend in depth order: the polygons of
    // `surfaces`, coloured by their cell scalars (RGBA unsigned char; alpha < 255 where
    // translucent), sorted back to front from this view's camera whenever it has moved
    // (vtkDepthSortPolyData, by cell centre). VTK blends translucent actors in the order they were
    // added and the cells of one actor in their order, so surfaces that can overlap share one
    // sorted actor; their cells should be small against the gaps between surfaces.
    vtkActor* add_depth_sorted(vtkPolyData* surfaces);

    // World point under pixel (x, y) of the last render (top-left origin) on `actor` (or any
    // pickable actor when null); false when nothing is there. `normal` gets the surface normal.
    bool pick_world(int x, int y, double world[3], double normal[3]);

private:
    vtkSmartPointer<vtkRenderer> renderer_;
    vtkSmartPointer<vtkRenderWindow> window_;  // made on the first render()
    vtkSmartPointer<vtkActor> mesh_actor_;
    int width_ = 0, height_ = 0;
    double last_render_ms_ = 0.0;
    bool framed_ = true;  // the camera is the view's own framing (no user orbit or zoom since)
};

// A colour per cascade level, shared by every view so a level looks the same everywhere.
void level_colour(int level, double rgb[3]);

// matplotlib's viridis and inferno, five stops each (a ViewLegend's `ramp`), and the colour at t
// (0..1, clamped) along such a ramp.
extern const std::array<double, 3> kViridis[5];
extern const std::array<double, 3> kInferno[5];
std::array<double, 3> ramp_colour(const std::array<double, 3>* stops, double t);

// Two unit vectors across the unit vector n (a right-handed frame t1, t2, n).
void tangent_frame(const glm::vec3& n, glm::vec3& t1, glm::vec3& t2);

// Translucent surfaces in one polydata, for View::add_depth_sorted: triangles with an RGBA
// cell colour each.
struct TranslucentSurfaces {
    vtkSmartPointer<vtkPoints> points;
    vtkSmartPointer<vtkCellArray> cells;
    vtkSmartPointer<vtkUnsignedCharArray> colours;
    TranslucentSurfaces();
    void triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const std::array<double, 3>& rgb, double opacity);
    vtkSmartPointer<vtkPolyData> poly();
};

// A cone's open surface from `apex` along unit `axis`, `length` long with `radius` at its end, in
// `segments` bands along the axis and `around` facets around it: bands short against the cone,
// so the depth sort by cell centre orders overlapping cones right (one apex-to-rim triangle's
// centre says little about where it is).
void add_cone_surface(TranslucentSurfaces& out, const glm::vec3& apex, const glm::vec3& axis, float length, float radius,
                      const std::array<double, 3>& rgb, double opacity, int segments = 8, int around = 32);

// An unpickable actor of `poly` (or, when null, of `port`'s output) in one colour and opacity;
// with `direct_scalars`, coloured by the data's own RGB(A) scalars instead.
vtkSmartPointer<vtkActor> make_actor(vtkPolyData* poly, vtkAlgorithmOutput* port, const std::array<double, 3>& rgb,
                                     double opacity, bool direct_scalars = false);

// A solid cone (no cap) from `apex` along unit `axis`, `length` long with `radius` at its end, as
// vtkConeSource's output: what a view's cone coverage measure renders alone.
vtkSmartPointer<vtkPolyData> make_cone_solid(const glm::vec3& apex, const glm::vec3& axis, float length, float radius,
                                             int resolution);

// vtkPolyData of triangles with per-cell RGB (unsigned char "albedo").
vtkSmartPointer<vtkPolyData> make_triangle_mesh(const SceneTriangles& mesh);

// The parts of the mesh's triangles inside the box [lo, hi] (each triangle clipped exactly to the
// box's six planes and fanned back into triangles; albedo kept): the scene around a point, for
// context, however large its triangles are.
SceneTriangles clip_triangles_to_box(const SceneTriangles& mesh, const glm::vec3& lo, const glm::vec3& hi);

// The same surface in triangles none of whose edges is longer than `max_edge` (m): each split
// at the midpoint of its longest edge (albedo kept), so a depth sort by cell centre holds for
// large walls and floors too.
SceneTriangles subdivide_triangles(const SceneTriangles& mesh, float max_edge);

}  // namespace cs
