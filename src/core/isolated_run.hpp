#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace ffr {

/// Runs `job` in a forked child process and waits for it, so that a crash inside a
/// third-party reader on a malformed file (libhdf5 and libtorch follow corrupt offsets
/// unchecked) becomes an Error here instead of killing the process. The child's results
/// stay in the child: use this to check that a read succeeds, then read again in-process.
///
/// Returns when `job` returned. Throws the child's Error with its message when `job`
/// threw one; Error("<what>: <message>") when it threw anything else; Error("<what>: it
/// crashed the process that read it (<signal>)") when the child died; after killing it,
/// Error("<what>: ... did not finish within <limit> s") when it ran past `limit` of wall
/// time; and Error("<what>: ... used more than <cpu_limit> s of CPU time") when it spun past
/// `cpu_limit`. The CPU limit is the one that stops a reader caught in a loop: it does not
/// grow with the machine's load, so it can be tight where the wall limit cannot.
/// The child's stderr is discarded: it would only repeat the crash report. The child may
/// allocate `memory_budget` bytes beyond what the process holds; past that its allocations
/// fail, which comes back as an Error too.
void run_isolated(const std::function<void()>& job, const std::string& what, std::chrono::seconds limit,
                  std::uint64_t memory_budget, std::chrono::seconds cpu_limit = std::chrono::seconds::max());

/// The memory budget for a job that reads the file `path`: 1 GiB plus `expansion` times the
/// file's size (what the reader may unpack it into); 1 GiB when it cannot be sized.
std::uint64_t read_budget(const std::string& path, std::uint64_t expansion);

}  // namespace ffr
