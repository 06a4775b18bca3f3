#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "env/graph.hpp"
#include "env/shape_io.hpp"
#include "env/shapes.hpp"
#include "scratch.hpp"

namespace ffr {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kShapes{"rectangle", "triangle", "arrow", "phi"};

double min_centre_distance(const Configuration& config) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < config.size(); ++i) {
    for (int j = i + 1; j < config.size(); ++j) {
      best = std::min(best, (config.positions[i] - config.positions[j]).norm());
    }
  }
  return best;
}

/// Length of the cycle that following parent pointers runs into, 0 when they end at a root.
int parent_cycle_length(const Configuration& config) {
  int module = 0;
  for (int step = 0; step < config.size(); ++step) {
    if (config.parents[module] == kNoParent) return 0;
    module = config.parents[module];
  }
  // After N steps the walk is inside the cycle; walk it once.
  int length = 0;
  int walker = module;
  do {
    walker = config.parents[walker];
    ++length;
  } while (walker != module);
  return length;
}

/// Module counts per row, bottom row first (rows = distinct y).
std::vector<int> row_sizes(const Configuration& config) {
  std::map<long long, int> rows;
  for (const Vec2& p : config.positions) ++rows[std::llround(p.y() * 1e6)];
  std::vector<int> sizes;
  for (const auto& [y, count] : rows) sizes.push_back(count);
  return sizes;
}

/// Module counts per vertical column, left column first.
std::vector<int> column_sizes(const Configuration& config) {
  std::map<long long, int> columns;
  for (const Vec2& p : config.positions) ++columns[std::llround(p.x() * 1e6)];
  std::vector<int> sizes;
  for (const auto& [x, count] : columns) sizes.push_back(count);
  return sizes;
}

bool mirror_symmetric(const Configuration& config) {
  for (const Vec2& p : config.positions) {
    const bool mirrored = std::any_of(config.positions.begin(), config.positions.end(),
                                      [&](const Vec2& q) { return (q - Vec2(-p.x(), p.y())).norm() < 1e-9; });
    if (!mirrored) return false;
  }
  return true;
}

TEST(BuiltinShapes, EveryShapeAndSizeIsValid) {
  for (const std::string& name : kShapes) {
    for (int n = kMinShapeModules; n <= kMaxShapeModules; ++n) {
      const Configuration config = make_builtin_shape(name, n);
      SCOPED_TRACE(name + " N=" + std::to_string(n));
      ASSERT_EQ(config.size(), n);
      ASSERT_EQ(static_cast<int>(config.parents.size()), n);
      EXPECT_EQ(config.name, name);
      EXPECT_DOUBLE_EQ(config.radius, 0.5);
      const auto issue = validate(config);
      EXPECT_FALSE(issue.has_value()) << issue->message;
    }
  }
}

TEST(BuiltinShapes, NeighbourSpacingIsExactlyTwoRadii) {
  for (const double radius : {0.5, 0.3, 1.25}) {
    for (const std::string& name : kShapes) {
      for (int n = kMinShapeModules; n <= kMaxShapeModules; ++n) {
        const Configuration config = make_builtin_shape(name, n, radius);
        EXPECT_NEAR(min_centre_distance(config), 2.0 * radius, 1e-9) << name << " N=" << n << " r=" << radius;
        EXPECT_FALSE(validate(config).has_value()) << name << " N=" << n << " r=" << radius;
      }
    }
  }
}

TEST(BuiltinShapes, CentroidIsAtTheOrigin) {
  for (const std::string& name : kShapes) {
    for (int n = kMinShapeModules; n <= kMaxShapeModules; ++n) {
      EXPECT_NEAR(make_builtin_shape(name, n).centroid().norm(), 0.0, 1e-9) << name << " N=" << n;
    }
  }
}

TEST(BuiltinShapes, ModulesAreOrderedByRowThenX) {
  for (const std::string& name : kShapes) {
    for (int n = kMinShapeModules; n <= kMaxShapeModules; ++n) {
      const Configuration config = make_builtin_shape(name, n);
      for (int i = 1; i < n; ++i) {
        const Vec2& a = config.positions[i - 1];
        const Vec2& b = config.positions[i];
        const bool ordered = a.y() < b.y() - 1e-9 || (std::abs(a.y() - b.y()) < 1e-9 && a.x() < b.x());
        EXPECT_TRUE(ordered) << name << " N=" << n << " modules " << i - 1 << ", " << i;
      }
    }
  }
}

TEST(BuiltinShapes, SameSizeGivesTheSameShape) {
  for (const std::string& name : kShapes) {
    for (const int n : {6, 12, 20, 41, 64}) {
      const Configuration first = make_builtin_shape(name, n);
      const Configuration second = make_builtin_shape(name, n);
      EXPECT_EQ(first.parents, second.parents) << name << " N=" << n;
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(first.positions[i].x(), second.positions[i].x());
        EXPECT_EQ(first.positions[i].y(), second.positions[i].y());
      }
    }
  }
}

TEST(BuiltinShapes, TreeShapesAreSpanningTreesRootedNearTheCentroid) {
  for (const std::string name : {"rectangle", "triangle", "arrow"}) {
    for (int n = kMinShapeModules; n <= kMaxShapeModules; ++n) {
      const Configuration config = make_builtin_shape(name, n);
      EXPECT_EQ(LinkGraph::from_parents(config.parents).edge_count(), n - 1) << name << " N=" << n;
      ASSERT_EQ(std::count(config.parents.begin(), config.parents.end(), kNoParent), 1) << name << " N=" << n;
      const int root = static_cast<int>(std::find(config.parents.begin(), config.parents.end(), kNoParent) -
                                        config.parents.begin());
      for (int i = 0; i < n; ++i) {
        EXPECT_GE(config.positions[i].norm(), config.positions[root].norm() - 1e-9) << name << " N=" << n;
      }
    }
  }
}

TEST(BuiltinShapes, TreeLinksJoinTouchingModulesOnly) {
  for (const std::string& name : kShapes) {
    const Configuration config = make_builtin_shape(name, 30);
    for (int i = 0; i < config.size(); ++i) {
      if (config.parents[i] == kNoParent) continue;
      EXPECT_NEAR((config.positions[i] - config.positions[config.parents[i]]).norm(), 1.0, 1e-9) << name;
    }
  }
}

TEST(BuiltinShapes, PhiKeepsExactlyOneLoopAroundItsHole) {
  for (int n = kMinShapeModules; n <= kMaxShapeModules; ++n) {
    const Configuration config = make_builtin_shape("phi", n);
    EXPECT_EQ(LinkGraph::from_parents(config.parents).edge_count(), n) << "N=" << n;
    EXPECT_EQ(std::count(config.parents.begin(), config.parents.end(), kNoParent), 0) << "N=" << n;
    EXPECT_GE(parent_cycle_length(config), 6) << "N=" << n;
  }
}

TEST(BuiltinShapes, RectangleHasFullRowsAndOnePartialTopRow) {
  EXPECT_EQ(row_sizes(make_builtin_shape("rectangle", 12)), (std::vector<int>{4, 4, 4}));
  EXPECT_EQ(row_sizes(make_builtin_shape("rectangle", 20)), (std::vector<int>{5, 5, 5, 5}));
  EXPECT_EQ(row_sizes(make_builtin_shape("rectangle", 7)), (std::vector<int>{3, 3, 1}));
  EXPECT_EQ(row_sizes(make_builtin_shape("rectangle", 64)), (std::vector<int>{10, 10, 10, 10, 10, 10, 4}));
}

TEST(BuiltinShapes, TriangleLosesModulesFromItsApex) {
  EXPECT_EQ(row_sizes(make_builtin_shape("triangle", 15)), (std::vector<int>{5, 4, 3, 2, 1}));
  EXPECT_EQ(row_sizes(make_builtin_shape("triangle", 12)), (std::vector<int>{5, 4, 3}));
  EXPECT_EQ(row_sizes(make_builtin_shape("triangle", 20)), (std::vector<int>{6, 5, 4, 3, 2}));
  EXPECT_EQ(row_sizes(make_builtin_shape("triangle", 13)), (std::vector<int>{5, 4, 3, 1}));
  for (const int n : {6, 10, 15, 21, 28, 36, 45, 55}) {
    EXPECT_TRUE(mirror_symmetric(make_builtin_shape("triangle", n))) << "N=" << n;
  }
}

TEST(BuiltinShapes, ArrowHasATriangularHeadOnANarrowShaft) {
  // N = 20: head of base 4 (10 modules) on a shaft of rows 3, 2, 3, 2 from the head down.
  EXPECT_EQ(row_sizes(make_builtin_shape("arrow", 20)), (std::vector<int>{2, 3, 2, 3, 4, 3, 2, 1}));
  // N = 12: head of base 3 on rows 2, 3 and a last row of 1.
  EXPECT_EQ(row_sizes(make_builtin_shape("arrow", 12)), (std::vector<int>{1, 3, 2, 3, 2, 1}));
  // Full shaft rows keep the arrow symmetric.
  EXPECT_TRUE(mirror_symmetric(make_builtin_shape("arrow", 20)));
  EXPECT_TRUE(mirror_symmetric(make_builtin_shape("arrow", 11)));
}

TEST(BuiltinShapes, PhiIsARingWithABarAndTails) {
  // N = 20: ring of radius 2 (12), bar inside (3), tails 3 above and 2 below, all on x = 0.
  const Configuration phi = make_builtin_shape("phi", 20);
  EXPECT_EQ(column_sizes(phi), (std::vector<int>{3, 2, 10, 2, 3}));
  // N = 12: ring of radius 1 (6) and tails of 3 on both sides.
  EXPECT_EQ(column_sizes(make_builtin_shape("phi", 12)), (std::vector<int>{2, 8, 2}));
  EXPECT_TRUE(mirror_symmetric(phi));
}

TEST(BuiltinShapes, NamesAreListed) {
  std::vector<std::string> names;
  for (std::string_view name : builtin_shape_names()) names.emplace_back(name);
  EXPECT_EQ(names, kShapes);
  EXPECT_TRUE(is_builtin_shape("phi"));
  EXPECT_FALSE(is_builtin_shape("circle"));
  EXPECT_FALSE(is_builtin_shape(""));
}

TEST(BuiltinShapes, UnknownNameIsAnError) {
  try {
    make_builtin_shape("circle", 12);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'circle'"));
    EXPECT_THAT(e.what(), HasSubstr("rectangle, triangle, arrow, phi"));
  }
}

TEST(BuiltinShapes, SizeOutOfRangeIsAnError) {
  for (const int n : {-1, 0, 5, 65}) {
    try {
      make_builtin_shape("triangle", n);
      FAIL() << "no error for N=" << n;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("between 6 and 64"));
      EXPECT_THAT(e.what(), HasSubstr("got " + std::to_string(n)));
      EXPECT_THAT(e.what(), HasSubstr("'triangle'"));
    }
  }
}

TEST(BuiltinShapes, BadRadiusIsAnError) {
  for (const double radius : {0.0, -0.5, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      make_builtin_shape("phi", 12, radius);
      FAIL() << "no error for radius " << radius;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("radius"));
    }
  }
}

/// Points of the lattice (spacing 1 for r = 0.5) that no module occupies but that all six
/// lattice neighbours do: the enclosed one-cell holes.
int enclosed_holes(const Configuration& config) {
  const auto occupied = [&](const Vec2& p) {
    return std::any_of(config.positions.begin(), config.positions.end(),
                       [&](const Vec2& q) { return (q - p).norm() < 1e-6; });
  };
  const auto direction = [](int k) {
    const double angle = k * std::numbers::pi / 3 + std::numbers::pi / 6;  // the column lattice's neighbours
    return Vec2(std::cos(angle), std::sin(angle));
  };
  std::vector<Vec2> holes;
  for (const Vec2& p : config.positions) {
    for (int k = 0; k < 6; ++k) {
      const Vec2 cell = p + direction(k);
      if (occupied(cell)) continue;
      if (std::any_of(holes.begin(), holes.end(), [&](const Vec2& q) { return (q - cell).norm() < 1e-6; })) continue;
      bool enclosed = true;
      for (int m = 0; m < 6 && enclosed; ++m) enclosed = occupied(cell + direction(m));
      if (enclosed) holes.push_back(cell);
    }
  }
  return static_cast<int>(holes.size());
}

TEST(RandomShapes, EverySizeAndManySeedsGiveValidConnectedShapes) {
  for (int n = kMinShapeModules; n <= kMaxShapeModules; ++n) {
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      const Configuration config = make_random_shape(n, seed);
      ASSERT_EQ(config.size(), n);
      const auto issue = validate(config);
      ASSERT_FALSE(issue.has_value()) << config.name << ": " << issue->message;
      EXPECT_NEAR(min_centre_distance(config), 1.0, 1e-9) << config.name << ": neighbours 2r apart";
      EXPECT_EQ(LinkGraph::from_parents(config.parents).edge_count(), n - 1) << config.name << ": a spanning tree";
      EXPECT_LT(config.centroid().norm(), 1e-9) << config.name;
    }
  }
}

TEST(RandomShapes, TheSeedFixesTheShapeAndDifferentSeedsDiffer) {
  const Configuration a = make_random_shape(20, 7);
  const Configuration b = make_random_shape(20, 7);
  EXPECT_EQ(a.name, "random-n20-s7");
  EXPECT_EQ(a.parents, b.parents);
  EXPECT_EQ(a.positions, b.positions);
  int distinct = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) distinct += make_random_shape(20, seed).positions != a.positions;
  EXPECT_EQ(distinct, 9) << "only seed 7 itself gives seed 7's shape";
}

TEST(RandomShapes, HolesStayEnclosedAndOneLoopIsClosed) {
  for (int holes = 1; holes <= kMaxRandomShapeHoles; ++holes) {
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      const int n = 12 * holes + 8;
      const Configuration config = make_random_shape(n, seed, holes);
      const auto issue = validate(config);
      ASSERT_FALSE(issue.has_value()) << config.name << ": " << issue->message;
      EXPECT_GE(enclosed_holes(config), holes) << config.name;
      EXPECT_EQ(LinkGraph::from_parents(config.parents).edge_count(), n) << config.name << ": the tree and one loop";
      EXPECT_GE(parent_cycle_length(config), 3) << config.name;
    }
  }
  EXPECT_EQ(make_random_shape(7, 0, 1).name, "random-n7-s0-h1") << "one ring of six and one more module";
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    EXPECT_FALSE(validate(make_random_shape(6, seed, 1)).has_value()) << "the bare ring";
    EXPECT_FALSE(validate(make_random_shape(12, seed, 2)).has_value()) << "two rings at their largest";
  }
}

TEST(RandomShapes, ImpossibleRequestsAreErrorsThatSayWhy) {
  const auto message = [](int n, int holes) {
    try {
      make_random_shape(n, 1, holes);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(5, 0), HasSubstr("needs between 6 and 64 modules, got 5"));
  EXPECT_THAT(message(65, 0), HasSubstr("got 65"));
  EXPECT_THAT(message(30, 5), HasSubstr("30 modules has 0 to 4 holes (at most 4, and one per 6 modules), got 5"));
  EXPECT_THAT(message(20, -1), HasSubstr("got -1"));
  EXPECT_THAT(message(8, 2), HasSubstr("8 modules has 0 to 1 holes"));
  EXPECT_EQ(max_random_shape_holes(11), 1);
  EXPECT_EQ(max_random_shape_holes(12), 2);
  EXPECT_EQ(max_random_shape_holes(64), 4);
}

using ResolveShape = test::ScratchFolder;

TEST_F(ResolveShape, BuiltinNameGivesTheBuiltinShape) {
  const Configuration resolved = resolve_shape("arrow", 17);
  const Configuration builtin = make_builtin_shape("arrow", 17);
  EXPECT_EQ(resolved.parents, builtin.parents);
  EXPECT_EQ(resolved.positions, builtin.positions);
}

TEST_F(ResolveShape, FileIsLoadedAndItsSizeChecked) {
  Configuration saved = make_builtin_shape("phi", 20);
  saved.name = "my phi";
  save_configuration(saved, file("phi20.json"));

  EXPECT_EQ(resolve_shape(file("phi20.json"), 20).name, "my phi");
  EXPECT_EQ(resolve_shape(file("phi20.json"), 0).size(), 20);
  try {
    resolve_shape(file("phi20.json"), 12);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shape file '" + file("phi20.json") + "' has 20 modules but 12 were asked for"));
  }
}

TEST_F(ResolveShape, UnknownNameThatIsNoFileIsAnError) {
  try {
    resolve_shape(file("missing.json"), 12);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown shape '" + file("missing.json") + "'"));
    EXPECT_THAT(e.what(), HasSubstr("built-ins: rectangle, triangle, arrow, phi; or a shape file"));
  }
}

}  // namespace
}  // namespace ffr
