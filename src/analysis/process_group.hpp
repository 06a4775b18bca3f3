#pragma once
// The processes an analysis runs on: this one alone, or the ranks of an MPI job
// (`mpirun -np K ffr sweep-alpha ...`). MPI is initialised only when the process was
// started by an MPI launcher and the build has MPI, so a plain `ffr` never touches it.
// docs/analysis.md ("Scale-out") explains how the work is shared.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace ffr {

class ProcessGroup {
 public:
  /// The group of this process, set up on the first call (MPI_Init under a launcher) and
  /// finished at exit (MPI_Finalize).
  static ProcessGroup& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }
  /// Whether work item `item` of a list is this rank's: items are dealt round-robin.
  bool owns(std::size_t item) const { return item % static_cast<std::size_t>(size_) == static_cast<std::size_t>(rank_); }

  /// What the ranks did in share().
  struct Shared {
    bool stopped = false;              ///< some rank's work returned false (known everywhere)
    std::string failure;               ///< the first failed rank's error, "rank R: ..." (known everywhere)
    std::vector<std::string> reports;  ///< every rank's report(), in rank order (at the root)
  };
  /// Runs work(k) for this rank's items k < `items` until one returns false or throws, then
  /// gathers each rank's status and report() at the root. Collective; alone it just works.
  Shared share(std::size_t items, const std::function<bool(std::size_t)>& work,
               const std::function<std::string()>& report) const;

  /// Every rank's `mine`, in rank order, at the root; an empty list elsewhere. Collective.
  std::vector<std::string> gather(const std::string& mine) const;
  /// The root's `value` at every rank. Collective.
  std::string broadcast(const std::string& value) const;

 private:
  ProcessGroup();
  int rank_ = 0;
  int size_ = 1;
};

/// A rank's failure as every rank of share() learns it: the same message everywhere, so
/// the command prints it at the root alone.
class RankFailure : public Error {
 public:
  using Error::Error;
};

/// Whether this build can run under MPI.
bool mpi_available();

}  // namespace ffr
