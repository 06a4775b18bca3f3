#include <cstdio>
#include <exception>

#include "analysis/process_group.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "ffr/build_info.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ffr: self-reconfiguration of freeform modular robots"};
  app.set_version_flag("--version", std::string("ffr ") + ffr::build_info::kVersion + " (" +
                                        ffr::build_info::kGitDescribe + ")");
  app.require_subcommand(1);
  ffr::cli::Run run;
  ffr::cli::add_shapes(app, run);
  ffr::cli::add_task(app, run);
  ffr::cli::add_rollout(app, run);
  ffr::cli::add_render(app, run);
  ffr::cli::add_view(app, run);
  ffr::cli::add_train(app, run);
  ffr::cli::add_eval(app, run);
  ffr::cli::add_plan(app, run);
  ffr::cli::add_dataset(app, run);
  ffr::cli::add_export(app, run);
  ffr::cli::add_compare(app, run);
  ffr::cli::add_sweep_alpha(app, run);
  ffr::cli::add_analyze(app, run);
  ffr::cli::refuse_integer_overflow(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "ffr: error: %s\nRun with --help for usage.\n", e.what());
    return 2;
  }
  try {
    if (run) run();
  } catch (const ffr::RankFailure& e) {
    if (ffr::ProcessGroup::world().is_root()) std::fprintf(stderr, "ffr: error: %s\n", e.what());
    return 2;
  } catch (const ffr::Error& e) {
    std::fprintf(stderr, "ffr: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ffr: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
