#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "env/configuration.hpp"

namespace ffr {

inline constexpr int kMinShapeModules = 6;
inline constexpr int kMaxShapeModules = 64;
inline constexpr int kMaxRandomShapeHoles = 4;
/// The module count of a built-in shape asked for without one, the default task's.
inline constexpr int kDefaultShapeModules = 12;

/// Names of the built-in shapes: rectangle, triangle, arrow, phi.
std::span<const std::string_view> builtin_shape_names();
bool is_builtin_shape(std::string_view name);

/// A built-in shape of N modules on a hexagonal close packing (neighbour spacing 2r),
/// linked by a spanning tree of its contact graph grown from the module nearest the
/// centroid; `phi` keeps one loop around its hole (SPEC §2). Throws Error on an unknown
/// name or N outside [kMinShapeModules, kMaxShapeModules].
Configuration make_builtin_shape(std::string_view name, int modules, double radius = 0.5);

/// A random connected shape of N modules on the same lattice, a pure function of `seed`:
/// grown by accretion from one cell, each step adding an empty neighbour of the shape drawn
/// uniformly. With `holes` > 0, the growth starts from the rings around that many empty cells,
/// which stay empty, and the longest loop of the contact tree is closed as phi's is (one
/// connector per module allows one loop). The growth may enclose further empty cells. The
/// links are the contact tree grown as the built-ins' is. Named random-n<N>-s<seed>[-h<holes>].
/// Throws Error on N outside [kMinShapeModules, kMaxShapeModules] or holes outside
/// [0, max_random_shape_holes(N)].
Configuration make_random_shape(int modules, std::uint64_t seed, int holes = 0, double radius = 0.5);

/// The most holes a random shape of N modules has: kMaxRandomShapeHoles, and no more than
/// the N / 6 whose rings of six fit in N modules.
int max_random_shape_holes(int modules);

/// Seeds from here up are reserved for held-out shapes (data/tasks/holdout): a training draw
/// of random shapes must stay below.
inline constexpr std::uint64_t kHoldoutShapeSeeds = std::uint64_t{1} << 63;

/// A built-in name, or the path of a shape file (loaded and validated). `modules` is used
/// for built-ins (0: kDefaultShapeModules) and checked against a file's module count when
/// positive.
Configuration resolve_shape(const std::string& name_or_file, int modules);

}  // namespace ffr
