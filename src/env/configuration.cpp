#include "env/configuration.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "env/graph.hpp"

namespace ffr {

Vec2 Configuration::centroid() const {
  Vec2 sum = Vec2::Zero();
  for (const Vec2& p : positions) sum += p;
  return positions.empty() ? sum : Vec2(sum / static_cast<double>(positions.size()));
}

void Configuration::translate(const Vec2& offset) {
  for (Vec2& p : positions) p += offset;
}

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

ValidationIssue issue(std::string rule, std::vector<int> modules, std::string message) {
  return {std::move(rule), std::move(modules), std::move(message)};
}

std::optional<ValidationIssue> check_size(const Configuration& config) {
  const std::size_t n = config.positions.size();
  if (n == 0) return issue("size", {}, "configuration has no modules");
  if (n > static_cast<std::size_t>(kMaxModules)) {
    return issue("size", {}, "configuration has " + std::to_string(n) + " modules (at most " +
                                 std::to_string(kMaxModules) + ")");
  }
  if (config.parents.size() != n) {
    return issue("size", {}, "configuration has " + std::to_string(n) + " positions but " +
                                 std::to_string(config.parents.size()) + " parents");
  }
  return std::nullopt;
}

std::optional<ValidationIssue> check_parents(const Configuration& config) {
  const int n = config.size();
  for (int i = 0; i < n; ++i) {
    const int p = config.parents[i];
    if (p == kNoParent) continue;
    if (p < 0 || p >= n) {
      return issue("parent-range", {i}, "module " + std::to_string(i) + " has parent " + std::to_string(p) +
                                            ", which is not a module index (0.." + std::to_string(n - 1) + ")");
    }
  }
  for (int i = 0; i < n; ++i) {
    if (config.parents[i] == i) return issue("self-parent", {i}, "module " + std::to_string(i) + " is its own parent");
  }
  for (int i = 0; i < n; ++i) {
    const int p = config.parents[i];
    if (p > i && config.parents[p] == i) {
      return issue("mutual-parent", {i, p},
                   "modules " + std::to_string(i) + " and " + std::to_string(p) + " are each other's parent");
    }
  }
  return std::nullopt;
}

std::optional<ValidationIssue> check_overlap(const Configuration& config, double tol) {
  const double min_distance = 2.0 * config.radius - tol;
  for (int i = 0; i < config.size(); ++i) {
    for (int j = i + 1; j < config.size(); ++j) {
      const double d = (config.positions[i] - config.positions[j]).norm();
      if (d < min_distance) {
        return issue("overlap", {i, j},
                     "modules " + std::to_string(i) + " and " + std::to_string(j) + " overlap (centre distance " +
                         number(d) + " < " + number(min_distance) + ")");
      }
    }
  }
  return std::nullopt;
}

std::optional<ValidationIssue> check_latch_gaps(const Configuration& config, double tol) {
  const double max_distance = 2.0 * config.radius + tol;
  for (int i = 0; i < config.size(); ++i) {
    const int p = config.parents[i];
    if (p == kNoParent) continue;
    const double d = (config.positions[i] - config.positions[p]).norm();
    if (d > max_distance) {
      return issue("latch-gap", {i, p},
                   "module " + std::to_string(i) + " is latched to module " + std::to_string(p) +
                       " but they do not touch (centre distance " + number(d) + " > " + number(max_distance) + ")");
    }
  }
  return std::nullopt;
}

std::optional<ValidationIssue> check_connected(const Configuration& config) {
  const LinkGraph graph = LinkGraph::from_parents(config.parents);
  const ModuleMask reached = graph.reachable(0);
  std::vector<int> unreached;
  for (int i = 0; i < config.size(); ++i) {
    if (((reached >> i) & 1U) == 0) unreached.push_back(i);
  }
  if (unreached.empty()) return std::nullopt;

  // A long list helps nobody; the first few show where the break is.
  constexpr std::size_t kNamed = 5;
  const std::size_t named = std::min(kNamed, unreached.size());
  std::string names;
  for (std::size_t k = 0; k < named; ++k) {
    const bool last_of_all = k + 1 == unreached.size() && k > 0;
    names += (k == 0 ? "" : last_of_all ? " and " : ", ") + std::to_string(unreached[k]);
  }
  if (unreached.size() > named) names += " and " + std::to_string(unreached.size() - named) + " more";
  const std::string subject = unreached.size() == 1 ? "module " + names + " is" : "modules " + names + " are";
  return issue("disconnected", std::move(unreached),
               "link graph is not connected: " + subject + " not linked to module 0");
}

}  // namespace

std::optional<ValidationIssue> validate(const Configuration& config, const ValidityTolerances& tol) {
  if (auto found = check_size(config)) return found;
  if (auto found = check_parents(config)) return found;
  if (auto found = check_overlap(config, tol.overlap)) return found;
  if (auto found = check_latch_gaps(config, tol.touching)) return found;
  return check_connected(config);
}

}  // namespace ffr
