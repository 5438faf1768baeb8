#include "views/distance_field_view.h"

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkExtractVOI.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3D.h>
#include <vtkGradientFilter.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkPolyLine.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace cs {

namespace {

// The legend's colours and the actors' lookup table: viridis from 0 to `max` voxels.
vtkSmartPointer<vtkColorTransferFunction> distance_colours(double max) {
    auto f = vtkSmartPointer<vtkColorTransferFunction>::New();
    for (int i = 0; i < 5; ++i) f->AddRGBPoint(max * i / 4.0, kViridis[i][0], kViridis[i][1], kViridis[i][2]);
    return f;
}

bool has_level(const CascadeVolume& v, int level) {
    const int r = v.resolution;
    return r > 0 && level >= 0 && level < v.level_count() && v.volume.width >= uint32_t(r) &&
           v.volume.height >= uint32_t(v.level_count() * r) && v.volume.depth >= uint32_t(r) && v.volume.channels >= 2;
}

glm::vec3 voxel_centre(const CascadeLevelBounds& b, const glm::ivec3& v) { return b.min + (glm::vec3(v) + 0.5f) * b.voxel; }

const std::array<double, 3> kIsoColour{0.95, 0.55, 0.2};
const std::array<double, 3> kGlyphColour{1.0, 1.0, 1.0};
// The march: the ray, and its spheres by what each step did.
const std::array<double, 3> kMarchPathColour{1.0, 0.2, 0.8};
const std::array<double, 3> kMarchAdvanceColour{0.85, 0.85, 0.95};
const std::array<double, 3> kMarchCoverColour{1.0, 0.3, 0.25};
const std::array<double, 3> kMarchPassColour{0.3, 0.6, 1.0};

}  // namespace

const char* distance_field_name(DistanceField f) { return f == DistanceField::Lights ? "lights" : "geometry"; }

float distance_value(const CascadeVolume& v, int level, DistanceField field, const glm::ivec3& voxel) {
    const int r = v.resolution;
    if (!has_level(v, level) || glm::any(glm::lessThan(voxel, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(voxel, glm::ivec3(r))))
        return -1.0f;
    return v.volume.at(uint32_t(voxel.x), uint32_t(level * r + voxel.y), uint32_t(voxel.z), field == DistanceField::Lights ? 1u : 0u);
}

vtkSmartPointer<vtkImageData> make_distance_image(const CascadeVolume& v, int level, DistanceField field) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    if (!has_level(v, level)) return image;
    const int r = v.resolution;
    const CascadeLevelBounds& b = v.levels[size_t(level)];
    image->SetOrigin(b.min.x + 0.5 * b.voxel, b.min.y + 0.5 * b.voxel, b.min.z + 0.5 * b.voxel);
    image->SetSpacing(b.voxel, b.voxel, b.voxel);
    image->SetExtent(0, r - 1, 0, r - 1, 0, r - 1);
    vtkNew<vtkFloatArray> values;
    values->SetName("distance");
    values->SetNumberOfTuples(vtkIdType(r) * r * r);
    for (int k = 0; k < r; ++k)
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i)  // VTK point order: x fastest
                values->SetValue((vtkIdType(k) * r + j) * r + i, distance_value(v, level, field, {i, j, k}));
    image->GetPointData()->SetScalars(values);
    return image;
}

vtkSmartPointer<vtkPolyData> make_distance_isosurface(const CascadeVolume& v, int level, DistanceField field, float iso) {
    vtkSmartPointer<vtkImageData> image = make_distance_image(v, level, field);
    if (image->GetNumberOfPoints() == 0) return vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkFlyingEdges3D> contour;
    contour->SetInputData(image);
    contour->SetValue(0, iso);
    contour->ComputeNormalsOn();
    contour->ComputeScalarsOff();
    contour->Update();
    vtkSmartPointer<vtkPolyData> out = contour->GetOutput();
    return out;
}

vtkSmartPointer<vtkPolyData> make_distance_slice(const CascadeVolume& v, int level, DistanceField field, int axis, int index) {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    if (!has_level(v, level) || axis < 0 || axis > 2) return poly;
    const int r = v.resolution;
    index = std::clamp(index, 0, r - 1);
    const CascadeLevelBounds& b = v.levels[size_t(level)];
    const int ua = (axis + 1) % 3, va = (axis + 2) % 3;  // the plane's two axes
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> values;
    values->SetName("distance");
    for (int vv = 0; vv < r; ++vv)
        for (int u = 0; u < r; ++u) {
            glm::ivec3 voxel(0);
            voxel[axis] = index;
            voxel[ua] = u;
            voxel[va] = vv;
            const glm::vec3 c = voxel_centre(b, voxel);
            points->InsertNextPoint(c.x, c.y, c.z);
            values->InsertNextValue(distance_value(v, level, field, voxel));
        }
    vtkNew<vtkCellArray> quads;
    for (int vv = 0; vv + 1 < r; ++vv)
        for (int u = 0; u + 1 < r; ++u) {
            const vtkIdType a = vtkIdType(vv) * r + u;
            const vtkIdType ids[4] = {a, a + 1, a + 1 + r, a + r};
            quads->InsertNextCell(4, ids);
        }
    poly->SetPoints(points);
    poly->SetPolys(quads);
    poly->GetPointData()->SetScalars(values);
    return poly;
}

std::vector<GradientSample> gradient_samples(const CascadeVolume& v, int level, DistanceField field, int axis, int index,
                                             int stride) {
    std::vector<GradientSample> out;
    vtkSmartPointer<vtkImageData> image = make_distance_image(v, level, field);
    if (image->GetNumberOfPoints() == 0 || axis < 0 || axis > 2) return out;
    const int r = v.resolution;
    stride = std::max(stride, 1);
    index = std::clamp(index, 0, r - 1);
    vtkNew<vtkGradientFilter> gradient;
    gradient->SetInputData(image);
    gradient->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "distance");
    gradient->SetResultArrayName("gradient");
    gradient->Update();
    vtkNew<vtkExtractVOI> slab;
    slab->SetInputConnection(gradient->GetOutputPort());
    int voi[6] = {stride / 2, r - 1, stride / 2, r - 1, stride / 2, r - 1};
    voi[axis * 2] = voi[axis * 2 + 1] = index;
    slab->SetVOI(voi);
    slab->SetSampleRate(stride, stride, stride);
    slab->Update();
    // Only the points with a direction (a flat field, e.g. a level without a seed, draws nothing).
    vtkImageData* sampled = slab->GetOutput();
    vtkDataArray* g = sampled->GetPointData()->GetArray("gradient");
    for (vtkIdType p = 0; g && p < sampled->GetNumberOfPoints(); ++p) {
        double d[3], x[3];
        g->GetTuple(p, d);
        const glm::vec3 dir(d[0], d[1], d[2]);
        if (glm::length(dir) < 1e-6f) continue;
        sampled->GetPoint(p, x);
        out.push_back({glm::vec3(x[0], x[1], x[2]), glm::normalize(dir)});
    }
    return out;
}

vtkSmartPointer<vtkPolyData> make_gradient_glyphs(const CascadeVolume& v, int level, DistanceField field, int axis, int index,
                                                  int stride, int* drawn) {
    const std::vector<GradientSample> samples = gradient_samples(v, level, field, axis, index, stride);
    if (drawn) *drawn = int(samples.size());
    if (samples.empty()) return vtkSmartPointer<vtkPolyData>::New();
    // Oriented by the unit gradient and all one size.
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> directions;
    directions->SetName("gradient");
    directions->SetNumberOfComponents(3);
    for (const GradientSample& s : samples) {
        points->InsertNextPoint(s.position.x, s.position.y, s.position.z);
        directions->InsertNextTuple3(s.direction.x, s.direction.y, s.direction.z);
    }
    vtkNew<vtkPolyData> sources;
    sources->SetPoints(points);
    sources->GetPointData()->SetVectors(directions);
    const CascadeLevelBounds& b = v.levels[size_t(level)];
    vtkNew<vtkArrowSource> arrow;
    arrow->SetTipResolution(8);
    arrow->SetShaftResolution(6);
    vtkNew<vtkGlyph3D> glyphs;
    glyphs->SetInputData(sources);
    glyphs->SetSourceConnection(arrow->GetOutputPort());
    glyphs->SetVectorModeToUseVector();
    glyphs->OrientOn();
    glyphs->SetScaleModeToDataScalingOff();
    glyphs->SetScaleFactor(0.8 * b.voxel * std::max(stride, 1));
    glyphs->Update();
    vtkSmartPointer<vtkPolyData> out = glyphs->GetOutput();
    return out;
}

std::optional<DistancePick> distance_pick_at(const CascadeVolume& v, int level, const glm::vec3& p) {
    if (!has_level(v, level)) return std::nullopt;
    const CascadeLevelBounds& b = v.levels[size_t(level)];
    auto voxel = voxel_at(b, v.resolution, p);
    if (!voxel) return std::nullopt;
    DistancePick pick;
    pick.level = level;
    pick.voxel = *voxel;
    pick.centre = voxel_centre(b, *voxel);
    pick.geometry = distance_value(v, level, DistanceField::Geometry, *voxel);
    pick.lights = distance_value(v, level, DistanceField::Lights, *voxel);
    return pick;
}

DistanceFieldView::DistanceFieldView() = default;
DistanceFieldView::~DistanceFieldView() = default;

void DistanceFieldView::set_volume(std::shared_ptr<const CascadeVolume> volume) {
    volume_ = std::move(volume);
    if (volume_) {
        settings_.level = std::clamp(settings_.level, 0, std::max(volume_->level_count() - 1, 0));
        settings_.slice_index = std::clamp(settings_.slice_index, 0, std::max(volume_->resolution - 1, 0));
    }
    rebuild();
    if (volume_ && !framed_once_) {
        framed_once_ = true;
        reset_camera();
    }
}

void DistanceFieldView::set_settings(const DistanceFieldSettings& settings) {
    const bool level_changed = settings.level != settings_.level;
    settings_ = settings;
    rebuild();
    if (level_changed && framed()) reset_camera();
}

void DistanceFieldView::reset_camera() {
    if (march_framed_ && frame_march()) return;
    View::reset_camera();
    if (!volume_ || settings_.level >= volume_->level_count()) return;
    // The whole level's box, obliquely from the front (+z) and above: slice and isosurface inside it.
    const CascadeLevelBounds& b = volume_->levels[size_t(settings_.level)];
    const float e = b.voxel * float(volume_->resolution);
    std::vector<glm::vec3> corners;
    for (int c = 0; c < 8; ++c) corners.push_back(b.min + e * glm::vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1));
    const glm::vec3 from = glm::normalize(glm::vec3(0.55f, 0.5f, 0.8f));
    frame_points(corners, from, glm::vec3(0.0f, 1.0f, 0.0f), 0.04f);
}

void DistanceFieldView::rebuild() {
    vtkRenderer* ren = renderer();
    for (auto& a : actors_) ren->RemoveActor(a);
    actors_.clear();
    iso_points_ = slice_points_ = glyph_count_ = march_spheres_ = 0;
    show_scene_mesh(settings_.show_mesh);
    if (!volume_ || !has_level(*volume_, settings_.level)) return;
    const DistanceFieldSettings& s = settings_;
    const int r = volume_->resolution;
    const CascadeLevelBounds& b = volume_->levels[size_t(s.level)];

    // The level's box, in its colour.
    {
        const double e = b.voxel * r;
        vtkNew<vtkOutlineSource> outline;
        outline->SetBounds(b.min.x, b.min.x + e, b.min.y, b.min.y + e, b.min.z, b.min.z + e);
        std::array<double, 3> rgb{};
        level_colour(s.level, rgb.data());
        auto box = make_actor(nullptr, outline->GetOutputPort(), rgb, 1.0);
        ren->AddActor(box);
        actors_.push_back(box);
    }

    vtkSmartPointer<vtkPolyData> slice = make_distance_slice(*volume_, s.level, s.field, s.slice_axis, s.slice_index);
    // The legend's range: the slice's largest distance, short of the "no seed" 2R (which would
    // flatten every real distance into the bottom colour).
    distance_max_ = 1.0;
    if (vtkDataArray* d = slice->GetPointData()->GetScalars())
        for (vtkIdType i = 0; i < d->GetNumberOfTuples(); ++i)
            if (d->GetTuple1(i) < 2.0 * r - 0.5) distance_max_ = std::max(distance_max_, d->GetTuple1(i));
    auto colours = distance_colours(distance_max_);

    if (s.show_slice) {
        slice_points_ = int(slice->GetNumberOfPoints());
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(slice);
        mapper->SetLookupTable(colours);
        mapper->SetScalarModeToUsePointData();
        mapper->SetScalarRange(0.0, distance_max_);
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        actor->GetProperty()->LightingOff();  // the colour is the value
        ren->AddActor(actor);
        actors_.push_back(actor);
    }
    if (s.show_iso) {
        vtkSmartPointer<vtkPolyData> iso = make_distance_isosurface(*volume_, s.level, s.field, s.iso);
        iso_points_ = int(iso->GetNumberOfPoints());
        auto actor = make_actor(iso, nullptr, kIsoColour, s.show_slice ? 0.6 : 1.0);
        actor->PickableOn();
        ren->AddActor(actor);
        actors_.push_back(actor);
    }
    if (s.glyphs && s.show_slice) {
        vtkSmartPointer<vtkPolyData> glyphs =
            make_gradient_glyphs(*volume_, s.level, s.field, s.slice_axis, s.slice_index, s.glyph_stride, &glyph_count_);
        auto actor = make_actor(glyphs, nullptr, kGlyphColour, 1.0);
        ren->AddActor(actor);
        actors_.push_back(actor);
    }
    if (march_ && !march_->steps.empty()) {
        auto path = make_march_path(*march_);
        auto line = make_actor(path, nullptr, kMarchPathColour, 1.0);
        line->GetProperty()->SetLineWidth(2.0f);
        ren->AddActor(line);
        actors_.push_back(line);
        const float min_radius = 0.01f * volume_->levels[0].voxel;
        for (auto [action, rgb] : {std::pair{MarchStepAction::Advance, kMarchAdvanceColour},
                                   std::pair{MarchStepAction::Cover, kMarchCoverColour},
                                   std::pair{MarchStepAction::Pass, kMarchPassColour}}) {
            int drawn = 0;
            auto spheres = make_march_spheres(*march_, action, min_radius, &drawn);
            if (drawn == 0) continue;
            march_spheres_ += drawn;
            // Translucent: the ray and the field stay visible through them.
            auto actor = make_actor(spheres, nullptr, rgb, 0.3);
            ren->AddActor(actor);
            actors_.push_back(actor);
        }
    }
    ren->ResetCameraClippingRange();
}

ViewLegend DistanceFieldView::legend() const {
    ViewLegend l;
    if (volume_) {
        l.ramp_label = std::string("voxels to the nearest ") + (settings_.field == DistanceField::Lights ? "light" : "surface") +
                       " (level " + std::to_string(settings_.level) + ", slice)";
        for (int i = 0; i < 5; ++i) l.ramp.push_back(kViridis[i]);
        l.ramp_min = 0.0;
        l.ramp_max = distance_max_;
        LegendEntry box{"level " + std::to_string(settings_.level) + " box", {}};
        level_colour(settings_.level, box.rgb.data());
        l.entries.push_back(box);
        if (settings_.show_iso) {
            char label[64];
            std::snprintf(label, sizeof(label), "isosurface at %.2g voxels", double(settings_.iso));
            l.entries.push_back({label, kIsoColour});
        }
        if (settings_.glyphs && settings_.show_slice) l.entries.push_back({"gradient (away from the nearest seed)", kGlyphColour});
        l.note = "distances in voxels of the level, centre to the nearest seed's centre; " + std::to_string(2 * volume_->resolution) +
                 " where the level has no seed";
    }
    if (march_ && !march_->steps.empty()) {
        l.entries.push_back({"the picked pixel's reflected ray", kMarchPathColour});
        l.entries.push_back({"march step: empty space (sphere = distance read)", kMarchAdvanceColour});
        l.entries.push_back({"march step: covering a surface", kMarchCoverColour});
        l.entries.push_back({"march step: passing a surface from behind", kMarchPassColour});
    }
    if (settings_.show_mesh) l.entries.push_back({"scene (its albedo, faint)", {0.7, 0.7, 0.7}});
    return l;
}

vtkSmartPointer<vtkPolyData> make_march_spheres(const MarchTrace& trace, MarchStepAction action, float min_radius,
                                                int* drawn) {
    vtkNew<vtkPoints> centres;
    vtkNew<vtkFloatArray> radius;
    radius->SetName("radius");
    for (const MarchStep& step : trace.steps) {
        if (step.action != action) continue;
        centres->InsertNextPoint(step.point.x, step.point.y, step.point.z);
        radius->InsertNextValue(std::max(step.distance_m, min_radius));
    }
    if (drawn) *drawn = int(centres->GetNumberOfPoints());
    auto out = vtkSmartPointer<vtkPolyData>::New();
    if (centres->GetNumberOfPoints() == 0) return out;
    vtkNew<vtkPolyData> sources;
    sources->SetPoints(centres);
    sources->GetPointData()->SetScalars(radius);
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(1.0);  // scaled by each step's distance
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(10);
    vtkNew<vtkGlyph3D> glyphs;
    glyphs->SetInputData(sources);
    glyphs->SetSourceConnection(sphere->GetOutputPort());
    glyphs->SetScaleModeToScaleByScalar();
    glyphs->SetScaleFactor(1.0);
    glyphs->OrientOff();
    glyphs->Update();
    out->ShallowCopy(glyphs->GetOutput());
    return out;
}

vtkSmartPointer<vtkPolyData> make_march_path(const MarchTrace& trace) {
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(trace.origin.x, trace.origin.y, trace.origin.z);
    for (const MarchStep& step : trace.steps) points->InsertNextPoint(step.point.x, step.point.y, step.point.z);
    vtkNew<vtkPolyLine> line;
    line->GetPointIds()->SetNumberOfIds(points->GetNumberOfPoints());
    for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) line->GetPointIds()->SetId(i, i);
    vtkNew<vtkCellArray> lines;
    lines->InsertNextCell(line);
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->SetPoints(points);
    out->SetLines(lines);
    return out;
}

void DistanceFieldView::set_march(std::optional<MarchTrace> march) {
    march_ = std::move(march);
    rebuild();
    if (march_framed_ && !frame_march()) frame_level();  // a new pick's march, framed as the last was
}

bool DistanceFieldView::frame_march() {
    if (!march_ || march_->steps.empty()) return false;
    march_framed_ = true;
    std::vector<glm::vec3> points{march_->origin};
    for (const MarchStep& st : march_->steps)
        for (int a = 0; a < 3; ++a)
            for (float sign : {-1.0f, 1.0f}) {
                glm::vec3 p = st.point;
                p[a] += sign * st.distance_m;
                points.push_back(p);
            }
    // From the side of the ray (and a little above), so the steps spread across the image.
    const glm::vec3 d = march_->direction;
    glm::vec3 side = glm::cross(d, glm::vec3(0.0f, 1.0f, 0.0f));
    if (glm::length(side) < 1e-3f) side = glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 from = glm::normalize(glm::normalize(side) + glm::vec3(0.0f, 0.4f, 0.0f));
    View::reset_camera();  // marks the view framed
    frame_points(points, from, glm::vec3(0.0f, 1.0f, 0.0f), 0.1f);
    framed_once_ = true;  // a snapshot that comes later keeps this framing
    return true;
}

void DistanceFieldView::frame_level() {
    march_framed_ = false;
    reset_camera();
}

std::optional<DistancePick> DistanceFieldView::pick(int x, int y) {
    if (!volume_) return std::nullopt;
    double world[3], normal[3];
    if (!pick_world(x, y, world, normal)) return std::nullopt;
    return distance_pick_at(*volume_, settings_.level, glm::vec3(world[0], world[1], world[2]));
}

}  // namespace cs
