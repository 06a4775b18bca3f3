#include "analysis/stop_signal.hpp"

#include <csignal>

namespace ffr {
namespace {

std::atomic<bool> signalled{false};
extern "C" void on_signal(int) { signalled.store(true); }

}  // namespace

const std::atomic<bool>& stop_on_signal() {
  static const bool installed = [] {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    return true;
  }();
  (void)installed;
  return signalled;
}

}  // namespace ffr
