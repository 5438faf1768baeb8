// The value a shader stores into an image of kAddedRadianceFormat (B10G11R11 unsigned floats,
// core/render/frame_resources.h: specular-radiance, subsurface-radiance). Vulkan lets a device
// convert to these formats by rounding to nearest or towards zero; llvmpipe truncates, which
// would darken every stored value by half a step on average (0.8 % in r and g, 1.6 % in b) and
// shift it towards yellow. So each channel is rounded here to the nearest value the format
// holds (6 mantissa bits in r and g, 5 in b), which either conversion then keeps exactly. GLSL only.
#ifndef CONESCOPE_SHADERS_SHARED_ADDED_RADIANCE_GLSL
#define CONESCOPE_SHADERS_SHARED_ADDED_RADIANCE_GLSL

// x >= 0 rounded to `bits` mantissa bits (the format's largest value, 65024, at most).
float round_to_unsigned_float(float x, int bits) {
    if (!(x > 0.0)) return 0.0;  // also NaN
    int e;
    float f = frexp(min(x, 65024.0), e);  // x = f 2^e, f in [0.5, 1)
    float steps = exp2(float(bits + 1));
    return ldexp(round(f * steps) / steps, e);
}

vec4 added_radiance_texel(vec3 rgb) {
    return vec4(round_to_unsigned_float(rgb.r, 6), round_to_unsigned_float(rgb.g, 6), round_to_unsigned_float(rgb.b, 5), 1.0);
}

#endif
