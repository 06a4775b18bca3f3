#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "env/assignment.hpp"
#include "core/error.hpp"

namespace ffr {
namespace {

using ::testing::HasSubstr;

double total_cost(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row) {
  double total = 0.0;
  for (int i = 0; i < static_cast<int>(column_of_row.size()); ++i) total += cost(i, column_of_row[i]);
  return total;
}

double brute_force_minimum(const Eigen::MatrixXd& cost) {
  std::vector<int> permutation(static_cast<std::size_t>(cost.rows()));
  std::iota(permutation.begin(), permutation.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, total_cost(cost, permutation));
  } while (std::next_permutation(permutation.begin(), permutation.end()));
  return best;
}

bool is_permutation_of_columns(const std::vector<int>& column_of_row, int n) {
  std::vector<int> sorted = column_of_row;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> expected(n);
  std::iota(expected.begin(), expected.end(), 0);
  return sorted == expected;
}

Eigen::MatrixXd random_matrix(std::mt19937_64& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> value(lo, hi);
  Eigen::MatrixXd cost(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) cost(i, j) = value(rng);
  }
  return cost;
}

// Small integer costs: many ties and many equally optimal assignments.
Eigen::MatrixXd random_integer_matrix(std::mt19937_64& rng, int n) {
  std::uniform_int_distribution<int> value(0, 3);
  Eigen::MatrixXd cost(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) cost(i, j) = value(rng);
  }
  return cost;
}

void expect_optimal(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows());
  const std::vector<int> assignment = solve_assignment(cost);
  ASSERT_EQ(static_cast<int>(assignment.size()), n);
  ASSERT_TRUE(is_permutation_of_columns(assignment, n)) << cost;
  EXPECT_NEAR(total_cost(cost, assignment), brute_force_minimum(cost), 1e-9) << cost;
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937_64 rng(20230817);
  for (int n = 1; n <= 7; ++n) {
    for (int trial = 0; trial < 60; ++trial) expect_optimal(random_matrix(rng, n, 0.0, 10.0));
  }
}

TEST(Assignment, MatchesBruteForceWithNegativeCosts) {
  std::mt19937_64 rng(7);
  for (int n = 1; n <= 7; ++n) {
    for (int trial = 0; trial < 30; ++trial) expect_optimal(random_matrix(rng, n, -50.0, 50.0));
  }
}

TEST(Assignment, MatchesBruteForceWithManyTies) {
  std::mt19937_64 rng(99);
  for (int n = 1; n <= 7; ++n) {
    for (int trial = 0; trial < 60; ++trial) expect_optimal(random_integer_matrix(rng, n));
  }
}

TEST(Assignment, SolvesHandCases) {
  Eigen::MatrixXd three(3, 3);
  three << 4, 1, 3,
           2, 0, 5,
           3, 2, 2;
  EXPECT_EQ(solve_assignment(three), (std::vector<int>{1, 0, 2}));

  // The greedy choice (row 0 takes its cheapest column) is wrong here.
  Eigen::MatrixXd trap(2, 2);
  trap << 1, 2,
          1, 100;
  EXPECT_EQ(solve_assignment(trap), (std::vector<int>{1, 0}));

  Eigen::MatrixXd anti_diagonal = Eigen::MatrixXd::Constant(4, 4, 10.0);
  for (int i = 0; i < 4; ++i) anti_diagonal(i, 3 - i) = 0.0;
  EXPECT_EQ(solve_assignment(anti_diagonal), (std::vector<int>{3, 2, 1, 0}));

  Eigen::MatrixXd single(1, 1);
  single << -3.5;
  EXPECT_EQ(solve_assignment(single), (std::vector<int>{0}));
}

TEST(Assignment, EmptyMatrixGivesEmptyAssignment) {
  EXPECT_TRUE(solve_assignment(Eigen::MatrixXd(0, 0)).empty());
}

TEST(Assignment, LargeMatrixHasNoImprovingSwap) {
  std::mt19937_64 rng(5);
  const int n = 64;
  const Eigen::MatrixXd cost = random_matrix(rng, n, 0.0, 1.0);
  const std::vector<int> assignment = solve_assignment(cost);
  ASSERT_TRUE(is_permutation_of_columns(assignment, n));
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double kept = cost(a, assignment[a]) + cost(b, assignment[b]);
      const double swapped = cost(a, assignment[b]) + cost(b, assignment[a]);
      EXPECT_LE(kept, swapped + 1e-12) << "rows " << a << " and " << b;
    }
  }
}

TEST(Assignment, RejectsNonSquareMatrix) {
  try {
    solve_assignment(Eigen::MatrixXd::Zero(2, 3));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("square"));
    EXPECT_THAT(e.what(), HasSubstr("2x3"));
  }
}

TEST(Assignment, RejectsNonFiniteEntries) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    Eigen::MatrixXd cost = Eigen::MatrixXd::Ones(3, 3);
    cost(1, 2) = bad;
    try {
      solve_assignment(cost);
      FAIL() << "no error for " << bad;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("non-finite"));
      EXPECT_THAT(e.what(), HasSubstr("(1, 2)"));
    }
  }
}

TEST(SquaredDistanceCosts, HoldsSquaredDistancesFromRowsToColumns) {
  const std::vector<Eigen::Vector2d> from{{0.0, 0.0}, {1.0, 2.0}};
  const std::vector<Eigen::Vector2d> to{{3.0, 4.0}, {1.0, 0.0}, {-1.0, 2.0}};
  const Eigen::MatrixXd cost = squared_distance_costs(from, to);
  ASSERT_EQ(cost.rows(), 2);
  ASSERT_EQ(cost.cols(), 3);
  EXPECT_DOUBLE_EQ(cost(0, 0), 25.0);
  EXPECT_DOUBLE_EQ(cost(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(cost(0, 2), 5.0);
  EXPECT_DOUBLE_EQ(cost(1, 0), 8.0);
  EXPECT_DOUBLE_EQ(cost(1, 1), 4.0);
  EXPECT_DOUBLE_EQ(cost(1, 2), 4.0);
  EXPECT_EQ(squared_distance_costs({}, {}).size(), 0);
}

}  // namespace
}  // namespace ffr
