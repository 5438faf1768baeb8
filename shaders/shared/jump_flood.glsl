// Jump flooding (P24's distance fields, issue 15), shared by the three passes that build them
// (cascade-jfa-seed, cascade-jfa-step, cascade-distance) and by C++ (the test's reference reads
// the same occupancy rule). GLSL and C++ alike: float literals with an f, no swizzles.
//
// Per level, two fields: geometry (a voxel any of whose faces has an occlusion of at least
// JFA_OCCUPIED) and lights (a voxel that emits, or holds a point light). Each voxel keeps the
// nearest seed found so far, packed as x | y << 10 | z << 20 (voxel indices inside the level),
// JFA_NONE where none is known. The seed texture cascade-jfa-seeds is (4 R) x (C R) x R R32UI:
// slot 2 * field + parity, so each step reads one parity and writes the other.
// Steps: R/2, R/4, ..., 1, then 1 again (the "JFA+1" pass, which mends most of the plain
// algorithm's rare errors: Rong and Tan 2006). Distances are in voxels of the level, from the
// voxel's centre to the seed voxel's centre; 2 R where a level has no seed at all.
#ifndef CONESCOPE_SHADERS_SHARED_JUMP_FLOOD_GLSL
#define CONESCOPE_SHADERS_SHARED_JUMP_FLOOD_GLSL

#define JFA_NONE 0xFFFFFFFFu
#define JFA_OCCUPIED 0.25f
#define JFA_FIELD_GEOMETRY 0
#define JFA_FIELD_LIGHTS 1

uint jfa_pack(ivec3 v) { return uint(v.x) | (uint(v.y) << 10) | (uint(v.z) << 20); }
ivec3 jfa_unpack(uint s) { return ivec3(int(s & 1023u), int((s >> 10) & 1023u), int((s >> 20) & 1023u)); }

// Step size of run `iteration` (0-based) for resolution r (a power of two): r/2, ..., 1, 1.
int jfa_step(int r, int iteration) { return max(r >> (iteration + 1), 1); }
// Runs of the step pass: log2(r) halvings plus the final 1.
int jfa_step_count(int r) {
    int n = 0;
    while ((1 << n) < r) ++n;
    return n + 1;
}

#endif
