// Layout of the voxelization accumulators (an r32i 3D image of (8R) x (6R) x R): channel c of
// voxel v lives at (v.x + R (c % 8), v.y + R (c / 8), v.z). Values are fixed point.
#ifndef CONESCOPE_SHADERS_SHARED_VOXEL_ACCUM_GLSL
#define CONESCOPE_SHADERS_SHARED_VOXEL_ACCUM_GLSL

#define ACCUM_COUNT 0        // 3 channels: surface crossings seen by the X, Y, Z rasters
#define ACCUM_NORMAL 3       // 3 channels: sum of unit normals
#define ACCUM_FACE 6         // 6 faces x 7 channels: weight, weight * albedo rgb, weight * emission rgb
#define ACCUM_FACE_STRIDE 7
#define ACCUM_CHANNELS 48
#define ACCUM_FIX 1024.0
#define ACCUM_FIX_EMISSION 64.0

ivec3 accum_texel(ivec3 v, int channel) {
    int r = cascade_resolution();
    return ivec3(v.x + r * (channel % 8), v.y + r * (channel / 8), v.z);
}

#endif
