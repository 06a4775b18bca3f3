#pragma once
// The analyses' CSV columns of a metric: "mean,sem", and seed SEMs that are empty where
// nothing was pooled over seeds.
#include <string>

#include "env/rollout.hpp"

namespace ffr {

/// "mean,sem" of a MeanSem.
std::string csv_pair(const MeanSem& m);

/// A seed SEM as a CSV field: empty where it is NaN (nothing pooled over seeds).
std::string csv_seed_sem(double sem);

/// The header of the fields csv_seed_sems writes; every analysis CSV ends in them.
inline constexpr const char* kSeedSemColumns = "MC_seed_sem,CR_seed_sem,AT_seed_sem";

/// The seed SEMs of MC, CR and AT of a summary (kSeedSemColumns), all empty where it pools
/// no trained seeds.
std::string csv_seed_sems(const MetricsSummary& s);

}  // namespace ffr
