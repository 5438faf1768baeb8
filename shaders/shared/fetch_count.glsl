// Exact texture-fetch counting (issue 13's achieved-against-roofline): a shader that defines
// FETCH_COUNT_BINDING before including this declares the counter buffer there and a
// specialization constant COUNT_FETCHES (constant_id 0). With COUNT_FETCHES = 0, the timed
// pipeline, COUNTED(x) is x and fetch_count_flush() nothing: the specialized code is the
// uncounted shader. With 1, the counting pipeline, each invocation counts the fetches it
// evaluates in a private integer and adds it once to a 64-bit counter (two words, carried), so
// a count is exact and the image the shader writes does not change. The host reads the counter
// before and after a frame (core/graph/fetch_counter.h); it is never reset.
// Without FETCH_COUNT_BINDING (e.g. fail_trace.comp, which shares screen_trace.glsl) COUNTED(x) is x.
#ifndef CONESCOPE_SHADERS_SHARED_FETCH_COUNT_GLSL
#define CONESCOPE_SHADERS_SHARED_FETCH_COUNT_GLSL

#ifdef FETCH_COUNT_BINDING
layout(constant_id = 0) const uint COUNT_FETCHES = 0u;
layout(set = 0, binding = FETCH_COUNT_BINDING, std430) buffer FetchCount { uint fetch_count_lo; uint fetch_count_hi; };
uint fetch_count_local = 0u;
// Adds n fetches to this invocation's count; returns 0 so it can sit in an expression.
uint fetch_count_add(uint n) {
    if (COUNT_FETCHES != 0u) fetch_count_local += n;
    return 0u;
}
// Call once, at the end of main: adds the invocation's count to the counter.
void fetch_count_flush() {
    if (COUNT_FETCHES == 0u || fetch_count_local == 0u) return;
    uint before = atomicAdd(fetch_count_lo, fetch_count_local);
    if (before + fetch_count_local < before) atomicAdd(fetch_count_hi, 1u);
}
#define COUNTED(fetch) (fetch_count_add(1u), (fetch))
#else
#define COUNTED(fetch) (fetch)
void fetch_count_flush() {}
#endif

#endif
