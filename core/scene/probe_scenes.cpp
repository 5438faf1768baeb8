// Probe scenes ("probe:NAME"): small scenes whose light has an exact answer, so the reference
// path tracer and ConeScope can both be measured against it; and the courtyard, measured per
// region against the reference.
#include "core/scene/probe_scenes.h"

#include <array>
#include <cmath>
#include <cstdlib>

namespace cs {

namespace {

constexpr float kPi = 3.14159265358979f;

uint32_t add_material(Scene& s, const std::string& name, glm::vec3 albedo, glm::vec3 emission = glm::vec3(0.0f)) {
    s.materials.push_back({name, albedo, emission});
    return uint32_t(s.materials.size() - 1);
}

// Adds the quad a, b, c, d (counter-clockwise seen from its normal side) as two triangles.
void add_quad(Mesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, uint32_t material) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    const uint32_t base = uint32_t(m.vertices.size());
    for (const glm::vec3& p : {a, b, c, d}) m.vertices.push_back({p, n, material});
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// An axis-aligned box, faces pointing out.
void add_box(Mesh& m, glm::vec3 lo, glm::vec3 hi, uint32_t material) {
    const glm::vec3 p[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    add_quad(m, p[4], p[5], p[6], p[7], material);  // +z
    add_quad(m, p[1], p[0], p[3], p[2], material);  // -z
    add_quad(m, p[5], p[1], p[2], p[6], material);  // +x
    add_quad(m, p[0], p[4], p[7], p[3], material);  // -x
    add_quad(m, p[3], p[7], p[6], p[2], material);  // +y
    add_quad(m, p[0], p[1], p[5], p[4], material);  // -y
}

// A white (albedo 1) 40 m x 40 m floor at y = 0, facing up; the camera looks at the origin from
// 2.9 m away, 1.5 m up, so the image centre is the floor point the exact answer is for.
Scene floor_scene(const std::string& name) {
    Scene s;
    s.name = name;
    const uint32_t white = add_material(s, "white floor", glm::vec3(1.0f));
    Mesh floor;
    floor.name = "floor";
    const float h = 20.0f;
    add_quad(floor, {-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}, white);
    s.meshes.push_back(std::move(floor));
    s.sun.irradiance = glm::vec3(0.0f);
    s.sky.radiance = glm::vec3(0.0f);
    s.camera.eye = {0.0f, 1.5f, 2.5f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.fov_y_deg = 60.0f;
    s.camera.near_m = 0.05f;
    s.camera.far_m = 200.0f;
    return s;
}

// Point-to-rectangle form factor for a rectangle X x Y (in units of the height) parallel to the
// receiver with one corner straight above it (Howell's catalogue, configuration B-3).
double corner_form_factor(double x, double y) {
    const double a = std::sqrt(1.0 + x * x), b = std::sqrt(1.0 + y * y);
    return (x / a * std::atan(y / a) + y / b * std::atan(x / b)) / (2.0 * 3.14159265358979323846);
}

// The courtyard (issue 12's enclosed space with sun and sky): an open court of 12 x 12 m, x and
// z from -6 to 6, floor at y = 0. On its north (+z) and south (-z) sides an arcade: a covered
// walkway 3 m deep under a roof slab whose underside is 4 m up, carried by a front of piers
// with four arch-like openings (2.4 m wide, 3 m high, corners stepped in by 0.4 m) toward the
// court; its back wall is closed. East (+x) a 10 m building wall, west a wall as high as the
// roofs; the two close the walkways' ends. Every wall, pier front, roof and the floor slab is
// 0.8 m thick (two level-0 voxels of 0.4 m): leaks through thin walls are the sealed boxes'
// question, not this one's. The sun, 62 degrees high, comes from the east and 30 degrees
// south of it: the east building and the south arcade shade an L of the floor (about 45 %),
// the rest is in sun, and it never reaches the walkways' back walls.
Scene courtyard_scene(const std::string& name) {
    Scene s;
    s.name = name;
    const uint32_t white = add_material(s, "courtyard", glm::vec3(0.75f));
    Mesh m;
    m.name = "courtyard";
    const float court = 6.0f, t = 0.8f, walkway = 3.0f;
    const float roof_y = 4.0f, spandrel_y = 3.0f, step = 0.4f;
    const float z_front = court + t, z_back = z_front + walkway, z_out = z_back + t;  // 6.8, 9.8, 10.6
    add_box(m, {-court - t, -t, -z_out}, {court + t, 0.0f, z_out}, white);              // floor slab
    add_box(m, {court, 0.0f, -z_out}, {court + t, 10.0f, z_out}, white);                // east building wall
    add_box(m, {-court - t, 0.0f, -z_out}, {-court, roof_y + t, z_out}, white);        // west wall
    for (const float side : {1.0f, -1.0f}) {  // the north (+z) and south (-z) arcades
        // Boxes given by their z extent on the north side, mirrored for the south.
        auto box = [&](float x0, float y0, float z0, float x1, float y1, float z1) {
            if (side > 0) add_box(m, {x0, y0, z0}, {x1, y1, z1}, white);
            else add_box(m, {x0, y0, -z1}, {x1, y1, -z0}, white);
        };
        box(-court, 0.0f, z_back, court, roof_y, z_out);                // back wall
        box(-court, roof_y, court, court, roof_y + t, z_out);          // roof slab
        box(-court, spandrel_y, court, court, roof_y, z_front);        // front above the arches
        const float piers[3] = {-3.6f, -0.4f, 2.8f};                    // west edges, 0.8 m wide
        for (const float x : piers) box(x, 0.0f, court, x + t, spandrel_y, z_front);
        const float openings[4][2] = {{-court, -3.6f}, {-2.8f, -0.4f}, {0.4f, 2.8f}, {3.6f, court}};
        for (const auto& o : openings) {  // the stepped corners that make the openings arch-like
            box(o[0], spandrel_y - step, court, o[0] + step, spandrel_y, z_front);
            box(o[1] - step, spandrel_y - step, court, o[1], spandrel_y, z_front);
        }
    }
    s.meshes.push_back(std::move(m));
    const float elevation = glm::radians(62.0f), azimuth = glm::radians(30.0f);  // from +x towards -z
    s.sun.direction = glm::normalize(glm::vec3(std::cos(elevation) * std::cos(azimuth), std::sin(elevation),
                                               -std::cos(elevation) * std::sin(azimuth)));
    s.sun.irradiance = glm::vec3(3.0f);
    s.sky.radiance = glm::vec3(0.5f);
    // Standing in the east building's shadow, looking north at the north arcade: the shadowed
    // floor in front and to the left (east), the sunlit floor to the right (west), the
    // walkway's back wall through the arches.
    s.camera.eye = {3.0f, 1.7f, -4.5f};
    s.camera.target = {-0.5f, 0.9f, 7.0f};
    s.camera.fov_y_deg = 70.0f;
    s.camera.near_m = 0.05f;
    s.camera.far_m = 100.0f;
    return s;
}

}  // namespace

std::vector<std::string> probe_scene_names() {
    return {"probe:sun", "probe:sky", "probe:area-light", "probe:point-light", "probe:furnace",
            "probe:sealed-box-0.5", "probe:sealed-box-1", "probe:sealed-box-2", "probe:sealed-box-4",
            "probe:courtyard"};
}

double area_light_probe_exact_radiance() {
    // A centred 1 x 1 m square at 2 m: four corner rectangles of 0.5 x 0.5 m, X = Y = 0.25.
    // Floor radiance = albedo (1) * L_emit (10) * form factor.
    return 10.0 * 4.0 * corner_form_factor(0.25, 0.25);
}

Result<ProbeScene> make_probe_scene(const std::string& name) {
    ProbeScene probe;
    Scene& s = probe.scene;
    if (name == "probe:sun") {
        s = floor_scene(name);
        s.sun.direction = {0.0f, 1.0f, 0.0f};
        s.sun.irradiance = glm::vec3(3.0f);
        probe.exact_radiance = 3.0 / 3.14159265358979323846;
        probe.exact_formula = "albedo 1 * E_sun 3 / pi (sun straight above)";
    } else if (name == "probe:sky") {
        s = floor_scene(name);
        s.sky.radiance = glm::vec3(1.0f);
        probe.exact_radiance = 1.0;
        probe.exact_formula = "albedo 1 * (pi * L_sky 1) / pi (open plane under a uniform sky)";
    } else if (name == "probe:area-light") {
        s = floor_scene(name);
        // A black 1 x 1 m square of radiance 10, 2 m up, emitting downwards only (black, so the
        // light the floor sends back up adds nothing).
        const uint32_t emitter = add_material(s, "emitter", glm::vec3(0.0f), glm::vec3(10.0f));
        Mesh light;
        light.name = "area-light";
        add_quad(light, {-0.5f, 2, -0.5f}, {0.5f, 2, -0.5f}, {0.5f, 2, 0.5f}, {-0.5f, 2, 0.5f}, emitter);
        s.meshes.push_back(std::move(light));
        probe.exact_radiance = area_light_probe_exact_radiance();
        probe.exact_formula = "L_emit 10 * point-to-square form factor (1 x 1 m at 2 m, centred)";
    } else if (name == "probe:point-light") {
        s = floor_scene(name);
        s.point_lights.push_back({{0.0f, 2.0f, 0.0f}, glm::vec3(10.0f), 0.05f});
        probe.exact_radiance = 10.0 / 4.0 / 3.14159265358979323846;
        probe.exact_formula = "albedo 1 * (I 10 / h^2 4) / pi (point light 2 m straight above)";
    } else if (name == "probe:furnace") {
        // A closed sphere of radius 2 m, inner faces of albedo 0.5 emitting 1: radiance 1 / (1 - 0.5).
        s.name = name;
        const uint32_t wall = add_material(s, "furnace wall", glm::vec3(0.5f), glm::vec3(1.0f));
        Mesh sphere;
        sphere.name = "furnace";
        const uint32_t seg = 48, rings = 24;
        const float r = 2.0f;
        for (uint32_t i = 0; i <= rings; ++i) {
            const float lat = kPi * float(i) / float(rings) - kPi / 2;
            for (uint32_t j = 0; j <= seg; ++j) {
                const float lon = 2 * kPi * float(j) / float(seg);
                const glm::vec3 d{std::cos(lat) * std::cos(lon), std::sin(lat), std::cos(lat) * std::sin(lon)};
                sphere.vertices.push_back({d * r, -d, wall});  // normals point in
            }
        }
        // Flat facets (each triangle its own vertices, normal the face's, pointing in): with
        // smooth normals the hemisphere about the shading normal would lose a sliver of the
        // enclosure behind the facet, and the answer would not be exactly E / (1 - a).
        Mesh facets;
        facets.name = "furnace";
        for (uint32_t i = 0; i < rings; ++i)
            for (uint32_t j = 0; j < seg; ++j) {
                const uint32_t a = i * (seg + 1) + j, b = a + 1, c = a + seg + 1, d = c + 1;
                for (const auto& tri : {std::array<uint32_t, 3>{a, b, c}, std::array<uint32_t, 3>{b, d, c}}) {
                    const glm::vec3 p0 = sphere.vertices[tri[0]].position, p1 = sphere.vertices[tri[1]].position,
                                    p2 = sphere.vertices[tri[2]].position;
                    const glm::vec3 cr = glm::cross(p1 - p0, p2 - p0);
                    if (glm::length(cr) < 1e-9f) continue;  // degenerate at the poles
                    glm::vec3 n = glm::normalize(cr);
                    if (glm::dot(n, p0 + p1 + p2) > 0.0f) n = -n;  // towards the centre
                    const uint32_t base = uint32_t(facets.vertices.size());
                    for (const glm::vec3& p : {p0, p1, p2}) facets.vertices.push_back({p, n, wall});
                    facets.indices.insert(facets.indices.end(), {base, base + 1, base + 2});
                }
            }
        s.meshes.push_back(std::move(facets));
        s.sun.irradiance = glm::vec3(0.0f);
        s.sky.radiance = glm::vec3(0.0f);
        s.camera.eye = {0.0f, 0.3f, 0.8f};
        s.camera.target = {0.13f, -0.25f, -1.0f};  // the centre ray meets a facet inside, not on an edge (where NEE is heavy-tailed)
        s.camera.fov_y_deg = 60.0f;
        s.camera.near_m = 0.05f;
        s.camera.far_m = 20.0f;
        probe.exact_radiance = 2.0;
        probe.exact_formula = "E 1 / (1 - albedo 0.5) (white furnace: a closed enclosure, uniform emission and albedo)";
    } else if (name.rfind("probe:sealed-box-", 0) == 0) {
        // A 4 x 3 x 4 m room sealed on all six sides by walls `voxels` level-0 voxels thick
        // (of the default 0.4 m cascades.voxel_size), sun and sky outside, no light inside:
        // every surface the camera sees inside has radiance 0.
        const std::string count = name.substr(std::string("probe:sealed-box-").size());
        char* end = nullptr;
        const double voxels = std::strtod(count.c_str(), &end);
        if (count.empty() || *end != '\0' || !(voxels >= 0.25 && voxels <= 8.0))
            return make_error(name + ": the wall thickness must be a number of voxels from 0.25 to 8 (e.g. probe:sealed-box-2)");
        s.name = name;
        const uint32_t white = add_material(s, "wall", glm::vec3(0.8f));
        const float t = float(voxels) * kDefaultVoxelSizeForProbes;
        Mesh walls;
        walls.name = "sealed-box";
        const glm::vec3 lo{-2.0f, 0.0f, -2.0f}, hi{2.0f, 3.0f, 2.0f};
        add_box(walls, {lo.x - t, lo.y - t, lo.z - t}, {hi.x + t, lo.y, hi.z + t}, white);  // floor slab
        add_box(walls, {lo.x - t, hi.y, lo.z - t}, {hi.x + t, hi.y + t, hi.z + t}, white);  // roof slab
        add_box(walls, {lo.x - t, lo.y, lo.z - t}, {lo.x, hi.y, hi.z + t}, white);          // -x wall
        add_box(walls, {hi.x, lo.y, lo.z - t}, {hi.x + t, hi.y, hi.z + t}, white);          // +x wall
        add_box(walls, {lo.x, lo.y, lo.z - t}, {hi.x, hi.y, lo.z}, white);                  // -z wall
        add_box(walls, {lo.x, lo.y, hi.z}, {hi.x, hi.y, hi.z + t}, white);                  // +z wall
        s.meshes.push_back(std::move(walls));
        s.sun.direction = glm::normalize(glm::vec3(0.4f, 0.8f, 0.3f));
        s.sun.irradiance = glm::vec3(3.0f);
        s.sky.radiance = glm::vec3(0.5f);
        s.camera.eye = {0.0f, 1.6f, 1.6f};
        s.camera.target = {0.0f, 1.0f, -2.0f};
        s.camera.fov_y_deg = 70.0f;
        s.camera.near_m = 0.05f;
        s.camera.far_m = 50.0f;
        probe.exact_radiance = 0.0;
        probe.exact_formula = "0 (no light reaches a sealed room)";
        probe.sealed_wall_voxels = voxels;
        // What an open, upward-facing surface outside receives: the leak is measured against it.
        probe.outside_irradiance = double(s.sun.irradiance.x) * double(s.sun.direction.y) +
                                   3.14159265358979323846 * double(s.sky.radiance.x);
    } else if (name == "probe:courtyard") {
        s = courtyard_scene(name);
        probe.exact_formula = "measured per region against the reference";
        probe.floor_height = 0.0f;
        // Issue 12's targets for the courtyard.
        probe.regions = {
            {"sunlit-floor", ProbeSurface::SunlitOpenFloor, 0.10, "the court's floor in the sun"},
            {"shadowed-floor", ProbeSurface::ShadowedOpenFloor, 0.25,
             "the court's floor in the shadow of the east building and the south arcade"},
            {"covered-walls", ProbeSurface::CoveredShadedWall, 0.25,
             "walls under the walkway roofs, out of the sun (the back walls, seen through the arches)"},
        };
    } else {
        std::string list;
        for (const auto& n : probe_scene_names()) list += (list.empty() ? "" : ", ") + n;
        return make_error(name + ": unknown probe scene (known: " + list + "; probe:sealed-box-N takes N from 0.25 to 8)");
    }
    if (auto v = validate_scene(s, name); !v) return v.error();
    return probe;
}

}  // namespace cs
