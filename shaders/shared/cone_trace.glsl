// The one cone march through the cascades (P9, P10, P13, P14, P16, P17, P18, P25): every cone
// ConeScope traces (the screen trace's 16 cones and its sun cone, the far-cone pass, the voxel
// light pass's 16 cones and its sun cone, and the cone view's CPU mirror) steps, picks levels,
// composites and ends here. What a step samples is the caller's: the including shader defines
//   ConeFetch cone_fetch(int what, ConeRay ray, ConeStep at)
// after including this file, for the CONE_FETCH_* kinds it uses (`what` is a constant at every
// call, so each kind compiles to its own loop). Needs cascade.glsl (and `cascade`) first.
//
// Also compiled as C++ (core/cascades/cone_footprint.cpp includes it inside a struct that holds
// `cascade` and defines cone_fetch() with a CPU sampler), so it keeps to cascade.glsl's subset.
#ifndef CONESCOPE_SHADERS_SHARED_CONE_TRACE_GLSL
#define CONESCOPE_SHADERS_SHARED_CONE_TRACE_GLSL

// What a step samples (the `what` of cone_fetch()).
#define CONE_FETCH_PRECOMBINED 0    // P13: direction ray.direction_index of the pre-combined texture
#define CONE_FETCH_FACES 1          // the 3 faces seen, of Bounce-Bounce and occlusion (P13's reference)
#define CONE_FETCH_TRANSMITTANCE 2  // the 3 faces seen, of occlusion alone (a light's visibility)
#define CONE_FETCH_LIGHT 3          // the 3 faces seen, of occlusion and Input, Direct, Bounce Light (P10)

#define CONE_MAX_STEPS 256
// A cone this opaque stops: what it would still gather is under 1 % and is dropped.
#define CONE_MIN_TRANSMITTANCE 0.01f

// One cone: from `start` to before `end` (m along the axis from `origin`), starting in level
// `start_level`. Made by cone_ray().
struct ConeRay {
    vec3 origin;          // world, m
    vec3 direction;       // unit axis
    int direction_index;  // which of the 16 P15 directions the axis is (pre-combined fetch); -1: none
    float tan_half;       // tan of the half aperture
    int start_level;
    float start;          // distance of the first sample, m
    float end;            // no sample at or past this distance, m
    ivec3 faces;          // faces_seen(direction): the 3 faces a step blends, and their weights
    vec3 face_weights;
};

// Where one step samples.
struct ConeStep {
    vec3 position;   // world, m
    float distance;  // along the axis, m
    float diameter;  // the footprint here, m (level is what level_for_footprint gives for it)
    int level;
    vec3 coord;      // continuous voxel coordinate of `position` in `level`
};

// What one step sampled: the rate at which the cone crosses the voxel's surfaces per voxel of
// length (`occlusion`, seen_through_faces()) and up to four radiances premultiplied by it
// (P10: one trace, several textures; unused ones are 0).
struct ConeFetch {
    float occlusion;
    vec3 radiance;
    vec3 radiance1;
    vec3 radiance2;
    vec3 radiance3;
};

// What the cone gathered, front to back.
struct ConeResult {
    vec3 radiance;  // sum over steps of transmittance in front * the step's opacity * its radiance
    vec3 radiance1;
    vec3 radiance2;
    vec3 radiance3;
    float transmittance;  // what the cone lets through
    float opacity;        // 1 - transmittance (the far-cone texture's alpha)
    bool escaped;         // the cone left the top cascade or reached its end: the sky shows through
};

#ifndef __cplusplus
ConeFetch cone_fetch(int what, ConeRay ray, ConeStep at);
#endif

ConeRay cone_ray(vec3 origin, vec3 direction, int direction_index, float tan_half, int start_level, float start,
                 float end) {
    ConeRay ray;
    ray.origin = origin;
    ray.direction = direction;
    ray.direction_index = direction_index;
    ray.tan_half = tan_half;
    ray.start_level = start_level;
    ray.start = start;
    ray.end = end;
    faces_seen(direction, ray.faces, ray.face_weights);
    return ray;
}

ConeFetch cone_fetch_occlusion(float occlusion) {
    ConeFetch f;
    f.occlusion = occlusion;
    f.radiance = vec3(0.0f);
    f.radiance1 = vec3(0.0f);
    f.radiance2 = vec3(0.0f);
    f.radiance3 = vec3(0.0f);
    return f;
}

// Before what distance the level rule (level_for_footprint) surely gives level l again, l being
// what it gave at distance t: until the footprint asks for the next level, or the cone leaves
// l's box (one voxel of margin; a straight line leaves a box once). A thousandth of a voxel
// short, so that float rounding never keeps a level the rule would have left (past it the rule
// is asked again); at least t, so the level's first step is taken.
float cone_level_kept_until(ConeRay ray, int l, float t, vec3 coord_origin, vec3 coord_dir) {
    float r = float(cascade_resolution());
    float until = 1e30f;
    // floor(log2(d / (F v0)) / log2(ratio)) reaches l + 1 at d = F v0 ratio^(l+1) = F voxel(l+1).
    if (l + 1 < cascade_count()) until = CONE_FOOTPRINT_IN_VOXELS * level_voxel(l + 1) / max(2.0f * ray.tan_half, 1e-8f);
    for (int a = 0; a < 3; ++a) {
        float d = coord_dir[a];
        if (abs(d) > 1e-8f) until = min(until, ((d > 0.0f ? r - 1.0f : 1.0f) - coord_origin[a]) / d);
    }
    return max(until - 1e-3f * level_voxel(l), t);
}

// The march. A step is half the footprint, within half a voxel and a voxel of the level
// sampled (whose voxels are a quarter of the footprint or less, level_for_footprint): a wide
// cone steps a voxel, a quarter of its footprint; a narrow one (a light's
// shadow cone, a cone near its start) keeps the half-voxel step it had, since along an oblique
// path the sum of trilinear weights is only phase-free for steps a whole fraction of a voxel
// across each axis. Measured against a voxel step for all: courtyard 0.843 / 0.427 / 0.141
// against 0.838 / 0.416 / 0.125, the rest unchanged. A longer step would jump over walls one
// voxel thick, where the footprint outgrows the top level (P16) too. The level is never finer
// than the start level.
// Occlusion accumulates linearly: a sample's `occlusion` is the rate at which the cone crosses
// the voxel's surfaces per voxel of length (seen_through_faces), the cone has crossed the sum
// of rate x step, and lets through 1 - that. A surface is one plane in its voxel, so the chance
// a ray meets it grows with the distance it travels across the plane's axis, and is certain
// once it has crossed the voxel: a wall one voxel thick, smeared over two by the trilinear
// filter, still adds up to one crossing whatever the sampling phase (the trilinear weights of
// samples a voxel apart along an axis sum to one; with opacities compounded per step it let
// 10-25 % through), and a cone running alongside a wall crosses it only as fast as it closes
// on it.
// The end of the cone: it stops before `ray.end`, when it leaves the top cascade (P16: then the
// cone ends in the sky), or when it is nearly opaque. It has escaped, and the sky shows through
// what it lets through, if it left the top cascade or reached the cones' end (cascade.cone.w),
// whatever else stopped it at that step; a cone that stops at a nearer `end` (the near part of
// P18) has not escaped.
// The shape of the loop (issue 13): the level rule runs once per level the cone passes through (the
// outer loop), and the steps within a level (the inner loop) are a fetch, its compositing and a
// multiply-add for the voxel coordinate. The rule per step (a log2, a loop over levels and a box
// test, each reading the level's constants at a level that differs between invocations) was a large
// part of a step on llvmpipe, whose SIMD code runs every `if` block for all lanes (Mesa 22.3 does
// not branch around an empty mask), so a test around it alone saved nothing. Same levels, same
// samples, but for a cone that starts outside a finer level's box (with its margin) and enters it
// later: it stays in the coarser level, where the per-step rule went back to the finer one. The
// images differ from the per-step rule's by float rounding (at most 1e-3 in 1.1 on demo at
// 320x180). Measured (demo 320x180, 34 frames, median GPU ms, llvmpipe; per-step rule / this, two
// pairs): cascade-far 288 / 181 and 303 / 209, screen-trace 29.5 / 25.8 and 31.3 / 27.6.
ConeResult cone_march(ConeRay ray, int what) {
    ConeResult res;
    res.radiance = vec3(0.0f);
    res.radiance1 = vec3(0.0f);
    res.radiance2 = vec3(0.0f);
    res.radiance3 = vec3(0.0f);
    res.escaped = false;
    float transmittance = 1.0f;
    float crossed = 0.0f;  // surfaces crossed so far (sum of rate x step in voxels)
    float t = ray.start;
    float start_voxel = level_voxel(ray.start_level);
    int steps = 0;
    bool marching = t < ray.end;
    while (marching) {
        // The level the rule gives here, and how far it holds.
        int level = level_for_footprint(ray.origin + ray.direction * t, max(2.0f * t * ray.tan_half, start_voxel),
                                        ray.start_level);
        if (level < 0) {
            res.escaped = true;
            break;
        }
        float voxel = level_voxel(level);
        float inv_voxel = 1.0f / voxel;
        vec3 coord_origin = level_coord(level, ray.origin);
        vec3 coord_dir = ray.direction * inv_voxel;
        float until = cone_level_kept_until(ray, level, t, coord_origin, coord_dir);
        // The steps in this level.
        do {
            ConeStep at;
            at.position = ray.origin + ray.direction * t;
            at.distance = t;
            at.diameter = max(2.0f * t * ray.tan_half, start_voxel);
            at.level = level;
            at.coord = coord_origin + coord_dir * t;
            ConeFetch s = cone_fetch(what, ray, at);
            float before = transmittance;
            // Half the footprint, between half a voxel and a voxel of the level sampled.
            float step_voxels = clamp(0.5f * at.diameter * inv_voxel, 0.5f, 1.0f);
            crossed += step_voxels * s.occlusion;
            transmittance = max(0.0f, 1.0f - crossed);
            // What this step stopped shines with the radiance of the voxel's covered part
            // (radiance premultiplied by the rate, over the rate).
            if (s.occlusion > 1e-4f) {
                float k = (before - transmittance) / s.occlusion;
                res.radiance += k * s.radiance;
                res.radiance1 += k * s.radiance1;
                res.radiance2 += k * s.radiance2;
                res.radiance3 += k * s.radiance3;
            }
            t += step_voxels * voxel;
            ++steps;
            marching = steps < CONE_MAX_STEPS && transmittance > CONE_MIN_TRANSMITTANCE && t < ray.end;
        } while (marching && t < until);
    }
    if (t >= cascade.cone.w) res.escaped = true;
    res.transmittance = transmittance;
    res.opacity = 1.0f - transmittance;
    return res;
}

#endif
