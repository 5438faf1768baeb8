// glTF 2.0 scenes (.gltf and .glb), read with tinygltf.
//
// Debian ships tinygltf as a shared library (libtinygltf, see /usr/share/doc/libtinygltf-dev/
// README.Debian), so this file includes the header without TINYGLTF_IMPLEMENTATION.
//
// - The default scene's node hierarchy (or every root node if there is no scene) is walked,
//   applying each node's matrix or translation * rotation * scale. Each node with a mesh gives
//   one Mesh in world space (glTF is +Y up, right-handed, metres, like the scene model).
// - Triangle primitives only (mode 4, the default); other modes are errors naming the mesh and
//   primitive. POSITION is required (float VEC3); NORMAL is optional (flat normals otherwise);
//   indices may be of any integer component type; non-indexed primitives are triangle lists.
// - Materials: baseColorFactor.rgb -> albedo, emissiveFactor (times the
//   KHR_materials_emissive_strength extension's emissiveStrength) -> emission;
//   pbrMetallicRoughness roughnessFactor -> roughness, metallicFactor -> metalness (glTF's
//   defaults, 1 and 1, where the file gives none: a glTF material that says nothing is a rough
//   metal), dielectric F0 (specular) 0.04, glTF's, times KHR_materials_specular's
//   specularFactor where present (its specularColorFactor is ignored); translucency (P23) from
//   KHR_materials_transmission's transmissionFactor (0 where absent). Factors outside [0, 1] are
//   refused (validate_scene). Textures are not decoded (the base colour, metallic-roughness and
//   specular textures are ignored; the factors are used alone). Primitives without a material
//   get the default material (kDefaultMaterialName, albedo 0.8, roughness 1, no specular lobe).
// - Accessors and buffer views are bounds-checked here (a malformed file must not crash).
// - tinygltf's error and warning text goes into the Error when loading fails.
// - The scene gets set_mesh_file_defaults() (camera framing the bounds, dim sky and a sun).
#include "core/scene/scene.h"

#include <tiny_gltf.h>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace cs {

namespace {

// Textures are not used: accept image bytes without decoding them.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
    return true;
}

std::string trim(std::string s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    size_t i = 0;
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    return s.substr(i);
}

// Raw bytes of one accessor element i (bounds already checked by `check_accessor`).
struct AccessorView {
    const unsigned char* data = nullptr;  // nullptr: no buffer view, all zeros (glTF spec)
    size_t stride = 0;
    size_t count = 0;
    int component_type = 0;
    int components = 0;
};

Result<AccessorView> view_accessor(const tinygltf::Model& model, int index, const std::string& what) {
    if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
        return make_error(what + ": accessor " + std::to_string(index) + " does not exist");
    }
    const tinygltf::Accessor& acc = model.accessors[index];
    if (acc.sparse.isSparse) return make_error(what + ": sparse accessors are not supported");
    AccessorView view;
    view.count = acc.count;
    view.component_type = acc.componentType;
    const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(acc.componentType));
    view.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
    if (comp_size <= 0 || view.components <= 0) {
        return make_error(what + ": accessor " + std::to_string(index) + " has an invalid type");
    }
    if (acc.count > (1u << 30)) return make_error(what + ": accessor " + std::to_string(index) + " is too large");
    const size_t elem = static_cast<size_t>(comp_size) * static_cast<size_t>(view.components);
    if (acc.bufferView < 0) {
        view.stride = elem;
        return view;
    }
    if (static_cast<size_t>(acc.bufferView) >= model.bufferViews.size()) {
        return make_error(what + ": accessor " + std::to_string(index) + " uses buffer view " +
                          std::to_string(acc.bufferView) + ", which does not exist");
    }
    const tinygltf::BufferView& bv = model.bufferViews[acc.bufferView];
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model.buffers.size()) {
        return make_error(what + ": buffer view " + std::to_string(acc.bufferView) + " uses buffer " +
                          std::to_string(bv.buffer) + ", which does not exist");
    }
    const tinygltf::Buffer& buf = model.buffers[bv.buffer];
    view.stride = bv.byteStride ? bv.byteStride : elem;
    if (view.stride > 4096) {  // glTF allows at most 252; also keeps the sums below from overflowing
        return make_error(what + ": buffer view " + std::to_string(acc.bufferView) + " has byteStride " +
                          std::to_string(view.stride));
    }
    // All terms are bounded (count < 2^30, stride <= 4096) or compared before adding, so no sum wraps.
    const bool view_fits = bv.byteOffset <= buf.data.size() && bv.byteLength <= buf.data.size() - bv.byteOffset;
    const bool accessor_fits =
        acc.byteOffset <= bv.byteLength &&
        (acc.count == 0 || static_cast<unsigned long long>(view.stride) * (acc.count - 1) + elem <=
                               static_cast<unsigned long long>(bv.byteLength - acc.byteOffset));
    if (!view_fits || !accessor_fits) {
        return make_error(what + ": accessor " + std::to_string(index) + " (" + std::to_string(acc.count) +
                          " elements) reads past the end of its buffer view or buffer (buffer view " +
                          std::to_string(acc.bufferView) + ": offset " + std::to_string(bv.byteOffset) +
                          ", length " + std::to_string(bv.byteLength) + "; buffer " +
                          std::to_string(bv.buffer) + " has " + std::to_string(buf.data.size()) + " bytes)");
    }
    view.data = buf.data.data() + bv.byteOffset + acc.byteOffset;
    return view;
}

Result<std::vector<glm::vec3>> read_vec3(const tinygltf::Model& model, int index, const std::string& what) {
    auto view = view_accessor(model, index, what);
    if (!view) return view.error();
    const AccessorView& v = view.value();
    if (v.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT || v.components != 3) {
        return make_error(what + ": accessor " + std::to_string(index) + " must be float VEC3");
    }
    std::vector<glm::vec3> out(v.count, glm::vec3(0.0f));
    if (v.data) {
        for (size_t i = 0; i < v.count; ++i) std::memcpy(&out[i], v.data + i * v.stride, sizeof(glm::vec3));
    }
    return out;
}

Result<std::vector<uint32_t>> read_indices(const tinygltf::Model& model, int index, const std::string& what) {
    auto view = view_accessor(model, index, what);
    if (!view) return view.error();
    const AccessorView& v = view.value();
    if (v.components != 1) return make_error(what + ": index accessor " + std::to_string(index) + " must be SCALAR");
    std::vector<uint32_t> out(v.count, 0u);
    if (!v.data) return out;
    for (size_t i = 0; i < v.count; ++i) {
        const unsigned char* p = v.data + i * v.stride;
        long long value = 0;
        switch (v.component_type) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: value = *p; break;
            case TINYGLTF_COMPONENT_TYPE_BYTE: value = *reinterpret_cast<const int8_t*>(p); break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t x; std::memcpy(&x, p, 2); value = x; break; }
            case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t x; std::memcpy(&x, p, 2); value = x; break; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t x; std::memcpy(&x, p, 4); value = x; break; }
            case TINYGLTF_COMPONENT_TYPE_INT: { int32_t x; std::memcpy(&x, p, 4); value = x; break; }
            default:
                return make_error(what + ": index accessor " + std::to_string(index) +
                                  " must have an integer component type");
        }
        if (value < 0) return make_error(what + ": negative index " + std::to_string(value));
        out[i] = static_cast<uint32_t>(value);
    }
    return out;
}

glm::dmat4 local_transform(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major, as glTF
    glm::dmat4 m(1.0);
    if (node.translation.size() == 3) {
        m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    }
    if (node.rotation.size() == 4) {
        // glTF quaternions are (x, y, z, w); glm's constructor takes (w, x, y, z).
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        m *= glm::mat4_cast(glm::normalize(q));
    }
    if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

class GltfBuilder {
public:
    GltfBuilder(const std::string& path, const tinygltf::Model& model, Scene& scene)
        : path_(path), model_(model), scene_(scene), on_stack_(model.nodes.size(), false) {}

    Status materials() {
        std::set<std::string> used;
        for (size_t i = 0; i < model_.materials.size(); ++i) {
            const tinygltf::Material& m = model_.materials[i];
            std::string name = m.name.empty() ? "material-" + std::to_string(i) : m.name;
            if (name == kDefaultMaterialName) name += "-file";
            std::string unique = name;
            for (int k = 2; used.count(unique); ++k) unique = name + "-" + std::to_string(k);
            used.insert(unique);

            Material mat;
            mat.name = unique;
            const auto& bc = m.pbrMetallicRoughness.baseColorFactor;
            if (bc.size() >= 3) mat.albedo = glm::vec3(float(bc[0]), float(bc[1]), float(bc[2]));
            glm::vec3 emission(0.0f);
            if (m.emissiveFactor.size() >= 3) {
                emission = glm::vec3(float(m.emissiveFactor[0]), float(m.emissiveFactor[1]), float(m.emissiveFactor[2]));
            }
            auto ext = m.extensions.find("KHR_materials_emissive_strength");
            if (ext != m.extensions.end() && ext->second.IsObject() && ext->second.Has("emissiveStrength")) {
                const tinygltf::Value& s = ext->second.Get("emissiveStrength");
                if (!s.IsNumber()) {
                    return make_error(path_ + ": material '" + mat.name +
                                      "': KHR_materials_emissive_strength.emissiveStrength must be a number");
                }
                emission *= float(s.GetNumberAsDouble());
            }
            mat.emission = emission;
            mat.roughness = float(m.pbrMetallicRoughness.roughnessFactor);
            mat.metalness = float(m.pbrMetallicRoughness.metallicFactor);
            mat.specular = 0.04f;
            auto spec = m.extensions.find("KHR_materials_specular");
            if (spec != m.extensions.end() && spec->second.IsObject() && spec->second.Has("specularFactor")) {
                const tinygltf::Value& f = spec->second.Get("specularFactor");
                if (!f.IsNumber()) {
                    return make_error(path_ + ": material '" + mat.name +
                                      "': KHR_materials_specular.specularFactor must be a number");
                }
                mat.specular *= float(f.GetNumberAsDouble());
            }
            // P23: KHR_materials_transmission's transmissionFactor is the share of light that
            // passes through the surface, what translucency means here (glTF's default 0 where
            // absent). KHR_materials_volume's thicknessFactor is not read: the subsurface look
            // takes the thickness it frosts by from the screen (ssdo-thickness), per pixel.
            auto transmission = m.extensions.find("KHR_materials_transmission");
            if (transmission != m.extensions.end() && transmission->second.IsObject() &&
                transmission->second.Has("transmissionFactor")) {
                const tinygltf::Value& f = transmission->second.Get("transmissionFactor");
                if (!f.IsNumber()) {
                    return make_error(path_ + ": material '" + mat.name +
                                      "': KHR_materials_transmission.transmissionFactor must be a number");
                }
                mat.translucency = float(f.GetNumberAsDouble());
            }
            scene_.materials.push_back(mat);
        }
        return ok_status();
    }

    Status node(int index, const glm::dmat4& parent) {
        if (index < 0 || static_cast<size_t>(index) >= model_.nodes.size()) {
            return make_error(path_ + ": node " + std::to_string(index) + " does not exist");
        }
        if (on_stack_[index]) return make_error(path_ + ": node " + std::to_string(index) + " is its own ancestor");
        if (depth_ >= 1024) return make_error(path_ + ": node hierarchy is deeper than 1024 levels");
        on_stack_[index] = true;
        ++depth_;
        const tinygltf::Node& n = model_.nodes[index];
        const glm::dmat4 world = parent * local_transform(n);
        if (n.mesh >= 0) {
            if (auto st = mesh(n, n.mesh, world); !st) return st;
        }
        for (int child : n.children) {
            if (auto st = node(child, world); !st) return st;
        }
        on_stack_[index] = false;
        --depth_;
        return ok_status();
    }

private:
    uint32_t default_material() {
        if (default_material_ == UINT32_MAX) {
            default_material_ = static_cast<uint32_t>(scene_.materials.size());
            scene_.materials.push_back({kDefaultMaterialName, glm::vec3(0.8f), glm::vec3(0.0f)});
        }
        return default_material_;
    }

    Status mesh(const tinygltf::Node& n, int mesh_index, const glm::dmat4& world) {
        if (static_cast<size_t>(mesh_index) >= model_.meshes.size()) {
            return make_error(path_ + ": node '" + n.name + "' uses mesh " + std::to_string(mesh_index) +
                              ", which does not exist");
        }
        const tinygltf::Mesh& src = model_.meshes[mesh_index];
        std::string base = !src.name.empty() ? src.name : !n.name.empty() ? n.name : "mesh-" + std::to_string(mesh_index);
        std::string name = base;
        for (int k = 2; mesh_names_.count(name); ++k) name = base + "-" + std::to_string(k);
        mesh_names_.insert(name);

        Mesh out;
        out.name = name;
        const glm::mat4 m(world);
        const glm::mat3 normal_matrix = glm::inverseTranspose(glm::mat3(m));
        const bool mirrored = glm::determinant(glm::mat3(m)) < 0.0f;

        for (size_t p = 0; p < src.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = src.primitives[p];
            const std::string what = path_ + ": mesh '" + name + "' primitive " + std::to_string(p);
            if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES) {
                return make_error(what + ": mode " + std::to_string(prim.mode) +
                                  " is not supported (only triangles, mode 4)");
            }
            auto pos_it = prim.attributes.find("POSITION");
            if (pos_it == prim.attributes.end()) return make_error(what + ": has no POSITION attribute");
            auto positions = read_vec3(model_, pos_it->second, what + " POSITION");
            if (!positions) return positions.error();
            std::vector<glm::vec3> normals;
            auto nrm_it = prim.attributes.find("NORMAL");
            if (nrm_it != prim.attributes.end()) {
                auto r = read_vec3(model_, nrm_it->second, what + " NORMAL");
                if (!r) return r.error();
                normals = std::move(r.value());
                if (normals.size() != positions->size()) {
                    return make_error(what + ": NORMAL has " + std::to_string(normals.size()) +
                                      " elements but POSITION has " + std::to_string(positions->size()));
                }
            }
            std::vector<uint32_t> indices;
            if (prim.indices >= 0) {
                auto r = read_indices(model_, prim.indices, what + " indices");
                if (!r) return r.error();
                indices = std::move(r.value());
            } else {
                indices.resize(positions->size());
                for (size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<uint32_t>(i);
            }
            if (indices.size() % 3 != 0) {
                return make_error(what + ": " + std::to_string(indices.size()) + " indices is not a multiple of 3");
            }
            for (uint32_t i : indices) {
                if (i >= positions->size()) {
                    return make_error(what + ": index " + std::to_string(i) + " out of range (POSITION has " +
                                      std::to_string(positions->size()) + " elements)");
                }
            }
            uint32_t material;
            if (prim.material < 0) {
                material = default_material();
            } else if (static_cast<size_t>(prim.material) < model_.materials.size()) {
                material = static_cast<uint32_t>(prim.material);
            } else {
                return make_error(what + ": material " + std::to_string(prim.material) + " does not exist");
            }

            std::vector<glm::vec3> world_pos(positions->size());
            for (size_t i = 0; i < world_pos.size(); ++i) world_pos[i] = glm::vec3(m * glm::vec4((*positions)[i], 1.0f));

            if (!normals.empty()) {
                const uint32_t base_vertex = static_cast<uint32_t>(out.vertices.size());
                for (size_t i = 0; i < world_pos.size(); ++i) {
                    glm::vec3 nrm = normal_matrix * normals[i];
                    const float len = glm::length(nrm);
                    nrm = (len > 1e-12f && std::isfinite(len)) ? nrm / len : glm::vec3(0.0f);
                    out.vertices.push_back({world_pos[i], nrm, material});
                }
                for (size_t t = 0; t < indices.size(); t += 3) {
                    uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
                    if (mirrored) std::swap(b, c);
                    // A zero normal from the file: use the face's.
                    for (uint32_t v : {a, b, c}) {
                        Vertex& vx = out.vertices[base_vertex + v];
                        if (vx.normal == glm::vec3(0.0f)) vx.normal = flat_normal(world_pos[a], world_pos[b], world_pos[c]);
                    }
                    out.indices.insert(out.indices.end(), {base_vertex + a, base_vertex + b, base_vertex + c});
                }
            } else {
                for (size_t t = 0; t < indices.size(); t += 3) {
                    uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
                    if (mirrored) std::swap(b, c);
                    const glm::vec3 nrm = flat_normal(world_pos[a], world_pos[b], world_pos[c]);
                    const uint32_t first = static_cast<uint32_t>(out.vertices.size());
                    for (uint32_t v : {a, b, c}) out.vertices.push_back({world_pos[v], nrm, material});
                    out.indices.insert(out.indices.end(), {first, first + 1, first + 2});
                }
            }
        }
        if (!out.indices.empty()) scene_.meshes.push_back(std::move(out));
        return ok_status();
    }

    static glm::vec3 flat_normal(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
        const glm::vec3 n = glm::cross(b - a, c - a);
        const float len = glm::length(n);
        return (len > 0.0f && std::isfinite(len)) ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
    }

    const std::string& path_;
    const tinygltf::Model& model_;
    Scene& scene_;
    std::vector<bool> on_stack_;
    int depth_ = 0;
    std::set<std::string> mesh_names_;
    uint32_t default_material_ = UINT32_MAX;
};

bool ignorable_extension(const std::string& ext) {
    // Extensions that only change appearance in ways this untextured model ignores (or reads
    // itself: KHR_materials_emissive_strength, KHR_materials_specular).
    return ext.rfind("KHR_materials_", 0) == 0 || ext.rfind("KHR_texture_", 0) == 0 ||
           ext.rfind("EXT_texture_", 0) == 0 || ext == "KHR_lights_punctual";
}

Result<Scene> load_gltf_impl(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return make_error(path + ": no such file");
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) return make_error(path + ": cannot open file");
        std::ostringstream ss;
        ss << in.rdbuf();
        bytes = ss.str();
    }
    if (bytes.size() > 0xffffffffull) return make_error(path + ": file is larger than 4 GiB");
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    const bool binary = ext == ".glb" || (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0);

    std::string base_dir = std::filesystem::path(path).parent_path().string();
    if (base_dir.empty()) base_dir = ".";

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    if (binary) {
        // Check the header first, so a truncated file gets a message that says so.
        if (bytes.size() < 12) {
            return make_error(path + ": truncated GLB: " + std::to_string(bytes.size()) +
                              " bytes, shorter than the 12-byte header");
        }
        if (bytes.compare(0, 4, "glTF") != 0) return make_error(path + ": not a GLB file (no 'glTF' magic)");
        uint32_t version = 0, length = 0;
        std::memcpy(&version, bytes.data() + 4, 4);
        std::memcpy(&length, bytes.data() + 8, 4);
        if (version != 2) return make_error(path + ": GLB version " + std::to_string(version) + ", expected 2");
        if (length > bytes.size()) {
            return make_error(path + ": truncated GLB: header says " + std::to_string(length) +
                              " bytes, file has " + std::to_string(bytes.size()));
        }
        ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                         static_cast<unsigned int>(bytes.size()), base_dir);
    } else {
        ok = loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                        base_dir);
    }
    err = trim(err);
    warn = trim(warn);
    if (!ok) {
        std::string msg = path + ": " + (err.empty() ? std::string("tinygltf could not load the file") : err);
        if (!warn.empty()) msg += " (warnings: " + warn + ")";
        return make_error(msg);
    }

    for (const std::string& e : model.extensionsRequired) {
        if (!ignorable_extension(e)) {
            return make_error(path + ": requires glTF extension " + e + ", which this loader does not support");
        }
    }

    Scene scene;
    scene.name = path;
    GltfBuilder builder(path, model, scene);
    if (auto st = builder.materials(); !st) return st.error();

    std::vector<int> roots;
    if (!model.scenes.empty()) {
        const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (static_cast<size_t>(s) >= model.scenes.size()) {
            return make_error(path + ": default scene " + std::to_string(s) + " does not exist");
        }
        roots = model.scenes[s].nodes;
    } else {
        std::vector<bool> is_child(model.nodes.size(), false);
        for (const tinygltf::Node& n : model.nodes) {
            for (int c : n.children) {
                if (c >= 0 && static_cast<size_t>(c) < is_child.size()) is_child[c] = true;
            }
        }
        for (size_t i = 0; i < model.nodes.size(); ++i) {
            if (!is_child[i]) roots.push_back(static_cast<int>(i));
        }
    }
    for (int r : roots) {
        if (auto st = builder.node(r, glm::dmat4(1.0)); !st) return st.error();
    }
    if (scene.meshes.empty()) {
        return make_error(path + ": no triangles (no node of the scene has a mesh with triangles)");
    }

    set_mesh_file_defaults(scene);
    if (auto st = validate_scene(scene, path); !st) return st.error();
    return scene;
}

}  // namespace

Result<Scene> load_gltf_scene(const std::string& path) {
    try {
        return load_gltf_impl(path);
    } catch (const std::exception& e) {
        return make_error(path + ": " + e.what());
    } catch (...) {
        return make_error(path + ": unknown error while reading the glTF file");
    }
}

}  // namespace cs
