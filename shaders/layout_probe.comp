#version 460
#extension GL_GOOGLE_include_directive : require
// Test shader (tests/gpu/struct_layout_test): writes every field of each shared struct with a
// value that encodes the field, through the GLSL layout, so the C++ side can read the buffer
// back through its own struct and find every value where it expects it.
#include "shared/gpu_types.h"

layout(local_size_x = 1) in;

layout(std430, set = 0, binding = 0) buffer Out {
    FrameConstants frame;
    GpuMaterial material;
    GpuPointLight light;
    DrawConstants draw;
} probe;

mat4 m(float base) {
    mat4 r;
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) r[c][row] = base + float(c * 4 + row);
    return r;
}
vec4 v(float base) { return vec4(base, base + 1.0, base + 2.0, base + 3.0); }

void main() {
    probe.frame.view = m(100.0);
    probe.frame.proj = m(200.0);
    probe.frame.view_proj = m(300.0);
    probe.frame.inv_view_proj = m(400.0);
    probe.frame.camera_position = v(500.0);
    probe.frame.sun_direction = v(510.0);
    probe.frame.sun_irradiance = v(520.0);
    probe.frame.sky_radiance = v(530.0);
    probe.frame.frame_info = uvec4(540, 541, 542, 543);
    probe.frame.tonemap = v(550.0);
    probe.material.albedo = v(600.0);
    probe.material.emission = v(610.0);
    probe.material.specular = v(620.0);
    probe.light.position_radius = v(700.0);
    probe.light.intensity = v(710.0);
    probe.draw.model = m(800.0);
}
