#pragma once
// The processes an analysis runs on: this one alone, or the ranks of an MPI job
// (`mpirun -np K ffr sweep-alpha ...`). MPI is initialised only when the process was
// started by an MPI launcher and the build has MPI, so a plain `ffr` never touches it.
// docs/analysis.md ("Scale-out") explains how analyses share their work, docs/scaling.md
// how one training is shared (the group is its Collective).
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "learn/collective.hpp"

namespace ffr {

class ProcessGroup final : public Collective {
 public:
  /// The group of this process, set up on the first call (MPI_Init under a launcher) and
  /// finished at exit (MPI_Finalize).
  static ProcessGroup& world();

  int rank() const override { return rank_; }
  int size() const override { return size_; }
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
  std::vector<std::string> gather(const std::string& mine) const override;
  /// The root's `value` at every rank. Collective.
  std::string broadcast(const std::string& value) const override;

  // Collective, over MPI_COMM_WORLD.
  void sum(std::span<float> values) const override;
  std::vector<double> all_gather(std::span<const double> mine) const override;
  void broadcast(std::span<float> values) const override;
  Traffic traffic() const override { return traffic_; }

 private:
  ProcessGroup();
  /// Counts one call's payload and its time from `start` on.
  void count(std::chrono::steady_clock::time_point start, std::size_t bytes) const;

  int rank_ = 0;
  int size_ = 1;
  mutable Traffic traffic_;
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
