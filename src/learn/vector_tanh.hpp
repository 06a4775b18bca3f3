#pragma once
#include <span>

namespace ffr {

/// y = tanh(x) elementwise, through glibc's vector math library at the widest vector width
/// this CPU has (AVX-512, AVX2 or SSE2; plain std::tanh off x86-64), to within 1e-7 of the
/// exact value. `y` may be `x`; the sizes must match. Results are reproducible on one
/// machine; across CPUs of different vector widths they may differ in the last bit.
void vector_tanh(std::span<const float> x, std::span<float> y);

}  // namespace ffr
