#pragma once
// The message of the ffr::Error a piece of code throws, for tests of refusals.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"

namespace ffr::test {

/// The message of the Error that `f` throws; fails the test when it throws nothing.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected ffr::Error";
  return {};
}

}  // namespace ffr::test
