#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace ffr {

/// Versions of ffr and of the libraries it was built with, written beside every result.
nlohmann::json versions_json();

/// The time now as an ISO 8601 UTC string.
std::string utc_timestamp();

}  // namespace ffr
