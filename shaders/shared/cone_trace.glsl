// Cone tracing through the pre-combined direction texture (P13), shared by the far-cone pass
// (P14) and the screen-space trace (P17). The including shader declares `cascade` and a
// sampler3D `precombined` first.
#ifndef CONESCOPE_SHADERS_SHARED_CONE_TRACE_GLSL
#define CONESCOPE_SHADERS_SHARED_CONE_TRACE_GLSL

// Front-to-back accumulation along direction index `dir` from distance t0 to t1 (metres) from
// `origin`, starting in level `start_level`. Returns rgb radiance and a = 1 - transmittance;
// `escaped` tells whether the cone left the top cascade (then the sky shows through).
vec4 trace_precombined(vec3 origin, int dir, float tan_half, int start_level, float t0, float t1, out bool escaped) {
    vec3 d = cascade.directions[dir].xyz;
    vec3 radiance = vec3(0.0);
    float transmittance = 1.0;
    float t = t0;
    escaped = false;
    for (int step = 0; step < 256 && transmittance > 0.01 && t < t1; ++step) {
        vec3 p = origin + d * t;
        float diameter = max(2.0 * t * tan_half, level_voxel(start_level));
        int l = level_for_footprint(p, diameter, start_level);
        if (l < 0) {
            escaped = true;
            break;
        }
        float voxel = level_voxel(l);
        // Half a voxel of the level sampled: where the footprint outgrows the top level (P16) a
        // longer step would jump over walls one voxel thick.
        float step_length = 0.5 * voxel;
        vec4 s = textureLod(precombined, cascade_uvw(dir, CASCADE_DIRECTIONS, l, level_coord(l, p)), 0.0);
        float alpha = opacity_for_half_voxel_step(s.a);
        if (s.a > 1e-4) radiance += transmittance * alpha / s.a * s.rgb;
        transmittance *= 1.0 - alpha;
        t += step_length;
    }
    if (t >= cascade.cone.w) escaped = true;
    return vec4(radiance, 1.0 - transmittance);
}

#ifdef CONE_TRACE_FACES
// Transmittance of a cone along d through the anisotropic occlusion alone (3 fetches a step):
// visibility of a light, e.g. the sun. Needs the sampler `tex_occlusion`.
float trace_transmittance(vec3 origin, vec3 d, float tan_half, int start_level, float t0, float t1) {
    ivec3 faces;
    vec3 weights;
    faces_seen(d, faces, weights);
    float transmittance = 1.0;
    float t = t0;
    for (int step = 0; step < 256 && transmittance > 0.01 && t < t1; ++step) {
        vec3 p = origin + d * t;
        float diameter = max(2.0 * t * tan_half, level_voxel(start_level));
        int l = level_for_footprint(p, diameter, start_level);
        if (l < 0) break;
        vec3 c = level_coord(l, p);
        float occ = 0.0;
        for (int a = 0; a < 3; ++a) occ += weights[a] * textureLod(tex_occlusion, cascade_uvw(faces[a], 6, l, c), 0.0).r;
        transmittance *= 1.0 - opacity_for_half_voxel_step(occ);
        t += 0.5 * level_voxel(l);
    }
    return transmittance;
}

// The reference for P13: the same trace, but every step blends the 3 faces it sees from the
// anisotropic Bounce-Bounce and occlusion textures (the including shader declares the
// samplers `tex_bounce_bounce` and `tex_occlusion`).
vec4 trace_faces(vec3 origin, vec3 d, float tan_half, int start_level, float t0, float t1, out bool escaped) {
    ivec3 faces;
    vec3 weights;
    faces_seen(d, faces, weights);
    vec3 radiance = vec3(0.0);
    float transmittance = 1.0;
    float t = t0;
    escaped = false;
    for (int step = 0; step < 256 && transmittance > 0.01 && t < t1; ++step) {
        vec3 p = origin + d * t;
        float diameter = max(2.0 * t * tan_half, level_voxel(start_level));
        int l = level_for_footprint(p, diameter, start_level);
        if (l < 0) {
            escaped = true;
            break;
        }
        float voxel = level_voxel(l);
        float step_length = 0.5 * voxel;
        vec3 c = level_coord(l, p);
        vec4 s = vec4(0.0);
        for (int a = 0; a < 3; ++a) {
            vec3 uvw = cascade_uvw(faces[a], 6, l, c);
            s += weights[a] * vec4(textureLod(tex_bounce_bounce, uvw, 0.0).rgb, textureLod(tex_occlusion, uvw, 0.0).r);
        }
        float alpha = opacity_for_half_voxel_step(s.a);
        if (s.a > 1e-4) radiance += transmittance * alpha / s.a * s.rgb;
        transmittance *= 1.0 - alpha;
        t += step_length;
    }
    if (t >= cascade.cone.w) escaped = true;
    return vec4(radiance, 1.0 - transmittance);
}
#endif

#endif
