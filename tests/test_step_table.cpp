// StepTable: the trainer's rollout storage, steps x agents x width in one contiguous
// block, which torch::from_blob and GAE read flat.
#include <gtest/gtest.h>

#include <numeric>

#include "learn/step_table.hpp"

namespace ffr {
namespace {

TEST(StepTable, ViewsByStepAndAgentAddressTheFlatLayout) {
  StepTable<int> table(3, 4, 2);  // 3 steps, 4 agents, 2 values each
  ASSERT_EQ(table.all().size(), 24u);
  std::iota(table.all().begin(), table.all().end(), 0);
  // Flat index (t * agents + k) * width + j.
  EXPECT_EQ(table.step(1).size(), 8u);
  EXPECT_EQ(table.step(1).front(), 8);
  EXPECT_EQ(table.step(2).back(), 23);
  EXPECT_EQ(table.row(2, 1).size(), 2u);
  EXPECT_EQ(table.row(2, 1)[0], (2 * 4 + 1) * 2);
  EXPECT_EQ(table.row(2, 1)[1], (2 * 4 + 1) * 2 + 1);
  // Writes through a view land in the flat block.
  table.row(0, 3)[1] = -1;
  EXPECT_EQ(table.all()[7], -1);
  table.fill(5);
  EXPECT_EQ(std::accumulate(table.all().begin(), table.all().end(), 0), 5 * 24);
  EXPECT_EQ(table.width(), 2);
}

TEST(StepTable, WidthOneTablesIndexSamplesByFlatRow) {
  StepTable<float> valid(2, 3);
  valid.at(1, 2) = 1.0f;
  EXPECT_EQ(valid.row_value(1 * 3 + 2), 1.0f);
  EXPECT_EQ(valid.row_value(0), 0.0f);
  const StepTable<float>& read_only = valid;
  EXPECT_EQ(read_only.step(1)[2], 1.0f);
}

}  // namespace
}  // namespace ffr
