#include "analysis/process_group.hpp"

#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>

#ifdef FFR_HAVE_MPI
#include <mpi.h>
#endif

namespace ffr {
namespace {

#ifdef FFR_HAVE_MPI
/// Open MPI's and PMIx's launchers set these in every rank's environment.
bool started_by_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

void finalise() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}
#endif

}  // namespace

ProcessGroup::ProcessGroup() {
#ifdef FFR_HAVE_MPI
  if (!started_by_launcher()) return;
  MPI_Init(nullptr, nullptr);
  std::atexit(finalise);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

ProcessGroup& ProcessGroup::world() {
  static ProcessGroup group;
  return group;
}

ProcessGroup::Shared ProcessGroup::share(std::size_t items, const std::function<bool(std::size_t)>& work,
                                         const std::function<std::string()>& report) const {
  nlohmann::json mine = {{"rank", rank_}, {"status", "done"}};
  try {
    for (std::size_t k = 0; k < items; ++k) {
      if (owns(k) && !work(k)) {
        mine["status"] = "stopped";
        break;
      }
    }
  } catch (const std::exception& e) {
    mine["status"] = "failed";
    mine["message"] = e.what();
  }
  mine["report"] = report ? report() : std::string();
  Shared shared;
  for (const std::string& part : gather(mine.dump())) {
    const nlohmann::json rank = nlohmann::json::parse(part);
    const std::string status = rank.at("status");
    if (status == "failed" && shared.failure.empty()) {
      shared.failure = "rank " + std::to_string(rank.at("rank").get<int>()) + ": " + rank.at("message").get<std::string>();
    }
    shared.stopped = shared.stopped || status == "stopped";
    shared.reports.push_back(rank.at("report"));
  }
  shared.failure = broadcast(shared.failure);
  shared.stopped = broadcast(shared.stopped ? "stopped" : "") == "stopped";
  return shared;
}

std::vector<std::string> ProcessGroup::gather(const std::string& mine) const {
  if (size_ == 1) return {mine};
#ifdef FFR_HAVE_MPI
  int length = static_cast<int>(mine.size());
  std::vector<int> lengths(is_root() ? size_ : 0), offsets(is_root() ? size_ : 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (is_root()) {
    int total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[r] = total;
      total += lengths[r];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> parts;
  for (int r = 0; r < (is_root() ? size_ : 0); ++r) parts.push_back(all.substr(offsets[r], lengths[r]));
  return parts;
#else
  return {mine};
#endif
}

std::string ProcessGroup::broadcast(const std::string& value) const {
  if (size_ == 1) return value;
#ifdef FFR_HAVE_MPI
  int length = static_cast<int>(value.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string out = is_root() ? value : std::string(static_cast<std::size_t>(length), '\0');
  MPI_Bcast(out.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
#else
  return value;
#endif
}

void ProcessGroup::count(std::chrono::steady_clock::time_point start, std::size_t bytes) const {
  traffic_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  traffic_.bytes += static_cast<double>(bytes);
}

void ProcessGroup::sum(std::span<float> values) const {
  if (size_ == 1) return;
#ifdef FFR_HAVE_MPI
  const auto start = std::chrono::steady_clock::now();
  MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD);
  count(start, values.size_bytes());
#endif
}

std::vector<double> ProcessGroup::all_gather(std::span<const double> mine) const {
  if (size_ == 1) return {mine.begin(), mine.end()};
  std::vector<double> all(mine.size() * static_cast<std::size_t>(size_));
#ifdef FFR_HAVE_MPI
  const auto start = std::chrono::steady_clock::now();
  MPI_Allgather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), static_cast<int>(mine.size()),
                MPI_DOUBLE, MPI_COMM_WORLD);
  count(start, mine.size_bytes());
#endif
  return all;
}

void ProcessGroup::broadcast(std::span<float> values) const {
  if (size_ == 1) return;
#ifdef FFR_HAVE_MPI
  const auto start = std::chrono::steady_clock::now();
  MPI_Bcast(values.data(), static_cast<int>(values.size()), MPI_FLOAT, 0, MPI_COMM_WORLD);
  count(start, is_root() ? values.size_bytes() : 0);
#endif
}

bool mpi_available() {
#ifdef FFR_HAVE_MPI
  return true;
#else
  return false;
#endif
}

}  // namespace ffr
