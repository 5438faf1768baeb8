// The visibility algebra of P19-P21 (sh_visibility.glsl) for C++: the one way C++ reads it, as
// cs::shv. Internal linkage (an unnamed namespace): each translation unit that includes this
// gets its own copy, so core, the GUI and the tests may include it side by side in one binary.
#ifndef CONESCOPE_SHADERS_SHARED_SH_VISIBILITY_CPP_H
#define CONESCOPE_SHADERS_SHARED_SH_VISIBILITY_CPP_H

#include "shaders/shared/prelude.h"

namespace cs {
namespace {
namespace shv {
using namespace cs::glsl;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"  // each includer uses a few of them
#include "shaders/shared/sh_visibility.glsl"
#pragma GCC diagnostic pop
}  // namespace shv
}  // namespace
}  // namespace cs

#endif
