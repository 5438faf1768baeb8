// The upscale's fail list (P17): pixels no low-resolution neighbour could stand for, which
// `fail-trace` traces at full resolution. The buffer `fail-pixels` holds a count of every fail
// case, the list's capacity (then 2 words of padding, 16 bytes; `fail-reset` writes both) and
// one 32-bit word per listed pixel, x in the low 16 bits and y in the high (images are at most
// 16384 wide on any device), 4 bytes a pixel instead of a uvec2's 8. The capacity
// (core/passes/screen_diffuse.cpp) is max(trace.fail_list_fraction x pixels,
// trace.fail_list_min_entries), at most one entry a pixel: 1/8 of 1920x1080 (a frame of the demo
// there has 0.05 % fail cases) is 6.9 MiB less than one entry a pixel; small frames, whose fail
// share is larger (24 % at 64x36), get an entry a pixel from the minimum. A frame with more fail
// cases than the capacity traces none of them (upscale.comp). GLSL only.
#ifndef CONESCOPE_SHADERS_SHARED_FAIL_LIST_GLSL
#define CONESCOPE_SHADERS_SHARED_FAIL_LIST_GLSL

uint pack_fail_pixel(ivec2 pixel) { return uint(pixel.x) | (uint(pixel.y) << 16); }
ivec2 unpack_fail_pixel(uint packed) { return ivec2(int(packed & 0xffffu), int(packed >> 16)); }

#endif
