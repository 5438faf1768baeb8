#include "views/cascade_view.h"

#include "core/cascades/cascade_config.h"

#include <vtkActor.h>
#include <vtkCellData.h>
#include <vtkCellDataToPointData.h>
#include <vtkColorTransferFunction.h>
#include <vtkConeSource.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDataSetMapper.h>
#include <vtkMapper.h>
#include <vtkExtractVOI.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartVolumeMapper.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkThreshold.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cs {

namespace {

const std::array<double, 3> kParticleBoxColour = {1.0, 0.55, 0.1};  // the particle volume's box: orange

float component_of(const glm::vec4& v, VoxelComponent c) {
    switch (c) {
        case VoxelComponent::Luminance: return 0.2126f * v.r + 0.7152f * v.g + 0.0722f * v.b;
        case VoxelComponent::R: return v.r;
        case VoxelComponent::G: return v.g;
        case VoxelComponent::B: return v.b;
        case VoxelComponent::A: return v.a;
    }
    return 0.0f;
}

// Colour maps as a few control points (matplotlib's viridis and inferno, sampled).
vtkSmartPointer<vtkColorTransferFunction> colour_map(const std::string& name, double max) {
    auto f = vtkSmartPointer<vtkColorTransferFunction>::New();
    static const double viridis[5][3] = {{0.267, 0.005, 0.329}, {0.229, 0.322, 0.546}, {0.128, 0.567, 0.551},
                                         {0.369, 0.789, 0.383}, {0.993, 0.906, 0.144}};
    static const double inferno[5][3] = {{0.001, 0.000, 0.014}, {0.341, 0.062, 0.429}, {0.735, 0.216, 0.330},
                                         {0.978, 0.557, 0.035}, {0.988, 0.998, 0.645}};
    static const double grey[5][3] = {{0, 0, 0}, {0.25, 0.25, 0.25}, {0.5, 0.5, 0.5}, {0.75, 0.75, 0.75}, {1, 1, 1}};
    const auto* points = name == "inferno" ? inferno : name == "grey" ? grey : viridis;
    for (int i = 0; i < 5; ++i) f->AddRGBPoint(max * i / 4.0, points[i][0], points[i][1], points[i][2]);
    return f;
}

}  // namespace

CascadeVolume particle_volume_as_cascade(const ParticleVolumeSnapshot& p) {
    CascadeVolume v;
    v.texture = kParticleVolumeTexture;
    v.resolution = p.resolution;
    v.slots = 1;
    v.frame = p.frame;
    if (p.empty) return v;  // no levels: nothing drawn
    v.volume = p.extinction;
    v.levels = {{p.origin, p.voxel, true}};
    return v;
}

const std::vector<std::string>& cascade_texture_names() {
    static const std::vector<std::string> names = {"albedo", "normal", "occlusion", "input",
                                                   "direct", "bounce", "bounce-bounce", "precombined", "far", "sh", "distance"};
    return names;
}

const std::vector<std::string>& cascade_opening_candidates() {
    // Bounce alone (the second bounce) is dim: it never showed more than a tenth of the others.
    static const std::vector<std::string> names = {"occlusion", "direct", "bounce-bounce"};
    return names;
}

const char* voxel_component_name(VoxelComponent c) {
    switch (c) {
        case VoxelComponent::Luminance: return "luminance";
        case VoxelComponent::R: return "r";
        case VoxelComponent::G: return "g";
        case VoxelComponent::B: return "b";
        case VoxelComponent::A: return "a";
    }
    return "?";
}

float voxel_value(const CascadeVolume& v, int level, int slot, int i, int j, int k, VoxelComponent component) {
    const int r = v.resolution;
    if (level < 0 || level >= v.level_count() || slot < kEverySlot || slot >= v.slots || r <= 0) return 0.0f;
    const bool has_data = v.volume.width >= uint32_t(v.slots * r) && v.volume.height >= uint32_t(v.level_count() * r) &&
                          v.volume.depth >= uint32_t(r) && v.volume.channels > 0;
    if (!has_data) return 0.0f;
    float value = 0.0f;
    for (int s = slot == kEverySlot ? 0 : slot; s <= (slot == kEverySlot ? v.slots - 1 : slot); ++s) {
        glm::vec4 t(0.0f);
        for (uint32_t c = 0; c < std::min<uint32_t>(v.volume.channels, 4); ++c)
            t[int(c)] = v.volume.at(uint32_t(s * r + i), uint32_t(level * r + j), uint32_t(k), c);
        // One-channel textures (occlusion's .r) read the same whatever the component.
        const float x = v.volume.channels == 1 ? t.r : component_of(t, component);
        value = s == (slot == kEverySlot ? 0 : slot) ? x : std::max(value, x);
    }
    return value;
}

glm::vec4 shown_value(const std::vector<glm::vec4>& values, int slot, VoxelComponent component) {
    if (values.empty()) return glm::vec4(0.0f);
    if (slot != kEverySlot) return values[size_t(std::clamp(slot, 0, int(values.size()) - 1))];
    size_t best = 0;
    for (size_t s = 1; s < values.size(); ++s)
        if (component_of(values[s], component) > component_of(values[best], component)) best = s;
    return values[best];
}

vtkSmartPointer<vtkImageData> make_level_image(const CascadeVolume& v, int level, int slot, VoxelComponent component) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    const int r = v.resolution;
    if (level < 0 || level >= v.level_count() || slot < kEverySlot || slot >= v.slots || r <= 0) return image;
    const CascadeLevelBounds& b = v.levels[size_t(level)];
    image->SetOrigin(b.min.x, b.min.y, b.min.z);
    image->SetSpacing(b.voxel, b.voxel, b.voxel);
    image->SetExtent(0, r, 0, r, 0, r);  // points; the r^3 cells are the voxels
    vtkNew<vtkFloatArray> values;
    values->SetName("value");
    values->SetNumberOfTuples(vtkIdType(r) * r * r);
    for (int k = 0; k < r; ++k)
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i)  // VTK cell order: x fastest
                values->SetValue((vtkIdType(k) * r + j) * r + i, voxel_value(v, level, slot, i, j, k, component));
    image->GetCellData()->SetScalars(values);
    return image;
}

int camera_level(const CascadeVolume& v, const glm::vec3* eye) {
    if (!eye || v.level_count() == 0) return 0;
    for (int l = 0; l < v.level_count(); ++l) {
        const CascadeLevelBounds& b = v.levels[size_t(l)];
        const glm::vec3 lo = b.min + 2.0f * b.voxel, hi = b.min + (float(v.resolution) - 2.0f) * b.voxel;
        if (b.filled && glm::all(glm::greaterThanEqual(*eye, lo)) && glm::all(glm::lessThanEqual(*eye, hi))) return l;
    }
    return v.level_count() - 1;
}

OpeningMeasure measure_opening(const CascadeVolume& v, const glm::vec3* eye, float threshold, VoxelComponent component) {
    OpeningMeasure m;
    m.texture = v.texture;
    m.level = camera_level(v, eye);
    const int r = v.resolution;
    if (r <= 0) return m;
    for (int l = m.level; l < v.level_count(); ++l) {
        // Every face's largest first: it draws every voxel any one face does, so it wins a tie.
        int best_slot = kEverySlot, best = 0;
        for (int slot = kEverySlot; slot < v.slots; ++slot) {
            int drawn = 0;
            for (int k = 0; k < r; ++k)
                for (int j = 0; j < r; ++j)
                    for (int i = 0; i < r; ++i) drawn += voxel_value(v, l, slot, i, j, k, component) > threshold ? 1 : 0;
            if (drawn > best) {
                best = drawn;
                best_slot = slot;
            }
        }
        if (best > 0) {
            m.level = l;
            m.slot = best_slot;
            m.drawn_voxels = best;
            m.share = double(best) / (double(r) * r * r);
            return m;
        }
    }
    return m;  // all dark from the camera's level up: that level, nothing drawn
}

namespace {

std::string slot_name(int slots, int slot) {
    if (slot == kEverySlot) return slots == 6 ? "(largest face)" : slots == 16 ? "(largest direction)" : "(largest)";
    return cascade_slot_name(slots, slot);
}

std::string describe(const OpeningMeasure& m, int slots) {
    char text[160];
    if (m.drawn_voxels == 0)
        std::snprintf(text, sizeof(text), "%s: nothing drawn from level %d up", m.texture.c_str(), m.level);
    else
        std::snprintf(text, sizeof(text), "%s %s: %d voxels of level %d (%.1f %%)", m.texture.c_str(),
                      slot_name(slots, m.slot).c_str(), m.drawn_voxels, m.level, 100.0 * m.share);
    return text;
}

// Another candidate, short: "direct 84" (at the chosen level) or "direct 12 at level 3".
std::string describe_other(const OpeningMeasure& m, int level) {
    std::string text = m.texture + " " + std::to_string(m.drawn_voxels);
    if (m.drawn_voxels > 0 && m.level != level) text += " at level " + std::to_string(m.level);
    return text;
}

}  // namespace

OpeningChoice choose_opening(const std::vector<const CascadeVolume*>& candidates, const glm::vec3* eye, float threshold,
                             VoxelComponent component) {
    OpeningChoice c;
    for (const CascadeVolume* v : candidates) {
        c.measures.push_back(measure_opening(*v, eye, threshold, component));
        const OpeningMeasure& m = c.measures.back();
        if (m.drawn_voxels == 0) continue;
        // The finest level first (the camera's, where the screen trace starts), then the most voxels.
        const OpeningMeasure* best = c.chosen >= 0 ? &c.measures[size_t(c.chosen)] : nullptr;
        if (!best || m.level < best->level || (m.level == best->level && m.drawn_voxels > best->drawn_voxels))
            c.chosen = int(c.measures.size()) - 1;
    }
    if (c.chosen < 0 && !candidates.empty()) c.chosen = 0;
    if (c.chosen < 0) return c;
    c.camera_level = camera_level(*candidates.front(), eye);
    const OpeningMeasure& chosen = c.measures[size_t(c.chosen)];
    // "opened on occlusion (largest face): 247 voxels of level 2 (0.8 %); direct 84, bounce-bounce
    // 84: the most at the finest level with any (the camera's, 0, is air)".
    c.reason = "opened on " + describe(chosen, candidates[size_t(c.chosen)]->slots) + "; ";
    bool first = true;
    for (size_t i = 0; i < c.measures.size(); ++i) {
        if (int(i) == c.chosen) continue;
        c.reason += (first ? "" : ", ") + describe_other(c.measures[i], chosen.level);
        first = false;
    }
    c.reason += chosen.drawn_voxels == 0            ? ": all dark"
                : chosen.level == c.camera_level ? ": the most at the camera's level"
                                                 : ": the most at the finest level with any (the camera's, " +
                                                       std::to_string(c.camera_level) + ", is air)";
    return c;
}

std::optional<glm::ivec3> voxel_at(const CascadeLevelBounds& level, int resolution, const glm::vec3& p) {
    const glm::vec3 c = (p - level.min) / level.voxel;
    const glm::ivec3 v = glm::ivec3(glm::floor(c));
    if (glm::any(glm::lessThan(v, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(v, glm::ivec3(resolution))))
        return std::nullopt;
    return v;
}

std::vector<glm::vec4> voxel_values(const CascadeVolume& v, int level, const glm::ivec3& voxel) {
    std::vector<glm::vec4> out;
    const int r = v.resolution;
    if (level < 0 || level >= v.level_count() || glm::any(glm::lessThan(voxel, glm::ivec3(0))) ||
        glm::any(glm::greaterThanEqual(voxel, glm::ivec3(r))) || v.volume.width < uint32_t(v.slots * r))
        return out;
    for (int s = 0; s < v.slots; ++s) {
        glm::vec4 t(0.0f);
        for (uint32_t c = 0; c < std::min<uint32_t>(v.volume.channels, 4); ++c)
            t[int(c)] = v.volume.at(uint32_t(s * r + voxel.x), uint32_t(level * r + voxel.y), uint32_t(voxel.z), c);
        out.push_back(t);
    }
    return out;
}

CascadeView::CascadeView() {
    legend_ = vtkSmartPointer<vtkScalarBarActor>::New();
    legend_->SetNumberOfLabels(5);
    legend_->SetMaximumWidthInPixels(70);
    legend_->SetPosition(0.88, 0.08);
    legend_->SetWidth(0.1);
    legend_->SetHeight(0.8);
    legend_->GetLabelTextProperty()->SetFontSize(11);
    legend_->GetTitleTextProperty()->SetFontSize(12);
    renderer()->AddViewProp(legend_);
}

CascadeView::~CascadeView() = default;

namespace {

// Voxels of `image` above `threshold`: their count and the world bounds of those cells.
int drawn_bounds(vtkImageData* image, float threshold, double bounds[6]) {
    int extent[6];
    image->GetExtent(extent);
    double origin[3], spacing[3];
    image->GetOrigin(origin);
    image->GetSpacing(spacing);
    vtkDataArray* values = image->GetCellData()->GetScalars();
    const int nx = extent[1] - extent[0], ny = extent[3] - extent[2], nz = extent[5] - extent[4];
    int count = 0;
    int lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
    if (!values) return 0;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                if (values->GetTuple1((vtkIdType(k) * ny + j) * nx + i) > threshold) {
                    ++count;
                    const int c[3] = {i, j, k};
                    for (int a = 0; a < 3; ++a) {
                        lo[a] = std::min(lo[a], c[a]);
                        hi[a] = std::max(hi[a], c[a]);
                    }
                }
    for (int a = 0; a < 3 && count > 0; ++a) {
        bounds[a * 2] = origin[a] + spacing[a] * (extent[a * 2] + lo[a]);
        bounds[a * 2 + 1] = origin[a] + spacing[a] * (extent[a * 2] + hi[a] + 1);
    }
    return count;
}

}  // namespace

void CascadeView::set_volume(std::shared_ptr<const CascadeVolume> volume) {
    const bool from_particles = particles_ != nullptr;
    if (from_particles) {  // back to the cascade texture's level and face
        particles_.reset();
        settings_.level = cascade_level_;
        settings_.slot = cascade_slot_;
    }
    volume_ = std::move(volume);
    if (volume_ && !level_chosen_) {
        level_chosen_ = true;
        const OpeningMeasure m = measure_opening(*volume_, has_camera_ ? &eye_ : nullptr, settings_.threshold, settings_.component);
        settings_.level = m.level;
        settings_.slot = m.slot;
    }
    if (volume_) {
        settings_.level = std::clamp(settings_.level, 0, std::max(volume_->level_count() - 1, 0));
        settings_.slot = std::clamp(settings_.slot, kEverySlot, volume_->slots - 1);
    }
    rebuild();
    if (from_particles) reset_camera();
}

void CascadeView::set_particle_volume(std::shared_ptr<const ParticleVolumeSnapshot> particles) {
    const bool switching = particles_ == nullptr;
    if (switching) {
        cascade_level_ = settings_.level;
        cascade_slot_ = settings_.slot;
    }
    particles_ = std::move(particles);
    volume_ = particles_ ? std::make_shared<const CascadeVolume>(particle_volume_as_cascade(*particles_)) : nullptr;
    settings_.level = 0;
    settings_.slot = 0;
    const bool reframe = switching || framed();
    rebuild();
    if (reframe) reset_camera();
}

float CascadeView::shown_threshold() const { return particles_ ? settings_.particle_threshold : settings_.threshold; }

vtkDataSet* CascadeView::drawn_cells() {
    if (cubes_.empty()) return nullptr;
    vtkMapper* mapper = cubes_.front()->GetMapper();
    mapper->Update();
    return mapper->GetInput();
}

int CascadeView::open_on_most_shown(const std::vector<std::shared_ptr<const CascadeVolume>>& candidates) {
    std::vector<const CascadeVolume*> raw;
    for (const auto& c : candidates) raw.push_back(c.get());
    opening_ = choose_opening(raw, has_camera_ ? &eye_ : nullptr, settings_.threshold, settings_.component);
    if (opening_.chosen < 0) return -1;
    const OpeningMeasure& m = opening_.measures[size_t(opening_.chosen)];
    level_chosen_ = true;
    settings_.level = m.level;
    settings_.slot = m.slot;
    set_volume(candidates[size_t(opening_.chosen)]);
    return opening_.chosen;
}

void CascadeView::set_camera(const glm::vec3& eye, const glm::vec3& target) {
    has_camera_ = true;
    eye_ = eye;
    target_ = target;
    rebuild_camera();
}

void CascadeView::rebuild_camera() {
    vtkRenderer* ren = renderer();
    for (auto& a : camera_actors_) ren->RemoveActor(a);
    camera_actors_.clear();
    if (!has_camera_ || !settings_.show_camera || !volume_ || volume_->level_count() == 0) return;
    // A pyramid from the eye along the view direction, 3 voxels of the shown level long.
    const float size = 3.0f * volume_->levels[size_t(std::clamp(settings_.level, 0, volume_->level_count() - 1))].voxel;
    const glm::vec3 dir = glm::length(target_ - eye_) > 0.0f ? glm::normalize(target_ - eye_) : glm::vec3(0, 0, -1);
    vtkNew<vtkConeSource> pyramid;
    pyramid->SetResolution(4);
    pyramid->SetHeight(size);
    pyramid->SetRadius(size * 0.6);
    const glm::vec3 centre = eye_ + dir * (size * 0.5f);
    pyramid->SetCenter(centre.x, centre.y, centre.z);
    pyramid->SetDirection(-dir.x, -dir.y, -dir.z);  // apex at the eye
    vtkNew<vtkSphereSource> ball;
    ball->SetCenter(eye_.x, eye_.y, eye_.z);
    ball->SetRadius(size * 0.15);
    for (vtkAlgorithm* source : {static_cast<vtkAlgorithm*>(pyramid), static_cast<vtkAlgorithm*>(ball)}) {
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputConnection(source->GetOutputPort());
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        actor->PickableOff();
        actor->GetProperty()->SetColor(1.0, 0.2, 0.9);
        actor->GetProperty()->SetOpacity(source == static_cast<vtkAlgorithm*>(pyramid) ? 0.6 : 1.0);
        ren->AddActor(actor);
        camera_actors_.push_back(actor);
    }
}

ViewLegend CascadeView::legend() const {
    ViewLegend l;
    // The colour map's ramp from 0 to the largest value shown.
    auto set_ramp = [&](std::string label) {
        l.ramp_label = std::move(label);
        auto f = colour_map(settings_.colour_map, 1.0);
        for (int i = 0; i < 5; ++i) {
            double rgb[3];
            f->GetColor(i / 4.0, rgb);
            l.ramp.push_back({rgb[0], rgb[1], rgb[2]});
        }
        l.ramp_min = 0.0;
        l.ramp_max = value_max_;
    };
    if (particles_) {
        if (!particles_->empty) {
            set_ramp("particle extinction, 1/m");
            if (settings_.show_bounds) l.entries.push_back({"particle volume box", kParticleBoxColour});
        }
        char note[200];
        if (particles_->empty)
            std::snprintf(note, sizeof note, "particle volume: no particles this frame");
        else
            std::snprintf(note, sizeof note, "particle volume of %u particles: %d of %d^3 voxels above %.3g 1/m, %.3g to %.3g 1/m",
                          particles_->particles, drawn_voxels_, particles_->resolution, double(settings_.particle_threshold),
                          drawn_min_, drawn_max_);
        l.note = note;
    } else if (volume_) {
        set_ramp(volume_->texture + " " + voxel_component_name(settings_.component) + (settings_.all_levels ? ", every level" : ""));
        if (settings_.show_bounds)
            for (int level = 0; level < volume_->level_count(); ++level) {
                if (!volume_->levels[size_t(level)].filled) continue;
                LegendEntry e;
                e.label = "level " + std::to_string(level) + " box";
                level_colour(level, e.rgb.data());
                l.entries.push_back(e);
            }
        if (settings_.show_bounds) l.entries.push_back({"updated this frame", {1, 1, 1}});
    }
    if (!camera_actors_.empty()) l.entries.push_back({"camera", {1.0, 0.2, 0.9}});  // drawn (not with no voxels to size it)
    if (settings_.show_mesh) l.entries.push_back({"scene (its albedo, faint)", {0.7, 0.7, 0.7}});
    // Why it shows this texture, while it shows the one it opened on.
    if (volume_ && opening_.chosen >= 0 && opening_.measures[size_t(opening_.chosen)].texture == volume_->texture)
        l.note = opening_.reason;
    return l;
}

double CascadeView::voxel_coverage() {
    std::vector<vtkProp*> props(cubes_.begin(), cubes_.end());
    return props.empty() ? 0.0 : coverage_of(props);
}

void CascadeView::set_settings(const CascadeViewSettings& settings) {
    settings_ = settings;
    rebuild();
}

void CascadeView::reset_camera() {
    View::reset_camera();
    if (!volume_ || settings_.level >= volume_->level_count()) return;
    // Frame the shown level's drawn voxels and the camera, not the whole (mostly empty) box.
    const CascadeLevelBounds& b = volume_->levels[size_t(settings_.level)];
    const double extent = b.voxel * volume_->resolution;
    double bounds[6] = {b.min.x, b.min.x + extent, b.min.y, b.min.y + extent, b.min.z, b.min.z + extent};
    vtkSmartPointer<vtkImageData> image = make_level_image(*volume_, settings_.level, settings_.slot, settings_.component);
    double drawn[6];
    std::vector<glm::vec3> points;
    if (drawn_bounds(image, shown_threshold(), drawn) > 0) {
        std::copy(drawn, drawn + 6, bounds);
        // The camera too when it is near the voxels (within half their extent): a camera far
        // outside them (the Cornell box's, in front of the room) would shrink them to a corner.
        double size = 0.0;
        for (int a = 0; a < 3; ++a) size = std::max(size, drawn[a * 2 + 1] - drawn[a * 2]);
        bool near = has_camera_ && settings_.show_camera;
        for (int a = 0; a < 3 && near; ++a)
            near = eye_[a] >= drawn[a * 2] - 0.5 * size && eye_[a] <= drawn[a * 2 + 1] + 0.5 * size;
        if (near) points.push_back(eye_);
    }
    // Every drawn voxel's corners (their box's corners for very many voxels, or for none): the
    // tightest fit of what is drawn, not of a box around it (one thin column would widen that).
    const int r = volume_->resolution;
    if (drawn_voxels_ > 0 && drawn_voxels_ <= 20000 && !settings_.all_levels) {
        for (int k = 0; k < r; ++k)
            for (int j = 0; j < r; ++j)
                for (int i = 0; i < r; ++i) {
                    if (voxel_value(*volume_, settings_.level, settings_.slot, i, j, k, settings_.component) <= shown_threshold())
                        continue;
                    for (int corner = 0; corner < 8; ++corner)
                        points.push_back(b.min + glm::vec3(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1)) * b.voxel);
                }
    } else {
        for (int corner = 0; corner < 8; ++corner)
            points.push_back(glm::vec3(bounds[(corner & 1) ? 1 : 0], bounds[(corner & 2) ? 3 : 2], bounds[(corner & 4) ? 5 : 4]));
    }
    // From the side the render camera looks from (+z without one), 35 degrees round it and 30 up:
    // the scene as the viewport shows it, its voxels reading as boxes, not squares. The same on
    // every reset whatever the view's camera was; as close as keeps every corner in the image.
    glm::vec3 back = has_camera_ ? eye_ - target_ : glm::vec3(0.0f, 0.0f, 1.0f);
    back.y = 0.0f;
    back = glm::length(back) > 1e-6f ? glm::normalize(back) : glm::vec3(0.0f, 0.0f, 1.0f);
    const float azimuth = glm::radians(35.0f), elevation = glm::radians(30.0f);
    const glm::vec3 side(back.z, 0.0f, -back.x);  // back turned 90 degrees about +y
    const glm::vec3 round = back * std::cos(azimuth) + side * std::sin(azimuth);
    const glm::vec3 from = round * std::cos(elevation) + glm::vec3(0.0f, std::sin(elevation), 0.0f);
    frame_points(points, from, glm::vec3(0.0f, 1.0f, 0.0f), 0.04f);
}

void CascadeView::rebuild() {
    vtkRenderer* ren = renderer();
    for (auto& c : cubes_) ren->RemoveActor(c);
    if (volume_prop_) ren->RemoveVolume(volume_prop_);
    cubes_.clear();
    volume_prop_ = nullptr;
    drawn_voxels_ = 0;
    drawn_min_ = drawn_max_ = 0.0;
    show_scene_mesh(settings_.show_mesh);
    if (!volume_ || volume_->level_count() == 0) {  // nothing (or an empty particle volume): no voxels, no boxes
        rebuild_camera();
        rebuild_bounds();
        return;
    }
    const CascadeViewSettings& s = settings_;
    const float cut = shown_threshold();  // voxels at or below are not drawn
    const bool every_level = s.all_levels && !s.as_volume;

    // The levels drawn: the chosen one, or all filled ones, each without the part a finer
    // filled level covers (nested, as the clipmap is: where a finer level exists it is the one used).
    std::vector<std::pair<int, vtkSmartPointer<vtkImageData>>> images;
    value_max_ = 1e-6;
    for (int l = 0; l < volume_->level_count(); ++l) {
        if (every_level ? !volume_->levels[size_t(l)].filled : l != s.level) continue;
        vtkSmartPointer<vtkImageData> image = make_level_image(*volume_, l, s.slot, s.component);
        if (every_level && l > 0) {
            int finer = -1;
            for (int f = l - 1; f >= 0 && finer < 0; --f)
                if (volume_->levels[size_t(f)].filled) finer = f;
            if (finer >= 0) {
                const CascadeLevelBounds &b = volume_->levels[size_t(l)], &fb = volume_->levels[size_t(finer)];
                const glm::vec3 flo = fb.min, fhi = fb.min + fb.voxel * float(volume_->resolution);
                vtkDataArray* values = image->GetCellData()->GetScalars();
                const int r = volume_->resolution;
                for (int k = 0; k < r; ++k)
                    for (int j = 0; j < r; ++j)
                        for (int i = 0; i < r; ++i) {
                            const glm::vec3 c = b.min + (glm::vec3(i, j, k) + 0.5f) * b.voxel;
                            if (glm::all(glm::greaterThan(c, flo)) && glm::all(glm::lessThan(c, fhi)))
                                values->SetTuple1((vtkIdType(k) * r + j) * r + i, 0.0);
                        }
            }
        }
        double range[2];
        image->GetCellData()->GetScalars()->GetRange(range);
        value_max_ = std::max(value_max_, range[1]);
        double unused[6];
        drawn_voxels_ += drawn_bounds(image, cut, unused);
        vtkDataArray* values = image->GetCellData()->GetScalars();
        for (vtkIdType c = 0; c < values->GetNumberOfTuples(); ++c) {
            const double x = values->GetTuple1(c);
            if (x <= cut) continue;
            const bool first = drawn_min_ == 0.0 && drawn_max_ == 0.0;
            drawn_min_ = first ? x : std::min(drawn_min_, x);
            drawn_max_ = first ? x : std::max(drawn_max_, x);
        }
        images.push_back({l, image});
    }
    auto colours = colour_map(s.colour_map, value_max_);
    legend_->SetLookupTable(colours);
    legend_->SetTitle(particles_ ? "particle\nextinction\n1/m"
                                 : (volume_->texture + "\n" + voxel_component_name(s.component)).c_str());

    for (auto& [level, image] : images) {
        vtkNew<vtkExtractVOI> slab;
        if (s.slice) {
            int voi[6] = {0, volume_->resolution, 0, volume_->resolution, 0, volume_->resolution};
            const int k = std::clamp(s.slice_index, 0, volume_->resolution - 1);
            voi[s.slice_axis * 2] = k;
            voi[s.slice_axis * 2 + 1] = k + 1;
            slab->SetInputData(image);
            slab->SetVOI(voi);
        }
        if (s.as_volume) {
            vtkNew<vtkCellDataToPointData> to_points;
            if (s.slice) to_points->SetInputConnection(slab->GetOutputPort());
            else to_points->SetInputData(image);
            vtkNew<vtkSmartVolumeMapper> mapper;
            mapper->SetInputConnection(to_points->GetOutputPort());
            vtkNew<vtkPiecewiseFunction> opacity;
            opacity->AddPoint(0.0, 0.0);
            opacity->AddPoint(std::min<double>(cut, value_max_ * 0.999), 0.0);
            opacity->AddPoint(value_max_, 0.8);
            vtkNew<vtkVolumeProperty> property;
            property->SetColor(colours);
            property->SetScalarOpacity(opacity);
            property->SetInterpolationTypeToLinear();
            volume_prop_ = vtkSmartPointer<vtkVolume>::New();
            volume_prop_->SetMapper(mapper);
            volume_prop_->SetProperty(property);
            ren->AddVolume(volume_prop_);
        } else {
            vtkNew<vtkThreshold> threshold;
            if (s.slice) threshold->SetInputConnection(slab->GetOutputPort());
            else threshold->SetInputData(image);
            threshold->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "value");
            threshold->SetThresholdFunction(vtkThreshold::THRESHOLD_BETWEEN);
            threshold->SetLowerThreshold(std::nextafter(double(cut), 1e30));
            threshold->SetUpperThreshold(1e30);
            vtkNew<vtkDataSetMapper> mapper;
            mapper->SetInputConnection(threshold->GetOutputPort());
            mapper->SetLookupTable(colours);
            mapper->SetScalarModeToUseCellData();
            mapper->SetScalarRange(0.0, value_max_);
            auto cubes = vtkSmartPointer<vtkActor>::New();
            cubes->SetMapper(mapper);
            cubes->GetProperty()->EdgeVisibilityOn();  // voxel edges: count voxels, see their size
            cubes->GetProperty()->SetEdgeColor(0.1, 0.1, 0.1);
            ren->AddActor(cubes);
            cubes_.push_back(cubes);
        }
    }

    rebuild_camera();
    rebuild_bounds();
    if (!camera_set_) {
        reset_camera();
        camera_set_ = true;
    }
    ren->ResetCameraClippingRange();
}

void CascadeView::set_level_bounds(std::vector<CascadeLevelBounds> levels, std::vector<int> updated) {
    live_levels_ = std::move(levels);
    live_updated_ = std::move(updated);
    rebuild_bounds();
}

void CascadeView::rebuild_bounds() {
    vtkRenderer* ren = renderer();
    for (auto& a : bounds_) ren->RemoveActor(a);
    bounds_.clear();
    if (!settings_.show_bounds) return;
    if (particles_) {  // the particle volume's own box (the cascades' levels are another grid)
        if (!volume_ || volume_->level_count() == 0) return;
        const CascadeLevelBounds& b = volume_->levels.front();
        const double e = b.voxel * volume_->resolution;
        vtkNew<vtkOutlineSource> outline;
        outline->SetBounds(b.min.x, b.min.x + e, b.min.y, b.min.y + e, b.min.z, b.min.z + e);
        auto actor = make_actor(nullptr, outline->GetOutputPort(), kParticleBoxColour, 1.0);
        actor->GetProperty()->SetLineWidth(2.5f);
        ren->AddActor(actor);
        bounds_.push_back(actor);
        return;
    }
    // The latest frame's placement when the GUI hands one in, else the snapshot's.
    const bool live = !live_levels_.empty();
    const std::vector<CascadeLevelBounds>* levels = live ? &live_levels_ : volume_ ? &volume_->levels : nullptr;
    const std::vector<int>* updated = live ? &live_updated_ : volume_ ? &volume_->updated_levels : nullptr;
    const int r = volume_ ? volume_->resolution : 0;
    if (!levels || r == 0) return;
    for (int l = 0; l < int(levels->size()); ++l) {
        const CascadeLevelBounds& b = (*levels)[size_t(l)];
        if (!b.filled) continue;
        const double e = b.voxel * r;
        vtkNew<vtkOutlineSource> outline;
        outline->SetBounds(b.min.x, b.min.x + e, b.min.y, b.min.y + e, b.min.z, b.min.z + e);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputConnection(outline->GetOutputPort());
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        actor->PickableOff();
        // The level(s) the frame updated flash white and thick.
        const bool flash = std::find(updated->begin(), updated->end(), l) != updated->end();
        double rgb[3] = {1, 1, 1};
        if (!flash) level_colour(l, rgb);
        actor->GetProperty()->SetColor(rgb);
        actor->GetProperty()->SetLineWidth(flash ? 4.0f : (l == settings_.level ? 2.5f : 1.0f));
        ren->AddActor(actor);
        bounds_.push_back(actor);
    }
}

std::optional<PickedVoxel> CascadeView::pick(int x, int y) {
    if (!volume_ || settings_.as_volume) return std::nullopt;  // volumes have no surface to pick
    double world[3], normal[3];
    if (!pick_world(x, y, world, normal)) return std::nullopt;
    // The level drawn there: the chosen one, or with every level shown the finest filled level
    // holding the point (the coarser ones are cut away where it is).
    for (int l = 0; l < volume_->level_count(); ++l) {
        if (settings_.all_levels ? !volume_->levels[size_t(l)].filled : l != settings_.level) continue;
        const CascadeLevelBounds& b = volume_->levels[size_t(l)];
        // The pick lands on a cube's face: step a tenth of a voxel into the cube.
        const glm::vec3 inside =
            glm::vec3(world[0], world[1], world[2]) - 0.1f * b.voxel * glm::vec3(normal[0], normal[1], normal[2]);
        auto v = voxel_at(b, volume_->resolution, inside);
        if (!v) continue;
        PickedVoxel p;
        p.level = l;
        p.voxel = *v;
        p.centre = b.min + (glm::vec3(*v) + 0.5f) * b.voxel;
        p.values = voxel_values(*volume_, l, *v);
        return p;
    }
    return std::nullopt;
}

}  // namespace cs
