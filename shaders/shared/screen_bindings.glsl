// Bindings shared by the screen-space trace passes (screen-trace, fail-trace).
#ifndef CONESCOPE_SHADERS_SHARED_SCREEN_BINDINGS_GLSL
#define CONESCOPE_SHADERS_SHARED_SCREEN_BINDINGS_GLSL
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 4) uniform sampler3D precombined;
layout(set = 0, binding = 5) uniform sampler3D far_cones;
layout(set = 0, binding = 6) uniform sampler3D tex_bounce_bounce;
layout(set = 0, binding = 7) uniform sampler3D tex_occlusion;
layout(set = 0, binding = 10) readonly buffer Lights { GpuPointLight lights[]; };
layout(set = 0, binding = 11) readonly buffer EmitterClusters { uvec4 emitter_header; GpuEmitterCluster emitter_clusters[]; };
layout(set = 0, binding = 12) readonly buffer EmitterTriangles { GpuEmitterTriangle emitter_triangles[]; };
layout(set = 0, binding = 13) uniform sampler2DArray occlusion_array;  // P19-P21, 16 layers, 1 = open
layout(set = 0, binding = 16) uniform sampler2D ssdo_curvature;        // P25: 0 flat .. 1 creased or occluded
layout(push_constant) uniform Push { TracePush push; };
// P22: the particles' occlusion volume shadows the pixels' sun cone (22: constants, 23: texture).
#define PARTICLE_VOLUME_BINDING 22
#include "particle_volume.glsl"
#endif
