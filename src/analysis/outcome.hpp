#pragma once
// What an analysis did and how a command tells its user: the work counts every analysis
// returns, and the closing lines of the command.
#include <string>

#include "analysis/plot.hpp"

namespace ffr {

/// What an analysis did; a rerun of a finished analysis only reuses.
struct WorkCounts {
  int trained = 0;             ///< runs started from nothing
  int resumed = 0;             ///< interrupted runs continued from their checkpoint
  int reused = 0;              ///< finished runs and existing policies used as they are
  int evaluated = 0;           ///< evaluations computed
  int evaluations_reused = 0;  ///< evaluations read back from their files
};

/// What every analysis returns besides its numbers.
struct AnalysisOutcome {
  WorkCounts work;
  PlotStatus plot = PlotStatus::written;
  bool complete = false;  ///< false when stopped: finished work is kept, no results are written
  bool worker = false;    ///< an MPI rank other than the root: its share is done, the root writes the results
};

/// Tells the user of a command where the results of analysis `name` are (or how to continue
/// after an interruption) and warns when the figure was skipped for want of gnuplot; throws
/// Error when gnuplot failed, after everything else was written.
void report_outcome(const AnalysisOutcome& outcome, const std::string& out, const std::string& name);

}  // namespace ffr
