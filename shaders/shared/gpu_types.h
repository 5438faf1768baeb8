// Every struct a shader sees, defined once for GLSL and C++ (see prelude.h).
// Spaces: world space is right-handed, metres, +Y up. Colours are linear RGB radiance unless
// named otherwise. Layouts are pinned below and by tests/gpu/struct_layout_test.
#ifndef CONESCOPE_SHADERS_SHARED_GPU_TYPES_H
#define CONESCOPE_SHADERS_SHARED_GPU_TYPES_H

#include "prelude.h"  // same directory, for GLSL and C++ alike

CS_GPU_BEGIN

// Per-frame constants, one uniform buffer per frame in flight (binding 0 of most passes).
struct FrameConstants {
    mat4 view;            // world -> view
    mat4 proj;            // view -> clip (Vulkan clip space, depth 0..1, y down)
    mat4 view_proj;       // world -> clip
    mat4 inv_view_proj;   // clip -> world
    vec4 camera_position; // xyz: eye in world metres; w: scene time in seconds
    vec4 sun_direction;   // xyz: unit vector towards the sun; w: cos(angular radius)
    vec4 sun_irradiance;  // rgb: W/m^2 at normal incidence; w: unused
    vec4 sky_radiance;    // rgb: uniform sky radiance; w: unused
    uvec4 frame_info;     // x: width, y: height, z: point light count, w: frame index
    vec4 tonemap;         // x: exposure (linear multiplier), y: operator id (TONEMAP_*), zw: unused
};

// One per cs::Material (core/scene/scene.h states the model and the ranges).
struct GpuMaterial {
    vec4 albedo;    // rgb: diffuse reflectance; a: perceptual roughness [0,1] (GGX alpha = a^2)
    vec4 emission;  // rgb: emitted radiance; a: unused
    vec4 specular;  // x: metalness [0,1]; y: dielectric F0 [0,1] (0: no specular lobe); z: translucency [0,1] (P23); w: unused
};

struct GpuPointLight {
    vec4 position_radius;  // xyz: world position; w: emitter radius (clamps 1/d^2 near the light)
    vec4 intensity;        // rgb: radiant intensity W/sr; a: unused
};

// Emissive surfaces as lights (direct_light.glsl): the static emissive triangles of the scene,
// grouped into clusters (per mesh, material and 2 m cell), each seen through one shadow cone.
struct GpuEmitterCluster {
    vec4 centre_radius;  // xyz: centre of the cluster's bounding sphere (m); w: its radius (m)
    vec4 radiance;       // rgb: emitted radiance of its triangles; a: unused
    uvec4 triangles;     // x: first triangle in the triangle buffer; y: count; zw: unused
};

struct GpuEmitterTriangle {
    vec4 a;       // xyz: world corners (m)
    vec4 b;
    vec4 c;
    vec4 normal;  // xyz: unit normal of the side that emits
};

// Push constants of the G-buffer draw: one per mesh instance.
struct DrawConstants {
    mat4 model;  // object -> world; rigid (rotation + translation), so it also maps normals
};

// Push constants of the screen-space passes (P17, P18, P25).
struct TracePush {
    uvec4 size;    // x, y: size of the image the pass writes; z: trace.scale; w: flags (TRACE_*)
    vec4 params;   // x: trace.bias (voxels); y: near/far split (voxels); z: upscale depth tolerance (relative); w: normal tolerance (cos)
    uvec4 occlusion;  // x: 1 when the screen occlusion array (P19-P21) multiplies the cones; y: full-resolution pixels per array texel (1 or 2); z: 1 when P25's curvature bias is on; w: unused
    vec4 bias;        // P25: x: ssdo.bias_flat (voxels); y: ssdo.curvature_full; zw: unused
};

// A character capsule at the frame's time (P20): segment a-b, radius r.
struct GpuCapsule {
    vec4 a_radius;  // xyz: world centre of one end sphere (m); w: radius (m)
    vec4 b;         // xyz: world centre of the other end sphere (m); w: unused
};

// A dynamic mesh at the frame's time (P21): where its baked visibility grid lies, in its own
// space and in the visibility atlas (the grids stacked along z, one slab per mesh).
struct GpuDynamicObject {
    mat4 world_to_object;  // inverse of the mesh's rigid object -> world transform at the frame's time
    vec4 grid_min;         // xyz: object-space corner of the padded grid (m); w: unused
    vec4 grid_max;         // xyz: the opposite corner (m); w: unused
    vec4 atlas;            // x: the grid's first z texel in the atlas; y: texels per axis; z: atlas depth (texels); w: unused
};

// Push constants of the screen occlusion passes (ssdo, capsule-occlusion, dynamic-occlusion).
struct OcclusionPush {
    uvec4 size;    // x, y: size of the occlusion array; z: full-resolution pixels per texel (1 or 2); w: flags (OCCLUSION_*)
    vec4 params;   // x: ssdo.radius (m); y: ssdo.samples; z: ssdo.strength (0..1); w: capsules.range (capsule radii)
    uvec4 counts;  // x: capsule count; y: dynamic object count; zw: unused
    vec4 dynamic;  // x: dynamic.strength (0..1); yzw: unused
};

// Push constants of the specular pass (P24).
struct SpecularPush {
    uvec4 size;    // x, y: size of the images it writes; z: specular.scale (full-resolution pixels per texel); w: specular.cones
    vec4 march;    // x: specular.steps (per cone); y: specular.hit_threshold (voxels); z: specular.roughness_cutoff; w: specular.glossy_below
    vec4 bias;     // x: start offset along the normal (voxels of level 0); y: 1 to write the march image
                   // (specular.march_image; else it is 1 x 1 and not written); zw: unused
    ivec4 probe;   // xy: the texel whose march is recorded into the probe buffer (-1: none); z: the serial it writes there; w: unused
};

// The march probe (the distance tab's spheres): what the specular pass's march did at one texel,
// step by step, written by that texel's invocation alone. Only the first cone the pixel marched
// is recorded (its only one below specular.glossy_below).
#define SPECULAR_PROBE_STEPS 512  // specular.steps' maximum
struct GpuMarchStep {
    vec4 point;  // xyz: where the step read the fields (world, m); w: the distance it read, min(geometry, lights), in m
    vec4 info;   // x: the level read; y: t, the distance along the cone (m); z: the cone's radius there (m); w: what the step did (SPECULAR_STEP_*)
};
struct GpuMarchProbe {
    uvec4 header;    // x: steps recorded; y: the serial of the frame that wrote it (SpecularPush.probe.z); z: how the cone ended (SPECULAR_END_*); w: cones the pixel marched
    vec4 origin;     // xyz: the march's start (world, m); w: the cone's tan(half angle)
    vec4 direction;  // xyz: the recorded cone's unit direction; w: its first hit distance (m; -1 sky, -2 out of steps)
    vec4 radiance;   // rgb: what the recorded cone gathered; a: the transmittance left at its end
    GpuMarchStep steps[SPECULAR_PROBE_STEPS];
};

// Push constants of the combine pass.
struct CombinePush {
    uvec4 flags;  // x: 1 when the specular pass ran (its images are this frame's); y: specular.scale;
                  // z: 1 when the subsurface pass ran (P23: its image is added); w: unused
};

// Push constants of the subsurface pass (P23, shaders/subsurface.comp).
struct SubsurfacePush {
    uvec4 size;    // x, y: the frame's width and height (what it writes); z: full-resolution pixels per
                   // texel of ssdo-thickness (1 or 2); w: subsurface.steps (samples along the view ray)
    vec4 params;   // x: subsurface.mfp (mean free path, m); y: subsurface.strength; z: subsurface.spread
                   // (footprint diameter per metre marched); w: unused
    ivec4 probe;   // xy: the pixel whose march is recorded into the probe buffer (-1: none); z: the
                   // frame's serial, written into the probe's header; w: unused
};

// The subsurface pass's probe (the SH lobe view's back-light samples): what the march read at
// the probe pixel, sample by sample. SUBSURFACE_PROBE_SAMPLES is subsurface.steps' maximum.
#define SUBSURFACE_PROBE_SAMPLES 32
struct GpuSubsurfaceSample {
    vec4 point;  // xyz: where the sample read the SH cascades (world, m); w: t along the view ray (m)
    vec4 seen;   // what the voxels there send towards the far side (+d): rgb radiance of the shown
                 // surfaces, a their coverage (0: they show nothing that way and add nothing)
    vec4 info;   // x: the level read; y: the footprint diameter it was chosen for (m); zw: unused
    vec4 c0, c1, c2, c3;  // the SH read there (ShVoxel, sh_cascade.glsl): per coefficient, premultiplied rgb and coverage
};
struct GpuSubsurfaceProbe {
    uvec4 header;   // x: samples recorded; y: the serial of the frame that wrote it (SubsurfacePush.probe.z);
                    // z: 1 when the pixel is translucent and marched (0: opaque or no geometry, nothing marched); w: unused
    vec4 origin;    // xyz: the visible surface point the march starts from (world, m); w: the thickness (m)
    vec4 direction; // xyz: the unit view direction marched (away from the eye); w: exp(-thickness / mfp)
    vec4 result;    // rgb: what the pixel adds (the pass's output); a: its translucency
    vec4 back;      // rgb: the coverage-weighted mean of the samples' radiance (L_back); a: the coverage summed
    GpuSubsurfaceSample samples[SUBSURFACE_PROBE_SAMPLES];
};

CS_GPU_END

#define TRACE_PRECOMBINED 1u
#define TRACE_NEAR_FAR 2u
#define TRACE_BOUNCE_ONLY 4u  // trace.debug_light: the gathered bounce alone, without the sun's and the sky's direct light
#define TRACE_LIGHTS_ONLY 8u  // trace.debug_light=lights: the direct light alone: the lights' cones, and the sky through the 16 cones' occlusion

#define OCCLUSION_SSDO 1u      // gather SSDO (else the ssdo pass writes open visibility)
#define OCCLUSION_CAPSULES 2u  // the capsule-occlusion pass runs
#define OCCLUSION_DYNAMIC 4u   // the dynamic-occlusion pass runs
#define OCCLUSION_SSDO_CONES 8u  // ssdo.enabled: the SSDO's cones go into the array (else open; it may gather for P25 alone)
#define OCCLUSION_THICKNESS 16u  // ssdo.thickness: P23's screen-space thickness is measured (else written as 2 ssdo.radius: thick)

#define SPECULAR_STEP_ADVANCE 0u  // empty space (or the pixel's own surface): stepped on by the safe distance less the radius
#define SPECULAR_STEP_COVER 1u    // a surface shown towards the cone covered part of it
#define SPECULAR_STEP_PASS 2u     // a surface seen from behind or edge-on: passed by half a voxel
#define SPECULAR_END_NO_LOBE 0u   // the pixel has no specular lobe (or no geometry): nothing marched
#define SPECULAR_END_CUTOFF 1u    // rougher than specular.roughness_cutoff: nothing marched, E / pi stands in
#define SPECULAR_END_SKY 2u       // left the top level or reached the cones' end: the sky
#define SPECULAR_END_STEPS 3u     // out of steps (specular.steps): dark beyond
#define SPECULAR_END_COVERED 4u   // surfaces covered all but 2 % of the cone
#define SPECULAR_END_NO_CONE 5u   // every GGX cone fell below the horizon

#define TONEMAP_ACES 0u
#define TONEMAP_REINHARD 1u
#define TONEMAP_CLAMP 2u

CS_GPU_ASSERT_SIZE(FrameConstants, 352);
CS_GPU_ASSERT_OFFSET(FrameConstants, inv_view_proj, 192);
CS_GPU_ASSERT_OFFSET(FrameConstants, camera_position, 256);
CS_GPU_ASSERT_OFFSET(FrameConstants, frame_info, 320);
CS_GPU_ASSERT_OFFSET(FrameConstants, tonemap, 336);
CS_GPU_ASSERT_SIZE(GpuMaterial, 48);
CS_GPU_ASSERT_SIZE(GpuPointLight, 32);
CS_GPU_ASSERT_SIZE(DrawConstants, 64);
CS_GPU_ASSERT_SIZE(GpuEmitterCluster, 48);
CS_GPU_ASSERT_SIZE(GpuEmitterTriangle, 64);
CS_GPU_ASSERT_SIZE(TracePush, 64);
CS_GPU_ASSERT_SIZE(GpuCapsule, 32);
CS_GPU_ASSERT_SIZE(GpuDynamicObject, 112);
CS_GPU_ASSERT_OFFSET(GpuDynamicObject, atlas, 96);
CS_GPU_ASSERT_SIZE(OcclusionPush, 64);
CS_GPU_ASSERT_SIZE(SpecularPush, 64);
CS_GPU_ASSERT_SIZE(GpuMarchStep, 32);
CS_GPU_ASSERT_SIZE(GpuMarchProbe, 64 + 32 * SPECULAR_PROBE_STEPS);
CS_GPU_ASSERT_SIZE(CombinePush, 16);
CS_GPU_ASSERT_SIZE(SubsurfacePush, 48);
CS_GPU_ASSERT_SIZE(GpuSubsurfaceSample, 112);
CS_GPU_ASSERT_SIZE(GpuSubsurfaceProbe, 80 + 112 * SUBSURFACE_PROBE_SAMPLES);

#endif
