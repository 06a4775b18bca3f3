#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "core/file_io.hpp"
#include "core/output_folder.hpp"
#include "env/record.hpp"
#include "render/viewer.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr view`, and the work it does with them.
struct ViewCommand {
  std::vector<std::string> episodes;
  std::string out = "view.html";
  OverwriteOption overwrite;

  void operator()() const;
};

void ViewCommand::operator()() const {
  std::vector<ViewerRun> runs;
  for (const std::string& file : episodes) {
    EpisodeRecord record = episode_from_json(read_json(file), file);
    std::string label = record.controller.empty() ? std::filesystem::path(file).filename().string() : record.controller;
    runs.push_back({std::move(label), file, {std::move(record)}});
  }
  const OutputLock claim = claim_output_file(out, overwrite.existing());
  write_viewer(runs, std::filesystem::path(out).stem().string(), out);
  std::printf("wrote %s (%zu episode%s side by side; open it in a browser)\n", out.c_str(), runs.size(),
              runs.size() == 1 ? "" : "s");
}

}  // namespace

void add_view(CLI::App& app, Run& run) {
  auto* view = app.add_subcommand(
      "view", "Write an interactive viewer of episodes (one self-contained HTML file): several play side by side");
  const auto c = std::make_shared<ViewCommand>();
  view->add_option("--episode", c->episodes, "Episode record (JSON) written by rollout, eval or plan; repeat it to "
                                             "play episodes of the same task side by side")
      ->required();
  view->add_option("--out", c->out, "HTML file to write")->capture_default_str();
  c->overwrite.add_to(*view);
  view->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli
