#include "analysis/outcome.hpp"

#include <cstdio>
#include <filesystem>

#include "analysis/process_group.hpp"
#include "core/error.hpp"

namespace ffr {

namespace fs = std::filesystem;

void report_outcome(const AnalysisOutcome& outcome, const std::string& out, const std::string& name) {
  if (outcome.worker) {
    const ProcessGroup& group = ProcessGroup::world();
    std::fprintf(stderr, "[rank %d/%d] share done; rank 0 writes the results into %s\n", group.rank(), group.size(),
                 out.c_str());
    return;
  }
  if (!outcome.complete) {
    std::fprintf(stderr, "interrupted: finished runs and evaluations are kept in %s; rerun the same command to continue\n",
                 out.c_str());
    return;
  }
  const WorkCounts& w = outcome.work;
  std::printf("runs: %d trained, %d resumed, %d reused · evaluations: %d computed, %d reused\n", w.trained, w.resumed,
              w.reused, w.evaluated, w.evaluations_reused);
  const std::string stem = (fs::path(out) / name).string();
  if (outcome.plot == PlotStatus::gnuplot_failed) {
    throw Error("gnuplot failed to draw " + stem + ".gp (its messages are above); " + stem +
                ".csv and the manifest are written");
  }
  if (outcome.plot == PlotStatus::gnuplot_missing) {
    std::fprintf(stderr, "ffr: warning: no figure: gnuplot is not on PATH (install gnuplot-nox, then run gnuplot %s.gp "
                 "in %s)\n", name.c_str(), out.c_str());
  }
  std::printf("wrote %s.csv, %s.{gp%s}, %s\n", stem.c_str(), stem.c_str(),
              outcome.plot == PlotStatus::written ? ",png,svg" : "",
              (fs::path(out) / "manifest.json").string().c_str());
}

}  // namespace ffr
