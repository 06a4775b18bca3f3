#include <cstdint>
#include <cstdio>

#include "commands.hpp"
#include "env/graph.hpp"
#include "env/shape_io.hpp"
#include "env/shapes.hpp"

namespace ffr::cli {
namespace {

void print_summary(const Configuration& c) {
  const LinkGraph links = LinkGraph::from_parents(c.parents);
  Vec2 lo = c.positions.front(), hi = c.positions.front();
  for (const Vec2& p : c.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  int roots = 0;
  for (int p : c.parents) roots += p < 0;
  std::printf("name      %s\nmodules   %d\nradius    %g\nlinks     %d (loops: %d, free connectors: %d)\n"
              "extent    %.3f x %.3f (module diameters)\n",
              c.name.c_str(), c.size(), c.radius, links.edge_count(), links.edge_count() - c.size() + 1, roots,
              hi.x() - lo.x() + 2 * c.radius, hi.y() - lo.y() + 2 * c.radius);
  std::printf("%6s %10s %10s %7s\n", "module", "x", "y", "parent");
  for (int i = 0; i < c.size(); ++i) {
    std::printf("%6d %10.4f %10.4f %7s\n", i, c.positions[i].x(), c.positions[i].y(),
                c.parents[i] < 0 ? "-" : std::to_string(c.parents[i]).c_str());
  }
}

}  // namespace

void add_shapes(CLI::App& app, Run& run) {
  CLI::App* shapes = app.add_subcommand("shapes", "List, show, generate and validate shapes");
  shapes->require_subcommand(1);

  shapes->add_subcommand("list", "List the built-in shapes")->callback([&run] {
    run = [] {
      for (std::string_view name : builtin_shape_names()) std::printf("%s\n", std::string(name).c_str());
    };
  });

  auto* show = shapes->add_subcommand("show", "Print a shape's modules and links");
  struct ShowFlags {
    std::string shape;
    int modules = 0;
  };
  const auto sf = std::make_shared<ShowFlags>();
  show->add_option("shape", sf->shape, "Built-in name or shape file")->required();
  show->add_option("--modules", sf->modules, "Modules (built-ins: 12 unless given; checked against a file's count)")
      ->check(CLI::Range(1, 64));
  show->callback([&run, sf] { run = [sf] { print_summary(resolve_shape(sf->shape, sf->modules)); }; });

  auto* generate = shapes->add_subcommand("generate", "Write a built-in or a random shape to a shape file");
  struct GenerateFlags {
    std::string shape, out;
    int modules = 12;
    std::uint64_t seed = 0;
    int holes = 0;
  };
  const auto gf = std::make_shared<GenerateFlags>();
  generate->add_option("shape", gf->shape, "Built-in name, or random")->required();
  generate->add_option("--modules", gf->modules, "Modules")->check(CLI::Range(1, 64));
  auto* seed = generate->add_option("--seed", gf->seed, "Seed of a random shape (the same seed, the same shape)");
  auto* holes = generate->add_option("--holes", gf->holes, "Enclosed empty cells of a random shape")
                    ->check(CLI::Range(0, kMaxRandomShapeHoles));
  generate->add_option("--out", gf->out, "Output shape file (.json)")->required();
  generate->callback([&run, gf, seed, holes] {
    const bool random = gf->shape == "random";
    for (const CLI::Option* only_random : {seed, holes}) {
      if (!random && only_random->count() > 0) {
        throw CLI::ValidationError(only_random->get_name(), "applies to a random shape only, not '" + gf->shape + "'");
      }
    }
    run = [gf, random] {
      const Configuration shape = random ? make_random_shape(gf->modules, gf->seed, gf->holes)
                                         : make_builtin_shape(gf->shape, gf->modules);
      save_configuration(shape, gf->out);
      std::printf("wrote %s (%s, %d modules)\n", gf->out.c_str(), shape.name.c_str(), gf->modules);
    };
  });

  auto* check = shapes->add_subcommand("validate", "Check shape files against the validity rules");
  const auto files = std::make_shared<std::vector<std::string>>();
  check->add_option("files", *files, "Shape files")->required();
  check->callback([&run, files] {
    run = [files] {
      for (const std::string& file : *files) {
        const Configuration c = load_configuration(file);
        std::printf("%s: valid (%d modules, %d links)\n", file.c_str(), c.size(),
                    LinkGraph::from_parents(c.parents).edge_count());
      }
    };
  });
}

}  // namespace ffr::cli
