#pragma once
#include <string>

#include "analysis/dataset.hpp"
#include "learn/trainer.hpp"

namespace ffr {

/// The decisions of a dataset's episodes: every module-step at which the module still
/// acted (not yet terminated), with its observation and the action it was given.
Demonstrations demonstrations_of(const Dataset& dataset);

/// The decisions of the HDF5 demonstrations at `path`; throws Error naming the file when
/// it is unreadable or holds no episode.
Demonstrations read_demonstrations(const std::string& path);

/// Reads the demonstrations at `path` and clones them into the trainer's actor.
CloningStats warm_start_from_file(Trainer& trainer, const std::string& path);

}  // namespace ffr
