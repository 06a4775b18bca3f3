#pragma once
// A thin layer over the HDF5 C API for the demonstration dataset: owned identifiers,
// attributes as JSON values, and whole n-dimensional arrays. Internal to src/analysis, so
// no public header pulls in hdf5.h.
#include <hdf5.h>

#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffr::hdf5 {

/// An HDF5 call failed. The message says what was attempted, on which object, and the
/// library's own reason; callers add the file name when they turn it into an ffr::Error.
class Failure : public std::runtime_error {
 public:
  explicit Failure(const std::string& message) : std::runtime_error(message) {}
};

/// Keeps the library from printing its error stack to stderr while alive: failures are
/// reported once, as exceptions. Restores the previous handler on destruction.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t handler_ = nullptr;
  void* data_ = nullptr;
};

/// Owns one identifier of any kind and closes it with the matching H5?close.
class Id {
 public:
  Id() = default;
  /// Takes `id`; throws Failure("<what>: <reason>") when the call that made it failed.
  /// `what` must be computed without HDF5 calls, which would clear the error stack.
  Id(hid_t id, const std::string& what);
  ~Id();
  Id(Id&& other) noexcept : id_(other.id_) { other.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& other) noexcept;
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;

  hid_t get() const { return id_; }
  /// Closes now and reports a failed close (for a file: the final flush).
  void close(const std::string& what);

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// Throws Failure("<what>: <reason>") when an HDF5 call returned a negative status.
void check(herr_t status, const std::string& what);

/// The absolute path of an object inside its file ("/data/demo_3").
std::string object_path(hid_t object);

/// Whether `group` has a member (group or dataset) called `name`.
bool has_member(hid_t group, const std::string& name);
/// How many members `group` has.
hsize_t member_count(hid_t group);

/// Writes a scalar attribute: a string as a variable-length UTF-8 string (h5py reads it
/// as str), an integer as int64 (uint64 when it does not fit), a floating-point number
/// as double, anything else as its JSON text.
void write_attribute(hid_t object, const std::string& name, const nlohmann::json& value);
/// Every scalar attribute of `object` as a JSON object: strings, integers, floats.
/// Attributes of other shapes or classes are skipped.
nlohmann::json read_attributes(hid_t object);

/// Writes a whole array as a chunked, compressed dataset. `file_type` is the stored type,
/// `memory_type` that of `data`, which holds product(dims) elements, row-major.
void write_array(hid_t group, const std::string& name, hid_t file_type, hid_t memory_type,
                 std::span<const hsize_t> dims, const void* data);
/// The shape of dataset `name` in `group`.
std::vector<hsize_t> array_shape(hid_t group, const std::string& name);
/// Reads dataset `name` of `group`, converted to `memory_type`, into `out`, which must
/// hold product(array_shape) elements.
void read_array(hid_t group, const std::string& name, hid_t memory_type, void* out);

}  // namespace ffr::hdf5
