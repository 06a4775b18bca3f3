#pragma once
// The processes one training is shared among (data-parallel PPO, docs/scaling.md). Each
// process steps its share of the worlds and holds the same networks; whatever is computed
// over the batch (gradients, advantage and value statistics, the meta step, the metrics)
// is combined through these calls. Every call is collective: every process makes the
// same calls, in the same order, with buffers of the same length.
#include <span>
#include <string>
#include <vector>

namespace ffr {

/// What a process's collective calls have cost so far.
struct Traffic {
  double seconds = 0;      ///< wall time inside the calls, waiting for slower processes included
  double bytes = 0;        ///< payload this process sent
};

class Collective {
 public:
  virtual ~Collective() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }

  /// Replaces `values` by their elementwise sum over the processes; every process gets the
  /// same sums, bit for bit.
  virtual void sum(std::span<float> values) const = 0;
  /// Every process's `mine`, concatenated in rank order, at every process.
  virtual std::vector<double> all_gather(std::span<const double> mine) const = 0;
  /// Every process's `mine`, in rank order, at the root; an empty list elsewhere.
  virtual std::vector<std::string> gather(const std::string& mine) const = 0;
  /// The root's `values` at every process.
  virtual void broadcast(std::span<float> values) const = 0;
  /// The root's `value` at every process.
  virtual std::string broadcast(const std::string& value) const = 0;
  virtual Traffic traffic() const { return {}; }
};

/// This process alone: every call leaves its arguments as they are.
class SingleProcess final : public Collective {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void sum(std::span<float>) const override {}
  std::vector<double> all_gather(std::span<const double> mine) const override { return {mine.begin(), mine.end()}; }
  std::vector<std::string> gather(const std::string& mine) const override { return {mine}; }
  void broadcast(std::span<float>) const override {}
  std::string broadcast(const std::string& value) const override { return value; }
};

/// A SingleProcess for the learners that train alone (the default everywhere).
const Collective& single_process();

}  // namespace ffr
