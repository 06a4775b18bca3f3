#pragma once
#include <span>
#include <string>
#include <string_view>

#include "env/configuration.hpp"

namespace ffr {

inline constexpr int kMinShapeModules = 6;
inline constexpr int kMaxShapeModules = 64;

/// Names of the built-in shapes: rectangle, triangle, arrow, phi.
std::span<const std::string_view> builtin_shape_names();
bool is_builtin_shape(std::string_view name);

/// A built-in shape of N modules on a hexagonal close packing (neighbour spacing 2r),
/// linked by a spanning tree of its contact graph grown from the module nearest the
/// centroid; `phi` keeps one loop around its hole (SPEC §2). Throws Error on an unknown
/// name or N outside [kMinShapeModules, kMaxShapeModules].
Configuration make_builtin_shape(std::string_view name, int modules, double radius = 0.5);

/// A built-in name, or the path of a shape file (loaded and validated). `modules` is used
/// for built-ins and checked against a file's module count when positive.
Configuration resolve_shape(const std::string& name_or_file, int modules);

}  // namespace ffr
