#pragma once
#include <Eigen/Core>
#include <vector>

namespace ffr {

/// Minimum-cost perfect assignment of rows to columns of a square cost matrix
/// (Hungarian algorithm with potentials, O(n^3)). Returns column_of_row.
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost);

/// Squared distances between two point sets (rows: `from`, columns: `to`).
Eigen::MatrixXd squared_distance_costs(const std::vector<Eigen::Vector2d>& from,
                                       const std::vector<Eigen::Vector2d>& to);

}  // namespace ffr
