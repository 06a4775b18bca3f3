// The layers of docs/architecture.md hold: apps → analysis → {learn, plan, render} → env
// → {core, deploy}, no include goes back up, and the heavy third-party libraries stay in their
// layers (core sees none of them; env never sees torch, OMPL, NLopt or cairo; plan never
// sees torch; deploy, the on-board inference header, sees nothing but the standard
// library). Read from the source tree, so a new include that breaks the layering fails
// here, not in review.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Layer {
  std::set<std::string> project;  ///< src/<layer> folders it may include from
  std::set<std::string> banned;   ///< third-party include prefixes it must not use
};

const std::map<std::string, Layer>& layers() {
  static const std::map<std::string, Layer> all = {
      {"deploy", {{"deploy"}, {"box2d", "torch", "ompl", "nlopt", "cairo", "H5", "hdf5", "mpi", "Eigen", "nlohmann"}}},
      {"core", {{"core", "ffr"}, {"box2d", "torch", "ompl", "nlopt", "cairo", "H5", "hdf5", "mpi"}}},
      {"env", {{"core", "deploy", "env", "ffr"}, {"torch", "ompl", "nlopt", "cairo", "H5", "hdf5", "mpi"}}},
      {"learn", {{"core", "env", "deploy", "learn", "ffr"}, {"box2d", "ompl", "nlopt", "cairo", "H5", "hdf5", "mpi"}}},
      {"plan", {{"core", "env", "plan", "ffr"}, {"box2d", "torch", "cairo", "H5", "hdf5", "mpi"}}},
      {"render", {{"core", "env", "render", "ffr"}, {"box2d", "torch", "ompl", "nlopt", "H5", "hdf5", "mpi"}}},
      {"analysis", {{"core", "env", "deploy", "learn", "plan", "render", "analysis", "ffr"}, {"box2d"}}},
  };
  return all;
}

/// Every `#include` of a file: the quoted ones' first folder, and the angled ones' path.
struct Includes {
  std::set<std::string> project, system;
};

/// What follows `#include` on `line` (spaces allowed around the `#`), or "" for any other line.
std::string included(const std::string& line) {
  std::size_t at = line.find_first_not_of(" \t");
  if (at == std::string::npos || line[at] != '#') return "";
  at = line.find_first_not_of(" \t", at + 1);
  if (at == std::string::npos || line.compare(at, 7, "include") != 0) return "";
  at = line.find_first_not_of(" \t", at + 7);
  return at == std::string::npos ? "" : line.substr(at);
}

Includes includes_of(const fs::path& file) {
  Includes found;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const std::string what = included(line);
    if (what.size() < 2) continue;
    const std::size_t end = what.find(what[0] == '"' ? '"' : '>', 1);
    if (end == std::string::npos) continue;
    const std::string path = what.substr(1, end - 1);
    // A quoted include names its layer by its first folder; one without a folder is local.
    if (what[0] == '"' && path.find('/') != std::string::npos) found.project.insert(path.substr(0, path.find('/')));
    if (what[0] == '<') found.system.insert(path);
  }
  return found;
}

TEST(Layering, NoIncludeGoesUpOrReachesABannedLibrary) {
  const fs::path src = fs::path(FFR_SOURCE_DIR) / "src";
  int files = 0;
  for (const auto& [name, layer] : layers()) {
    ASSERT_TRUE(fs::is_directory(src / name)) << name;
    for (const auto& entry : fs::recursive_directory_iterator(src / name)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".cpp" && ext != ".hpp") continue;
      ++files;
      const Includes inc = includes_of(entry.path());
      const std::string where = fs::relative(entry.path(), src).string();
      for (const std::string& dep : inc.project) {
        EXPECT_TRUE(layer.project.contains(dep)) << where << " includes from " << dep << "/, above its layer";
      }
      for (const std::string& header : inc.system) {
        for (const std::string& banned : layer.banned) {
          EXPECT_FALSE(header.starts_with(banned)) << where << " includes <" << header << ">, not allowed in " << name;
        }
      }
    }
  }
  EXPECT_GT(files, 100) << "the walk found the source tree";
}

TEST(Layering, EveryLibraryFolderHasALayer) {
  for (const auto& entry : fs::directory_iterator(fs::path(FFR_SOURCE_DIR) / "src")) {
    if (entry.is_directory()) {
      EXPECT_TRUE(layers().contains(entry.path().filename().string())) << entry.path();
    }
  }
}

}  // namespace
