// The built-in "cornell" scene: the Cornell box from the Cornell University Program of Computer
// Graphics' published measurements ("Cornell Box Data", http://www.graphics.cornell.edu/online/box/data.html),
// credit "Cornell University Program of Computer Graphics".
//
// Geometry: the published quads, vertex positions exactly as published in millimetres, times
// 0.001 (metres), in the page's own frame (y up, camera at z = -0.8 looking along +z, open side
// at z = 0). So with up +y and view +z, image-right is -x: the red wall (x ~ 0.55) is on the
// left, the green wall (x = 0) on the right. The quads are not exactly planar or axis-aligned
// (the real box is not a perfect cube); they are kept as published.
//
// Normals are computed from each quad's geometry (Newell's method) and oriented: the walls,
// floor, ceiling and light towards the inside of the box, the blocks' faces away from the
// block's centre. Each quad's triangles are wound counter-clockwise seen from its normal side.
//
// Materials: the published reflectances are diffuse, so every material has the default
// specular 0 (no specular lobe). "cornell-mirror" (make_cornell_mirror_scene) adds one material,
// "mirror", for the tall block: a silver-ish metal (albedo 0.95, metalness 1, roughness 0.02).
#include "core/scene/scene.h"

#include <array>

namespace cs {

namespace {

using Quad = std::array<glm::vec3, 4>;

// Reflectances as RGB: the Cornell page gives spectra (cornell-reflectance.csv: 400..700 nm in
// 4 nm steps, 76 samples). Each channel is the mean of the linearly interpolated spectrum over
// its band, R = 600..700 nm, G = 500..600 nm, B = 400..500 nm, i.e. the trapezoid-rule integral
// over the band's 26 samples (end samples weighted 1/2) divided by 100 nm. This is the same
// band average that turns the published light spectrum into the emission below. Computed once
// from the CSV (the tests do not read it).
constexpr glm::vec3 kWhite{0.733740f, 0.735660f, 0.705920f};  // floor, ceiling, back wall, blocks
constexpr glm::vec3 kRed{0.580540f, 0.087780f, 0.056600f};    // left wall, x ~ 0.55
constexpr glm::vec3 kGreen{0.131860f, 0.348340f, 0.117460f};  // right wall, x = 0

// Light: the published emission spectrum, linearly interpolated through 400 nm: 0, 500: 8,
// 600: 15.6, 700: 18.4, averaged over the same bands: R = (15.6 + 18.4) / 2, G = (8 + 15.6) / 2,
// B = (0 + 8) / 2. Used directly as radiance (as Mitsuba's cbox does; the page gives no unit).
constexpr glm::vec3 kLightEmission{17.0f, 11.8f, 4.0f};
// The page gives no reflectance for the luminaire; this is McGuire's OBJ's Kd for it.
constexpr glm::vec3 kLightAlbedo{0.78f};

Quad mm(std::array<float, 12> v) {
    Quad q;
    for (int i = 0; i < 4; ++i) q[i] = 0.001f * glm::vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    return q;
}

glm::vec3 centroid(const Quad& q) { return 0.25f * (q[0] + q[1] + q[2] + q[3]); }

// Newell's method: robust for slightly non-planar quads; follows the vertex order's winding.
glm::vec3 newell_normal(const Quad& q) {
    glm::vec3 n(0.0f);
    for (int i = 0; i < 4; ++i) {
        const glm::vec3& a = q[i];
        const glm::vec3& b = q[(i + 1) % 4];
        n += glm::vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return glm::normalize(n);
}

// Adds `q` as two triangles whose normal points along `towards` (a direction the face should
// face, e.g. from the face to the box's centre).
void add_quad(Mesh& mesh, const Quad& q, glm::vec3 towards, uint32_t material) {
    glm::vec3 n = newell_normal(q);
    const bool flip = glm::dot(n, towards) < 0.0f;
    if (flip) n = -n;
    const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
    for (const glm::vec3& p : q) mesh.vertices.push_back({p, n, material});
    if (!flip) {
        mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    } else {
        mesh.indices.insert(mesh.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
}

Mesh block_mesh(const char* name, const std::array<Quad, 5>& faces, uint32_t material) {
    Mesh mesh;
    mesh.name = name;
    glm::vec3 c(0.0f);
    for (const Quad& q : faces) c += centroid(q);
    // The block's centre: the faces' centroids average to a point inside the block (the
    // missing bottom face only pulls it up a little).
    c /= static_cast<float>(faces.size());
    for (const Quad& q : faces) add_quad(mesh, q, centroid(q) - c, material);
    return mesh;
}

Scene cornell_box(bool mirror) {
    Scene scene;
    scene.name = mirror ? "cornell-mirror" : "cornell";
    // The box is 0.56 m across: level 0 voxels of 2 cm (a 0.64 m level) resolve it; the
    // default 0.4 m is for the town. A scene's params apply before --set.
    scene.params.push_back({"cascades.voxel_size", "0.02"});
    // The published camera stands 0.8 m outside the box: centred on the eye, level 0 would hold
    // only air and the box would fall in the 8-16 cm levels. Centred on the box (1.08 m ahead),
    // level 0 holds the whole box (docs/pipeline-decisions.md, "Cascades centred ahead of the eye").
    scene.params.push_back({"cascades.centre_ahead", "1.08"});
    scene.materials = {
        {"white", kWhite, glm::vec3(0.0f)},
        {"red", kRed, glm::vec3(0.0f)},
        {"green", kGreen, glm::vec3(0.0f)},
        {"light", kLightAlbedo, kLightEmission},
    };
    const uint32_t white = 0, red = 1, green = 2, light = 3;

    // Centre of the box's interior, used to orient the wall normals inwards.
    const glm::vec3 inside = 0.001f * glm::vec3(278.0f, 274.4f, 279.6f);

    struct Face {
        const char* name;
        Quad quad;
        uint32_t material;
    };
    const Face walls[] = {
        {"floor", mm({552.8f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 559.2f, 549.6f, 0.0f, 559.2f}), white},
        // Published at y = 548.8, in the ceiling plane. Lowered by 0.1 mm to y = 548.7 (as many
        // renderers do) so the emitter does not coincide with the ceiling: coplanar faces would
        // z-fight in rasterisation and tie in ray or voxel tests.
        {"light", mm({343.0f, 548.7f, 227.0f, 343.0f, 548.7f, 332.0f, 213.0f, 548.7f, 332.0f, 213.0f, 548.7f, 227.0f}), light},
        {"ceiling", mm({556.0f, 548.8f, 0.0f, 556.0f, 548.8f, 559.2f, 0.0f, 548.8f, 559.2f, 0.0f, 548.8f, 0.0f}), white},
        {"back-wall", mm({549.6f, 0.0f, 559.2f, 0.0f, 0.0f, 559.2f, 0.0f, 548.8f, 559.2f, 556.0f, 548.8f, 559.2f}), white},
        {"right-wall", mm({0.0f, 0.0f, 559.2f, 0.0f, 0.0f, 0.0f, 0.0f, 548.8f, 0.0f, 0.0f, 548.8f, 559.2f}), green},
        {"left-wall", mm({552.8f, 0.0f, 0.0f, 549.6f, 0.0f, 559.2f, 556.0f, 548.8f, 559.2f, 556.0f, 548.8f, 0.0f}), red},
    };
    for (const Face& f : walls) {
        Mesh mesh;
        mesh.name = f.name;
        add_quad(mesh, f.quad, inside - centroid(f.quad), f.material);
        scene.meshes.push_back(std::move(mesh));
    }

    // The blocks: 5 faces each (top and four sides) as published; no bottom face.
    const std::array<Quad, 5> short_block = {
        mm({130.0f, 165.0f, 65.0f, 82.0f, 165.0f, 225.0f, 240.0f, 165.0f, 272.0f, 290.0f, 165.0f, 114.0f}),
        mm({290.0f, 0.0f, 114.0f, 290.0f, 165.0f, 114.0f, 240.0f, 165.0f, 272.0f, 240.0f, 0.0f, 272.0f}),
        mm({130.0f, 0.0f, 65.0f, 130.0f, 165.0f, 65.0f, 290.0f, 165.0f, 114.0f, 290.0f, 0.0f, 114.0f}),
        mm({82.0f, 0.0f, 225.0f, 82.0f, 165.0f, 225.0f, 130.0f, 165.0f, 65.0f, 130.0f, 0.0f, 65.0f}),
        mm({240.0f, 0.0f, 272.0f, 240.0f, 165.0f, 272.0f, 82.0f, 165.0f, 225.0f, 82.0f, 0.0f, 225.0f}),
    };
    const std::array<Quad, 5> tall_block = {
        mm({423.0f, 330.0f, 247.0f, 265.0f, 330.0f, 296.0f, 314.0f, 330.0f, 456.0f, 472.0f, 330.0f, 406.0f}),
        mm({423.0f, 0.0f, 247.0f, 423.0f, 330.0f, 247.0f, 472.0f, 330.0f, 406.0f, 472.0f, 0.0f, 406.0f}),
        mm({472.0f, 0.0f, 406.0f, 472.0f, 330.0f, 406.0f, 314.0f, 330.0f, 456.0f, 314.0f, 0.0f, 456.0f}),
        mm({314.0f, 0.0f, 456.0f, 314.0f, 330.0f, 456.0f, 265.0f, 330.0f, 296.0f, 265.0f, 0.0f, 296.0f}),
        mm({265.0f, 0.0f, 296.0f, 265.0f, 330.0f, 296.0f, 423.0f, 330.0f, 247.0f, 423.0f, 0.0f, 247.0f}),
    };
    scene.meshes.push_back(block_mesh("short-block", short_block, white));
    uint32_t tall = white;
    if (mirror) {
        Material m{"mirror", glm::vec3(0.95f), glm::vec3(0.0f)};
        m.metalness = 1.0f;
        m.roughness = 0.02f;
        tall = static_cast<uint32_t>(scene.materials.size());
        scene.materials.push_back(m);
    }
    scene.meshes.push_back(block_mesh("tall-block", tall_block, tall));

    // Lit only by the emissive light quad.
    scene.sun.irradiance = glm::vec3(0.0f);
    scene.sky.radiance = glm::vec3(0.0f);
    scene.point_lights.clear();

    // Published camera: position (278, 273, -800) mm, direction +z, up +y, 35 mm focal length
    // on a 25 mm square film: fov = 2 atan(12.5 / 35) = 39.31 degrees.
    scene.camera.eye = glm::vec3(0.278f, 0.273f, -0.8f);
    scene.camera.target = glm::vec3(0.278f, 0.273f, 0.0f);
    scene.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    scene.camera.fov_y_deg = 39.31f;
    scene.camera.near_m = 0.01f;
    scene.camera.far_m = 10.0f;
    return scene;
}

}  // namespace

Scene make_cornell_scene() { return cornell_box(false); }
Scene make_cornell_mirror_scene() { return cornell_box(true); }

}  // namespace cs
