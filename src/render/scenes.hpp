#pragma once
// Turning configurations and episode records into panel scenes, with the checks that make
// the drawing code safe to index into them.
#include <string>

#include "env/configuration.hpp"
#include "env/env.hpp"
#include "env/record.hpp"
#include "render/panel.hpp"
#include "render/render.hpp"

namespace ffr {

/// Throws Error naming `path` when an option cannot give a picture.
void check_options(const RenderOptions& options, const std::string& path);

/// Throws Error naming `path` unless every parent index is in range.
Scene configuration_scene(const Configuration& config, const std::string& path);

/// Throws Error naming `path` unless the record has frames and consistent sizes.
void check_episode(const EpisodeRecord& episode, const std::string& path);

/// The frame recorded for `step`; throws Error "episode has no step 450 (steps 0..300)".
const RecordedFrame& frame_at_step(const EpisodeRecord& episode, int step, const std::string& path);

/// A frame of a checked episode, with rings on every module that caused a conflict at or
/// before the frame's step.
Scene frame_scene(const EpisodeRecord& episode, const RecordedFrame& frame, std::string caption);

/// The running episode of `env`, ringed like frame_scene. The spans point into `env`.
Scene env_scene(const Env& env, std::string caption);

/// "step 30 · t = 3.0 s"
std::string step_caption(int step, double dt);
/// "r2t · seed 7 · 12 modules"
std::string episode_title(const EpisodeRecord& episode);

}  // namespace ffr
