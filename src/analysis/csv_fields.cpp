#include "analysis/csv_fields.hpp"

#include <cmath>
#include <sstream>

namespace ffr {

std::string csv_pair(const MeanSem& m) {
  std::ostringstream out;
  out << m.mean << ',' << m.sem;
  return out.str();
}

std::string csv_seed_sem(double sem) {
  std::ostringstream out;
  if (!std::isnan(sem)) out << sem;
  return out.str();
}

std::string csv_seed_sems(const MetricsSummary& s) {
  return csv_seed_sem(s.congruence_seed_sem) + ',' + csv_seed_sem(s.conflict_rate_seed_sem) + ',' +
         csv_seed_sem(s.average_time_seed_sem);
}

}  // namespace ffr
