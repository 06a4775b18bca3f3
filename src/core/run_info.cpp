#include "core/run_info.hpp"

#include <chrono>
#include <ctime>

#include "ffr/build_info.hpp"

namespace ffr {

nlohmann::json versions_json() {
  namespace bi = build_info;
  return {{"ffr", bi::kVersion},         {"git", bi::kGitDescribe},
          {"build_type", bi::kBuildType}, {"compiler", bi::kCompiler},
          {"eigen", bi::kEigen},
          {"box2d", bi::kBox2d},         {"ompl", bi::kOmpl},
          {"nlopt", bi::kNlopt},
          {"torch", bi::kTorch}};
}

std::string utc_timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace ffr
