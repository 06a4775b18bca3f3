#include <cstdio>

#include "commands.hpp"
#include "core/output_folder.hpp"
#include "learn/policy_export.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr export`, and the work it does with them.
struct ExportCommand {
  std::string policy;
  std::string out;
  std::uint64_t seed = 0;
  OverwriteOption overwrite;

  void operator()() const {
    const OutputLock claim = claim_output_file(out, overwrite.existing());
    write_exported_policy(policy, out, seed);
    std::printf("wrote %s\n", out.c_str());
  }
};

}  // namespace

void add_export(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("export", "Write a trained policy's actor for on-board inference (docs/deploy.md)");
  const auto c = std::make_shared<ExportCommand>();
  cmd->add_option("--policy", c->policy, "Run folder or checkpoint file")->required();
  cmd->add_option("--out", c->out, "Policy file to write (atomically)")->required();
  cmd->add_option("--seed", c->seed, "Episode seed of the coordination inputs (only CoPO's depend on it)")
      ->capture_default_str();
  c->overwrite.add_to(*cmd);
  cmd->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli
