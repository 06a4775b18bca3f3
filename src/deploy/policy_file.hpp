#pragma once
// ffr's exported policy, for on-board inference: the actor's deterministic action for one
// module from one module's observation, added to the greedy law's action for a residual
// policy (greedy_law.hpp beside this file). Header-only C++17 with no dependency beyond
// the standard library: plain loops, and no allocation after load(). The file format
// (written by `ffr export`, docs/deploy.md) is defined here, writer and reader side by side.
//
//   ffr::deploy::Policy policy;
//   if (policy.load_file("appo-r2t.ffrp") != ffr::deploy::Status::ok) { ... }
//   float action[3];
//   policy.act(observation, action);  // observation: policy.observation_size() floats
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "greedy_law.hpp"

namespace ffr::deploy {

/// The result of load(), as an OMPL-style status rather than an exception.
enum class Status {
  ok,
  cannot_open,          ///< the file could not be opened or read
  not_a_policy,         ///< no "FFRP" magic: another kind of file
  unsupported_version,  ///< an ffr policy of a format version this header does not read
  truncated,            ///< shorter than its header says
  corrupt,              ///< the checksum or the sizes do not add up
};

inline const char* describe(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::cannot_open: return "cannot be opened";
    case Status::not_a_policy: return "is not an ffr policy file";
    case Status::unsupported_version: return "is an ffr policy of an unsupported format version";
    case Status::truncated: return "is truncated";
    case Status::corrupt: return "is corrupt (checksum or sizes do not match)";
  }
  return "unknown status";
}

inline constexpr char kMagic[4] = {'F', 'F', 'R', 'P'};
/// Version 2 added the base controller, version 3 the greedy law's loaded gain, version 4
/// its speed lead, version 5 its approach gain, version 6 its closing cap, version 7 its
/// loaded hold, version 8 the hold's share on the target parent; older files are still read,
/// the constants they lack being the law's own (no base in version 1).
inline constexpr std::uint32_t kVersion = 8;
/// Sizes beyond these are refused as corrupt before anything is allocated.
inline constexpr std::uint32_t kMaxWidth = 1u << 16;
inline constexpr std::uint32_t kMaxLayers = 16;
inline constexpr std::uint32_t kMaxModules = 1u << 16;

/// What the file holds, in the order it holds it (all little-endian).
struct PolicyData {
  std::uint32_t observation_size = 0;  ///< inputs of the actor (SPEC §3)
  std::uint32_t own_size = 0;          ///< the module's own block at the start of an observation
  std::uint32_t neighbour_size = 0;    ///< the size of each neighbour slot after it
  std::uint32_t neighbours = 0;        ///< neighbour slots: observation_size = own + neighbours x slot
  std::uint32_t coordination_index = 0;  ///< where the coordination input sits in the own block
  std::uint32_t action_size = 0;
  std::uint32_t hidden = 0;  ///< units per hidden layer
  std::uint32_t layers = 0;  ///< hidden layers, each tanh(W x + b); then a linear output layer
  std::uint32_t base = 0;    ///< 0: the network's output is the action; 1: it is added to the greedy law's
  GreedyParameters greedy;   ///< the greedy law's constants (read and written when base is 1)
  /// The coordination input of each module the policy was trained with (APPO: its alpha_i).
  std::vector<float> coordination;
  /// Layer l's weights [out x in], row-major, then its biases [out]; layers + 1 of them.
  std::vector<std::vector<float>> weights, biases;
};

namespace detail {

/// FNV-1a, 64-bit: enough to tell a damaged file from an intact one.
inline std::uint64_t checksum(const unsigned char* bytes, std::size_t size) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

inline void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<unsigned char>(v >> (8 * b)));
}

inline void put_floats(std::vector<unsigned char>& out, const std::vector<float>& values) {
  for (float f : values) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32(out, bits);
  }
}

/// Reads little-endian fields from a byte range, remembering whether it ran out.
struct Reader {
  const unsigned char* at;
  const unsigned char* end;
  bool short_read = false;

  std::uint32_t u32() {
    if (end - at < 4) {
      short_read = true;
      return 0;
    }
    std::uint32_t v = 0;
    for (int b = 0; b < 4; ++b) v |= static_cast<std::uint32_t>(at[b]) << (8 * b);
    at += 4;
    return v;
  }
  bool floats(std::vector<float>& out, std::size_t n) {
    if (static_cast<std::size_t>(end - at) < 4 * n) {
      short_read = true;
      return false;
    }
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t bits = u32();
      std::memcpy(&out[i], &bits, 4);
    }
    return true;
  }
};

/// The greedy constants of `g` (a GreedyParameters, const or not) in file order; a file of
/// version v >= 2 holds the first v + 3.
template <class Parameters>
inline auto greedy_fields(Parameters& g) {
  return std::array{&g.v_max,       &g.mass,       &g.linear_damping, &g.f_max,        &g.touch_distance,
                    &g.loaded_gain, &g.speed_lead, &g.approach_gain,  &g.closing_cap,
                    &g.loaded_hold, &g.loaded_hold_seated};
}

}  // namespace detail

/// The file's bytes for `data`: magic, version, the eight sizes, the base (and with the
/// greedy base its eleven constants), the module count, the coordination values, each
/// layer's weights and biases, then the checksum of all before.
inline std::vector<unsigned char> serialize(const PolicyData& data) {
  std::vector<unsigned char> out(kMagic, kMagic + 4);
  detail::put_u32(out, kVersion);
  for (std::uint32_t v : {data.observation_size, data.own_size, data.neighbour_size, data.neighbours,
                          data.coordination_index, data.action_size, data.hidden, data.layers}) {
    detail::put_u32(out, v);
  }
  detail::put_u32(out, data.base);
  if (data.base == 1) {
    std::vector<float> constants;
    for (const float* constant : detail::greedy_fields(data.greedy)) constants.push_back(*constant);
    detail::put_floats(out, constants);
  }
  detail::put_u32(out, static_cast<std::uint32_t>(data.coordination.size()));
  detail::put_floats(out, data.coordination);
  for (std::size_t l = 0; l < data.weights.size(); ++l) {
    detail::put_floats(out, data.weights[l]);
    detail::put_floats(out, data.biases[l]);
  }
  const std::uint64_t sum = detail::checksum(out.data(), out.size());
  detail::put_u32(out, static_cast<std::uint32_t>(sum));
  detail::put_u32(out, static_cast<std::uint32_t>(sum >> 32));
  return out;
}

/// Parses a whole file's bytes into `data`.
inline Status parse(const unsigned char* bytes, std::size_t size, PolicyData& data) {
  if (size < 4 || std::memcmp(bytes, kMagic, 4) != 0) return Status::not_a_policy;
  detail::Reader in{bytes + 4, bytes + size};
  const std::uint32_t version = in.u32();
  if (version < 1 || version > kVersion) return in.short_read ? Status::truncated : Status::unsupported_version;
  std::uint32_t* sizes[] = {&data.observation_size, &data.own_size, &data.neighbour_size, &data.neighbours,
                            &data.coordination_index, &data.action_size, &data.hidden, &data.layers};
  for (std::uint32_t* s : sizes) *s = in.u32();
  data.base = version >= 2 ? in.u32() : 0;
  if (data.base > 1) return in.short_read ? Status::truncated : Status::corrupt;
  if (data.base == 1) {
    std::vector<float> constants;
    if (!in.floats(constants, version + 3)) return Status::truncated;
    data.greedy = {};
    const auto fields = detail::greedy_fields(data.greedy);
    for (std::size_t k = 0; k < constants.size(); ++k) *fields[k] = constants[k];
  }
  const std::uint32_t modules = in.u32();
  if (in.short_read) return Status::truncated;
  const std::uint64_t neighbour_part = std::uint64_t{data.neighbours} * data.neighbour_size;
  if (data.observation_size == 0 || data.observation_size > kMaxWidth || data.hidden == 0 ||
      data.hidden > kMaxWidth || data.action_size == 0 || data.action_size > kMaxWidth || data.layers == 0 ||
      data.layers > kMaxLayers || modules == 0 || modules > kMaxModules ||
      data.own_size + neighbour_part != data.observation_size || data.coordination_index >= data.own_size ||
      (data.base == 1 && (data.action_size != 3 || data.own_size != obs::kOwnSize ||
                          data.neighbour_size != obs::kNeighbourSize || !(data.greedy.f_max > 0.0f) ||
                          !(data.greedy.loaded_gain > 0.0f && data.greedy.loaded_gain <= 1.0f) ||
                          !(data.greedy.speed_lead >= 0.0f && data.greedy.speed_lead <= 1e3f) ||
                          !(data.greedy.approach_gain > 0.0f && data.greedy.approach_gain <= 1e3f) ||
                          !(data.greedy.closing_cap >= 0.0f && data.greedy.closing_cap <= 1e3f) ||
                          !(data.greedy.loaded_hold >= 0.0f && data.greedy.loaded_hold <= 1.0f) ||
                          !(data.greedy.loaded_hold_seated >= 0.0f && data.greedy.loaded_hold_seated <= 1.0f)))) {
    return Status::corrupt;
  }
  if (!in.floats(data.coordination, modules)) return Status::truncated;
  data.weights.assign(data.layers + 1, {});
  data.biases.assign(data.layers + 1, {});
  std::size_t inputs = data.observation_size;
  for (std::uint32_t l = 0; l <= data.layers; ++l) {
    const std::size_t outputs = l == data.layers ? data.action_size : data.hidden;
    if (!in.floats(data.weights[l], outputs * inputs) || !in.floats(data.biases[l], outputs)) return Status::truncated;
    inputs = outputs;
  }
  const std::size_t body = static_cast<std::size_t>(in.at - bytes);
  const std::uint32_t low = in.u32(), high = in.u32();
  if (in.short_read) return Status::truncated;
  if (in.at != in.end) return Status::corrupt;
  const std::uint64_t sum = detail::checksum(bytes, body);
  if (low != static_cast<std::uint32_t>(sum) || high != static_cast<std::uint32_t>(sum >> 32)) return Status::corrupt;
  return Status::ok;
}

/// An exported policy, ready to act. Copyable; act() is const and uses only the scratch
/// space load() reserved, so one Policy serves one thread.
class Policy {
 public:
  Status load(const unsigned char* bytes, std::size_t size) {
    PolicyData parsed;
    const Status s = parse(bytes, size, parsed);
    if (s != Status::ok) return s;
    data_ = std::move(parsed);
    // act() runs input-major (out += column_k * in_k): its inner loop then walks contiguous
    // outputs with independent sums, which the compiler vectorises without reassociating.
    std::size_t inputs = data_.observation_size;
    for (std::size_t l = 0; l < data_.weights.size(); ++l) {
      std::vector<float>& w = data_.weights[l];
      const std::size_t outputs = data_.biases[l].size();
      std::vector<float> columns(w.size());
      for (std::size_t o = 0; o < outputs; ++o) {
        for (std::size_t k = 0; k < inputs; ++k) columns[k * outputs + o] = w[o * inputs + k];
      }
      w = std::move(columns);
      inputs = outputs;
    }
    scratch_a_.assign(data_.hidden, 0.0f);
    scratch_b_.assign(data_.hidden, 0.0f);
    return Status::ok;
  }

  Status load_file(const char* path) {
    std::FILE* f = std::fopen(path, "rb");
    if (f == nullptr) return Status::cannot_open;
    std::vector<unsigned char> bytes;
    unsigned char chunk[1 << 14];
    std::size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) bytes.insert(bytes.end(), chunk, chunk + n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) return Status::cannot_open;
    return load(bytes.data(), bytes.size());
  }

  int observation_size() const { return static_cast<int>(data_.observation_size); }
  int action_size() const { return static_cast<int>(data_.action_size); }
  int modules() const { return static_cast<int>(data_.coordination.size()); }
  /// Module i's coordination input, to be written at coordination_index() of its observation.
  float coordination(int module) const { return data_.coordination[static_cast<std::size_t>(module)]; }
  int coordination_index() const { return static_cast<int>(data_.coordination_index); }

  /// The deterministic action: the actor's mean (plus the greedy law's action for a
  /// residual policy), clipped to [-1, 1] as the module executes it. `observation` holds
  /// observation_size() floats, `action` receives action_size().
  void act(const float* observation, float* action) const {
    const float* in = observation;
    std::size_t inputs = data_.observation_size;
    float* out = scratch_a_.data();
    for (std::uint32_t l = 0; l <= data_.layers; ++l) {
      const bool last = l == data_.layers;
      const std::size_t outputs = last ? data_.action_size : data_.hidden;
      float* target = last ? action : out;
      const float* bias = data_.biases[l].data();
      const float* column = data_.weights[l].data();
      for (std::size_t o = 0; o < outputs; ++o) target[o] = bias[o];
      for (std::size_t k = 0; k < inputs; ++k, column += outputs) {
        const float x = in[k];
        for (std::size_t o = 0; o < outputs; ++o) target[o] += column[o] * x;
      }
      if (!last) {
        for (std::size_t o = 0; o < outputs; ++o) target[o] = std::tanh(target[o]);
      }
      in = target;
      inputs = outputs;
      out = out == scratch_a_.data() ? scratch_b_.data() : scratch_a_.data();
    }
    if (data_.base == 1) {
      const float correction[3] = {action[0], action[1], action[2]};
      residual_action(observation, data_.neighbours, data_.greedy, correction, action);
      return;
    }
    for (std::size_t o = 0; o < data_.action_size; ++o) action[o] = std::clamp(action[o], -1.0f, 1.0f);
  }

  /// 0: the network acts alone; 1: its output corrects the greedy law's action.
  int base() const { return static_cast<int>(data_.base); }

 private:
  PolicyData data_;  ///< as parsed, but each layer's weights input-major: [in x out]
  mutable std::vector<float> scratch_a_, scratch_b_;
};

}  // namespace ffr::deploy
