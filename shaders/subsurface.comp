#version 460
#extension GL_GOOGLE_include_directive : require
// Pass `subsurface` (upscale-combine, P23): the light that comes through a translucent object
// from its back, per pixel, for the combine to add.
//
// The SH cascades hold the light voxels send *out* (sh_cascade.glsl). The light falling on the
// object's back is read where it lands: the back faces send out albedo / pi times the
// irradiance they receive, towards the far side, i.e. along the view direction d. So the march
// starts at the visible surface and walks away from the eye through the object, `steps` samples
// at t = thickness (k + 1) / steps, the last one at the back face the screen-space thickness
// places, and at each reads what the voxels there send along +d (sh_cascade_seen of a ray
// travelling along -d: their shown surfaces' radiance and coverage). Each sample reads the level
// whose voxels hold a footprint growing with t (`spread` metres of diameter per metre, from one
// level-0 voxel): "higher cascades give the average over a wider area", so what the back of a
// thick object gathers is the mean over more of it. The samples are averaged by the coverage
// they show; interior voxels (P8's black fill) show coverage with no light, so a sample deep in
// an object darkens the mean, as it should.
//
// That outgoing radiance of the back, albedo / pi x E_back, is the diffuse transmission with
// the albedo as the transmission colour (one Lambertian scattering on the way through), so it
// needs no division by the albedo. It is frosted by the thickness with Beer-Lambert,
// exp(-thickness / mfp), and scaled by the material's translucency and subsurface.strength:
//   out = translucency x strength x exp(-thickness / mfp) x L_back.
// A look, not energy conserving: the front's diffuse is not reduced by what passes through
// (docs/pipeline-decisions.md, "Subsurface"). Pixels with translucency 0 write exactly 0, so
// the combine's sum is bit for bit the image without the pass.
//
// The probe pixel (push.probe.xy, the GUI's pick) also writes its march, sample by sample, into
// the probe buffer (GpuSubsurfaceProbe): the SH lobe view's back-light samples. Every other
// pixel pays one compare.
#include "shared/gpu_types.h"
#include "shared/cascade_types.h"
#include "shared/common.glsl"
#include "shared/added_radiance.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform Cascade { CascadeConstants cascade; };
layout(set = 0, binding = 2) uniform sampler2D gbuffer_depth;
layout(set = 0, binding = 3) uniform sampler2D gbuffer_normal;
layout(set = 0, binding = 4) uniform sampler2D gbuffer_material;  // a: translucency
layout(set = 0, binding = 5) uniform sampler2D ssdo_thickness;    // r: metres, at the SSDO's resolution
layout(set = 0, binding = 6) uniform sampler3D tex_sh;
layout(set = 0, binding = 7, r11f_g11f_b10f) uniform writeonly image2D out_subsurface;  // kAddedRadianceFormat: rgb only
layout(set = 0, binding = 8) writeonly buffer Probe { GpuSubsurfaceProbe probe; };
layout(push_constant) uniform Push { SubsurfacePush push; };

#include "shared/cascade.glsl"
#include "shared/sh_cascade.glsl"

ShVoxel sh_sample(int l, vec3 p) {
    vec3 c = level_coord(l, p);
    ShVoxel s;
    s.c0 = textureLod(tex_sh, cascade_uvw(0, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c1 = textureLod(tex_sh, cascade_uvw(1, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c2 = textureLod(tex_sh, cascade_uvw(2, SH_CASCADE_SLOTS, l, c), 0.0);
    s.c3 = textureLod(tex_sh, cascade_uvw(3, SH_CASCADE_SLOTS, l, c), 0.0);
    return s;
}

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(pixel), push.size.xy))) return;
    vec4 normal = texelFetch(gbuffer_normal, pixel, 0);
    float translucency = texelFetch(gbuffer_material, pixel, 0).a;
    bool record = all(equal(pixel, push.probe.xy));
    if (normal.w == 0.0 || translucency <= 0.0) {
        imageStore(out_subsurface, pixel, vec4(0.0));
        if (record) probe.header = uvec4(0u, uint(push.probe.z), 0u, 0u);
        return;
    }
    vec3 p = reconstruct_world_position(pixel, vec2(push.size.xy), texelFetch(gbuffer_depth, pixel, 0).r,
                                        frame.inv_view_proj);
    vec3 d = normalize(p - frame.camera_position.xyz);  // away from the eye
    ivec2 tq = min(pixel / int(push.size.z), textureSize(ssdo_thickness, 0) - 1);
    float thickness = max(texelFetch(ssdo_thickness, tq, 0).r, 0.0);
    float transmittance = exp(-thickness / push.params.x);

    int steps = int(push.size.w);
    float v0 = level_voxel(0);
    vec3 gathered = vec3(0.0);
    float covered = 0.0;
    int recorded = 0;
    for (int k = 0; k < min(steps, SUBSURFACE_PROBE_SAMPLES); ++k) {
        float t = thickness * float(k + 1) / float(steps);
        vec3 q = p + d * t;
        float footprint = v0 * CONE_FOOTPRINT_IN_VOXELS + push.params.z * t;
        int l = level_for_footprint(q, footprint, 0);
        if (l < 0) break;  // out of the top cascade
        ShVoxel sh = sh_sample(l, q);
        vec4 seen = sh_cascade_seen(sh, -d);  // what leaves towards +d, the far side
        gathered += seen.rgb * seen.a;
        covered += seen.a;
        if (record) {
            probe.samples[k].point = vec4(q, t);
            probe.samples[k].seen = seen;
            probe.samples[k].info = vec4(float(l), footprint, 0.0, 0.0);
            probe.samples[k].c0 = sh.c0;
            probe.samples[k].c1 = sh.c1;
            probe.samples[k].c2 = sh.c2;
            probe.samples[k].c3 = sh.c3;
            recorded = k + 1;
        }
    }
    vec3 back = covered > 0.0 ? gathered / covered : vec3(0.0);
    vec3 through = translucency * push.params.y * transmittance * back;
    imageStore(out_subsurface, pixel, added_radiance_texel(through));  // the transmittance: in the probe
    if (record) {
        probe.header = uvec4(uint(recorded), uint(push.probe.z), 1u, 0u);
        probe.origin = vec4(p, thickness);
        probe.direction = vec4(d, transmittance);
        probe.result = vec4(through, translucency);
        probe.back = vec4(back, covered);
    }
}
