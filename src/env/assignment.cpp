#include "env/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace ffr {

namespace {

void check_cost_matrix(const Eigen::MatrixXd& cost) {
  if (cost.rows() != cost.cols()) {
    throw Error("assignment cost matrix must be square, got " + std::to_string(cost.rows()) + "x" +
                std::to_string(cost.cols()));
  }
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      if (!std::isfinite(cost(i, j))) {
        throw Error("assignment cost matrix has a non-finite entry at (" + std::to_string(i) + ", " +
                    std::to_string(j) + ")");
      }
    }
  }
}

}  // namespace

// Rows enter one at a time. Each entry grows a Dijkstra-like tree of tight edges over the
// reduced costs cost(i, j) - row_potential[i] - col_potential[j] >= 0 until it reaches a free
// column, then flips the assignment along that path. Column n is a virtual column that
// holds the entering row, so the path always starts from a column.
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost) {
  check_cost_matrix(cost);
  const int n = static_cast<int>(cost.rows());
  constexpr int kFree = -1;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();

  std::vector<double> row_potential(n, 0.0);
  std::vector<double> col_potential(n + 1, 0.0);
  std::vector<int> row_of_col(n + 1, kFree);
  std::vector<double> slack(n + 1);
  std::vector<int> came_from(n + 1);
  std::vector<bool> in_tree(n + 1);

  for (int entering = 0; entering < n; ++entering) {
    row_of_col[n] = entering;
    std::fill(slack.begin(), slack.end(), kInfinity);
    std::fill(came_from.begin(), came_from.end(), n);
    std::fill(in_tree.begin(), in_tree.end(), false);

    int col = n;
    do {
      in_tree[col] = true;
      const int row = row_of_col[col];
      double step = kInfinity;
      int next_col = n;
      for (int j = 0; j < n; ++j) {
        if (in_tree[j]) continue;
        const double reduced = cost(row, j) - row_potential[row] - col_potential[j];
        if (reduced < slack[j]) {
          slack[j] = reduced;
          came_from[j] = col;
        }
        if (slack[j] < step) {
          step = slack[j];
          next_col = j;
        }
      }
      // Raise the tree's potentials by the smallest slack, making at least one more edge tight.
      for (int j = 0; j <= n; ++j) {
        if (in_tree[j]) {
          row_potential[row_of_col[j]] += step;
          col_potential[j] -= step;
        } else {
          slack[j] -= step;
        }
      }
      col = next_col;
    } while (row_of_col[col] != kFree);

    while (col != n) {
      const int previous = came_from[col];
      row_of_col[col] = row_of_col[previous];
      col = previous;
    }
  }

  std::vector<int> column_of_row(n);
  for (int j = 0; j < n; ++j) column_of_row[row_of_col[j]] = j;
  return column_of_row;
}

Eigen::MatrixXd squared_distance_costs(const std::vector<Eigen::Vector2d>& from,
                                       const std::vector<Eigen::Vector2d>& to) {
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(from.size()), static_cast<Eigen::Index>(to.size()));
  for (std::size_t i = 0; i < from.size(); ++i) {
    for (std::size_t j = 0; j < to.size(); ++j) {
      cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (from[i] - to[j]).squaredNorm();
    }
  }
  return cost;
}

}  // namespace ffr
