#include "views/cone_view.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkConeSource.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3D.h>
#include <vtkIntArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <algorithm>
#include <set>

namespace cs {

std::vector<ConeGlyph> cone_glyphs(const PixelCones& pc) {
    std::vector<ConeGlyph> out;
    if (!pc.hit) return out;
    for (const ConeFootprint& c : pc.cones) {
        ConeGlyph g;
        g.direction = c.direction;
        g.apex = pc.origin;
        g.axis = c.axis;
        g.traced = c.weight > 0.0f;
        // Untraced cones have no split of their own: draw them as long as the traced ones.
        float length = c.split_distance;
        if (!g.traced)
            for (const ConeFootprint& o : pc.cones) length = std::max(length, o.split_distance);
        g.length = length;
        g.radius = length * c.tan_half;
        out.push_back(g);
    }
    return out;
}

vtkSmartPointer<vtkPolyData> make_cone_samples(const PixelCones& pc, bool with_far) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> diameter;
    diameter->SetName("diameter");
    vtkNew<vtkIntArray> level, direction, far;
    level->SetName("level");
    direction->SetName("direction");
    far->SetName("far");
    if (pc.hit)
        for (const ConeFootprint& c : pc.cones)
            for (const ConeSample& s : c.samples) {
                if (s.far && !with_far) continue;
                points->InsertNextPoint(s.position.x, s.position.y, s.position.z);
                diameter->InsertNextValue(s.diameter);
                level->InsertNextValue(s.level);
                direction->InsertNextValue(c.direction);
                far->InsertNextValue(s.far ? 1 : 0);
            }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->GetPointData()->AddArray(diameter);
    poly->GetPointData()->AddArray(level);
    poly->GetPointData()->AddArray(direction);
    poly->GetPointData()->AddArray(far);
    return poly;
}

ConeView::ConeView() = default;
ConeView::~ConeView() = default;

void ConeView::set_cones(const PixelCones& cones, const CascadePlacement& placement) {
    cones_ = cones;
    placement_ = placement;
    rebuild();
    reset_camera();
}

void ConeView::show_far(bool show) {
    show_far_ = show;
    rebuild();
}

void ConeView::highlight(int direction) {
    highlight_ = direction;
    rebuild();
}

void ConeView::reset_camera() {
    View::reset_camera();
    if (!cones_.hit) return;
    // Frame the near parts around the origin, whatever the far samples reach.
    float reach = 0.0f;
    for (const ConeGlyph& g : cone_glyphs(cones_)) reach = std::max(reach, g.length);
    const glm::vec3 o = cones_.origin;
    renderer()->ResetCamera(o.x - reach, o.x + reach, o.y - reach, o.y + reach, o.z - reach, o.z + reach);
}

void ConeView::rebuild() {
    vtkRenderer* ren = renderer();
    for (auto& a : actors_) ren->RemoveActor(a);
    actors_.clear();
    auto add = [&](vtkAlgorithmOutput* port, const double rgb[3], double opacity) {
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputConnection(port);
        mapper->ScalarVisibilityOff();
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
        actor->GetProperty()->SetOpacity(opacity);
        ren->AddActor(actor);
        actors_.push_back(actor);
        return actor;
    };
    if (!cones_.hit) return;

    for (const ConeGlyph& g : cone_glyphs(cones_)) {
        const bool focus = highlight_ < 0 || highlight_ == g.direction;
        vtkNew<vtkConeSource> cone;
        cone->SetResolution(32);
        cone->CappingOff();
        cone->SetHeight(g.length);
        cone->SetRadius(g.radius);
        // vtkConeSource puts its apex at centre + direction * height / 2: point it back at the origin.
        const glm::vec3 centre = g.apex + g.axis * (g.length * 0.5f);
        cone->SetCenter(centre.x, centre.y, centre.z);
        cone->SetDirection(-g.axis.x, -g.axis.y, -g.axis.z);
        const double colour[3] = {0.75, 0.8, 0.9};
        add(cone->GetOutputPort(), colour, !g.traced ? 0.05 : focus ? 0.3 : 0.08);
        if (!g.traced) continue;
        // The near/far split: a ring across the cone where the far-cone texture takes over.
        vtkNew<vtkRegularPolygonSource> ring;
        ring->SetNumberOfSides(32);
        ring->GeneratePolygonOff();
        ring->SetCenter(g.apex.x + g.axis.x * g.length, g.apex.y + g.axis.y * g.length, g.apex.z + g.axis.z * g.length);
        ring->SetNormal(g.axis.x, g.axis.y, g.axis.z);
        ring->SetRadius(g.radius);
        const double white[3] = {1, 1, 1};
        add(ring->GetOutputPort(), white, focus ? 1.0 : 0.3);
    }

    // One glyph pass per level: each level's spheres in its colour.
    vtkSmartPointer<vtkPolyData> samples = make_cone_samples(cones_, show_far_);
    std::set<int> levels_used;
    for (const ConeFootprint& c : cones_.cones)
        for (const ConeSample& s : c.samples)
            if ((!s.far || show_far_) && (highlight_ < 0 || highlight_ == c.direction)) levels_used.insert(s.level);
    for (int l : levels_used) {
        vtkNew<vtkPoints> pts;
        vtkNew<vtkFloatArray> scale;
        scale->SetName("diameter");
        auto* level = vtkIntArray::SafeDownCast(samples->GetPointData()->GetArray("level"));
        auto* dir = vtkIntArray::SafeDownCast(samples->GetPointData()->GetArray("direction"));
        auto* diam = vtkFloatArray::SafeDownCast(samples->GetPointData()->GetArray("diameter"));
        for (vtkIdType i = 0; i < samples->GetNumberOfPoints(); ++i) {
            if (level->GetValue(i) != l || (highlight_ >= 0 && dir->GetValue(i) != highlight_)) continue;
            pts->InsertNextPoint(samples->GetPoint(i));
            scale->InsertNextValue(diam->GetValue(i));
        }
        vtkNew<vtkPolyData> subset;
        subset->SetPoints(pts);
        subset->GetPointData()->SetScalars(scale);
        vtkNew<vtkSphereSource> sphere;
        sphere->SetRadius(0.5);  // unit diameter, scaled by each sample's footprint
        sphere->SetThetaResolution(12);
        sphere->SetPhiResolution(8);
        vtkNew<vtkGlyph3D> glyphs;
        glyphs->SetInputData(subset);
        glyphs->SetSourceConnection(sphere->GetOutputPort());
        glyphs->SetScaleModeToScaleByScalar();
        glyphs->SetScaleFactor(1.0);
        glyphs->OrientOff();
        double rgb[3];
        level_colour(l, rgb);
        add(glyphs->GetOutputPort(), rgb, 0.45);  // see the cone axes and rings through them
        // That level's box, for where the cone switched level.
        if (l < placement_.count) {
            vtkNew<vtkOutlineSource> outline;
            const glm::vec3 lo = placement_.level_min(l), hi = placement_.level_max(l);
            outline->SetBounds(lo.x, hi.x, lo.y, hi.y, lo.z, hi.z);
            add(outline->GetOutputPort(), rgb, 1.0)->PickableOff();
        }
    }
    // The surface normal at the pixel.
    vtkNew<vtkConeSource> arrow;
    const float voxel = placement_.voxel[size_t(std::max(cones_.start_level, 0))];
    arrow->SetHeight(voxel);
    arrow->SetRadius(voxel * 0.15);
    const glm::vec3 tip = cones_.position + cones_.normal * (voxel * 0.5f);
    arrow->SetCenter(tip.x, tip.y, tip.z);
    arrow->SetDirection(cones_.normal.x, cones_.normal.y, cones_.normal.z);
    const double magenta[3] = {1.0, 0.2, 0.9};
    add(arrow->GetOutputPort(), magenta, 1.0);
}

}  // namespace cs
