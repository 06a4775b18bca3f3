#pragma once
// The interactive episode viewer (`ffr view`, and `--render` of eval, rollout and plan): one
// self-contained HTML file holding the episodes and the page's script, which opens from
// disk with no network. docs/viewer.md describes the page.
#include <string>
#include <vector>

#include "env/record.hpp"

namespace ffr {

/// One column of the viewer: a controller's episodes, in the order of their seeds.
struct ViewerRun {
  std::string label;   ///< shown above the column ("greedy", a policy's run folder)
  std::string source;  ///< where the episodes came from (a file), for messages
  std::vector<EpisodeRecord> episodes;
};

/// Throws Error naming the runs' sources unless they can play side by side: at least one
/// run, the same number of episodes in each, and episode k of every run on the same task
/// (task name and goals), each with its frames in increasing step order.
void check_viewer_runs(const std::vector<ViewerRun>& runs);

/// The page for `runs`, which check_viewer_runs accepts; `title` heads it. Every string
/// of the runs reaches the page as JSON data inside a script element that cannot be
/// closed early (each '<', '>' and '&' is escaped), and the page shows it as text.
std::string viewer_html(const std::vector<ViewerRun>& runs, const std::string& title);

/// check_viewer_runs, then viewer_html written atomically to `path` (Error naming it).
void write_viewer(const std::vector<ViewerRun>& runs, const std::string& title, const std::string& path);

}  // namespace ffr
