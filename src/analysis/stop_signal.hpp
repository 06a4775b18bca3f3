#pragma once
#include <atomic>

namespace ffr {

/// A stop flag that SIGINT and SIGTERM set (the handlers are installed on the first call),
/// so that an interrupted training or analysis checkpoints its work and can be rerun to
/// continue.
const std::atomic<bool>& stop_on_signal();

}  // namespace ffr
