// The upscale's fail list (P17): pixels no low-resolution neighbour could stand for, which
// `fail-trace` traces at full resolution. The buffer `fail-pixels` holds a count (then 3 words
// of padding, 16 bytes) and one 32-bit word per pixel, x in the low 16 bits and y in the high
// (images are at most 16384 wide on any device), 4 bytes a pixel instead of a uvec2's 8:
// 7.9 MiB less at 1920x1080 (core/passes/screen_diffuse.cpp sizes it). GLSL only.
#ifndef CONESCOPE_SHADERS_SHARED_FAIL_LIST_GLSL
#define CONESCOPE_SHADERS_SHARED_FAIL_LIST_GLSL

uint pack_fail_pixel(ivec2 pixel) { return uint(pixel.x) | (uint(pixel.y) << 16); }
ivec2 unpack_fail_pixel(uint packed) { return ivec2(int(packed & 0xffffu), int(packed >> 16)); }

#endif
