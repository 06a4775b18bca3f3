#include "env/shapes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <numbers>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "core/error.hpp"
#include "env/rng.hpp"
#include "env/shape_io.hpp"

namespace ffr {

namespace {

constexpr std::array<std::string_view, 4> kBuiltinNames{"rectangle", "triangle", "arrow", "phi"};
/// Centres at most this much farther apart than 2r touch (c_tol of SPEC §1).
constexpr double kContactSlack = 0.05;
constexpr double kRowHeight = std::numbers::sqrt3 / 2.0;

std::string builtin_list() {
  std::string list;
  for (std::string_view name : kBuiltinNames) list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

int triangular(int b) { return b * (b + 1) / 2; }

// Shapes are first laid out in units of one neighbour spacing, then scaled by 2r.
//
// Horizontal-row lattice: cell (c, row) with c = row (mod 2) lies at (c / 2, row * sqrt(3) / 2),
// so c counts half spacings and odd rows sit half a spacing to the right.
// Appends `count` neighbouring cells of `row` whose middle is as close to x = axis / 2 as the
// row's parity allows (the left choice on a tie).
void add_centred_row(std::vector<Vec2>& cells, int row, int count, double axis) {
  const int parity = (row + count - 1) % 2;
  const int lower = parity + 2 * static_cast<int>(std::floor((axis - parity) / 2.0));
  const int middle = axis - lower <= lower + 2 - axis ? lower : lower + 2;
  const int first = middle - (count - 1);
  for (int k = 0; k < count; ++k) cells.emplace_back(0.5 * (first + 2 * k), kRowHeight * row);
}

std::vector<Vec2> rectangle_cells(int n) {
  const int cols = static_cast<int>(std::lround(std::sqrt(1.5 * n)));
  const int rows = (n + cols - 1) / cols;
  // The middle of the rectangle, between its even and odd rows.
  const double axis = cols - 0.5;
  std::vector<Vec2> cells;
  for (int row = 0; row < rows; ++row) add_centred_row(cells, row, std::min(cols, n - row * cols), axis);
  return cells;
}

std::vector<Vec2> triangle_cells(int n) {
  int base = 1;
  while (triangular(base) < n) ++base;
  std::vector<int> row_sizes(base);
  for (int row = 0; row < base; ++row) row_sizes[row] = base - row;
  // Surplus modules come off the apex, so the triangle turns flat-topped rather than lopsided.
  int surplus = triangular(base) - n;
  for (int row = base - 1; surplus > 0; --row) {
    const int removed = std::min(surplus, row_sizes[row]);
    row_sizes[row] -= removed;
    surplus -= removed;
  }
  std::vector<Vec2> cells;
  for (int row = 0; row < base; ++row) {
    if (row_sizes[row] > 0) add_centred_row(cells, row, row_sizes[row], base - 1);
  }
  return cells;
}

std::vector<Vec2> arrow_cells(int n) {
  int head = 3;
  while (5 * triangular(head + 1) <= 3 * n) ++head;  // largest head with T(head) <= 0.6 n
  // The shaft alternates rows of 2 and 3 so that it stays symmetric on the offset rows; the
  // row under the head's base must have the parity that keeps both on one axis.
  std::vector<int> shaft_sizes;  // from the head downwards
  int width = head % 2 == 0 ? 3 : 2;
  for (int left = n - triangular(head); left > 0; left -= shaft_sizes.back()) {
    shaft_sizes.push_back(std::min(width, left));
    width = 5 - width;
  }
  const int shaft_rows = static_cast<int>(shaft_sizes.size());
  const double axis = (shaft_rows + head - 1) % 2;
  std::vector<Vec2> cells;
  for (int u = 0; u < shaft_rows; ++u) add_centred_row(cells, shaft_rows - 1 - u, shaft_sizes[u], axis);
  for (int t = 0; t < head; ++t) add_centred_row(cells, shaft_rows + t, head - t, axis);
  return cells;
}

// Vertical-column lattice: axial cell (a, b) lies at (a * sqrt(3) / 2, b + a / 2).
Vec2 axial_cell(int a, int b) { return {kRowHeight * a, b + 0.5 * a}; }
int hex_distance(int a, int b) { return (std::abs(a) + std::abs(b) + std::abs(a + b)) / 2; }
/// The bar inside a ring of radius k; a ring of radius 1 has only a one-cell hole.
int inner_bar_size(int k) { return k >= 2 ? 2 * k - 1 : 0; }

std::vector<Vec2> phi_cells(int n) {
  // The largest ring that leaves at least one tail module above and below it.
  int k = 1;
  while (6 * (k + 1) + inner_bar_size(k + 1) + 2 <= n) ++k;
  std::vector<Vec2> cells;
  for (int a = -k; a <= k; ++a) {
    for (int b = -k; b <= k; ++b) {
      if (hex_distance(a, b) == k) cells.push_back(axial_cell(a, b));
    }
  }
  if (inner_bar_size(k) > 0) {
    for (int b = -(k - 1); b <= k - 1; ++b) cells.push_back(axial_cell(0, b));
  }
  const int tails = n - 6 * k - inner_bar_size(k);
  for (int t = 1; t <= (tails + 1) / 2; ++t) cells.push_back(axial_cell(0, k + t));
  for (int t = 1; t <= tails / 2; ++t) cells.push_back(axial_cell(0, -(k + t)));
  return cells;
}

// Random accretion (Eden growth) on the axial lattice. Cells are kept in ordered sets, so a
// seed gives the same shape with every standard library.
using AxialCell = std::pair<int, int>;
constexpr std::array<AxialCell, 6> kAxialSteps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, -1}, {-1, 1}}};

AxialCell neighbour(const AxialCell& c, int direction) {
  return {c.first + kAxialSteps[direction].first, c.second + kAxialSteps[direction].second};
}

/// Hole centres two or three cells apart, each from an earlier one, never adjacent to another.
std::vector<AxialCell> hole_centres(int holes, Rng& rng) {
  std::vector<AxialCell> centres;
  if (holes > 0) centres.push_back({0, 0});
  while (static_cast<int>(centres.size()) < holes) {
    AxialCell c = centres[uniform_index(rng, static_cast<int>(centres.size()))];
    const int distance = 2 + uniform_index(rng, 2);  // 2: the two rings share cells; 3: they touch
    const int direction = uniform_index(rng, static_cast<int>(kAxialSteps.size()));
    for (int k = 0; k < distance; ++k) c = neighbour(c, direction);
    const bool apart = std::all_of(centres.begin(), centres.end(), [&](const AxialCell& h) {
      return hex_distance(c.first - h.first, c.second - h.second) >= 2;
    });
    if (apart) centres.push_back(c);
  }
  return centres;
}

/// Each hole starts as the full ring of its six neighbours, so it stays enclosed; the
/// growth then adds a uniformly drawn empty neighbour of the shape until it has n cells.
/// The rings take at most 6 cells a hole, so they fit whenever holes <= n / 6.
std::vector<Vec2> random_cells(int n, int holes, Rng& rng) {
  const std::vector<AxialCell> centres = hole_centres(holes, rng);
  const std::set<AxialCell> reserved(centres.begin(), centres.end());
  std::set<AxialCell> shape;
  if (holes == 0) shape.insert({0, 0});
  for (const AxialCell& c : centres) {
    for (int d = 0; d < static_cast<int>(kAxialSteps.size()); ++d) {
      if (!reserved.contains(neighbour(c, d))) shape.insert(neighbour(c, d));
    }
  }
  std::set<AxialCell> frontier;
  const auto grow_around = [&](const AxialCell& c) {
    for (int d = 0; d < static_cast<int>(kAxialSteps.size()); ++d) {
      const AxialCell next = neighbour(c, d);
      if (!shape.contains(next) && !reserved.contains(next)) frontier.insert(next);
    }
  };
  for (const AxialCell& c : shape) grow_around(c);
  while (static_cast<int>(shape.size()) < n) {
    auto chosen = frontier.begin();
    std::advance(chosen, uniform_index(rng, static_cast<int>(frontier.size())));
    const AxialCell cell = *chosen;
    frontier.erase(chosen);
    shape.insert(cell);
    grow_around(cell);
  }
  std::vector<Vec2> cells;
  for (const auto& [a, b] : shape) cells.push_back(axial_cell(a, b));
  return cells;
}

/// Module order: by y, then x, compared after rounding so that lattice round-off cannot
/// reorder cells of one row.
void sort_by_rows(std::vector<Vec2>& positions) {
  const auto key = [](const Vec2& p) { return std::make_tuple(std::llround(p.y() * 1e9), std::llround(p.x() * 1e9)); };
  std::sort(positions.begin(), positions.end(), [&](const Vec2& a, const Vec2& b) { return key(a) < key(b); });
}

bool in_contact(const Configuration& config, int i, int j) {
  return (config.positions[i] - config.positions[j]).norm() <= 2.0 * config.radius + kContactSlack;
}

int module_nearest_centroid(const Configuration& config) {
  const Vec2 centroid = config.centroid();
  int nearest = 0;
  double best = (config.positions[0] - centroid).norm();
  for (int i = 1; i < config.size(); ++i) {
    const double d = (config.positions[i] - centroid).norm();
    if (d < best - 1e-9) {  // near-ties keep the lower index
      best = d;
      nearest = i;
    }
  }
  return nearest;
}

struct SpanningTree {
  std::vector<int> parent;
  std::vector<int> depth;
};

/// Breadth-first spanning tree of the contact graph, neighbours taken in index order.
SpanningTree contact_tree(const Configuration& config) {
  const int n = config.size();
  SpanningTree tree{std::vector<int>(n, kNoParent), std::vector<int>(n, -1)};
  const int root = module_nearest_centroid(config);
  tree.depth[root] = 0;
  std::deque<int> queue{root};
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    for (int v = 0; v < n; ++v) {
      if (tree.depth[v] >= 0 || !in_contact(config, u, v)) continue;
      tree.parent[v] = u;
      tree.depth[v] = tree.depth[u] + 1;
      queue.push_back(v);
    }
  }
  return tree;
}

/// Number of modules on the cycle that edge {i, j} closes with the tree path between them.
int fundamental_cycle_length(const SpanningTree& tree, int i, int j) {
  int length = 1;
  while (i != j) {
    if (tree.depth[i] >= tree.depth[j]) {
      i = tree.parent[i];
    } else {
      j = tree.parent[j];
    }
    ++length;
  }
  return length;
}

/// Adds the contact edge with the longest fundamental cycle (the loop around the hole) to
/// the tree. With one connector per module, the lower end m of that edge must become the
/// one that latches, so the parent pointers from m to the root are reversed first.
void close_longest_loop(Configuration& config, const SpanningTree& tree) {
  int best_length = 0, m = -1, other = -1;
  for (int i = 0; i < config.size(); ++i) {
    for (int j = i + 1; j < config.size(); ++j) {
      if (tree.parent[i] == j || tree.parent[j] == i || !in_contact(config, i, j)) continue;
      const int length = fundamental_cycle_length(tree, i, j);
      if (length > best_length) {
        best_length = length;
        m = i;
        other = j;
      }
    }
  }
  if (m < 0) throw std::logic_error("closing a loop in a shape without one");
  std::vector<int>& parents = config.parents;
  int child = m;
  int next = parents[m];
  parents[m] = other;
  while (next != kNoParent) {
    const int after = parents[next];
    parents[next] = child;
    child = next;
    next = after;
  }
}

using CellLayout = std::vector<Vec2> (*)(int);

CellLayout layout_of(std::string_view name) {
  if (name == "rectangle") return rectangle_cells;
  if (name == "triangle") return triangle_cells;
  if (name == "arrow") return arrow_cells;
  if (name == "phi") return phi_cells;
  throw Error("unknown shape '" + std::string(name) + "' (built-ins: " + builtin_list() + ")");
}

void check_shape_request(std::string_view name, int modules, double radius) {
  if (modules < kMinShapeModules || modules > kMaxShapeModules) {
    throw Error("shape '" + std::string(name) + "' needs between " + std::to_string(kMinShapeModules) + " and " +
                std::to_string(kMaxShapeModules) + " modules, got " + std::to_string(modules));
  }
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw Error("shape '" + std::string(name) + "': module radius must be positive, got " + std::to_string(radius));
  }
}

/// Lattice cells (in neighbour spacings) to a configuration: scaled by 2r, ordered by rows,
/// centred, linked by the contact tree from the module nearest the centroid, and with the
/// longest loop closed when `close_loop`.
Configuration shape_from_cells(std::string name, const std::vector<Vec2>& cells, double radius, bool close_loop) {
  Configuration config;
  config.name = std::move(name);
  config.radius = radius;
  for (const Vec2& cell : cells) config.positions.push_back(2.0 * radius * cell);
  sort_by_rows(config.positions);
  config.translate(-config.centroid());

  const SpanningTree tree = contact_tree(config);
  config.parents = tree.parent;
  if (close_loop) close_longest_loop(config, tree);
  return config;
}

}  // namespace

std::span<const std::string_view> builtin_shape_names() { return kBuiltinNames; }

bool is_builtin_shape(std::string_view name) {
  return std::find(kBuiltinNames.begin(), kBuiltinNames.end(), name) != kBuiltinNames.end();
}

Configuration make_builtin_shape(std::string_view name, int modules, double radius) {
  const CellLayout layout = layout_of(name);
  check_shape_request(name, modules, radius);
  return shape_from_cells(std::string(name), layout(modules), radius, name == "phi");
}

int max_random_shape_holes(int modules) { return std::min(kMaxRandomShapeHoles, modules / 6); }

Configuration make_random_shape(int modules, std::uint64_t seed, int holes, double radius) {
  check_shape_request("random", modules, radius);
  const int most = max_random_shape_holes(modules);
  if (holes < 0 || holes > most) {
    throw Error("a random shape of " + std::to_string(modules) + " modules has 0 to " + std::to_string(most) +
                " holes (at most " + std::to_string(kMaxRandomShapeHoles) + ", and one per 6 modules), got " +
                std::to_string(holes));
  }
  Rng rng(mix_seed(seed));
  std::string name = "random-n" + std::to_string(modules) + "-s" + std::to_string(seed);
  if (holes > 0) name += "-h" + std::to_string(holes);
  return shape_from_cells(std::move(name), random_cells(modules, holes, rng), radius, holes > 0);
}

Configuration resolve_shape(const std::string& name_or_file, int modules) {
  if (is_builtin_shape(name_or_file)) return make_builtin_shape(name_or_file, modules > 0 ? modules : kDefaultShapeModules);
  if (!std::filesystem::exists(name_or_file)) {
    throw Error("unknown shape '" + name_or_file + "' (built-ins: " + builtin_list() + "; or a shape file)");
  }
  Configuration config = load_configuration(name_or_file);
  if (modules > 0 && config.size() != modules) {
    throw Error("shape file '" + name_or_file + "' has " + std::to_string(config.size()) + " modules but " +
                std::to_string(modules) + " were asked for");
  }
  return config;
}

}  // namespace ffr
