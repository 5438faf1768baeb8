#include "core/passes/subsurface_probe.h"

#include <algorithm>

#include "shaders/shared/gpu_types.h"

namespace cs {

SubsurfaceTrace subsurface_trace_from(const gpu::GpuSubsurfaceProbe& probe, glm::uvec2 pixel) {
    SubsurfaceTrace trace;
    trace.pixel = pixel;
    trace.serial = probe.header.y;
    trace.marched = probe.header.z != 0u;
    if (!trace.marched) return trace;
    trace.origin = glm::vec3(probe.origin);
    trace.thickness_m = probe.origin.w;
    trace.direction = glm::vec3(probe.direction);
    trace.transmittance = probe.direction.w;
    trace.result = glm::vec3(probe.result);
    trace.translucency = probe.result.a;
    trace.back = glm::vec3(probe.back);
    trace.covered = probe.back.a;
    const uint32_t count = std::min<uint32_t>(probe.header.x, SUBSURFACE_PROBE_SAMPLES);
    for (uint32_t i = 0; i < count; ++i) {
        const gpu::GpuSubsurfaceSample& s = probe.samples[i];
        SubsurfaceSample out;
        out.point = glm::vec3(s.point);
        out.t = s.point.w;
        out.seen = glm::vec3(s.seen);
        out.coverage = s.seen.a;
        out.level = int(s.info.x);
        out.footprint_m = s.info.y;
        out.sh[0] = s.c0;
        out.sh[1] = s.c1;
        out.sh[2] = s.c2;
        out.sh[3] = s.c3;
        trace.samples.push_back(out);
    }
    return trace;
}

}  // namespace cs
