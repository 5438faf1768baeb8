// The built-in "demo" scene: a small town on hills, in the spirit of The Tomorrow Children.
//
// Everything is generated from closed-form functions and a fixed integer hash (no rand(), no
// clock), so two calls give the same scene bit for bit. Layout (metres, +Y up):
//   - a 160 m x 160 m heightfield (1 m cells) from a few sines: a gentle valley for the town,
//     rising to hills at the rim; vertex normals from the heightfield's central differences.
//     Cells of the street (along x, |z| < 3) and of the town square (r < 12) are a separate
//     "street" mesh in cobble colour (same heights, so no overlap);
//   - 15 buildings: 10 on a ring (r = 24) around the square facing it, 5 on the hills
//     (r = 55); boxes with pitched or flat roofs, walls red / yellow / blue / white;
//   - 3 arches (two gates over the street at x = +-38, one on a hill) and 6 stepped walls;
//   - 4 street lamps around the square: a post, an emissive head and a warm point light;
//   - 3 walking capsule characters on closed paths that follow the terrain;
//   - 2 dynamic meshes: a floating block that bobs over the square and a cart that rolls
//     up and down the street;
//   - 4 particle emitters (P22): smoke rising from the roof of house-09, drifting with a light
//     wind, and dust kicked up at each walker's feet (the emitter follows the walker's path).
//     No chimney mesh: new geometry would change the layout-1 blob hash that the committed
//     sample capture samples/demo-orbit.capture replays against (tests/unit/capture_file_test).
// Params: the occlusion of the 16 cones by SSDO, the capsules and the dynamic meshes (P19-P21).
// Materials (for P24's specular): the cobbles of the street and square are polished stone
// (roughness 0.15, F0 0.04), the floating block and the lamp posts metal (metalness 1, roughness
// 0.3 and 0.4), slate roofs semi-gloss (0.5); plaster, stone, wood and red roofs rough (0.7 to
// 0.9, F0 0.04); grass, flat roofs and the lamp heads rough with no specular lobe; the lamp
// heads frosted glass for P23 (translucency 0.7).
#include "core/scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/scene/hash.h"

namespace cs {

namespace {

constexpr float kPi = 3.14159265358979323846f;

// ---- deterministic hash ----

// Uniform in [0, 1) from an item number and a salt naming what it is used for.
float hash01(uint32_t item, uint32_t salt) {
    const uint32_t h = hash_u32(item * 0x9e3779b9u ^ hash_u32(salt + 0x632be5abu));
    return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// ---- terrain ----

constexpr float kHalfSize = 80.0f;  // terrain spans [-80, 80] in x and z
constexpr int kCells = 160;         // 1 m cells

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

float terrain_height(float x, float z) {
    const float r = std::sqrt(x * x + z * z);
    const float hills = 4.0f * std::sin(0.045f * x + 0.7f) * std::cos(0.038f * z - 0.3f) +
                        2.2f * std::sin(0.083f * x + 0.061f * z + 1.9f) +
                        1.1f * std::sin(0.17f * z - 0.13f * x + 0.4f);
    // Flatter in the town (r < 18), full hills beyond r = 55, and a rim rising to the edges.
    const float town = 0.2f + 0.8f * smoothstep(18.0f, 55.0f, r);
    return 2.0f + hills * town + 7.0f * smoothstep(50.0f, 85.0f, r);
}

glm::vec3 terrain_normal(float x, float z) {
    const float e = 0.5f;
    const float dx = terrain_height(x + e, z) - terrain_height(x - e, z);
    const float dz = terrain_height(x, z + e) - terrain_height(x, z - e);
    return glm::normalize(glm::vec3(-dx, 2.0f * e, -dz));
}

glm::vec3 ground(float x, float z) { return {x, terrain_height(x, z), z}; }

// Lowest and highest terrain under a rotated rectangular footprint (sampled on a 5x5 grid).
void footprint_range(glm::vec2 centre, float half_w, float half_d, float yaw, float& lo, float& hi) {
    lo = 1e30f;
    hi = -1e30f;
    const float c = std::cos(yaw), s = std::sin(yaw);
    for (int i = 0; i <= 4; ++i) {
        for (int j = 0; j <= 4; ++j) {
            const float lx = half_w * (i / 2.0f - 1.0f), lz = half_d * (j / 2.0f - 1.0f);
            // rotate_y(yaw): x' = c x + s z, z' = -s x + c z
            const float h = terrain_height(centre.x + c * lx + s * lz, centre.y - s * lx + c * lz);
            lo = std::min(lo, h);
            hi = std::max(hi, h);
        }
    }
}

// ---- mesh building ----

struct Builder {
    Mesh mesh;
    explicit Builder(std::string name) { mesh.name = std::move(name); }

    void tri(glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material) {
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
        for (const glm::vec3& p : {a, b, c}) mesh.vertices.push_back({p, n, material});
        mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2});
    }
    // A planar quad, counter-clockwise seen from the side its normal points to.
    void quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, uint32_t material) {
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
        for (const glm::vec3& p : {a, b, c, d}) mesh.vertices.push_back({p, n, material});
        mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    // An oriented box: `axes` columns are its unit x, y, z axes in world space.
    void box(glm::vec3 centre, glm::vec3 half, const glm::mat3& axes, uint32_t material) {
        const glm::vec3 ax = axes[0] * half.x, ay = axes[1] * half.y, az = axes[2] * half.z;
        // (normal, u, v) with cross(u, v) = normal, so corners -u-v, +u-v, +u+v, -u+v are CCW.
        const glm::vec3 faces[6][3] = {{ax, ay, az},  {-ax, az, ay}, {ay, az, ax},
                                       {-ay, ax, az}, {az, ax, ay},  {-az, ay, ax}};
        for (const auto& f : faces) {
            const glm::vec3 c = centre + f[0];
            quad(c - f[1] - f[2], c + f[1] - f[2], c + f[1] + f[2], c - f[1] + f[2], material);
        }
    }
    void box(glm::vec3 centre, glm::vec3 half, float yaw, uint32_t material) {
        box(centre, half, glm::mat3(glm::rotate(glm::mat4(1.0f), yaw, glm::vec3(0, 1, 0))), material);
    }
    // An axis-aligned box from min to max corners.
    void aabox(glm::vec3 lo, glm::vec3 hi, uint32_t material) {
        box(0.5f * (lo + hi), 0.5f * (hi - lo), glm::mat3(1.0f), material);
    }
};

// The specular terms of a material: perceptual roughness, metalness, dielectric F0.
struct Gloss {
    float roughness = 0.9f, metalness = 0.0f, specular = 0.04f;
};
constexpr Gloss kRough{0.9f, 0.0f, 0.04f};
constexpr Gloss kMatte{0.9f, 0.0f, 0.0f};  // no specular lobe

struct Materials {
    std::vector<Material>& list;
    uint32_t add(const char* name, glm::vec3 albedo, Gloss gloss, glm::vec3 emission = glm::vec3(0.0f)) {
        Material m{name, albedo, emission};
        m.roughness = gloss.roughness, m.metalness = gloss.metalness, m.specular = gloss.specular;
        list.push_back(m);
        return static_cast<uint32_t>(list.size() - 1);
    }
};

std::string numbered(const char* prefix, int n) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s-%02d", prefix, n);
    return buf;
}

bool is_street_cell(float cx, float cz) {
    return (std::abs(cz) < 3.0f && std::abs(cx) < kHalfSize) || (cx * cx + cz * cz < 12.0f * 12.0f);
}

void add_terrain(Scene& scene, uint32_t grass, uint32_t cobble) {
    Builder terrain("terrain"), street("street");
    const int n = kCells + 1;
    std::vector<int> terrain_index(n * n, -1), street_index(n * n, -1);
    const float cell = 2.0f * kHalfSize / kCells;
    auto vertex = [&](Builder& b, std::vector<int>& map, int i, int j, uint32_t material) {
        int& slot = map[j * n + i];
        if (slot < 0) {
            const float x = -kHalfSize + i * cell, z = -kHalfSize + j * cell;
            slot = static_cast<int>(b.mesh.vertices.size());
            b.mesh.vertices.push_back({ground(x, z), terrain_normal(x, z), material});
        }
        return static_cast<uint32_t>(slot);
    };
    for (int j = 0; j < kCells; ++j) {
        for (int i = 0; i < kCells; ++i) {
            const float cx = -kHalfSize + (i + 0.5f) * cell, cz = -kHalfSize + (j + 0.5f) * cell;
            const bool in_street = is_street_cell(cx, cz);
            Builder& b = in_street ? street : terrain;
            std::vector<int>& map = in_street ? street_index : terrain_index;
            const uint32_t m = in_street ? cobble : grass;
            const uint32_t v00 = vertex(b, map, i, j, m), v10 = vertex(b, map, i + 1, j, m);
            const uint32_t v01 = vertex(b, map, i, j + 1, m), v11 = vertex(b, map, i + 1, j + 1, m);
            // Counter-clockwise seen from above (+Y).
            b.mesh.indices.insert(b.mesh.indices.end(), {v00, v01, v10, v10, v01, v11});
        }
    }
    scene.meshes.push_back(std::move(terrain.mesh));
    scene.meshes.push_back(std::move(street.mesh));
}

struct BuildingMaterials {
    uint32_t walls[4];  // red, yellow, blue, white
    uint32_t roof_red, roof_slate, roof_flat;
};

void add_building(Scene& scene, int number, glm::vec2 pos, const BuildingMaterials& mats) {
    const uint32_t id = static_cast<uint32_t>(number);
    const float w = 5.0f + 3.0f * hash01(id, 1);  // along local x (the ridge)
    const float d = 4.5f + 2.5f * hash01(id, 2);  // along local z (front faces the square)
    const int storeys = 1 + static_cast<int>(3.0f * hash01(id, 3));
    const bool pitched = hash01(id, 4) < 0.65f;
    const uint32_t wall = mats.walls[(id * 3u) % 4u];  // each colour on 3-4 houses, neighbours differ
    const float yaw = std::atan2(-pos.x, -pos.y);  // local +Z towards the town centre

    float lo, hi;
    footprint_range(pos, 0.5f * w, 0.5f * d, yaw, lo, hi);
    const float base = lo - 0.4f;  // sunk into the ground on the uphill side
    const float top = hi + 3.0f * storeys;

    Builder b(numbered("house", number));
    const glm::mat3 axes(glm::rotate(glm::mat4(1.0f), yaw, glm::vec3(0, 1, 0)));
    const glm::vec3 centre(pos.x, 0.5f * (base + top), pos.y);
    b.box(centre, glm::vec3(0.5f * w, 0.5f * (top - base), 0.5f * d), axes, wall);

    auto world = [&](float lx, float y, float lz) { return glm::vec3(pos.x, 0.0f, pos.y) + axes * glm::vec3(lx, 0.0f, lz) + glm::vec3(0.0f, y, 0.0f); };
    if (pitched) {
        // A closed prism with 0.4 m overhang and a ~35 degree pitch, ridge along local x.
        const float o = 0.4f, hw = 0.5f * w + o, hd = 0.5f * d + o;
        const float ridge = top + std::tan(glm::radians(35.0f)) * hd;
        const uint32_t roof = hash01(id, 5) < 0.5f ? mats.roof_red : mats.roof_slate;
        const glm::vec3 A = world(-hw, top, -hd), B = world(hw, top, -hd);
        const glm::vec3 C = world(hw, top, hd), D = world(-hw, top, hd);
        const glm::vec3 E = world(-hw, ridge, 0.0f), F = world(hw, ridge, 0.0f);
        b.quad(D, C, F, E, roof);  // front slope
        b.quad(B, A, E, F, roof);  // back slope
        b.tri(C, B, F, wall);      // gables
        b.tri(A, D, E, wall);
        b.quad(A, B, C, D, roof);  // underside of the overhang
    } else {
        // A flat roof slab with a small overhang.
        b.box(glm::vec3(pos.x, top + 0.15f, pos.y), glm::vec3(0.5f * w + 0.2f, 0.15f, 0.5f * d + 0.2f),
              axes, mats.roof_flat);
    }
    scene.meshes.push_back(std::move(b.mesh));
}

// A round arch: two pillars and a ring of voussoirs. The opening spans the arch's local x; it is
// turned by `yaw` about +Y.
void add_arch(Scene& scene, int number, glm::vec2 pos, float yaw, float inner_radius, uint32_t stone) {
    const float thickness = 1.0f, half_depth = 0.6f, spring_above = 2.8f;
    const float pillar_x = inner_radius + 0.5f * thickness;
    const glm::mat3 yaw_axes(glm::rotate(glm::mat4(1.0f), yaw, glm::vec3(0, 1, 0)));
    float lo, hi;
    footprint_range(pos, pillar_x + 0.5f * thickness, half_depth, yaw, lo, hi);
    const float base = lo - 0.4f, spring = hi + spring_above;

    Builder b(numbered("arch", number));
    const glm::vec3 origin(pos.x, 0.0f, pos.y);
    for (float side : {-1.0f, 1.0f}) {
        const glm::vec3 c = origin + yaw_axes * glm::vec3(side * pillar_x, 0.0f, 0.0f) +
                            glm::vec3(0.0f, 0.5f * (base + spring), 0.0f);
        b.box(c, glm::vec3(0.5f * thickness, 0.5f * (spring - base), half_depth), yaw_axes, stone);
    }
    const int segments = 9;
    const float mid = inner_radius + 0.5f * thickness;
    const float half_len = 0.5f * kPi * mid / segments * 1.06f;  // slight overlap closes the joints
    for (int i = 0; i < segments; ++i) {
        const float theta = kPi * (i + 0.5f) / segments;
        const glm::vec3 radial(std::cos(theta), std::sin(theta), 0.0f);
        const glm::vec3 tangent(-std::sin(theta), std::cos(theta), 0.0f);
        const glm::mat3 axes = yaw_axes * glm::mat3(tangent, radial, glm::vec3(0, 0, 1));
        const glm::vec3 c = origin + glm::vec3(0.0f, spring, 0.0f) + yaw_axes * (radial * mid);
        b.box(c, glm::vec3(half_len, 0.5f * thickness, half_depth), axes, stone);
    }
    scene.meshes.push_back(std::move(b.mesh));
}

// A stepped wall along a polyline: one box per <= 4 m piece, each sunk into the terrain and
// 2.2 m above its highest point.
void add_wall(Scene& scene, int number, const std::vector<glm::vec2>& points, uint32_t stone) {
    Builder b(numbered("wall", number));
    for (size_t i = 0; i + 1 < points.size(); ++i) {
        const glm::vec2 a = points[i], c = points[i + 1];
        const float len = glm::length(c - a);
        const int pieces = std::max(1, static_cast<int>(std::ceil(len / 4.0f)));
        const glm::vec2 dir = (c - a) / len;
        const float yaw = std::atan2(dir.x, dir.y) - 0.5f * kPi;  // local x along the wall
        for (int k = 0; k < pieces; ++k) {
            const glm::vec2 p = a + (c - a) * ((k + 0.5f) / pieces);
            const float half_len = 0.5f * len / pieces + 0.02f;
            float lo, hi;
            footprint_range(p, half_len, 0.3f, yaw, lo, hi);
            const float base = lo - 0.4f, top = hi + 2.2f;
            b.box(glm::vec3(p.x, 0.5f * (base + top), p.y), glm::vec3(half_len, 0.5f * (top - base), 0.3f),
                  yaw, stone);
        }
    }
    scene.meshes.push_back(std::move(b.mesh));
}

std::vector<glm::vec2> arc(float radius, float deg0, float deg1, int steps) {
    std::vector<glm::vec2> pts;
    for (int i = 0; i <= steps; ++i) {
        const float a = glm::radians(deg0 + (deg1 - deg0) * i / steps);
        pts.push_back(radius * glm::vec2(std::cos(a), std::sin(a)));
    }
    return pts;
}

// A street lamp at `pos` whose arm reaches towards `towards`; adds the post, the emissive head
// and the point light just below the head.
void add_lamp(Scene& scene, int number, glm::vec2 pos, glm::vec2 towards, float power, uint32_t post_mat,
              uint32_t glow_mat) {
    const float g = terrain_height(pos.x, pos.y);
    const glm::vec2 dir = glm::normalize(towards - pos);
    const float yaw = std::atan2(dir.x, dir.y);  // local +Z along the arm
    const float post_top = g + 3.7f, arm = 0.6f;

    Builder post(numbered("lamp", number) + "-post");
    post.box(glm::vec3(pos.x, 0.5f * (g - 0.3f + post_top), pos.y), glm::vec3(0.08f, 0.5f * (post_top - g + 0.3f), 0.08f),
             yaw, post_mat);
    const glm::vec2 mid = pos + dir * (0.5f * arm);
    post.box(glm::vec3(mid.x, post_top - 0.05f, mid.y), glm::vec3(0.05f, 0.05f, 0.5f * arm + 0.05f), yaw, post_mat);
    scene.meshes.push_back(std::move(post.mesh));

    const glm::vec2 end = pos + dir * arm;
    const glm::vec3 head_centre(end.x, post_top - 0.22f, end.y);
    Builder head(numbered("lamp", number) + "-head");
    head.box(head_centre, glm::vec3(0.17f, 0.12f, 0.17f), yaw, glow_mat);
    scene.meshes.push_back(std::move(head.mesh));

    PointLight light;
    light.position = head_centre - glm::vec3(0.0f, 0.3f, 0.0f);  // just below the head, clear of it
    light.intensity = power * glm::vec3(1.0f, 0.75f, 0.45f);     // warm, W/sr
    light.radius = 0.1f;
    scene.point_lights.push_back(light);
}

Path ground_loop(const std::vector<glm::vec2>& points, float speed) {
    Path path;
    for (const glm::vec2& p : points) path.waypoints.push_back(ground(p.x, p.y));
    path.speed_mps = speed;
    path.loop = true;
    path.face_travel = true;
    return path;
}

std::vector<glm::vec2> ellipse(glm::vec2 centre, float rx, float rz, int steps) {
    std::vector<glm::vec2> pts;
    for (int i = 0; i < steps; ++i) {
        const float a = 2.0f * kPi * i / steps;
        pts.push_back(centre + glm::vec2(rx * std::cos(a), rz * std::sin(a)));
    }
    return pts;
}

}  // namespace

Scene make_demo_scene() {
    Scene scene;
    scene.name = "demo";
    Materials mat{scene.materials};
    const uint32_t grass = mat.add("grass", {0.42f, 0.48f, 0.30f}, kMatte);
    const uint32_t cobble = mat.add("cobble", {0.50f, 0.47f, 0.43f}, {0.15f, 0.0f, 0.04f});
    BuildingMaterials bm{};
    bm.walls[0] = mat.add("plaster-red", {0.75f, 0.22f, 0.18f}, kRough);
    bm.walls[1] = mat.add("plaster-yellow", {0.85f, 0.72f, 0.30f}, kRough);
    bm.walls[2] = mat.add("plaster-blue", {0.25f, 0.40f, 0.75f}, kRough);
    bm.walls[3] = mat.add("plaster-white", {0.85f, 0.85f, 0.82f}, kRough);
    bm.roof_red = mat.add("roof-red", {0.55f, 0.15f, 0.12f}, {0.7f, 0.0f, 0.04f});
    bm.roof_slate = mat.add("roof-slate", {0.25f, 0.27f, 0.32f}, {0.5f, 0.0f, 0.04f});
    bm.roof_flat = mat.add("roof-flat", {0.45f, 0.45f, 0.45f}, kMatte);
    const uint32_t stone = mat.add("stone", {0.60f, 0.58f, 0.55f}, {0.8f, 0.0f, 0.04f});
    const uint32_t lamp_post = mat.add("lamp-post", {0.15f, 0.15f, 0.15f}, {0.4f, 1.0f, 0.04f});
    // P23: the lamp heads are frosted glass (translucency 0.7), lit from inside by their light.
    // A material term, not new geometry, so the demo's layout-1 and layout-2 blobs (the hashes
    // the sample captures and older recordings name it by) are unchanged.
    const uint32_t lamp_glow = mat.add("lamp-glow", {0.90f, 0.85f, 0.70f}, kMatte, {12.0f, 9.0f, 5.4f});
    scene.materials[lamp_glow].translucency = 0.7f;
    const uint32_t block = mat.add("float-block", {0.30f, 0.60f, 0.90f}, {0.3f, 1.0f, 0.04f});
    const uint32_t wood = mat.add("cart-wood", {0.45f, 0.30f, 0.18f}, {0.8f, 0.0f, 0.04f});
    const uint32_t wheel = mat.add("cart-wheel", {0.12f, 0.12f, 0.12f}, {0.6f, 0.0f, 0.04f});

    add_terrain(scene, grass, cobble);

    // Buildings: a ring round the square, leaving gaps for the street at 0 and 180 degrees,
    // and a few on the hills.
    int house = 1;
    for (float deg : {25.0f, 55.0f, 90.0f, 125.0f, 155.0f, 205.0f, 235.0f, 270.0f, 305.0f, 335.0f}) {
        const float a = glm::radians(deg + 6.0f * (hash01(static_cast<uint32_t>(house), 9) - 0.5f));
        add_building(scene, house++, 24.0f * glm::vec2(std::cos(a), std::sin(a)), bm);
    }
    for (float deg : {40.0f, 100.0f, 150.0f, 220.0f, 320.0f}) {
        const float a = glm::radians(deg);
        add_building(scene, house++, 55.0f * glm::vec2(std::cos(a), std::sin(a)), bm);
    }

    // Arches: gates over the street (opening across z) and a lone one on a hill.
    add_arch(scene, 1, {38.0f, 0.0f}, 0.5f * kPi, 3.2f, stone);
    add_arch(scene, 2, {-38.0f, 0.0f}, 0.5f * kPi, 3.2f, stone);
    add_arch(scene, 3, {20.0f, -60.0f}, 0.3f, 2.2f, stone);

    // Walls: four arcs of a town wall (r = 44) and two garden walls.
    add_wall(scene, 1, arc(44.0f, 20.0f, 70.0f, 6), stone);
    add_wall(scene, 2, arc(44.0f, 110.0f, 160.0f, 6), stone);
    add_wall(scene, 3, arc(44.0f, 200.0f, 250.0f, 6), stone);
    add_wall(scene, 4, arc(44.0f, 290.0f, 340.0f, 6), stone);
    add_wall(scene, 5, {{-62.0f, 8.0f}, {-62.0f, 22.0f}, {-50.0f, 22.0f}}, stone);
    add_wall(scene, 6, {{58.0f, -12.0f}, {70.0f, -12.0f}, {70.0f, -26.0f}}, stone);

    // Street lamps round the square, arms reaching in.
    int lamp = 1;
    for (float deg : {45.0f, 135.0f, 225.0f, 315.0f}) {
        const float a = glm::radians(deg);
        const float power = 100.0f + 40.0f * hash01(static_cast<uint32_t>(lamp), 11);
        add_lamp(scene, lamp++, 11.0f * glm::vec2(std::cos(a), std::sin(a)), {0.0f, 0.0f}, power, lamp_post,
                 lamp_glow);
    }

    // Characters: capsules whose bottom sphere rests on the ground (base y = radius) and whose
    // waypoints are ground points.
    struct Walker {
        const char* name;
        std::vector<glm::vec2> loop;
        float speed;
        glm::vec3 albedo;
    };
    const Walker walkers[] = {
        {"walker-01", ellipse({0.0f, 0.0f}, 8.0f, 8.0f, 24), 1.2f, {0.85f, 0.25f, 0.20f}},
        {"walker-02", ellipse({0.0f, 0.0f}, 33.0f, 33.0f, 64), 1.4f, {0.20f, 0.50f, 0.85f}},
        {"walker-03", ellipse({-30.0f, -58.0f}, 6.0f, 4.0f, 24), 1.0f, {0.95f, 0.80f, 0.20f}},
    };
    for (const Walker& w : walkers) {
        Capsule c;
        c.name = w.name;
        c.radius = 0.3f;
        c.height = 1.1f;
        c.base = glm::vec3(0.0f, c.radius, 0.0f);
        c.albedo = w.albedo;
        c.path = ground_loop(w.loop, w.speed);
        scene.capsules.push_back(std::move(c));
    }

    // A floating block that bobs above the square.
    {
        Builder b("float-block");
        b.aabox(glm::vec3(-0.8f), glm::vec3(0.8f), block);
        b.mesh.dynamic = true;
        b.mesh.path.waypoints = {ground(5.0f, -5.0f) + glm::vec3(0.0f, 4.5f, 0.0f)};
        b.mesh.path.bob_height = 0.6f;
        b.mesh.path.bob_period_s = 5.0f;
        scene.meshes.push_back(std::move(b.mesh));
    }
    // A cart (length along local +Z, origin on the ground under its centre) that rolls along the
    // street's southern lane through both gates and back.
    {
        Builder b("cart");
        b.aabox({-0.6f, 0.45f, -1.1f}, {0.6f, 1.25f, 1.1f}, wood);
        for (float sx : {-1.0f, 1.0f}) {
            for (float sz : {-1.0f, 1.0f}) {
                const glm::vec3 c(sx * 0.68f, 0.25f, sz * 0.7f);
                b.aabox(c - glm::vec3(0.08f, 0.25f, 0.25f), c + glm::vec3(0.08f, 0.25f, 0.25f), wheel);
            }
        }
        b.mesh.dynamic = true;
        for (float x = -60.0f; x <= 60.0f; x += 4.0f) b.mesh.path.waypoints.push_back(ground(x, -1.5f));
        b.mesh.path.speed_mps = 2.5f;
        b.mesh.path.loop = false;  // ping-pong
        b.mesh.path.face_travel = true;
        scene.meshes.push_back(std::move(b.mesh));
    }

    // Particles (P22). Smoke: from just above the highest point of house-09 (across the square
    // from the camera), 12 a second living 8 s, rising at ~1.2 m/s and drifting east.
    for (const Mesh& m : scene.meshes) {
        if (m.name != "house-09") continue;
        Aabb box;
        for (const Vertex& v : m.vertices) box.extend(v.position);
        ParticleEmitter smoke;
        smoke.name = "smoke";
        smoke.position = glm::vec3(0.5f * (box.min.x + box.max.x), box.max.y + 0.3f, 0.5f * (box.min.z + box.max.z));
        smoke.radius = 0.3f;
        smoke.rate_per_s = 12.0f;
        smoke.lifetime_s = 8.0f;
        smoke.start_s = -8.0f;  // pre-warmed: a full column from the first frame
        smoke.velocity = glm::vec3(0.0f, 1.2f, 0.0f);
        smoke.spread_mps = 0.25f;
        smoke.acceleration = glm::vec3(0.25f, -0.05f, 0.05f);  // wind, and buoyancy dying away
        smoke.size_start_m = 0.4f;
        smoke.size_end_m = 2.0f;
        smoke.albedo = glm::vec3(0.55f, 0.55f, 0.57f);
        smoke.opacity = 0.45f;
        scene.particles.push_back(smoke);
    }
    // Dust at the walkers' feet: the source is the bottom of the capsule (its path's offset).
    for (const Capsule& c : scene.capsules) {
        ParticleEmitter dust;
        dust.name = "dust-" + c.name;
        dust.position = glm::vec3(0.0f, 0.1f, 0.0f);
        dust.radius = 0.2f;
        dust.path = c.path;
        dust.rate_per_s = 6.0f;
        dust.lifetime_s = 1.5f;
        dust.start_s = -1.5f;
        dust.velocity = glm::vec3(0.0f, 0.3f, 0.0f);
        dust.spread_mps = 0.3f;
        dust.acceleration = glm::vec3(0.0f, -0.15f, 0.0f);
        dust.size_start_m = 0.12f;
        dust.size_end_m = 0.45f;
        dust.albedo = glm::vec3(0.55f, 0.50f, 0.42f);
        dust.opacity = 0.3f;
        scene.particles.push_back(dust);
    }

    scene.sun.direction = glm::normalize(glm::vec3(0.4f, 0.8f, 0.3f));
    scene.sun.irradiance = glm::vec3(3.0f, 2.8f, 2.5f);
    scene.sun.angular_diameter_deg = 0.53f;
    scene.sky.radiance = glm::vec3(0.25f, 0.35f, 0.55f);

    // From a hill north-west of the town, looking at the square.
    scene.camera.eye = ground(-40.0f, 58.0f) + glm::vec3(0.0f, 12.0f, 0.0f);
    scene.camera.target = ground(0.0f, 0.0f) + glm::vec3(0.0f, 1.5f, 0.0f);
    scene.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    scene.camera.fov_y_deg = 60.0f;
    scene.camera.near_m = 0.1f;
    scene.camera.far_m = 1000.0f;
    // The town is where the characters and the dynamic meshes are: the talk's fine occlusion
    // (P19-P21) is on here, off by default elsewhere (docs/pipeline-decisions.md, "Occlusion on
    // in the demo"). A scene's params apply before --set, so --set ssdo.enabled=false still wins.
    scene.params.push_back({"ssdo.enabled", "true"});
    scene.params.push_back({"capsules.occlusion", "true"});
    scene.params.push_back({"dynamic.occlusion", "true"});
    return scene;
}

}  // namespace cs
