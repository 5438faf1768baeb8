// A 3D view of the workbench: a VTK scene built from core's CPU snapshots (never Vulkan
// handles), rendered offscreen and handed to the GUI as RGBA8 pixels. Building a view's data
// (vtkImageData, vtkPolyData) needs no display, so tests check it without rendering; only
// render() and pick() need an X server (Debian's VTK is X11 only).
//
// Each kind of view (cascades, cone footprints; later SH lobes and distance fields) derives
// from View, takes its own snapshot struct and adds its actors to renderer().
#pragma once

#include <vtkSmartPointer.h>

#include <cstdint>
#include <string>
#include <vector>

class vtkRenderer;
class vtkRenderWindow;
class vtkActor;
class vtkPolyData;

namespace cs {

struct SceneTriangles;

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
    virtual void reset_camera();

    // Pixel (top-left origin) of the last render where world point p lands; false when it is
    // behind the camera or outside the image, or before the first render.
    bool screen_position(const double p[3], int& x, int& y);

    // The scene's triangles for context (drawn translucent).
    void set_scene_mesh(const SceneTriangles& mesh);
    void show_scene_mesh(bool show);

protected:
    vtkRenderer* renderer();
    // World point under pixel (x, y) of the last render (top-left origin) on `actor` (or any
    // pickable actor when null); false when nothing is there. `normal` gets the surface normal.
    bool pick_world(int x, int y, double world[3], double normal[3]);

private:
    vtkSmartPointer<vtkRenderer> renderer_;
    vtkSmartPointer<vtkRenderWindow> window_;  // made on the first render()
    vtkSmartPointer<vtkActor> mesh_actor_;
    int width_ = 0, height_ = 0;
    double last_render_ms_ = 0.0;
};

// A colour per cascade level, shared by every view so a level looks the same everywhere.
void level_colour(int level, double rgb[3]);

// vtkPolyData of triangles with per-cell RGB (unsigned char "albedo").
vtkSmartPointer<vtkPolyData> make_triangle_mesh(const SceneTriangles& mesh);

}  // namespace cs
