// The move ordering on every built-in shape pair at N = 12 (phi as a start has a loop to
// open): complete, and replayed one move at a time it never disintegrates the structure
// or closes a non-target loop, judged by the environment's own rules, and ends with the
// target links.
#include <gtest/gtest.h>

#include <string>

#include "env/conflicts.hpp"
#include "env/shapes.hpp"
#include "plan/ordering.hpp"
#include "plan/path_planner.hpp"

namespace ffr {
namespace {

constexpr const char* kShapes[] = {"rectangle", "triangle", "arrow", "phi"};

class OrderingOnShapePair : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(OrderingOnShapePair, KeepsTheStructureConnected) {
  const auto [from, to] = GetParam();
  const Task task = make_task(std::string(kShapes[from]) + ":" + kShapes[to], make_builtin_shape(kShapes[from], 12),
                              make_builtin_shape(kShapes[to], 12), true);
  PlanSettings settings;
  settings.planner.iterations = 400;
  const Ordering ordering = order_moves(task, settings, 0.25, [&](const PathRequest& r) {
    return plan_path(r, settings.planner);
  });
  ASSERT_TRUE(ordering.complete) << ordering.failure;

  std::vector<int> parents = task.start.parents;
  LinkGraph graph = LinkGraph::from_parents(parents);
  ModuleMask unmoved = module_bit(task.size()) - 1, placed = 0;
  const ModuleMask anchors = anchor_modules(task);
  for (const Move& move : ordering.moves) {
    const int i = move.module;
    ASSERT_GE(move.path.size(), 2u);
    const bool drives = move.kind != MoveKind::release;
    ASSERT_TRUE(!move.departs || (unmoved & module_bit(i)));
    if (drives && (unmoved & module_bit(i))) {
      EXPECT_EQ(graph.neighbours(i) & ~(parents[i] >= 0 ? module_bit(parents[i]) : 0), 0u)
          << "module " << i << " leaves with children";
    }
    if (move.departs) {
      ASSERT_GE(parents[i], 0);
      const LinkGraph before = graph;
      graph.unlink(i, parents[i]);
      parents[i] = kNoParent;
      EXPECT_FALSE(is_disintegration(before, graph, i)) << "module " << i;
    }
    if (drives) unmoved &= ~module_bit(i);
    // What is left of the start structure stays in one piece.
    if (unmoved != 0) {
      EXPECT_TRUE(graph.connects(unmoved, unmoved));
    }
    if (move.kind != MoveKind::to_slot) continue;
    placed |= module_bit(i);
    const int tp = task.target_parent[i];
    EXPECT_TRUE((anchors & module_bit(i)) || (tp >= 0 && (placed & module_bit(tp)))) << "slot before its parent";
    const auto latch = [&](int child, int parent) {
      EXPECT_FALSE(is_closure(graph, task.target_links, child, parent)) << child << " -> " << parent;
      graph.link(child, parent);
      parents[child] = parent;
    };
    if (tp >= 0 && (placed & module_bit(tp))) latch(i, tp);
    for (int a = 0; a < task.size(); ++a) {
      if ((placed & module_bit(a)) && a != i && task.target_parent[a] == i && parents[a] != i) latch(a, i);
    }
  }
  EXPECT_EQ(graph, task.target_links);
}

std::vector<std::pair<int, int>> all_pairs() {
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) pairs.emplace_back(a, b);
  }
  return pairs;
}

INSTANTIATE_TEST_SUITE_P(BuiltInShapes, OrderingOnShapePair, ::testing::ValuesIn(all_pairs()),
                         [](const auto& pair) {
                           return std::string(kShapes[pair.param.first]) + "_to_" + kShapes[pair.param.second];
                         });

TEST(Ordering, AnchorsAreTheRootsAndOneModuleOfTheLoop) {
  const Task phi = make_task("r2phi", make_builtin_shape("rectangle", 12), make_builtin_shape("phi", 12), true);
  EXPECT_EQ(mask_count(anchor_modules(phi)), 1);
  const Task tri = make_task("r2t", make_builtin_shape("rectangle", 12), make_builtin_shape("triangle", 12), true);
  const ModuleMask anchors = anchor_modules(tri);
  ASSERT_EQ(mask_count(anchors), 1);
  EXPECT_EQ(tri.target_parent[std::countr_zero(anchors)], kNoParent);
}

}  // namespace
}  // namespace ffr
