#include "core/passes/specular_probe.h"

#include <algorithm>

#include "shaders/shared/gpu_types.h"

namespace cs {

const char* march_step_action_name(MarchStepAction a) {
    switch (a) {
        case MarchStepAction::Advance: return "advance";
        case MarchStepAction::Cover: return "cover";
        case MarchStepAction::Pass: return "pass";
    }
    return "advance";
}

const char* march_end_name(MarchEnd e) {
    switch (e) {
        case MarchEnd::NoLobe: return "no-lobe";
        case MarchEnd::Cutoff: return "cutoff";
        case MarchEnd::Sky: return "sky";
        case MarchEnd::OutOfSteps: return "out-of-steps";
        case MarchEnd::Covered: return "covered";
        case MarchEnd::NoCone: return "no-cone";
    }
    return "no-lobe";
}

MarchTrace march_trace_from(const gpu::GpuMarchProbe& probe, glm::uvec2 texel) {
    MarchTrace trace;
    trace.texel = texel;
    trace.serial = probe.header.y;
    trace.end = probe.header.z <= SPECULAR_END_NO_CONE ? MarchEnd(probe.header.z) : MarchEnd::NoLobe;
    trace.cones = int(probe.header.w);
    trace.origin = glm::vec3(probe.origin);
    trace.tan_half = probe.origin.w;
    trace.direction = glm::vec3(probe.direction);
    trace.hit_distance = probe.direction.w;
    trace.radiance = glm::vec3(probe.radiance);
    trace.transmittance = probe.radiance.a;
    const uint32_t count = std::min<uint32_t>(probe.header.x, SPECULAR_PROBE_STEPS);
    trace.steps.reserve(count);
    for (uint32_t i = 0; i < count; ++i) {
        const gpu::GpuMarchStep& s = probe.steps[i];
        MarchStep step;
        step.point = glm::vec3(s.point);
        step.distance_m = s.point.w;
        step.level = int(s.info.x);
        step.t = s.info.y;
        step.cone_radius = s.info.z;
        const uint32_t action = uint32_t(s.info.w);
        step.action = action <= SPECULAR_STEP_PASS ? MarchStepAction(action) : MarchStepAction::Advance;
        trace.steps.push_back(step);
    }
    return trace;
}

}  // namespace cs
