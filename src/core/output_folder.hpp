#pragma once
// The promise that nothing a user saved is replaced without a word: an output folder or
// file is claimed before a command writes into it. docs/reliability.md lists the rules.
#include <string>
#include <vector>

namespace ffr {

/// An exclusive claim on an output place for as long as the object lives: an advisory lock
/// (flock) on `<folder>/.ffr.lock`, or on `<file>.lock` beside an output file. A second ffr
/// process that asks for the same place is refused instead of writing beside the first.
/// The kernel drops the lock when the process ends, kill -9 included, so none goes stale.
class OutputLock {
 public:
  /// Takes the lock on `lock_file` (created if missing); throws Error naming `place` when
  /// another process holds it or it cannot be created.
  OutputLock(const std::string& lock_file, const std::string& place);
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

 private:
  int fd_ = -1;
};

/// What a command may find in its output place before it writes.
enum class ExistingOutput {
  refuse,  ///< nothing: the folder must be absent or empty, the file absent
  replace  ///< anything (`--overwrite`): files of the names the command writes are replaced
};

/// The name of the lock file inside a claimed folder; it is not counted as content.
inline constexpr const char* kLockFileName = ".ffr.lock";

/// Creates `dir` when missing, checks that it can be written and locks it. With
/// ExistingOutput::refuse, a folder that already holds files is an Error that names a few
/// of them and says how to proceed: `alternative` (e.g. "continue it with --resume DIR")
/// when given, another --out, or --overwrite.
OutputLock claim_output_dir(const std::string& dir, ExistingOutput existing, const std::string& alternative = "");

/// The same for an output file: its folder is created, the lock sits beside it, and with
/// ExistingOutput::refuse an existing file is an Error.
OutputLock claim_output_file(const std::string& file, ExistingOutput existing);

/// The entries of `dir` other than the lock file, sorted; empty when `dir` does not exist.
std::vector<std::string> folder_contents(const std::string& dir);

}  // namespace ffr
