// Analytic probe scenes ("probe:NAME"): small scenes whose light has an exact answer, so the
// reference path tracer and ConeScope can both be measured against it (docs/quality.md).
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

}  // namespace

std::vector<std::string> probe_scene_names() {
    return {"probe:sun", "probe:sky", "probe:area-light", "probe:point-light", "probe:furnace",
            "probe:sealed-box-0.5", "probe:sealed-box-1", "probe:sealed-box-2", "probe:sealed-box-4"};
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
    } else {
        std::string list;
        for (const auto& n : probe_scene_names()) list += (list.empty() ? "" : ", ") + n;
        return make_error(name + ": unknown probe scene (known: " + list + "; probe:sealed-box-N takes N from 0.25 to 8)");
    }
    if (auto v = validate_scene(s, name); !v) return v.error();
    return probe;
}

}  // namespace cs
