#include "analysis/hdf5_file.hpp"

#include <algorithm>
#include <cstdint>

namespace ffr::hdf5 {
namespace {

herr_t collect_description(unsigned, const H5E_error2_t* entry, void* out) {
  if (entry->desc != nullptr && entry->desc[0] != '\0') {
    static_cast<std::vector<std::string>*>(out)->push_back(entry->desc);
  }
  return 0;
}

/// The innermost description on the error stack (walking upward starts there): the
/// specific cause, such as "truncated file: ..."; outer entries only repeat the call.
std::string reason() {
  std::vector<std::string> descriptions;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_description, &descriptions);
  return descriptions.empty() ? "unknown HDF5 error" : descriptions.front();
}

herr_t release(hid_t id) {
  switch (H5Iget_type(id)) {
    case H5I_FILE:
      return H5Fclose(id);
    case H5I_GROUP:
      return H5Gclose(id);
    case H5I_DATASET:
      return H5Dclose(id);
    case H5I_ATTR:
      return H5Aclose(id);
    case H5I_DATASPACE:
      return H5Sclose(id);
    case H5I_DATATYPE:
      return H5Tclose(id);
    case H5I_GENPROP_LST:
      return H5Pclose(id);
    default:
      return H5Idec_ref(id);
  }
}

Id string_type(bool variable, std::size_t size, H5T_cset_t cset) {
  Id type(H5Tcopy(H5T_C_S1), "cannot make a string type");
  check(H5Tset_size(type.get(), variable ? H5T_VARIABLE : size), "cannot size a string type");
  check(H5Tset_cset(type.get(), cset), "cannot set the character set of a string type");
  return type;
}

void write_scalar(hid_t object, const std::string& name, hid_t file_type, hid_t memory_type, const void* value) {
  const std::string what = "cannot write attribute '" + name + "' of " + object_path(object);
  const Id space(H5Screate(H5S_SCALAR), what);
  const Id attribute(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), what);
  check(H5Awrite(attribute.get(), memory_type, value), what);
}

herr_t collect_name(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

std::string read_string(hid_t attribute, hid_t file_type, const std::string& what) {
  const H5T_cset_t cset = H5Tget_cset(file_type);
  if (H5Tis_variable_str(file_type) > 0) {
    const Id memory = string_type(true, 0, cset);
    char* text = nullptr;
    check(H5Aread(attribute, memory.get(), &text), what);
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(file_type);
  const Id memory = string_type(false, size, cset);
  std::string value(size, '\0');
  check(H5Aread(attribute, memory.get(), value.data()), what);
  // Fixed-length strings are padded with nulls or spaces, depending on the writer.
  value.resize(std::min(value.find('\0'), value.size()));
  if (H5Tget_strpad(file_type) == H5T_STR_SPACEPAD) value.erase(value.find_last_not_of(' ') + 1);
  return value;
}

template <class T>
T read_number(hid_t attribute, hid_t memory_type, const std::string& what) {
  T value{};
  check(H5Aread(attribute, memory_type, &value), what);
  return value;
}

}  // namespace

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &handler_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, handler_, data_); }

Id::Id(hid_t id, const std::string& what) : id_(id) {
  if (id_ < 0) throw Failure(what + ": " + reason());
}

Id::~Id() {
  if (id_ >= 0) release(id_);
}

Id& Id::operator=(Id&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) release(id_);
    id_ = other.id_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Id::close(const std::string& what) {
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  check(release(id), what);
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Failure(what + ": " + reason());
}

std::string object_path(hid_t object) {
  const ssize_t length = H5Iget_name(object, nullptr, 0);
  if (length <= 0) return "an unnamed object";
  std::string name(static_cast<std::size_t>(length) + 1, '\0');
  H5Iget_name(object, name.data(), name.size());
  name.resize(static_cast<std::size_t>(length));
  return name;
}

bool has_member(hid_t group, const std::string& name) { return H5Lexists(group, name.c_str(), H5P_DEFAULT) > 0; }

hsize_t member_count(hid_t group) {
  const std::string what = "cannot list the members of " + object_path(group);
  H5G_info_t info{};
  check(H5Gget_info(group, &info), what);
  return info.nlinks;
}

void write_attribute(hid_t object, const std::string& name, const nlohmann::json& value) {
  if (value.is_number_unsigned()) {
    const std::uint64_t v = value.get<std::uint64_t>();
    write_scalar(object, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &v);
  } else if (value.is_number_integer()) {
    const std::int64_t v = value.get<std::int64_t>();
    write_scalar(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v);
  } else if (value.is_number_float()) {
    const double v = value.get<double>();
    write_scalar(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
  } else {
    const std::string text = value.is_string() ? value.get<std::string>() : value.dump();
    const Id type = string_type(true, 0, H5T_CSET_UTF8);
    const char* pointer = text.c_str();
    write_scalar(object, name, type.get(), type.get(), &pointer);
  }
}

nlohmann::json read_attributes(hid_t object) {
  const std::string where = object_path(object);
  std::vector<std::string> names;
  hsize_t index = 0;
  check(H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names),
        "cannot list the attributes of " + where);
  nlohmann::json attributes = nlohmann::json::object();
  for (const std::string& name : names) {
    const std::string what = "cannot read attribute '" + name + "' of " + where;
    const Id attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), what);
    const Id space(H5Aget_space(attribute.get()), what);
    if (H5Sget_simple_extent_type(space.get()) != H5S_SCALAR) continue;
    const Id type(H5Aget_type(attribute.get()), what);
    switch (H5Tget_class(type.get())) {
      case H5T_STRING:
        attributes[name] = read_string(attribute.get(), type.get(), what);
        break;
      case H5T_INTEGER:
        if (H5Tget_sign(type.get()) == H5T_SGN_NONE) {
          attributes[name] = read_number<std::uint64_t>(attribute.get(), H5T_NATIVE_UINT64, what);
        } else {
          attributes[name] = read_number<std::int64_t>(attribute.get(), H5T_NATIVE_INT64, what);
        }
        break;
      case H5T_FLOAT:
        attributes[name] = read_number<double>(attribute.get(), H5T_NATIVE_DOUBLE, what);
        break;
      default:
        break;
    }
  }
  return attributes;
}

void write_array(hid_t group, const std::string& name, hid_t file_type, hid_t memory_type,
                 std::span<const hsize_t> dims, const void* data) {
  const std::string what = "cannot write dataset '" + name + "' in " + object_path(group);
  const int rank = static_cast<int>(dims.size());
  const Id space(H5Screate_simple(rank, dims.data(), nullptr), what);
  const Id create(H5Pcreate(H5P_DATASET_CREATE), what);
  // Chunks of up to 64 steps keep an episode's observation chunk within HDF5's default
  // 1 MiB chunk cache, so reading an episode decompresses each chunk once.
  std::vector<hsize_t> chunk(dims.begin(), dims.end());
  for (hsize_t& c : chunk) c = std::max<hsize_t>(c, 1);
  chunk[0] = std::min<hsize_t>(chunk[0], 64);
  check(H5Pset_chunk(create.get(), rank, chunk.data()), what);
  check(H5Pset_shuffle(create.get()), what);
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) check(H5Pset_deflate(create.get(), 4), what);
  const Id dataset(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, create.get(), H5P_DEFAULT),
                   what);
  check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), what);
}

std::vector<hsize_t> array_shape(hid_t group, const std::string& name) {
  const std::string what = "cannot read the shape of dataset '" + name + "' in " + object_path(group);
  const Id dataset(H5Dopen2(group, name.c_str(), H5P_DEFAULT), what);
  const Id space(H5Dget_space(dataset.get()), what);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  check(rank, what);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), what);
  return dims;
}

void read_array(hid_t group, const std::string& name, hid_t memory_type, void* out) {
  const std::string what = "cannot read dataset '" + name + "' in " + object_path(group);
  const Id dataset(H5Dopen2(group, name.c_str(), H5P_DEFAULT), what);
  check(H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), what);
}

}  // namespace ffr::hdf5
