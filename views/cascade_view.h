// The cascades view: the voxels of one level of one cascade texture, one face (attribute and
// light textures) or direction (pre-combined, far), as cubes or as a volume, above an opacity
// threshold, coloured through a colour map with its legend; optionally one slice plane; the
// bounds of every level as nested boxes (the levels the snapshot's frame updated drawn white:
// the flash of the updated level); the scene mesh for context; pick a voxel to read it.
//
// Input is a CascadeVolume: a CPU snapshot of one texture plus the placement of its levels,
// which a live renderer or (later) a capture's stored snapshot can provide alike. Or, in the
// same world space, the particles' dynamic occlusion volume (P22; a ParticleVolumeSnapshot):
// its voxels above an extinction threshold coloured by extinction in 1/m, its box outlined.
#pragma once

#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/snapshot.h"
#include "views/view.h"

class vtkImageData;
class vtkDataSet;
class vtkActor;
class vtkVolume;
class vtkScalarBarActor;
class vtkAssembly;

namespace cs {

struct CascadeLevelBounds {
    glm::vec3 min{0.0f};  // world min corner, m
    float voxel = 1.0f;   // voxel edge, m
    bool filled = false;
};

struct CascadeVolume {
    std::string texture;   // "albedo", "occlusion", ..., "precombined", "far"
    VolumeSnapshot volume;  // packed as in shaders/shared/cascade_types.h
    int resolution = 0;
    int slots = 6;         // 6 faces, or 16 directions
    std::vector<CascadeLevelBounds> levels;
    std::vector<int> updated_levels;  // levels the snapshot's frame updated
    uint64_t frame = 0;

    int level_count() const { return int(levels.size()); }
};

// The particles' occlusion volume as a CascadeVolume of one level, one slot and one channel
// (texture kParticleVolumeTexture, the extinction in 1/m): level 0 is the volume's placement, and
// an empty snapshot (no particles this frame) gives no levels, so nothing is drawn.
inline constexpr const char* kParticleVolumeTexture = "particle-volume";
CascadeVolume particle_volume_as_cascade(const ParticleVolumeSnapshot& particles);

// The names of CascadeTextures::inspectable(), in its order (the GUI lists them without a
// device; tests/gpu/cone_footprint_test checks they agree).
const std::vector<std::string>& cascade_texture_names();

// The textures the cascades view measures when it opens without a texture asked for (`auto`):
// occupancy first, then the light textures (choose_opening).
const std::vector<std::string>& cascade_opening_candidates();

// The slot that stands for every face (direction) at once: a voxel shows the largest of them, so
// occupancy shows every voxel with geometry whichever way its surfaces face.
inline constexpr int kEverySlot = -1;

// What a voxel's colour shows.
enum class VoxelComponent { Luminance, R, G, B, A };
const char* voxel_component_name(VoxelComponent c);

// The level's voxels as VTK image data: one cell per voxel, origin the level's world min
// corner, spacing its voxel size, point extent 0..R on each axis, so its bounds are the
// level's world bounds; cell scalars "value" (the chosen component of slot `slot`, or of every
// slot's largest for kEverySlot).
vtkSmartPointer<vtkImageData> make_level_image(const CascadeVolume& volume, int level, int slot,
                                               VoxelComponent component);

// Value of voxel (i, j, k) of `level`, slot `slot` (or kEverySlot: the largest): the chosen
// component (one-channel textures read their only channel whatever the component); 0 when the
// snapshot lacks it.
float voxel_value(const CascadeVolume& volume, int level, int slot, int i, int j, int k, VoxelComponent component);
// Of a voxel's per-slot values (voxel_values), the one slot `slot` shows (kEverySlot: the one
// whose component is largest).
glm::vec4 shown_value(const std::vector<glm::vec4>& values, int slot, VoxelComponent component);

// The level around the camera: P17's rule for the eye, the finest filled level holding it with
// 2 voxels of room on every side (the coarsest level when none does); 0 without a camera.
int camera_level(const CascadeVolume& volume, const glm::vec3* eye);

// How much one texture shows where the cascades view would open on it: from the camera's level
// up, the first level with a voxel above the threshold, on the face (or direction) of that
// level that draws the most voxels.
struct OpeningMeasure {
    std::string texture;
    int level = 0;           // the level it opens on (the camera's, or coarser when that is all dark)
    int slot = kEverySlot;   // its face or direction (or kEverySlot: every one's largest) with the most voxels drawn
    int drawn_voxels = 0;    // voxels above the threshold there
    double share = 0.0;      // drawn_voxels / resolution^3 (of the level's voxels)
};
OpeningMeasure measure_opening(const CascadeVolume& volume, const glm::vec3* eye, float threshold, VoxelComponent component);

// Of several textures' snapshots of one frame (occupancy and light), the one that shows the most
// where the view opens: the one that has voxels at the finest level (the camera's first), and
// of those the one with the most voxels drawn; a tie keeps the earlier. `reason` says so in a
// line for the legend ("opened on occlusion (largest face): 247 voxels of level 2 (0.8 %); direct
// 84, bounce-bounce 84: the most at ...").
struct OpeningChoice {
    int chosen = -1;  // index into `measures` (and the candidates); -1 when there were none
    std::vector<OpeningMeasure> measures;  // one per candidate, in their order
    int camera_level = 0;  // camera_level() of the candidates
    std::string reason;
};
OpeningChoice choose_opening(const std::vector<const CascadeVolume*>& candidates, const glm::vec3* eye, float threshold,
                             VoxelComponent component);

// Voxel of `level` holding world point p, or nothing outside the level.
std::optional<glm::ivec3> voxel_at(const CascadeLevelBounds& level, int resolution, const glm::vec3& p);
// Every slot's RGBA at voxel v of `level`.
std::vector<glm::vec4> voxel_values(const CascadeVolume& volume, int level, const glm::ivec3& v);

struct CascadeViewSettings {
    int level = 0;
    int slot = kEverySlot;        // a face or direction, or kEverySlot: their largest
    VoxelComponent component = VoxelComponent::Luminance;
    bool as_volume = false;       // false: cubes
    float threshold = 0.02f;      // voxels at or below are not drawn (cubes) / transparent (volume)
    std::string colour_map = "viridis";  // viridis | inferno | grey
    bool slice = false;           // only one slab of voxels
    int slice_axis = 2;           // 0 x, 1 y, 2 z
    int slice_index = 16;
    bool show_bounds = true;
    bool show_mesh = true;
    bool show_camera = true;      // the render camera's eye and view direction
    bool all_levels = false;      // cubes of every level nested, each at its own voxel size
    // The particle volume's voxels at or below this extinction (1/m) are not drawn: a thousandth
    // of 1/m dims the sun by 0.1 % over a metre, below what the image shows.
    float particle_threshold = 1e-3f;
};

struct PickedVoxel {
    int level = 0;
    glm::ivec3 voxel{0};
    glm::vec3 centre{0.0f};
    std::vector<glm::vec4> values;  // per slot
};

class CascadeView : public View {
public:
    CascadeView();
    ~CascadeView() override;
    const char* name() const override { return "cascades"; }

    // The first volume also picks the level and face (measure_opening): the level around the
    // camera (the finest holding the eye with 2 voxels of room, as P17 picks a pixel's), or the
    // next coarser one that has a voxel above the threshold when that one is all air (without a
    // camera the finest such level), on its face that draws the most voxels.
    void set_volume(std::shared_ptr<const CascadeVolume> volume);
    // Opens on the candidate that shows the most (choose_opening: snapshots of one frame, e.g.
    // occupancy and light), at its level and face; returns its index (-1: none given). The
    // choice and its reason stay in opening() and in the legend's note while that texture shows.
    int open_on_most_shown(const std::vector<std::shared_ptr<const CascadeVolume>>& candidates);
    // Shows the particles' occlusion volume instead of a cascade texture (set_volume() goes
    // back, to the level and face shown before): volume() is then particle_volume_as_cascade()
    // of it, drawn at level 0 against settings().particle_threshold, and the legend says
    // "no particles this frame" for an empty one. Frames the volume's voxels on the switch (and on
    // a new snapshot while the camera is the view's framing).
    void set_particle_volume(std::shared_ptr<const ParticleVolumeSnapshot> particles);
    // The particle volume shown, or null while a cascade texture is.
    const ParticleVolumeSnapshot* particle_volume() const { return particles_.get(); }
    const OpeningChoice& opening() const { return opening_; }
    // The render camera, drawn as a small pyramid from the eye along the view direction.
    void set_camera(const glm::vec3& eye, const glm::vec3& target);
    const CascadeVolume* volume() const { return volume_.get(); }
    std::shared_ptr<const CascadeVolume> shared_volume() const { return volume_; }
    // The threshold the shown volume is drawn against: settings().threshold for a cascade
    // texture, settings().particle_threshold (1/m) for the particle volume.
    float shown_threshold() const;
    // Every frame's placement of the levels and the levels it updated: the boxes follow the
    // camera and flash on the frame a level updates, between (costly) voxel snapshots. The
    // resolution is the snapshot's: nothing is drawn before the first set_volume().
    void set_level_bounds(std::vector<CascadeLevelBounds> levels, std::vector<int> updated);
    // Rebuilds the pipeline for new settings (cheap when only the threshold changes).
    void set_settings(const CascadeViewSettings& settings);
    const CascadeViewSettings& settings() const { return settings_; }
    // Frames the shown level's drawn voxels (and the camera when it is near them), obliquely.
    void reset_camera() override;
    ViewLegend legend() const override;
    // Fraction of the last render's pixels covered by voxel cubes (View::coverage_of); 0 for
    // the volume mode (a volume has no surface).
    double voxel_coverage();
    // Voxels drawn (above the threshold) in the last rebuild.
    int drawn_voxels() const { return drawn_voxels_; }
    // Voxel under pixel (x, y) of the last render, top-left origin.
    std::optional<PickedVoxel> pick(int x, int y);
    // Range of the shown values (for the legend), after the last rebuild.
    double value_max() const { return value_max_; }
    // The smallest and largest value of the voxels drawn in the last rebuild (0, 0: none drawn).
    double drawn_min() const { return drawn_min_; }
    double drawn_max() const { return drawn_max_; }
    // The cells the cubes of the shown level draw (its threshold's output, updated): one
    // hexahedron per drawn voxel, in world space; null in the volume mode or with nothing shown.
    vtkDataSet* drawn_cells();

private:
    void rebuild();
    void rebuild_bounds();
    std::shared_ptr<const CascadeVolume> volume_;
    std::vector<CascadeLevelBounds> live_levels_;
    std::vector<int> live_updated_;
    CascadeViewSettings settings_;
    void rebuild_camera();
    std::vector<vtkSmartPointer<vtkActor>> cubes_;  // one per level drawn
    std::vector<vtkSmartPointer<vtkActor>> camera_actors_;
    bool has_camera_ = false;
    glm::vec3 eye_{0.0f}, target_{0.0f, 0.0f, -1.0f};
    int drawn_voxels_ = 0;
    vtkSmartPointer<vtkVolume> volume_prop_;
    vtkSmartPointer<vtkScalarBarActor> legend_;
    std::vector<vtkSmartPointer<vtkActor>> bounds_;
    double value_max_ = 1.0;
    double drawn_min_ = 0.0, drawn_max_ = 0.0;
    std::shared_ptr<const ParticleVolumeSnapshot> particles_;  // shown instead of a cascade texture
    int cascade_level_ = 0, cascade_slot_ = kEverySlot;       // the cascade texture's, while particles show
    bool camera_set_ = false;
    bool level_chosen_ = false;  // the first volume picks the level to show
    OpeningChoice opening_;      // open_on_most_shown()'s, or empty
};

}  // namespace cs
