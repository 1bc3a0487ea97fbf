// HDF5 files over the C API (see hdf5_file.hpp).
#include "gouge/io/hdf5_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>

#include "gouge/core/version.hpp"

namespace gouge {

// ---------------------------------------------------------------------------------------------
// Handles and errors

H5Handle& H5Handle::operator=(H5Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    close_ = other.close_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void H5Handle::reset() noexcept {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
  id_ = H5I_INVALID_HID;
}

void h5_initialize() {
  static std::once_flag once;
  std::call_once(once, [] {
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

namespace {

// The description of the innermost error on HDF5's stack (where it was detected).
herr_t take_innermost(unsigned int n, const H5E_error2_t* error, void* data) {
  if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(data) = error->desc;
  return 0;
}

}  // namespace

void h5_fail(const std::string& context) {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  if (detail.empty()) throw Error(context);
  throw Error(fmt::format("{} ({})", context, detail));
}

namespace {

// Fails with `context()` if `id` is negative; returns it otherwise.
template <typename Context>
hid_t checked(hid_t id, Context&& context) {
  if (id < 0) h5_fail(context());
  return id;
}

template <typename Context>
void checked_status(herr_t status, Context&& context) {
  if (status < 0) h5_fail(context());
}

H5Handle make_space(const std::vector<hsize_t>& dims, const std::vector<hsize_t>& max_dims = {}) {
  const hid_t id = H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                                    max_dims.empty() ? nullptr : max_dims.data());
  if (id < 0) h5_fail("cannot create an HDF5 dataspace");
  return {id, H5Sclose};
}

H5Handle scalar_space() {
  const hid_t id = H5Screate(H5S_SCALAR);
  if (id < 0) h5_fail("cannot create an HDF5 dataspace");
  return {id, H5Sclose};
}

// A variable-length UTF-8 string type (what h5py writes for str).
H5Handle string_type() {
  const hid_t id = H5Tcopy(H5T_C_S1);
  if (id < 0 || H5Tset_size(id, H5T_VARIABLE) < 0 || H5Tset_cset(id, H5T_CSET_UTF8) < 0) {
    h5_fail("cannot create an HDF5 string type");
  }
  return {id, H5Tclose};
}

std::vector<std::size_t> extent(hid_t dataset, bool maximum, const std::string& what) {
  const H5Handle space{
      checked(H5Dget_space(dataset), [&] { return fmt::format("{}: cannot get extent", what); }), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) h5_fail(fmt::format("{}: cannot get rank", what));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), max_dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), max_dims.data());
  std::vector<std::size_t> out;
  for (const hsize_t d : maximum ? max_dims : dims) {
    out.push_back(d == H5S_UNLIMITED ? H5Dataset::unlimited : static_cast<std::size_t>(d));
  }
  return out;
}

bool valid_column_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// H5Object: attributes

std::string H5Object::describe() const {
  return fmt::format("{}:{}", file_path_, path_);
}

std::string H5Object::child_path(std::string_view name) const {
  return path_ == "/" ? fmt::format("/{}", name) : fmt::format("{}/{}", path_, name);
}

namespace {

// Creates attribute `name` on `object` (deleting an existing one) and writes `value` to it.
void write_attribute(const H5Object& object, std::string_view name, hid_t file_type, hid_t memory_type,
                     const void* value) {
  const std::string attribute(name);
  const auto context = [&] {
    return fmt::format("{}: cannot write attribute {}", object.describe(), attribute);
  };
  const htri_t exists = H5Aexists(object.id(), attribute.c_str());
  if (exists < 0) h5_fail(context());
  if (exists > 0) checked_status(H5Adelete(object.id(), attribute.c_str()), context);
  const H5Handle space = scalar_space();
  const H5Handle handle{
      checked(H5Acreate2(object.id(), attribute.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              context),
      H5Aclose};
  checked_status(H5Awrite(handle.get(), memory_type, value), context);
}

H5Handle open_attribute(const H5Object& object, std::string_view name) {
  const std::string attribute(name);
  const htri_t exists = H5Aexists(object.id(), attribute.c_str());
  if (exists < 0) h5_fail(fmt::format("{}: cannot read attribute {}", object.describe(), attribute));
  if (exists == 0) fail("{}: has no attribute {}", object.describe(), attribute);
  return {checked(H5Aopen(object.id(), attribute.c_str(), H5P_DEFAULT),
                  [&] { return fmt::format("{}: cannot open attribute {}", object.describe(), attribute); }),
          H5Aclose};
}

// Reads a one-element numeric attribute as `memory_type`.
template <typename T>
T read_number_attribute(const H5Object& object, std::string_view name, hid_t memory_type, bool integer) {
  const H5Handle attribute = open_attribute(object, name);
  const auto context = [&] { return fmt::format("{}: cannot read attribute {}", object.describe(), name); };
  const H5Handle type{checked(H5Aget_type(attribute.get()), context), H5Tclose};
  const H5T_class_t type_class = H5Tget_class(type.get());
  if (type_class != H5T_INTEGER && (integer || type_class != H5T_FLOAT)) {
    fail("{}: attribute {} is not {}", object.describe(), name, integer ? "an integer" : "a number");
  }
  const H5Handle space{checked(H5Aget_space(attribute.get()), context), H5Sclose};
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    fail("{}: attribute {} is not a single value", object.describe(), name);
  }
  T value{};
  checked_status(H5Aread(attribute.get(), memory_type, &value), context);
  return value;
}

}  // namespace

void H5Object::set_string_attribute(std::string_view name, std::string_view value) const {
  const H5Handle type = string_type();
  const std::string text(value);
  const char* pointer = text.c_str();
  write_attribute(*this, name, type.get(), type.get(), &pointer);
}

void H5Object::set_double_attribute(std::string_view name, double value) const {
  write_attribute(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void H5Object::set_int_attribute(std::string_view name, std::int64_t value) const {
  write_attribute(*this, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

bool H5Object::has_attribute(std::string_view name) const {
  const std::string attribute(name);
  const htri_t exists = H5Aexists(id(), attribute.c_str());
  if (exists < 0) h5_fail(fmt::format("{}: cannot look up attribute {}", describe(), attribute));
  return exists > 0;
}

std::string H5Object::string_attribute(std::string_view name) const {
  const H5Handle attribute = open_attribute(*this, name);
  const auto context = [&] { return fmt::format("{}: cannot read attribute {}", describe(), name); };
  const H5Handle type{checked(H5Aget_type(attribute.get()), context), H5Tclose};
  if (H5Tget_class(type.get()) != H5T_STRING) fail("{}: attribute {} is not a string", describe(), name);
  const H5Handle space{checked(H5Aget_space(attribute.get()), context), H5Sclose};
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    fail("{}: attribute {} is not a single string", describe(), name);
  }
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) h5_fail(context());
  if (variable > 0) {
    const H5Handle memory_type = string_type();
    char* pointer = nullptr;
    checked_status(H5Aread(attribute.get(), memory_type.get(), &pointer), context);
    std::string value = pointer != nullptr ? std::string(pointer) : std::string();
    H5free_memory(pointer);
    return value;
  }
  const std::size_t size = H5Tget_size(type.get());
  const H5Handle memory_type{checked(H5Tcopy(H5T_C_S1), context), H5Tclose};
  checked_status(H5Tset_size(memory_type.get(), size), context);
  std::string value(size, '\0');
  checked_status(H5Aread(attribute.get(), memory_type.get(), value.data()), context);
  value.resize(std::min(value.find('\0'), value.size()));
  return value;
}

double H5Object::double_attribute(std::string_view name) const {
  return read_number_attribute<double>(*this, name, H5T_NATIVE_DOUBLE, false);
}

std::int64_t H5Object::int_attribute(std::string_view name) const {
  return read_number_attribute<std::int64_t>(*this, name, H5T_NATIVE_INT64, true);
}

namespace {

herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> H5Object::attribute_names() const {
  std::vector<std::string> names;
  hsize_t position = 0;
  if (H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &position, collect_attribute_name, &names) < 0) {
    h5_fail(fmt::format("{}: cannot list attributes", describe()));
  }
  return names;
}

// ---------------------------------------------------------------------------------------------
// H5Dataset

std::vector<std::size_t> H5Dataset::dims() const {
  return extent(id(), false, describe());
}

std::vector<std::size_t> H5Dataset::max_dims() const {
  return extent(id(), true, describe());
}

namespace {

H5T_class_t element_class(const H5Object& dataset) {
  const H5Handle type{
      checked(H5Dget_type(dataset.id()),
              [&] { return fmt::format("{}: cannot get the element type", dataset.describe()); }),
      H5Tclose};
  return H5Tget_class(type.get());
}

}  // namespace

bool H5Dataset::is_integer() const {
  return element_class(*this) == H5T_INTEGER;
}

bool H5Dataset::is_float() const {
  return element_class(*this) == H5T_FLOAT;
}

// ---------------------------------------------------------------------------------------------
// H5Group

H5Group H5Group::create_group(std::string_view name) const {
  const std::string path = child_path(name);
  const std::string link(name);
  const hid_t group = checked(H5Gcreate2(id(), link.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                              [&] { return fmt::format("{}:{}: cannot create group", file_path(), path); });
  return H5Group(H5Handle(group, H5Gclose), file_path(), path);
}

H5Group H5Group::open_group(std::string_view name) const {
  const std::string path = child_path(name);
  if (!contains(name)) fail("{}:{}: no such group", file_path(), path);
  const std::string link(name);
  const hid_t group = checked(H5Gopen2(id(), link.c_str(), H5P_DEFAULT),
                              [&] { return fmt::format("{}:{}: cannot open group", file_path(), path); });
  return H5Group(H5Handle(group, H5Gclose), file_path(), path);
}

H5Dataset H5Group::open_dataset(std::string_view name) const {
  const std::string path = child_path(name);
  if (!contains(name)) fail("{}:{}: no such dataset", file_path(), path);
  const std::string link(name);
  const hid_t dataset = checked(H5Dopen2(id(), link.c_str(), H5P_DEFAULT),
                                [&] { return fmt::format("{}:{}: cannot open dataset", file_path(), path); });
  return H5Dataset(H5Handle(dataset, H5Dclose), file_path(), path);
}

bool H5Group::contains(std::string_view name) const {
  const std::string link(name);
  if (link.empty() || link.find('/') != std::string::npos) return false;
  const htri_t exists = H5Lexists(id(), link.c_str(), H5P_DEFAULT);
  if (exists < 0) h5_fail(fmt::format("{}: cannot look up {}", describe(), link));
  return exists > 0;
}

namespace {

// Names of the links in `group` whose objects have identifier type `type`, sorted.
std::vector<std::string> member_names(const H5Group& group, H5I_type_t type) {
  const auto context = [&] { return fmt::format("{}: cannot list members", group.describe()); };
  H5G_info_t info;
  checked_status(H5Gget_info(group.id(), &info), context);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t length =
        H5Lget_name_by_idx(group.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (length < 0) h5_fail(context());
    std::string name(static_cast<std::size_t>(length) + 1, '\0');
    if (H5Lget_name_by_idx(group.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                           H5P_DEFAULT) < 0) {
      h5_fail(context());
    }
    name.resize(static_cast<std::size_t>(length));
    const htri_t resolves = H5Oexists_by_name(group.id(), name.c_str(), H5P_DEFAULT);  // not a dangling link
    if (resolves <= 0) {
      H5Eclear2(H5E_DEFAULT);
      continue;
    }
    const H5Handle object{checked(H5Oopen(group.id(), name.c_str(), H5P_DEFAULT), context), H5Oclose};
    if (H5Iget_type(object.get()) == type) names.push_back(std::move(name));
  }
  return names;
}

}  // namespace

std::vector<std::string> H5Group::dataset_names() const {
  return member_names(*this, H5I_DATASET);
}

std::vector<std::string> H5Group::group_names() const {
  return member_names(*this, H5I_GROUP);
}

// ---------------------------------------------------------------------------------------------
// H5File

H5File H5File::create(const std::string& path, hid_t access) {
  h5_initialize();
  const hid_t file = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access),
                             [&] { return fmt::format("cannot create HDF5 file {}", path); });
  H5File result(H5Handle(file, H5Fclose), path, "/");
  result.set_string_attribute("gouge_version", version_string);
  result.set_int_attribute("file_format_version", file_format_version);
  return result;
}

H5File H5File::open_read(const std::string& path, hid_t access) {
  h5_initialize();
  const hid_t file = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, access),
                             [&] { return fmt::format("cannot open HDF5 file {} for reading", path); });
  return H5File(H5Handle(file, H5Fclose), path, "/");
}

H5File H5File::open_rw(const std::string& path, hid_t access) {
  h5_initialize();
  const hid_t file = checked(H5Fopen(path.c_str(), H5F_ACC_RDWR, access),
                             [&] { return fmt::format("cannot open HDF5 file {} for writing", path); });
  return H5File(H5Handle(file, H5Fclose), path, "/");
}

void H5File::flush() const {
  checked_status(H5Fflush(id(), H5F_SCOPE_LOCAL),
                 [&] { return fmt::format("{}: cannot flush", file_path()); });
}

// ---------------------------------------------------------------------------------------------
// Whole arrays

namespace {

template <typename T>
struct TypeOf;
template <>
struct TypeOf<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static constexpr bool integer = false;
};
template <>
struct TypeOf<std::int64_t> {
  static hid_t file() { return H5T_STD_I64LE; }
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static constexpr bool integer = true;
};
template <>
struct TypeOf<std::uint32_t> {
  static hid_t file() { return H5T_STD_U32LE; }
  static hid_t memory() { return H5T_NATIVE_UINT32; }
  static constexpr bool integer = true;
};
template <>
struct TypeOf<std::uint8_t> {
  static hid_t file() { return H5T_STD_U8LE; }
  static hid_t memory() { return H5T_NATIVE_UINT8; }
  static constexpr bool integer = true;
};

template <typename T>
H5Dataset write_array_of(const H5Group& group, std::string_view name, std::span<const T> data,
                         const std::vector<std::size_t>& dims, int deflate) {
  const std::string where =
      fmt::format("{}:{}", group.file_path(),
                  group.path() == "/" ? fmt::format("/{}", name) : fmt::format("{}/{}", group.path(), name));
  std::vector<hsize_t> shape;
  if (dims.empty()) {
    shape.push_back(data.size());
  } else {
    for (const std::size_t d : dims) shape.push_back(d);
  }
  const std::size_t count =
      std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<std::size_t>());
  if (count != data.size()) {
    fail("{}: the dimensions [{}] hold {} elements, the data has {}", where, fmt::join(shape, ", "), count,
         data.size());
  }
  if (deflate < 0 || deflate > 9) fail("{}: deflate level {} is not in 0..9", where, deflate);

  const auto context = [&] { return fmt::format("{}: cannot write dataset", where); };
  const H5Handle space = make_space(shape);
  const H5Handle properties{checked(H5Pcreate(H5P_DATASET_CREATE), context), H5Pclose};
  if (deflate > 0 && count > 0) {
    // Chunks of whole rows, about 64 Ki elements each.
    std::vector<hsize_t> chunk = shape;
    const hsize_t row =
        std::accumulate(shape.begin() + 1, shape.end(), hsize_t{1}, std::multiplies<hsize_t>());
    chunk[0] = std::clamp<hsize_t>(hsize_t{65536} / std::max<hsize_t>(row, 1), 1, shape[0]);
    checked_status(H5Pset_chunk(properties.get(), static_cast<int>(chunk.size()), chunk.data()), context);
    checked_status(H5Pset_shuffle(properties.get()), context);
    checked_status(H5Pset_deflate(properties.get(), static_cast<unsigned>(deflate)), context);
  }
  const std::string link(name);
  const hid_t dataset = checked(H5Dcreate2(group.id(), link.c_str(), TypeOf<T>::file(), space.get(),
                                           H5P_DEFAULT, properties.get(), H5P_DEFAULT),
                                [&] { return fmt::format("{}: cannot create dataset", where); });
  H5Handle handle(dataset, H5Dclose);
  if (count > 0) {
    checked_status(H5Dwrite(dataset, TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                   context);
  }
  return group.open_dataset(name);
}

template <typename T>
H5Array<T> read_array_of(const H5Group& group, std::string_view name) {
  const H5Dataset dataset = group.open_dataset(name);
  if (TypeOf<T>::integer && !dataset.is_integer()) {
    fail("{}: is not an integer dataset", dataset.describe());
  }
  if (!dataset.is_integer() && !dataset.is_float()) fail("{}: is not a numeric dataset", dataset.describe());
  H5Array<T> result;
  result.dims = dataset.dims();
  const std::size_t count =
      std::accumulate(result.dims.begin(), result.dims.end(), std::size_t{1}, std::multiplies<std::size_t>());
  result.data.resize(count);
  if (count > 0) {
    checked_status(
        H5Dread(dataset.id(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, result.data.data()),
        [&] { return fmt::format("{}: cannot read dataset", dataset.describe()); });
  }
  return result;
}

}  // namespace

H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const double> data,
                      const std::vector<std::size_t>& dims, int deflate) {
  return write_array_of(group, name, data, dims, deflate);
}
H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const std::int64_t> data,
                      const std::vector<std::size_t>& dims, int deflate) {
  return write_array_of(group, name, data, dims, deflate);
}
H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const std::uint32_t> data,
                      const std::vector<std::size_t>& dims, int deflate) {
  return write_array_of(group, name, data, dims, deflate);
}
H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const std::uint8_t> data,
                      const std::vector<std::size_t>& dims, int deflate) {
  return write_array_of(group, name, data, dims, deflate);
}

H5Array<double> read_double_array(const H5Group& group, std::string_view name) {
  return read_array_of<double>(group, name);
}
H5Array<std::int64_t> read_int64_array(const H5Group& group, std::string_view name) {
  return read_array_of<std::int64_t>(group, name);
}
H5Array<std::uint32_t> read_uint32_array(const H5Group& group, std::string_view name) {
  return read_array_of<std::uint32_t>(group, name);
}
H5Array<std::uint8_t> read_uint8_array(const H5Group& group, std::string_view name) {
  return read_array_of<std::uint8_t>(group, name);
}
std::vector<double> read_doubles(const H5Group& group, std::string_view name) {
  return read_array_of<double>(group, name).data;
}
std::vector<std::int64_t> read_int64s(const H5Group& group, std::string_view name) {
  return read_array_of<std::int64_t>(group, name).data;
}

// ---------------------------------------------------------------------------------------------
// TimeSeriesWriter

namespace {

// Rows per chunk of the table: about 1 MiB per chunk. The writer bypasses the chunk cache, so a
// row goes to the file as one write of its own bytes whatever the chunk size; large chunks make the
// flushes that start a new chunk (the only ones that change more than the table's extent) rare.
hsize_t chunk_rows(std::size_t width) {
  return std::clamp<hsize_t>(hsize_t{131072} / std::max<std::size_t>(width, 1), 256, 65536);
}

// Dataset access properties of the table for the writer: no chunk cache, so that every row is
// written straight to the file by H5Dwrite, before the flush that publishes the new extent.
H5Handle table_access() {
  const hid_t id = H5Pcreate(H5P_DATASET_ACCESS);
  if (id < 0 || H5Pset_chunk_cache(id, 0, 0, 1.0) < 0) {
    h5_fail("cannot create HDF5 dataset access properties");
  }
  return {id, H5Pclose};
}

const char* kind_name(TimeSeriesWriter::Kind kind) {
  switch (kind) {
    case TimeSeriesWriter::Kind::scalar:
      return "a scalar";
    case TimeSeriesWriter::Kind::integer:
      return "an integer";
    case TimeSeriesWriter::Kind::vector:
      return "a vector";
  }
  return "?";
}

constexpr double largest_exact_integer = 9007199254740992.0;  // 2^53

}  // namespace

TimeSeriesWriter::TimeSeriesWriter(H5File file) : file_(std::move(file)) {}

TimeSeriesWriter TimeSeriesWriter::create(const std::string& path) {
  return TimeSeriesWriter(H5File::create(path));
}

std::string TimeSeriesWriter::where(const ColumnData& column) const {
  return fmt::format("{}:/{}", file_.file_path(), column.name);
}

TimeSeriesWriter TimeSeriesWriter::resume(const std::string& path, std::size_t rows) {
  TimeSeriesWriter writer(H5File::open_rw(path));
  const H5File& file = writer.file_;
  if (!file.contains(table_name)) fail("{}: is not a time-series file (no {} dataset)", path, table_name);
  const hid_t table = checked(H5Dopen2(file.id(), table_name, table_access().get()),
                              [&] { return fmt::format("{}:/{}: cannot open", path, table_name); });
  writer.table_ = H5Handle(table, H5Dclose);
  const std::vector<std::size_t> dims = extent(table, false, fmt::format("{}:/{}", path, table_name));
  if (dims.size() != 2) fail("{}:/{}: is not a 2-D table", path, table_name);
  if (dims[0] < rows) fail("{}: has {} rows, fewer than the {} to resume from", path, dims[0], rows);

  // Every virtual dataset onto the table is a column; its mapping gives the offset and width.
  for (const std::string& name : file.dataset_names()) {
    if (name == table_name) continue;
    const H5Dataset dataset = file.open_dataset(name);
    const auto context = [&] {
      return fmt::format("{}: cannot read the column mapping", dataset.describe());
    };
    const H5Handle properties{checked(H5Dget_create_plist(dataset.id()), context), H5Pclose};
    if (H5Pget_layout(properties.get()) != H5D_VIRTUAL) continue;
    std::size_t mappings = 0;
    checked_status(H5Pget_virtual_count(properties.get(), &mappings), context);
    if (mappings != 1) fail("{}: is not a column of {}", dataset.describe(), table_name);
    const H5Handle source{checked(H5Pget_virtual_srcspace(properties.get(), 0), context), H5Sclose};
    hsize_t start[2], stride[2], count[2], block[2];
    checked_status(H5Sget_regular_hyperslab(source.get(), start, stride, count, block), context);
    ColumnData column;
    column.name = name;
    column.offset = static_cast<std::size_t>(start[1]);
    column.width = static_cast<std::size_t>(block[1]);
    column.kind = dataset.dims().size() == 2 ? Kind::vector
                  : dataset.is_integer()     ? Kind::integer
                                             : Kind::scalar;
    column.unit = dataset.has_attribute("unit") ? dataset.string_attribute("unit") : std::string();
    column.description = dataset.has_attribute("description") ? dataset.string_attribute("description") : "";
    if (column.offset + column.width > dims[1]) {
      fail("{}: maps columns outside {}", dataset.describe(), table_name);
    }
    writer.index_.emplace(name, writer.columns_.size());
    writer.columns_.push_back(std::move(column));
  }
  std::vector<hsize_t> cut{rows, dims[1]};
  checked_status(H5Dset_extent(table, cut.data()),
                 [&] { return fmt::format("{}:/{}: cannot cut to {} rows", path, table_name, rows); });
  writer.row_.assign(dims[1], 0.0);
  writer.rows_ = rows;
  writer.flush();
  return writer;
}

TimeSeriesWriter::Column TimeSeriesWriter::add(std::string_view name, Kind kind, std::size_t width,
                                               std::string_view unit, std::string_view description) {
  const std::string location = fmt::format("{}:/{}", file_.file_path(), name);
  if (!valid_column_name(name) || name.front() == '_') {
    fail("{}: a time-series name must be made of A-Z a-z 0-9 _ and not start with _", location);
  }
  if (width == 0) fail("{}: a vector column needs a width of at least 1", location);
  if (const auto it = index_.find(name); it != index_.end()) {
    const ColumnData& existing = columns_[it->second];
    if (existing.kind != kind || existing.width != width) {
      fail("{}: exists as {} column of width {}", location, kind_name(existing.kind), existing.width);
    }
    return Column{it->second};
  }
  if (table_.valid()) fail("{}: columns must be added before the first row is committed", location);
  if (file_.contains(name)) fail("{}: the file already has an object of this name", location);
  ColumnData column;
  column.name = std::string(name);
  column.kind = kind;
  column.width = width;
  column.offset = row_.size();
  column.unit = std::string(unit);
  column.description = std::string(description);
  row_.resize(row_.size() + width, 0.0);
  index_.emplace(column.name, columns_.size());
  columns_.push_back(std::move(column));
  return Column{columns_.size() - 1};
}

TimeSeriesWriter::Column TimeSeriesWriter::add_scalar(std::string_view name, std::string_view unit,
                                                      std::string_view description) {
  return add(name, Kind::scalar, 1, unit, description);
}

TimeSeriesWriter::Column TimeSeriesWriter::add_int(std::string_view name, std::string_view unit,
                                                   std::string_view description) {
  return add(name, Kind::integer, 1, unit, description);
}

TimeSeriesWriter::Column TimeSeriesWriter::add_vector(std::string_view name, std::size_t width,
                                                      std::string_view unit, std::string_view description) {
  return add(name, Kind::vector, width, unit, description);
}

TimeSeriesWriter::Column TimeSeriesWriter::column(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) fail("{}: no time-series column {}", file_.file_path(), name);
  return Column{it->second};
}

void TimeSeriesWriter::set_column_attribute(Column column, std::string_view attribute,
                                            std::string_view value) {
  ColumnData& c = columns_.at(column.index);
  if (attribute == "unit" || attribute == "description") {
    fail("{}: set the {} with add_*, not as an extra attribute", where(c), attribute);
  }
  if (table_.valid()) {
    file_.open_dataset(c.name).set_string_attribute(attribute, value);
  } else {
    c.attributes.emplace_back(attribute, value);
  }
}

void TimeSeriesWriter::set_scalar(Column column, double value) {
  ColumnData& c = columns_.at(column.index);
  if (c.kind != Kind::scalar) fail("{}: is {} column, set as a scalar", where(c), kind_name(c.kind));
  row_[c.offset] = value;
  c.is_set = true;
}

void TimeSeriesWriter::set_int(Column column, std::int64_t value) {
  ColumnData& c = columns_.at(column.index);
  if (c.kind != Kind::integer) fail("{}: is {} column, set as an integer", where(c), kind_name(c.kind));
  const auto stored = static_cast<double>(value);
  if (std::abs(stored) > largest_exact_integer) {
    fail("{}: the value {} is beyond 2^53, which a time-series integer can hold exactly", where(c), value);
  }
  row_[c.offset] = stored;
  c.is_set = true;
}

void TimeSeriesWriter::set_vector(Column column, std::span<const double> values) {
  ColumnData& c = columns_.at(column.index);
  if (c.kind != Kind::vector) fail("{}: is {} column, set as a vector", where(c), kind_name(c.kind));
  if (values.size() != c.width)
    fail("{}: has width {}, set with {} values", where(c), c.width, values.size());
  std::copy(values.begin(), values.end(), row_.begin() + static_cast<std::ptrdiff_t>(c.offset));
  c.is_set = true;
}

void TimeSeriesWriter::create_table() {
  const hsize_t width = row_.size();
  const std::string table_where = fmt::format("{}:/{}", file_.file_path(), table_name);
  const auto context = [&] { return fmt::format("{}: cannot create the time-series table", table_where); };
  {
    const H5Handle space = make_space({0, width}, {H5S_UNLIMITED, width});
    const H5Handle properties{checked(H5Pcreate(H5P_DATASET_CREATE), context), H5Pclose};
    const std::vector<hsize_t> chunk{chunk_rows(row_.size()), width};
    checked_status(H5Pset_chunk(properties.get(), 2, chunk.data()), context);
    // Chunks are not filled when allocated (rows are written one by one); a row inside the extent
    // whose chunk is missing from the index would read as NaN, not as 0.
    const double fill = std::numeric_limits<double>::quiet_NaN();
    checked_status(H5Pset_fill_value(properties.get(), H5T_NATIVE_DOUBLE, &fill), context);
    checked_status(H5Pset_fill_time(properties.get(), H5D_FILL_TIME_NEVER), context);
    const hid_t table = checked(H5Dcreate2(file_.id(), table_name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                           properties.get(), table_access().get()),
                                context);
    table_ = H5Handle(table, H5Dclose);
  }
  const H5Dataset table = file_.open_dataset(table_name);
  table.set_string_attribute("description",
                             "storage of every column, one row per record; read the named datasets instead");
}

void TimeSeriesWriter::create_views() {
  const hsize_t width = row_.size();
  for (const ColumnData& c : columns_) {
    const auto column_context = [&] {
      return fmt::format("{}: cannot create the time-series dataset", where(c));
    };
    const bool is_vector = c.kind == Kind::vector;
    const hsize_t w = c.width;
    // The column's view: [unlimited] or [unlimited, width] <- _table[:, offset : offset + width].
    const H5Handle view_space =
        is_vector ? make_space({0, w}, {H5S_UNLIMITED, w}) : make_space({0}, {H5S_UNLIMITED});
    {
      const hsize_t start[2] = {0, 0}, stride[2] = {1, 1}, count[2] = {H5S_UNLIMITED, 1}, block[2] = {1, w};
      checked_status(H5Sselect_hyperslab(view_space.get(), H5S_SELECT_SET, start, stride, count, block),
                     column_context);
    }
    const H5Handle source_space = make_space({0, width}, {H5S_UNLIMITED, width});
    {
      const hsize_t start[2] = {0, c.offset}, stride[2] = {1, 1}, count[2] = {H5S_UNLIMITED, 1},
                    block[2] = {1, w};
      checked_status(H5Sselect_hyperslab(source_space.get(), H5S_SELECT_SET, start, stride, count, block),
                     column_context);
    }
    const H5Handle properties{checked(H5Pcreate(H5P_DATASET_CREATE), column_context), H5Pclose};
    checked_status(H5Pset_virtual(properties.get(), view_space.get(), ".", table_name, source_space.get()),
                   column_context);
    const hid_t type = c.kind == Kind::integer ? H5T_STD_I64LE : H5T_IEEE_F64LE;
    const H5Handle dataset{checked(H5Dcreate2(file_.id(), c.name.c_str(), type, view_space.get(), H5P_DEFAULT,
                                              properties.get(), H5P_DEFAULT),
                                   column_context),
                           H5Dclose};
    const H5Dataset view = file_.open_dataset(c.name);
    view.set_string_attribute("unit", c.unit);
    view.set_string_attribute("description", c.description);
    for (const auto& [attribute, value] : c.attributes) view.set_string_attribute(attribute, value);
  }
}

void TimeSeriesWriter::append_row() {
  const std::string table_where = fmt::format("{}:/{}", file_.file_path(), table_name);
  const auto context = [&] { return fmt::format("{}: cannot append row {}", table_where, rows_); };
  const hsize_t width = row_.size();
  const hsize_t dims[2] = {rows_ + 1, width};
  checked_status(H5Dset_extent(table_.get(), dims), context);
  const H5Handle file_space{checked(H5Dget_space(table_.get()), context), H5Sclose};
  const hsize_t start[2] = {rows_, 0}, count[2] = {1, width};
  checked_status(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
                 context);
  const H5Handle memory_space = make_space({width});
  checked_status(H5Dwrite(table_.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
                          row_.data()),
                 context);
  for (ColumnData& c : columns_) c.is_set = false;
  ++rows_;
}

void TimeSeriesWriter::commit_row() {
  if (columns_.empty()) fail("{}: no time-series columns to commit a row to", file_.file_path());
  for (const ColumnData& c : columns_) {
    if (!c.is_set) fail("{}: not set for row {}", where(c), rows_);
  }
  if (!table_.valid()) {
    create_table();
    create_views();
  }
  // The row goes to the file now (no chunk cache); the flush then writes the table's new extent.
  append_row();
  flush();
}

}  // namespace gouge
