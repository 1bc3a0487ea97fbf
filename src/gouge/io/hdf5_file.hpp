// HDF5 files: RAII handles over the HDF5 C API, attributes, whole-array writes and reads, and the
// time-series writer behind timeseries.h5 (layout in docs/file-formats.md).
//
//   gouge::H5File file = gouge::H5File::create("runs/mini/fields.h5");  // + gouge_version attributes
//   gouge::H5Group step = file.create_group("step_000100");
//   gouge::write_array(step, "x", positions, {n_nodes, 2}).set_string_attribute("unit", "m");
//   std::vector<double> x = gouge::read_doubles(step, "x");
//
// Every failure is a gouge::Error naming the file and the object (HDF5's own error printing is
// switched off; its innermost message is appended). Handles are move-only; an object (group,
// dataset) keeps its file open in HDF5 even after the H5File is gone. Serial HDF5 1.10; the
// files use the library's default (earliest) format, readable by any HDF5 1.8+ reader (h5py).
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gouge/core/error.hpp"

namespace gouge {

// Owns one HDF5 identifier and closes it with the matching H5?close function.
class H5Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Handle() = default;
  H5Handle(hid_t id, Closer close) noexcept : id_(id), close_(close) {}
  ~H5Handle() { reset(); }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = H5I_INVALID_HID; }
  H5Handle& operator=(H5Handle&& other) noexcept;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() noexcept;

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// Switches off HDF5's automatic error printing (once per process); called by every way of opening
// a file, and by the tests before they call the C API directly.
void h5_initialize();

// Throws gouge::Error "<context>: <HDF5's innermost message>" and clears HDF5's error stack.
[[noreturn]] void h5_fail(const std::string& context);

// Something in a file that can carry attributes: the root group, a group, a dataset.
class H5Object {
 public:
  hid_t id() const { return handle_.get(); }
  const std::string& file_path() const { return file_path_; }
  const std::string& path() const { return path_; }  // inside the file: "/", "/step_1", "/time"
  // "file.h5:/time", for messages.
  std::string describe() const;

  // Attributes: a scalar UTF-8 string (variable length, as h5py writes str), a float64, an int64.
  // Setting an existing attribute replaces it (its type may change).
  void set_string_attribute(std::string_view name, std::string_view value) const;
  void set_double_attribute(std::string_view name, double value) const;
  void set_int_attribute(std::string_view name, std::int64_t value) const;
  bool has_attribute(std::string_view name) const;
  // Reading fails if the attribute is missing or of another kind (an integer reads as a double).
  std::string string_attribute(std::string_view name) const;
  double double_attribute(std::string_view name) const;
  std::int64_t int_attribute(std::string_view name) const;
  std::vector<std::string> attribute_names() const;

 protected:
  H5Object(H5Handle handle, std::string file_path, std::string path)
      : handle_(std::move(handle)), file_path_(std::move(file_path)), path_(std::move(path)) {}
  std::string child_path(std::string_view name) const;

 private:
  H5Handle handle_;
  std::string file_path_;
  std::string path_;
};

// A dataset, opened.
class H5Dataset : public H5Object {
 public:
  // The current extent, slowest dimension first.
  std::vector<std::size_t> dims() const;
  // The maximum extent; H5Dataset::unlimited for an extendible dimension.
  std::vector<std::size_t> max_dims() const;
  bool is_integer() const;  // element type is an integer type (else floating point or other)
  bool is_float() const;

  static constexpr std::size_t unlimited = static_cast<std::size_t>(-1);

 private:
  friend class H5Group;
  using H5Object::H5Object;
};

// A group (the root group of a file is an H5File).
class H5Group : public H5Object {
 public:
  H5Group create_group(std::string_view name) const;
  H5Group open_group(std::string_view name) const;
  H5Dataset open_dataset(std::string_view name) const;
  // True if a link `name` exists in this group.
  bool contains(std::string_view name) const;
  // Names of the datasets and groups directly in this group, sorted by name.
  std::vector<std::string> dataset_names() const;
  std::vector<std::string> group_names() const;

 protected:
  using H5Object::H5Object;
};

class H5File : public H5Group {
 public:
  // Creates `path`, replacing an existing file, and stores the attributes gouge_version (string)
  // and file_format_version (int64) on the root group.
  // `access` is an HDF5 file access property list (H5P_DEFAULT, or one that tunes allocation or
  // caching; the caller keeps ownership).
  static H5File create(const std::string& path, hid_t access = H5P_DEFAULT);
  static H5File open_read(const std::string& path, hid_t access = H5P_DEFAULT);
  static H5File open_rw(const std::string& path, hid_t access = H5P_DEFAULT);
  // Writes everything buffered (raw data and metadata) to the file (H5Fflush).
  void flush() const;

 private:
  using H5Group::H5Group;
};

// Whole arrays in one call. `dims` empty: one dimension of data.size(); otherwise the product of
// `dims` must equal data.size() (row-major, slowest dimension first). The element types stored are
// little-endian IEEE float64, int64, uint32, uint8. `deflate` 1-9 compresses (chunked, shuffled);
// 0 stores the array contiguously. Returns the dataset (e.g. to add "unit" and "description").
H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const double> data,
                      const std::vector<std::size_t>& dims = {}, int deflate = 0);
H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const std::int64_t> data,
                      const std::vector<std::size_t>& dims = {}, int deflate = 0);
H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const std::uint32_t> data,
                      const std::vector<std::size_t>& dims = {}, int deflate = 0);
H5Dataset write_array(const H5Group& group, std::string_view name, std::span<const std::uint8_t> data,
                      const std::vector<std::size_t>& dims = {}, int deflate = 0);

// An array read back: the elements in row-major order and the extent.
template <typename T>
struct H5Array {
  std::vector<T> data;
  std::vector<std::size_t> dims;
};

// Whole datasets, any rank, flattened row-major. HDF5 converts the stored numbers to the type
// asked for; reading a floating-point dataset as integers is an error.
H5Array<double> read_double_array(const H5Group& group, std::string_view name);
H5Array<std::int64_t> read_int64_array(const H5Group& group, std::string_view name);
H5Array<std::uint32_t> read_uint32_array(const H5Group& group, std::string_view name);
H5Array<std::uint8_t> read_uint8_array(const H5Group& group, std::string_view name);
std::vector<double> read_doubles(const H5Group& group, std::string_view name);
std::vector<std::int64_t> read_int64s(const H5Group& group, std::string_view name);

// The time series of a run (timeseries.h5): one dataset per quantity in the root group ("time",
// "step", "sensor_x", ...), all with the same number of rows, each with "unit" and "description"
// attributes. Declare every column first, then per row set every column and commit_row(), which
// appends the row and flushes the file.
//
// A run killed at any moment should leave a file that h5py reads with whole rows in every dataset
// and equal lengths. One extendible dataset per quantity cannot give that: their extents live in
// separate object headers that a flush writes one by one, and a kill between two of those writes
// leaves datasets of different lengths (about one kill in eight, measured while writing as fast as
// possible). So the rows are stored in one chunked, extendible float64 dataset "_table"
// [rows, total width], and every quantity is an HDF5 virtual dataset (HDF5 >= 1.10, read by h5py
// like any dataset) that maps its columns of "_table". All quantities then share the one extent of
// "_table". The table is written without a chunk cache, so a row is in the file before the flush
// that writes the extent covering it. The flush that starts a new chunk (about every 1 MiB of rows)
// writes more than the extent, and a kill inside it can still damage the last row or chunk; see
// docs/file-formats.md ("A killed run") for what was measured. Integer columns are stored as
// float64 (exact up to 2^53) and read back as int64.
//
//   auto ts = gouge::TimeSeriesWriter::create(run_dir + "/timeseries.h5");
//   auto t = ts.add_scalar("time", "s", "simulated time");
//   auto sx = ts.add_vector("sensor_x", n_sensors, "m", "x position of each sensor");
//   ts.set_scalar(t, time); ts.set_vector(sx, xs); ts.commit_row();
class TimeSeriesWriter {
 public:
  // A column, for setting values without a name lookup.
  struct Column {
    std::size_t index;
  };
  enum class Kind { scalar, integer, vector };

  // The name of the dataset that stores the rows.
  static constexpr const char* table_name = "_table";

  // Creates `path` (replacing it) with the version attributes of H5File::create.
  static TimeSeriesWriter create(const std::string& path);
  // Writes into the root group of `file`, which must not yet hold datasets of these names.
  explicit TimeSeriesWriter(H5File file);
  // Reopens a time-series file to go on appending after its first `rows` rows (a resumed run):
  // every column in the file is declared again and the rows after the first `rows` are dropped
  // (fails if the file has fewer). add_* of an existing column with the same kind and width
  // returns it.
  static TimeSeriesWriter resume(const std::string& path, std::size_t rows);

  // Columns, declared before the first row. Names are [A-Za-z0-9_]+ and do not start with '_';
  // `unit` is an SI unit ("s", "N", "J", "m"), "1" for a dimensionless quantity, "" for a count or
  // a code (step, phase).
  Column add_scalar(std::string_view name, std::string_view unit, std::string_view description);
  Column add_int(std::string_view name, std::string_view unit, std::string_view description);
  Column add_vector(std::string_view name, std::size_t width, std::string_view unit,
                    std::string_view description);

  // An extra string attribute of a column's dataset (e.g. "phase_names" of "phase"), written when
  // the datasets are created or at once if they exist.
  void set_column_attribute(Column column, std::string_view attribute, std::string_view value);

  // The values of the row being built. A value of the wrong kind or width is an error, and so is
  // an integer beyond +-2^53.
  void set_scalar(Column column, double value);
  void set_int(Column column, std::int64_t value);
  void set_vector(Column column, std::span<const double> values);
  void set_scalar(std::string_view name, double value) { set_scalar(column(name), value); }
  void set_int(std::string_view name, std::int64_t value) { set_int(column(name), value); }
  void set_vector(std::string_view name, std::span<const double> values) { set_vector(column(name), values); }

  // Appends the row (every column must have been set since the last commit) and flushes. The
  // first commit creates the datasets.
  void commit_row();
  // Flushes the file (commit_row() already does).
  void flush() const { file_.flush(); }

  std::size_t rows() const { return rows_; }
  std::size_t columns() const { return columns_.size(); }
  Column column(std::string_view name) const;
  H5File& file() { return file_; }
  const H5File& file() const { return file_; }

 private:
  struct ColumnData {
    std::string name;
    Kind kind;
    std::size_t width;   // 1 for scalar and integer columns
    std::size_t offset;  // first column in the table
    std::string unit;
    std::string description;
    std::vector<std::pair<std::string, std::string>> attributes;  // extra string attributes
    bool is_set = false;
  };
  Column add(std::string_view name, Kind kind, std::size_t width, std::string_view unit,
             std::string_view description);
  void create_table();
  void create_views();
  void append_row();
  std::string where(const ColumnData& column) const;

  H5File file_;
  std::vector<ColumnData> columns_;
  std::map<std::string, std::size_t, std::less<>> index_;
  std::vector<double> row_;  // the row being built, table_width() values
  H5Handle table_;           // "_table", once created
  std::size_t rows_ = 0;
};

}  // namespace gouge
