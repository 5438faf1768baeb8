// Layout of the voxelization accumulators (an r32i 3D image of (8R) x (9R) x R): channel c of
// voxel v lives at (v.x + R (c % 8), v.y + R (c / 8), v.z). Values are fixed point.
#ifndef CONESCOPE_SHADERS_SHARED_VOXEL_ACCUM_GLSL
#define CONESCOPE_SHADERS_SHARED_VOXEL_ACCUM_GLSL

// 6 channels, one per face (+X -X +Y -Y +Z -Z): crossings of that axis' raster rays with
// surfaces that face the face's way (normal within 90 degrees of it), i.e. the surfaces a
// viewer on that side sees from the front.
#define ACCUM_COUNT 0
// 6 faces x 10 channels: weight, weight * albedo rgb, weight * emission rgb, weight * normal xyz
// (the normal of the surfaces the face shows, which the light pass lights: cascade_light.comp).
#define ACCUM_FACE 6
#define ACCUM_FACE_STRIDE 10
#define ACCUM_CHANNELS 66  // 9 rows of 8
#define ACCUM_FIX 1024.0
#define ACCUM_FIX_EMISSION 64.0

ivec3 accum_texel(ivec3 v, int channel) {
    int r = cascade_resolution();
    return ivec3(v.x + r * (channel % 8), v.y + r * (channel / 8), v.z);
}

#endif
