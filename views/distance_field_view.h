// The distance-field view: one level of the cascades' jump-flood distance texture (P24,
// `cascade-distance`), for one field (geometry or lights):
//   - an isosurface at a chosen distance (vtkFlyingEdges3D on the distances at voxel centres),
//   - a slice plane through voxel centres (axis and index) coloured by distance, with a legend,
//   - the field's gradient on the slice as arrows (vtkGradientFilter + vtkGlyph3D, every
//     `glyph_stride`-th voxel so they stay readable), pointing away from the nearest seed,
//   - the scene mesh for context; a pick reads both fields at the voxel clicked.
//
// Input: a CascadeVolume of the texture "distance" (CascadeTextures::distance, one slot:
// R x (C R) x R, texel (i, l R + j, k) for voxel (i, j, k) of level l; r = geometry, g = lights,
// each in voxels of that level from the voxel's centre to its nearest seed's centre, 2R where the
// level has no seed). Distances are in voxels of the shown level everywhere in this header;
// positions are world metres.
#pragma once

#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <memory>
#include <optional>
#include <vector>

#include "core/passes/specular_probe.h"
#include "views/cascade_view.h"
#include "views/view.h"

class vtkImageData;
class vtkPolyData;
class vtkActor;

namespace cs {

enum class DistanceField { Geometry, Lights };  // the texture's r and g
const char* distance_field_name(DistanceField f);

// Distance (voxels) of voxel v of `level` in `field`; -1 when the snapshot lacks it.
float distance_value(const CascadeVolume& volume, int level, DistanceField field, const glm::ivec3& v);

// The level's distances as point data at voxel centres: origin the first voxel's centre
// (level min + half a voxel), spacing the voxel, point extent 0..R-1, point scalars "distance"
// (voxels). Empty image when the level or texture is missing.
vtkSmartPointer<vtkImageData> make_distance_image(const CascadeVolume& volume, int level, DistanceField field);

// The isosurface where the (trilinearly interpolated) distance equals `iso` voxels, world metres.
vtkSmartPointer<vtkPolyData> make_distance_isosurface(const CascadeVolume& volume, int level, DistanceField field, float iso);

// The slice through the centres of the voxels with index `index` on `axis` (0 x, 1 y, 2 z): an
// R x R grid of points at those centres, quads between them, point scalars "distance" (the
// texture's values there, unchanged).
vtkSmartPointer<vtkPolyData> make_distance_slice(const CascadeVolume& volume, int level, DistanceField field, int axis,
                                                 int index);

// Arrows along the distance gradient (vtkGradientFilter, central differences; the field's
// direction of growth) at every `stride`-th voxel of the slice, each `stride` x 0.8 voxels long
// (unit direction, fixed size: the length of a distance field's gradient is 1 where it is exact).
// Point vectors "gradient" on the glyph sources are in voxels per metre. Voxels with a zero gradient
// draw nothing. `drawn` gets the number of arrows.
// The arrows' sources: every `stride`-th voxel of the slice (from stride / 2) with a non-zero
// gradient, its centre (world, m) and the gradient's unit direction.
struct GradientSample {
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f};
};
std::vector<GradientSample> gradient_samples(const CascadeVolume& volume, int level, DistanceField field, int axis, int index,
                                             int stride);
vtkSmartPointer<vtkPolyData> make_gradient_glyphs(const CascadeVolume& volume, int level, DistanceField field, int axis,
                                                  int index, int stride, int* drawn = nullptr);

// The picked pixel's specular march (the GPU's probe, core/passes/specular_probe.h) as spheres:
// one per step, centred where the step read the fields, its radius the distance read there (m;
// at least 1 % of level 0's voxel so a step on a surface still shows), of the steps whose action
// is `action`. `drawn` gets the number of spheres.
vtkSmartPointer<vtkPolyData> make_march_spheres(const MarchTrace& trace, MarchStepAction action, float min_radius,
                                                int* drawn = nullptr);
// The marched ray: the origin, each step's point in order, and where the cone ended (its last
// step, or the first hit when it was covered), as one polyline.
vtkSmartPointer<vtkPolyData> make_march_path(const MarchTrace& trace);

// What a pick reads: the voxel and both fields there.
struct DistancePick {
    int level = 0;
    glm::ivec3 voxel{0};
    glm::vec3 centre{0.0f};  // world, m
    float geometry = 0.0f, lights = 0.0f;  // voxels of the level
};
// The voxel of `level` holding world point p, or nothing outside it (or without data).
std::optional<DistancePick> distance_pick_at(const CascadeVolume& volume, int level, const glm::vec3& p);

struct DistanceFieldSettings {
    int level = 0;
    DistanceField field = DistanceField::Geometry;
    float iso = 2.0f;         // voxels of the level
    bool show_iso = true;
    bool show_slice = true;
    int slice_axis = 1;       // 0 x, 1 y, 2 z
    int slice_index = 16;
    bool glyphs = true;
    int glyph_stride = 3;
    bool show_mesh = true;
};

class DistanceFieldView : public View {
public:
    DistanceFieldView();
    ~DistanceFieldView() override;
    const char* name() const override { return "distance"; }

    // A snapshot of the texture "distance"; the first one frames the view.
    void set_volume(std::shared_ptr<const CascadeVolume> volume);
    const CascadeVolume* volume() const { return volume_.get(); }
    void set_settings(const DistanceFieldSettings& settings);
    const DistanceFieldSettings& settings() const { return settings_; }
    void reset_camera() override;
    ViewLegend legend() const override;
    // The picked pixel's march, drawn over the field at every level it read (none: nothing).
    void set_march(std::optional<MarchTrace> march);
    const std::optional<MarchTrace>& march() const { return march_; }
    // Frames the march: its origin and spheres, seen from the side of the ray, until
    // frame_level(); a resize keeps it. False without a march.
    bool frame_march();
    // Back to framing the shown level's box (the "reset camera" button).
    void frame_level();
    // The voxel under pixel (x, y) of the last render (on the slice or the isosurface).
    std::optional<DistancePick> pick(int x, int y);

    // What the last rebuild drew (the GUI's layout report).
    int iso_points() const { return iso_points_; }
    int slice_points() const { return slice_points_; }
    int glyph_count() const { return glyph_count_; }
    int march_spheres() const { return march_spheres_; }
    double distance_max() const { return distance_max_; }  // the legend's top, voxels

private:
    void rebuild();
    std::shared_ptr<const CascadeVolume> volume_;
    DistanceFieldSettings settings_;
    std::vector<vtkSmartPointer<vtkActor>> actors_;
    std::optional<MarchTrace> march_;
    int iso_points_ = 0, slice_points_ = 0, glyph_count_ = 0, march_spheres_ = 0;
    double distance_max_ = 1.0;
    bool framed_once_ = false;
    bool march_framed_ = false;  // the camera frames the march (reset_camera redoes that)
};

}  // namespace cs
