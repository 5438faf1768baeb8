#version 460
#extension GL_GOOGLE_include_directive : require
// G-buffer fill (pass `gbuffer`): world normal, albedo, emission and material per pixel.
#include "shared/gpu_types.h"

layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) readonly buffer Materials { GpuMaterial materials[]; };

layout(location = 0) in vec3 in_world_position;
layout(location = 1) in vec3 in_world_normal;
layout(location = 2) flat in uint in_material;

layout(location = 0) out vec4 out_normal;    // xyz: unit world normal facing the camera; w: 1 = geometry
layout(location = 1) out vec4 out_albedo;    // rgb: diffuse reflectance
layout(location = 2) out vec4 out_emission;  // rgb: emitted radiance
layout(location = 3) out vec4 out_material;  // r: roughness, g: metalness, b: dielectric F0; a: translucency (P23) (RGBA8)

void main() {
    vec3 n = normalize(in_world_normal);
    // Scenes from files are not consistently wound and surfaces are lit from the side they are
    // seen from, so the stored normal always faces the camera.
    vec3 to_eye = frame.camera_position.xyz - in_world_position;
    if (dot(n, to_eye) < 0.0) n = -n;
    GpuMaterial m = materials[in_material];
    out_normal = vec4(n, 1.0);
    out_albedo = vec4(m.albedo.rgb, 1.0);
    out_emission = vec4(m.emission.rgb, 1.0);
    // Alpha was a constant 1 "geometry" mark that nothing read (the normal's w says where
    // geometry is); it carries P23's translucency, 0 for an opaque surface as for the sky.
    out_material = vec4(m.albedo.a, m.specular.x, m.specular.y, m.specular.z);
}
