#pragma once
#include <cstdint>
#include <string>

#include "deploy/policy_file.hpp"

namespace ffr {

class PolicyController;

/// The deployable form of `policy` (src/deploy/policy_file.hpp, docs/deploy.md): the
/// actor's layers, the observation layout, and each module's coordination input as an
/// episode of `seed` sets it (APPO and fixed alpha: the trained alpha_i, whatever the
/// seed; CoPO: one draw of its LCF distribution).
deploy::PolicyData export_policy(PolicyController& policy, std::uint64_t seed);

/// Loads the policy at `policy_path` (a run folder or a checkpoint) and writes its export
/// to `out` atomically. Throws Error naming the file that cannot be read or written.
void write_exported_policy(const std::string& policy_path, const std::string& out, std::uint64_t seed);

}  // namespace ffr
