// The workbench's views without rendering (no X server): the data each view builds from core's
// snapshots, and the CPU cone re-evaluation the cone view draws.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkCell.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/cascades/cascade_config.h"
#include "core/cascades/cone_footprint.h"
#include "views/cascade_view.h"
#include "views/cone_view.h"

namespace cs::test {
namespace {

constexpr int kR = 8;

// Two levels of a 6-face texture whose texel (x, y, z) holds (x, y, z, 1) / 100: every value says
// where it came from.
CascadeVolume test_volume() {
    CascadeVolume v;
    v.texture = "albedo";
    v.resolution = kR;
    v.slots = 6;
    v.levels = {{glm::vec3(-1.6f, -1.6f, -1.6f), 0.4f, true}, {glm::vec3(-4.0f, -2.4f, -3.2f), 0.8f, true}};
    v.volume.width = 6 * kR;
    v.volume.height = 2 * kR;
    v.volume.depth = kR;
    v.volume.channels = 4;
    v.volume.texels.resize(size_t(v.volume.width) * v.volume.height * v.volume.depth * 4);
    for (uint32_t z = 0; z < v.volume.depth; ++z)
        for (uint32_t y = 0; y < v.volume.height; ++y)
            for (uint32_t x = 0; x < v.volume.width; ++x) {
                float* t = &v.volume.texels[((size_t(z) * v.volume.height + y) * v.volume.width + x) * 4];
                t[0] = float(x) / 100.0f;
                t[1] = float(y) / 100.0f;
                t[2] = float(z) / 100.0f;
                t[3] = 0.01f;
            }
    return v;
}

TEST(CascadeView, LevelImageHasTheLevelsWorldBounds) {
    const CascadeVolume v = test_volume();
    for (int level = 0; level < 2; ++level) {
        vtkSmartPointer<vtkImageData> image = make_level_image(v, level, 2, VoxelComponent::R);
        const CascadeLevelBounds& b = v.levels[size_t(level)];
        double origin[3], spacing[3], bounds[6];
        int extent[6];
        image->GetOrigin(origin);
        image->GetSpacing(spacing);
        image->GetExtent(extent);
        image->GetBounds(bounds);
        for (int a = 0; a < 3; ++a) {
            EXPECT_FLOAT_EQ(float(origin[a]), b.min[a]) << "level " << level << " axis " << a;
            EXPECT_FLOAT_EQ(float(spacing[a]), b.voxel);
            EXPECT_EQ(extent[2 * a], 0);
            EXPECT_EQ(extent[2 * a + 1], kR);  // points 0..R: R cells, one per voxel
            EXPECT_FLOAT_EQ(float(bounds[2 * a]), b.min[a]);
            EXPECT_NEAR(bounds[2 * a + 1], b.min[a] + b.voxel * kR, 1e-5);
        }
        EXPECT_EQ(image->GetNumberOfCells(), kR * kR * kR);
    }
}

TEST(CascadeView, LevelImageCellsHoldTheirVoxelsValues) {
    const CascadeVolume v = test_volume();
    const int level = 1, face = 3;
    vtkSmartPointer<vtkImageData> image = make_level_image(v, level, face, VoxelComponent::R);
    vtkDataArray* values = image->GetCellData()->GetScalars();
    ASSERT_NE(values, nullptr);
    for (int k : {0, 5})
        for (int j : {0, 7})
            for (int i : {1, 6}) {
                int ijk[3] = {i, j, k};
                const vtkIdType cell = image->ComputeCellId(ijk);
                // Texel x = face * R + i (cascade_types.h packing); the test texture's r is x / 100.
                EXPECT_FLOAT_EQ(float(values->GetTuple1(cell)), float(face * kR + i) / 100.0f);
            }
    // The component: g is the texel's y = level * R + j.
    vtkSmartPointer<vtkImageData> g = make_level_image(v, level, face, VoxelComponent::G);
    int ijk[3] = {2, 4, 6};
    EXPECT_FLOAT_EQ(float(g->GetCellData()->GetScalars()->GetTuple1(g->ComputeCellId(ijk))), float(level * kR + 4) / 100.0f);
}

TEST(CascadeView, PickedPointsMapToTheirVoxelAndValues) {
    const CascadeVolume v = test_volume();
    const CascadeLevelBounds& b = v.levels[1];
    const glm::ivec3 voxel(3, 0, 7);
    const glm::vec3 centre = b.min + (glm::vec3(voxel) + 0.5f) * b.voxel;
    auto found = voxel_at(b, kR, centre);
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(*found, voxel);
    EXPECT_FALSE(voxel_at(b, kR, b.min - glm::vec3(0.01f)).has_value());
    EXPECT_FALSE(voxel_at(b, kR, b.min + glm::vec3(b.voxel * kR + 0.01f)).has_value());
    const auto values = voxel_values(v, 1, voxel);
    ASSERT_EQ(values.size(), 6u);
    for (int face = 0; face < 6; ++face) {
        EXPECT_FLOAT_EQ(values[size_t(face)].r, float(face * kR + voxel.x) / 100.0f);
        EXPECT_FLOAT_EQ(values[size_t(face)].g, float(1 * kR + voxel.y) / 100.0f);
        EXPECT_FLOAT_EQ(values[size_t(face)].b, float(voxel.z) / 100.0f);
    }
}

// test_volume()'s two levels, every texel 0 but the voxels set() lights.
struct DarkVolume {
    CascadeVolume v = test_volume();
    explicit DarkVolume(const std::string& texture) {
        v.texture = texture;
        std::fill(v.volume.texels.begin(), v.volume.texels.end(), 0.0f);
    }
    void set(int level, int slot, int i, int j, int k, float value) {
        float* t = &v.volume.texels[((size_t(k) * v.volume.height + size_t(level * kR + j)) * v.volume.width + size_t(slot * kR + i)) * 4];
        t[0] = t[1] = t[2] = value;
        t[3] = 1.0f;
    }
    void fill(int level, int slot, int count, int first = 0) {  // voxels first.. of a level's face lit, row by row
        for (int n = first; n < first + count; ++n) set(level, slot, n % kR, (n / kR) % kR, n / (kR * kR), 1.0f);
    }
};

TEST(CascadeView, CameraLevelIsTheFinestHoldingTheEyeWithRoom) {
    const CascadeVolume v = test_volume();  // level 0: -1.6..1.6, voxel 0.4; level 1: from (-4, -2.4, -3.2), voxel 0.8
    const glm::vec3 centre(0.0f), edge(1.4f, 0.0f, 0.0f), outside(10.0f);
    EXPECT_EQ(camera_level(v, &centre), 0);
    EXPECT_EQ(camera_level(v, &edge), 1) << "within 2 voxels of level 0's side: no room there";
    EXPECT_EQ(camera_level(v, &outside), 1) << "outside every level: the coarsest";
    EXPECT_EQ(camera_level(v, nullptr), 0);
}

// The cascades view opens on the candidate that shows the most at the camera's level, on its
// face with the most voxels; coarser only where the camera's level is dark.
TEST(CascadeView, OpensOnTheTextureThatShowsTheMostAtTheCameraLevel) {
    const glm::vec3 eye(0.0f);  // level 0 is the camera's
    DarkVolume occupancy("occlusion"), light("direct"), far_light("bounce");
    occupancy.fill(0, 0, 40);
    light.fill(0, 4, 90);  // its +z face shows the most
    light.fill(0, 0, 10);  // +x: some of the same voxels
    far_light.fill(1, 2, 400);  // more voxels, but only at the coarser level
    const OpeningMeasure m = measure_opening(light.v, &eye, 0.02f, VoxelComponent::Luminance);
    EXPECT_EQ(m.level, 0);
    EXPECT_EQ(m.slot, kEverySlot) << "every face's largest draws what +z does: it wins the tie";
    EXPECT_EQ(m.drawn_voxels, 90);
    EXPECT_DOUBLE_EQ(m.share, 90.0 / (kR * kR * kR));
    // Faces lit in different voxels (a floor and a wall): every face's largest draws them all.
    DarkVolume room("occlusion");
    room.fill(0, 2, 30);       // +y: the floor
    room.fill(0, 0, 20, 100);  // +x: a wall elsewhere
    const OpeningMeasure all = measure_opening(room.v, &eye, 0.02f, VoxelComponent::Luminance);
    EXPECT_EQ(all.slot, kEverySlot);
    EXPECT_EQ(all.drawn_voxels, 50);
    room.fill(0, 3, 60, 200);  // -y: more than the others together
    EXPECT_EQ(measure_opening(room.v, &eye, 0.02f, VoxelComponent::Luminance).drawn_voxels, 110);
    EXPECT_FLOAT_EQ(voxel_value(room.v, 0, kEverySlot, 100 % kR, (100 / kR) % kR, 100 / (kR * kR), VoxelComponent::Luminance), 1.0f);
    EXPECT_FLOAT_EQ(voxel_value(room.v, 0, 2, 100 % kR, (100 / kR) % kR, 100 / (kR * kR), VoxelComponent::Luminance), 0.0f);
    const OpeningMeasure coarse = measure_opening(far_light.v, &eye, 0.02f, VoxelComponent::Luminance);
    EXPECT_EQ(coarse.level, 1) << "dark at the camera's level: the next with a voxel drawn";
    EXPECT_EQ(coarse.drawn_voxels, 400);

    OpeningChoice c = choose_opening({&occupancy.v, &light.v, &far_light.v}, &eye, 0.02f, VoxelComponent::Luminance);
    ASSERT_EQ(c.measures.size(), 3u);
    EXPECT_EQ(c.chosen, 1) << c.reason;
    EXPECT_NE(c.reason.find("opened on direct (largest face): 90 voxels of level 0"), std::string::npos) << c.reason;
    EXPECT_NE(c.reason.find("; occlusion 40, bounce 400 at level 1: the most at the camera's level"), std::string::npos)
        << c.reason;
    // More occupancy than light: occupancy; a tie keeps the earlier (occupancy first).
    occupancy.fill(0, 0, 120);
    EXPECT_EQ(choose_opening({&occupancy.v, &light.v}, &eye, 0.02f, VoxelComponent::Luminance).chosen, 0);
    light.fill(0, 4, 120);
    EXPECT_EQ(choose_opening({&occupancy.v, &light.v}, &eye, 0.02f, VoxelComponent::Luminance).chosen, 0);
    // Above the threshold only: light too dim to be drawn shows nothing.
    DarkVolume dim("direct");
    for (int n = 0; n < 200; ++n) dim.set(0, 0, n % kR, (n / kR) % kR, n / (kR * kR), 0.01f);
    EXPECT_EQ(measure_opening(dim.v, &eye, 0.02f, VoxelComponent::Luminance).drawn_voxels, 0);
}

// Placement as Cascades::prepare_frame sets it: level l centred on `camera`, voxel 0.4 * 2^l,
// the 16 directions of P15 with the half aperture whose cones tile the sphere (cos = 7/8).
CascadePlacement test_placement(const glm::vec3& camera) {
    CascadeConfig config;
    CascadePlacement pl;
    pl.count = config.count;
    pl.resolution = config.resolution;
    for (int l = 0; l < config.count; ++l) {
        pl.voxel[size_t(l)] = config.level_voxel_size(l);
        pl.origin[size_t(l)] = glm::vec3(level_min_index(config, l, camera)) * pl.voxel[size_t(l)];
        pl.filled[size_t(l)] = true;
    }
    for (int i = 0; i < kCascadeDirections; ++i) pl.directions[size_t(i)] = cascade_directions()[size_t(i)];
    pl.tan_half = std::sqrt(1.0f - 0.875f * 0.875f) / 0.875f;
    pl.split_voxels = config.far_split_voxels;
    pl.max_distance_m = 2.0f * config.level_extent(config.count - 1);
    pl.inv_log2_ratio = 1.0f / std::log2(config.ratio);
    return pl;
}

// A particle occlusion volume of 8^3 voxels of 0.25 m from (10, -2, 3), every voxel 0 but four:
// two well above the threshold, one just above it (0.0011 1/m against 0.001) and one just below
// (0.0009). The view draws the three above and nothing else, each as the cube of its own world
// bounds (origin + ijk * voxel, one voxel wide), coloured over the range it drew (1/m).
TEST(CascadeView, ParticleVolumeDrawsVoxelsWhereTheExtinctionExceedsTheThreshold) {
    auto p = std::make_shared<ParticleVolumeSnapshot>();
    p->empty = false;
    p->particles = 12;
    p->resolution = kR;
    p->origin = glm::vec3(10.0f, -2.0f, 3.0f);
    p->voxel = 0.25f;
    p->extinction.width = p->extinction.height = p->extinction.depth = kR;
    p->extinction.channels = 1;
    p->extinction.texels.assign(size_t(kR) * kR * kR, 0.0f);
    auto set = [&](glm::ivec3 v, float x) { p->extinction.texels[(size_t(v.z) * kR + size_t(v.y)) * kR + size_t(v.x)] = x; };
    const std::vector<std::pair<glm::ivec3, float>> above = {{{1, 2, 3}, 0.5f}, {{7, 0, 0}, 0.0011f}, {{0, 7, 6}, 2.0f}};
    for (const auto& [v, x] : above) set(v, x);
    set({4, 4, 4}, 0.0009f);

    CascadeView view;
    view.set_particle_volume(p);
    ASSERT_NE(view.particle_volume(), nullptr);
    ASSERT_NE(view.volume(), nullptr);
    EXPECT_EQ(view.volume()->texture, kParticleVolumeTexture);
    EXPECT_FLOAT_EQ(view.shown_threshold(), 1e-3f);
    EXPECT_EQ(view.drawn_voxels(), 3);
    EXPECT_FLOAT_EQ(float(view.drawn_min()), 0.0011f);
    EXPECT_FLOAT_EQ(float(view.drawn_max()), 2.0f);
    vtkDataSet* cells = view.drawn_cells();
    ASSERT_NE(cells, nullptr);
    ASSERT_EQ(cells->GetNumberOfCells(), 3);
    std::vector<bool> found(above.size(), false);
    for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c) {
        double b[6];
        cells->GetCell(c)->GetBounds(b);
        const glm::vec3 lo{float(b[0]), float(b[2]), float(b[4])}, hi{float(b[1]), float(b[3]), float(b[5])};
        EXPECT_LT(glm::length(hi - lo - glm::vec3(p->voxel)), 1e-5f) << "a drawn cell is not one voxel";
        bool matched = false;
        for (size_t i = 0; i < above.size(); ++i)
            if (glm::length(lo - (p->origin + glm::vec3(above[i].first) * p->voxel)) < 1e-5f) {
                EXPECT_FALSE(found[i]);
                found[i] = matched = true;
                EXPECT_FLOAT_EQ(float(cells->GetCellData()->GetScalars()->GetTuple1(c)), above[i].second);
            }
        EXPECT_TRUE(matched) << "a cube at (" << lo.x << ", " << lo.y << ", " << lo.z << ") where no voxel is above the threshold";
    }
    const ViewLegend legend = view.legend();
    EXPECT_EQ(legend.ramp_label, "particle extinction, 1/m");
    EXPECT_NE(legend.note.find("3 of 8^3 voxels"), std::string::npos) << legend.note;

    // A lower threshold takes in the fourth voxel.
    CascadeViewSettings settings = view.settings();
    settings.particle_threshold = 5e-4f;
    view.set_settings(settings);
    EXPECT_EQ(view.drawn_voxels(), 4);

    // No particles this frame: nothing drawn, and the legend says why.
    view.set_particle_volume(std::make_shared<ParticleVolumeSnapshot>());
    EXPECT_EQ(view.drawn_voxels(), 0);
    EXPECT_EQ(view.drawn_cells(), nullptr);
    EXPECT_EQ(view.volume()->level_count(), 0);
    EXPECT_NE(view.legend().note.find("no particles this frame"), std::string::npos) << view.legend().note;

    // A cascade texture again: the particle volume is no longer shown.
    view.set_volume(std::make_shared<CascadeVolume>(test_volume()));
    EXPECT_EQ(view.particle_volume(), nullptr);
    EXPECT_EQ(view.volume()->texture, "albedo");
}

TEST(ConeView, GeometryMatchesThe16DirectionsAndApertures) {
    const CascadePlacement pl = test_placement(glm::vec3(0.0f));
    const glm::vec3 normal = glm::normalize(glm::vec3(0.3f, 1.0f, -0.2f));
    const PixelCones cones = trace_cones(pl, {}, glm::vec3(0.1f, 0.2f, 0.3f), normal, nullptr, nullptr, glm::vec3(0));
    ASSERT_TRUE(cones.hit);
    const std::vector<ConeGlyph> glyphs = cone_glyphs(cones);
    ASSERT_EQ(glyphs.size(), 16u);
    int traced = 0;
    for (int i = 0; i < 16; ++i) {
        const ConeGlyph& g = glyphs[size_t(i)];
        EXPECT_EQ(g.direction, i);
        EXPECT_NEAR(glm::distance(g.axis, cascade_directions()[size_t(i)]), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::distance(g.apex, cones.origin), 0.0f, 1e-6f);
        ASSERT_GT(g.length, 0.0f);
        // Aperture: radius / length is tan(half angle), and the cone's solid angle is 4 pi / 16.
        EXPECT_NEAR(g.radius / g.length, pl.tan_half, 1e-5f);
        const double half = std::atan(double(g.radius) / g.length);
        EXPECT_NEAR(2.0 * M_PI * (1.0 - std::cos(half)), 4.0 * M_PI / 16.0, 1e-4);
        // Traced exactly when the cone faces the normal's side (the screen trace's cosine weight).
        EXPECT_EQ(g.traced, glm::dot(cascade_directions()[size_t(i)], normal) > 0.0f) << i;
        traced += g.traced;
    }
    EXPECT_GT(traced, 4);
    EXPECT_LT(traced, 12);
}

TEST(ConeView, SamplesFollowTheConeStepRules) {
    const CascadePlacement pl = test_placement(glm::vec3(0.0f));
    const glm::vec3 p(0.05f, -0.1f, 0.2f), n(0, 1, 0);
    ConeTraceSettings settings;
    settings.bias_voxels = 0.5f;
    const PixelCones cones = trace_cones(pl, settings, p, n, nullptr, nullptr, glm::vec3(0));
    EXPECT_EQ(cones.start_level, 0);  // the camera's own level holds p with room
    EXPECT_NEAR(glm::distance(cones.origin, p + n * 0.5f * pl.voxel[0]), 0.0f, 1e-6f);
    size_t near_total = 0;
    for (const ConeFootprint& c : cones.cones) {
        if (c.weight <= 0.0f) {
            EXPECT_TRUE(c.samples.empty());
            continue;
        }
        ASSERT_FALSE(c.samples.empty());
        EXPECT_FLOAT_EQ(c.samples.front().distance, pl.voxel[0]);  // first sample one voxel out
        EXPECT_FLOAT_EQ(c.split_distance, pl.split_voxels * pl.voxel[0]);
        float previous = 0.0f, previous_diameter = 0.0f;
        int previous_level = 0;
        bool previous_far = false;
        for (const ConeSample& s : c.samples) {
            EXPECT_NEAR(glm::distance(s.position, cones.origin + c.axis * s.distance), 0.0f, 1e-4f);
            EXPECT_FLOAT_EQ(s.diameter, std::max(2.0f * s.distance * pl.tan_half, pl.voxel[0]));
            EXPECT_GE(s.level, previous_level);  // footprints only grow
            // The level's voxels are at most a quarter of the footprint (level_for_footprint),
            // unless the start level's are larger; the next level's would be too coarse, unless
            // this is the top level (P16: a wider footprint samples the top level).
            if (s.level > 0) {
                EXPECT_LE(pl.voxel[size_t(s.level)], 0.25f * s.diameter * 1.0001f) << s.distance;
            }
            if (s.level + 1 < pl.count) {
                EXPECT_GT(pl.voxel[size_t(s.level)] * 2.0f, 0.25f * s.diameter) << s.distance;
            }
            EXPECT_EQ(s.far, s.distance >= c.split_distance);
            if (previous > 0.0f) {
                EXPECT_GT(s.distance, previous);
                // The shared march's step (cone_trace.glsl, which the GPU runs too): half the
                // previous sample's footprint, within half a voxel and a voxel of its level; the
                // far part starts at the split.
                const float voxel = pl.voxel[size_t(previous_level)];
                const float step = std::clamp(0.5f * previous_diameter / voxel, 0.5f, 1.0f) * voxel;
                const float expected = s.far == previous_far ? previous + step : c.split_distance;
                EXPECT_NEAR(s.distance, expected, 1e-5f * expected);
            }
            previous = s.distance;
            previous_diameter = s.diameter;
            previous_level = s.level;
            previous_far = s.far;
            near_total += !s.far;
        }
    }
    vtkSmartPointer<vtkPolyData> near = make_cone_samples(cones, false);
    EXPECT_EQ(size_t(near->GetNumberOfPoints()), near_total);
    ASSERT_NE(near->GetPointData()->GetArray("diameter"), nullptr);
    ASSERT_NE(near->GetPointData()->GetArray("level"), nullptr);
    vtkSmartPointer<vtkPolyData> all = make_cone_samples(cones, true);
    EXPECT_GT(all->GetNumberOfPoints(), near->GetNumberOfPoints());
}

TEST(ConeView, PickingAPixelSelectsThatPixelsCones) {
    const glm::vec3 eye(0.0f, 2.0f, 6.0f);
    const CascadePlacement pl = test_placement(eye);
    // The camera as Renderer::frame_constants builds it.
    const uint32_t w = 16, h = 9;
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(60.0f), float(w) / float(h), 0.1f, 1000.0f);
    proj[1][1] *= -1.0f;
    const glm::mat4 view_proj = proj * glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0, 1, 0));
    const glm::mat4 inv_view_proj = glm::inverse(view_proj);
    ImageSnapshot depth{"depth", w, h, 1, false, std::vector<float>(w * h, 1.0f)};
    ImageSnapshot normal{"normal", w, h, 4, false, std::vector<float>(w * h * 4, 0.0f)};
    auto put = [&](uint32_t x, uint32_t y, float d, glm::vec3 n) {
        depth.pixels[y * w + x] = d;
        for (int c = 0; c < 3; ++c) normal.pixels[(y * w + x) * 4 + uint32_t(c)] = n[c];
        normal.pixels[(y * w + x) * 4 + 3] = 1.0f;
    };
    put(5, 3, 0.995f, glm::vec3(0, 1, 0));
    put(11, 6, 0.990f, glm::normalize(glm::vec3(1, 1, 0)));

    const PixelCones a = pick_pixel_cones(pl, {}, depth, normal, inv_view_proj, 5, 3, nullptr, nullptr, glm::vec3(0));
    ASSERT_TRUE(a.hit);
    EXPECT_EQ(a.x, 5u);
    EXPECT_EQ(a.y, 3u);
    // The surface point projects back onto the picked pixel's centre at its depth.
    const glm::vec4 clip = view_proj * glm::vec4(a.position, 1.0f);
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    EXPECT_NEAR((ndc.x * 0.5f + 0.5f) * w, 5.5f, 1e-2f);
    EXPECT_NEAR((ndc.y * 0.5f + 0.5f) * h, 3.5f, 1e-2f);
    EXPECT_NEAR(ndc.z, 0.995f, 1e-4f);
    EXPECT_NEAR(glm::distance(a.normal, glm::vec3(0, 1, 0)), 0.0f, 1e-6f);
    // Its cones start off that surface point and the traced ones are those facing its normal.
    EXPECT_NEAR(glm::distance(a.origin, a.position + a.normal * 0.5f * pl.voxel[size_t(a.start_level)]), 0.0f, 1e-4f);
    for (const ConeFootprint& c : a.cones) EXPECT_EQ(c.weight > 0.0f, c.axis.y > 0.0f);

    const PixelCones b = pick_pixel_cones(pl, {}, depth, normal, inv_view_proj, 11, 6, nullptr, nullptr, glm::vec3(0));
    ASSERT_TRUE(b.hit);
    EXPECT_GT(glm::distance(a.position, b.position), 0.1f);
    for (const ConeFootprint& c : b.cones) EXPECT_EQ(c.weight > 0.0f, glm::dot(c.axis, b.normal) > 0.0f);

    EXPECT_FALSE(pick_pixel_cones(pl, {}, depth, normal, inv_view_proj, 0, 0, nullptr, nullptr, glm::vec3(0)).hit)
        << "sky pixel";
    EXPECT_FALSE(pick_pixel_cones(pl, {}, depth, normal, inv_view_proj, w, 0, nullptr, nullptr, glm::vec3(0)).hit)
        << "outside the image";
}

// The cone view's context mesh: a wall far larger than the box around the cone origin keeps
// exactly its part inside the box (a clip of vertices alone would drop the whole wall).
TEST(ConeView, ContextMeshIsClippedExactlyToTheBox) {
    SceneTriangles wall;
    wall.points = {{-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}, {-10, -10, 5}, {10, -10, 5}, {10, 10, 5}};
    wall.triangles = {0, 1, 2, 0, 2, 3, 4, 5, 6};  // two at z = 0 (the wall), one at z = 5 (outside)
    wall.albedo = {glm::vec3(0.8f, 0.1f, 0.1f), glm::vec3(0.8f, 0.1f, 0.1f), glm::vec3(0.1f, 0.8f, 0.1f)};
    const glm::vec3 lo(-1.0f, -0.5f, -1.0f), hi(2.0f, 1.5f, 1.0f);
    const SceneTriangles near = clip_triangles_to_box(wall, lo, hi);
    ASSERT_FALSE(near.triangles.empty());
    EXPECT_EQ(near.albedo.size() * 3, near.triangles.size());
    double area = 0.0;
    for (size_t t = 0; t < near.triangles.size(); t += 3) {
        const glm::vec3 a = near.points[near.triangles[t]], b = near.points[near.triangles[t + 1]],
                        c = near.points[near.triangles[t + 2]];
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
        EXPECT_EQ(near.albedo[t / 3], glm::vec3(0.8f, 0.1f, 0.1f)) << "the wall's albedo, not the far triangle's";
    }
    for (const glm::vec3& p : near.points)
        for (int a = 0; a < 3; ++a) {
            EXPECT_GE(p[a], lo[a] - 1e-5f);
            EXPECT_LE(p[a], hi[a] + 1e-5f);
        }
    // The wall's part inside the box: 3 m x 2 m.
    EXPECT_NEAR(area, 6.0, 1e-4);
}

// The context mesh cut for the depth sort: no edge longer than asked, the same area and albedo.
TEST(ConeView, ContextMeshIsCutIntoPiecesNoLongerThanAsked) {
    SceneTriangles floor;
    floor.points = {{0, 0, 0}, {4, 0, 0}, {4, 0, 3}, {0, 0, 3}};
    floor.triangles = {0, 1, 2, 0, 2, 3};
    floor.albedo = {glm::vec3(0.2f, 0.4f, 0.6f), glm::vec3(0.6f, 0.4f, 0.2f)};
    const SceneTriangles cut = subdivide_triangles(floor, 0.5f);
    ASSERT_EQ(cut.albedo.size() * 3, cut.triangles.size());
    EXPECT_GE(cut.albedo.size(), 2u * 8u * 6u) << "a 4 m x 3 m floor in pieces at most 0.5 m across";
    double area = 0.0;
    size_t first = 0;
    for (size_t t = 0; t < cut.triangles.size(); t += 3) {
        const glm::vec3 p[3] = {cut.points[cut.triangles[t]], cut.points[cut.triangles[t + 1]], cut.points[cut.triangles[t + 2]]};
        for (int e = 0; e < 3; ++e) EXPECT_LE(glm::length(p[(e + 1) % 3] - p[e]), 0.5f + 1e-5f);
        area += 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
        first += cut.albedo[t / 3] == floor.albedo[0] ? 1 : 0;
    }
    EXPECT_NEAR(area, 12.0, 1e-4);
    EXPECT_EQ(first * 2, cut.albedo.size()) << "each half of the floor keeps its albedo";
}

TEST(ConeFootprint, StartLevelIsTheFinestLevelWithRoom) {
    const CascadePlacement pl = test_placement(glm::vec3(0.0f));
    EXPECT_EQ(start_level_for(pl, glm::vec3(0.0f)), 0);
    // Level 0 spans 12.8 m around the camera; 7 m out needs level 1 (25.6 m).
    EXPECT_EQ(start_level_for(pl, glm::vec3(7.0f, 0.0f, 0.0f)), 1);
    // Within 2 voxels of level 0's border counts as outside (the near part needs room).
    const float edge = pl.level_max(0).x - 1.5f * pl.voxel[0];
    EXPECT_EQ(start_level_for(pl, glm::vec3(edge, 0.0f, 0.0f)), 1);
    CascadePlacement unfilled = pl;
    unfilled.filled[0] = false;
    EXPECT_EQ(start_level_for(unfilled, glm::vec3(0.0f)), 1);
}

// The shared march chooses a sample's level once per level it passes through, not per step
// (cone_trace.glsl: the distance up to which the level holds). Every sample must still be in the
// level the per-step rule gives (level_for_footprint, written out here): the finest filled level
// at or above the start level whose voxels are at most a quarter of the footprint and whose box
// holds the sample with a voxel of margin, the footprint clamped to the top level. Cones start at
// points spread over level 0 and 1, near their borders too (there a cone leaves its level's box
// while its footprint still fits it), and with level 2 unfilled.
TEST(ConeFootprint, EverySampleIsInTheLevelThePerStepRuleGives) {
    for (bool level2_filled : {true, false}) {
        CascadePlacement pl = test_placement(glm::vec3(0.3f, -0.2f, 0.1f));
        pl.filled[2] = level2_filled;
        const auto rule = [&](const glm::vec3& p, float diameter, int min_level) {
            const float r = float(pl.resolution);
            int l = std::max(min_level, int(std::floor(std::log2(std::max(diameter / (4.0f * pl.voxel[0]), 1.0f)) *
                                                       pl.inv_log2_ratio)));
            for (l = std::min(l, pl.count - 1); l < pl.count; ++l) {
                const glm::vec3 c = (p - pl.origin[size_t(l)]) / pl.voxel[size_t(l)];
                if (pl.filled[size_t(l)] && glm::all(glm::greaterThanEqual(c, glm::vec3(1.0f))) &&
                    glm::all(glm::lessThanEqual(c, glm::vec3(r - 1.0f))))
                    return l;
            }
            return -1;
        };
        const float edge0 = pl.level_max(0).x - 2.5f * pl.voxel[0];
        const float edge1 = pl.level_min(1).y + 2.5f * pl.voxel[1];
        const glm::vec3 points[] = {{0.05f, -0.1f, 0.2f}, {edge0, 0.3f, -1.1f}, {-2.0f, edge1, 4.0f},
                                    {edge0, edge1 + 0.7f, 2.5f}, {-5.9f, 5.7f, -6.0f}};
        const glm::vec3 normals[] = {{1, 0, 0}, {0, -1, 0}, glm::normalize(glm::vec3(1, 1, -1)),
                                     glm::normalize(glm::vec3(-0.3f, 0.2f, 0.9f))};
        size_t checked = 0, level_changes = 0;
        for (const glm::vec3& p : points)
            for (const glm::vec3& n : normals) {
                const PixelCones cones = trace_cones(pl, {}, p, n, nullptr, nullptr, glm::vec3(0));
                for (const ConeFootprint& c : cones.cones) {
                    int previous = -1;
                    for (const ConeSample& s : c.samples) {
                        EXPECT_EQ(s.level, rule(s.position, s.diameter, cones.start_level))
                            << "cone " << c.direction << " from (" << p.x << ", " << p.y << ", " << p.z
                            << ") at " << s.distance << " m, level 2 filled " << level2_filled;
                        level_changes += previous >= 0 && s.level != previous;
                        previous = s.level;
                        ++checked;
                    }
                }
            }
        EXPECT_GT(checked, 2000u);
        EXPECT_GT(level_changes, 100u);  // the cones cross levels, by footprint and by leaving boxes
    }
}

TEST(ConeFootprint, TrilinearSampleMatchesTexelCentres) {
    const CascadeVolume v = test_volume();
    // At a texel centre the sample is that texel.
    const glm::vec4 t = sample_cascade(v.volume, kR, 2, 1, glm::vec3(3.5f, 4.5f, 5.5f));
    EXPECT_NEAR(t.r, float(2 * kR + 3) / 100.0f, 1e-6f);
    EXPECT_NEAR(t.g, float(kR + 4) / 100.0f, 1e-6f);
    EXPECT_NEAR(t.b, 5.0f / 100.0f, 1e-6f);
    // Halfway between two texels, their mean; clamped half a texel inside the tile.
    EXPECT_NEAR(sample_cascade(v.volume, kR, 2, 1, glm::vec3(4.0f, 4.5f, 5.5f)).r, float(2 * kR + 3.5f) / 100.0f, 1e-6f);
    EXPECT_NEAR(sample_cascade(v.volume, kR, 2, 1, glm::vec3(-3.0f, 4.5f, 5.5f)).r, float(2 * kR) / 100.0f, 1e-6f);
}

}  // namespace
}  // namespace cs::test
