#pragma once
#include <memory>
#include <optional>

#include "learn/method.hpp"

namespace ffr {

/// One factory per algorithm file (ippo.cpp, mfppo.cpp, copo.cpp, appo.cpp).
std::unique_ptr<Method> make_ippo1();
std::unique_ptr<Method> make_ippo2();
std::unique_ptr<Method> make_mfppo();
std::unique_ptr<Method> make_copo(double lcf_std_init);
/// APPO with learned alpha_i; with `fixed_alpha`, alpha frozen for all modules.
std::unique_ptr<Method> make_appo(int modules, std::optional<double> fixed_alpha);

}  // namespace ffr
