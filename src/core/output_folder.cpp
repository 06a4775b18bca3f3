#include "core/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "core/error.hpp"
#include "core/file_io.hpp"

namespace ffr {
namespace fs = std::filesystem;

namespace {

/// The holder's pid as the lock file records it ("" when it cannot be read).
std::string holder_of(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return "";
  std::string pid(text, static_cast<std::size_t>(n));
  pid.erase(std::find_if(pid.begin(), pid.end(), [](char c) { return c < '0' || c > '9'; }), pid.end());
  return pid;
}

/// "a, b, c and 4 more": enough of a folder's contents to recognise it.
std::string some_of(const std::vector<std::string>& names) {
  std::string text;
  const std::size_t shown = std::min<std::size_t>(names.size(), 3);
  for (std::size_t k = 0; k < shown; ++k) text += (k == 0 ? "" : ", ") + names[k];
  if (names.size() > shown) text += " and " + std::to_string(names.size() - shown) + " more";
  return text;
}

}  // namespace

OutputLock::OutputLock(const std::string& lock_file, const std::string& place) {
  fd_ = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("cannot lock " + place + ": cannot create '" + lock_file + "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int reason = errno;
    const std::string pid = holder_of(fd_);
    ::close(fd_);
    fd_ = -1;
    if (reason != EWOULDBLOCK) throw Error("cannot lock " + place + ": " + std::strerror(reason));
    throw Error(place + " is being written by another ffr process" + (pid.empty() ? "" : " (pid " + pid + ")") +
                "; wait for it to finish, or choose another --out");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  // The pid only serves the message of a refused process; the lock holds without it.
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
}

OutputLock::OutputLock(OutputLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);
}

std::vector<std::string> folder_contents(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    std::string name = entry.path().filename().string();
    if (name != kLockFileName) names.push_back(std::move(name));
  }
  std::sort(names.begin(), names.end());
  return names;
}

OutputLock claim_output_dir(const std::string& dir, ExistingOutput existing, const std::string& alternative) {
  ensure_writable_dir(dir);
  OutputLock lock((fs::path(dir) / kLockFileName).string(), "output folder '" + dir + "'");
  if (existing == ExistingOutput::refuse) {
    if (const std::vector<std::string> names = folder_contents(dir); !names.empty()) {
      throw Error("output folder '" + dir + "' already holds " + some_of(names) + "; " +
                  (alternative.empty() ? "" : alternative + ", ") +
                  "choose another --out, or pass --overwrite to replace what this command writes");
    }
  }
  return lock;
}

OutputLock claim_output_file(const std::string& file, ExistingOutput existing) {
  const fs::path target(file);
  ensure_writable_dir(target.has_parent_path() ? target.parent_path().string() : ".");
  OutputLock lock(file + ".lock", "output file '" + file + "'");
  std::error_code ec;
  if (existing == ExistingOutput::refuse && fs::exists(target, ec)) {
    throw Error("output file '" + file + "' already exists; choose another --out, or pass --overwrite to replace it");
  }
  return lock;
}

}  // namespace ffr
