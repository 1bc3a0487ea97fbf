// Tests of the HDF5 layer: attributes, whole arrays of every element type, groups and listings, the
// time-series writer (1000 rows, every error path, resuming) and the messages of failures.
#include "gouge/io/hdf5_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/errors.hpp"
#include "gouge/core/version.hpp"

namespace {

using gouge::H5File;
using gouge::TimeSeriesWriter;

using gouge::test::error_of;

// A fresh file path in the temporary directory, removed at the end of the test.
class Hdf5 : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (std::filesystem::temp_directory_path() /
             (std::string("gouge_test_") + info->name() + "_" + std::to_string(getpid()) + ".h5"))
                .string();
  }
  void TearDown() override { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST_F(Hdf5, FileAttributesRoundTrip) {
  {
    H5File file = H5File::create(path());
    file.set_string_attribute("label", "grain é");
    file.set_double_attribute("dt", 1.25e-7);
    file.set_int_attribute("seed", -42);
    file.set_int_attribute("seed", 43);  // replaces
    file.set_string_attribute("empty", "");
  }
  H5File file = H5File::open_read(path());
  EXPECT_EQ(file.string_attribute("gouge_version"), gouge::version_string);
  EXPECT_EQ(file.int_attribute("file_format_version"), gouge::file_format_version);
  EXPECT_EQ(file.string_attribute("label"), "grain é");
  EXPECT_EQ(file.double_attribute("dt"), 1.25e-7);
  EXPECT_EQ(file.int_attribute("seed"), 43);
  EXPECT_EQ(file.double_attribute("seed"), 43.0);  // an integer reads as a double
  EXPECT_EQ(file.string_attribute("empty"), "");
  EXPECT_TRUE(file.has_attribute("dt"));
  EXPECT_FALSE(file.has_attribute("nothing"));
  EXPECT_EQ(file.attribute_names(), (std::vector<std::string>{"dt", "empty", "file_format_version",
                                                              "gouge_version", "label", "seed"}));
  EXPECT_CONTAINS(error_of([&] { (void)file.double_attribute("nothing"); }),
                  path() + ":/: has no attribute nothing");
  EXPECT_CONTAINS(error_of([&] { (void)file.int_attribute("dt"); }), "attribute dt is not an integer");
  EXPECT_CONTAINS(error_of([&] { (void)file.string_attribute("dt"); }), "attribute dt is not a string");
  EXPECT_CONTAINS(error_of([&] { (void)file.double_attribute("label"); }), "attribute label is not a number");
}

TEST_F(Hdf5, ArraysOfEveryKindRoundTrip) {
  const std::vector<double> d{1.5, -2.0, 3.25, 4.0, 5.0, 6.125};
  const std::vector<std::int64_t> i{-1, 0, 1, std::int64_t{1} << 40};
  const std::vector<std::uint32_t> u{0, 7, 4000000000u};
  const std::vector<std::uint8_t> b{0, 1, 255};
  {
    H5File file = H5File::create(path());
    gouge::write_array(file, "d1", d);
    gouge::write_array(file, "d2", d, {3, 2}).set_string_attribute("unit", "m");
    gouge::write_array(file, "i", i);
    gouge::write_array(file, "u", u, {1, 3});
    gouge::write_array(file, "b", b);
    gouge::write_array(file, "empty", std::vector<double>{}, {0, 2});
    gouge::H5Group group = file.create_group("step_1");
    gouge::H5Group inner = group.create_group("inner");
    std::vector<double> big(100000);
    for (std::size_t k = 0; k < big.size(); ++k) big[k] = std::sin(static_cast<double>(k));
    gouge::write_array(inner, "big", big, {50000, 2}, 4);
    group.set_double_attribute("time", 0.5);
  }
  H5File file = H5File::open_read(path());
  EXPECT_EQ(gouge::read_doubles(file, "d1"), d);
  const auto d2 = gouge::read_double_array(file, "d2");
  EXPECT_EQ(d2.data, d);
  EXPECT_EQ(d2.dims, (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(file.open_dataset("d2").string_attribute("unit"), "m");
  EXPECT_EQ(gouge::read_int64s(file, "i"), i);
  const auto uu = gouge::read_uint32_array(file, "u");
  EXPECT_EQ(uu.data, u);
  EXPECT_EQ(uu.dims, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(gouge::read_uint8_array(file, "b").data, b);
  EXPECT_EQ(gouge::read_doubles(file, "b"), (std::vector<double>{0, 1, 255}));  // converted
  const auto empty = gouge::read_double_array(file, "empty");
  EXPECT_TRUE(empty.data.empty());
  EXPECT_EQ(empty.dims, (std::vector<std::size_t>{0, 2}));
  EXPECT_TRUE(file.open_dataset("i").is_integer());
  EXPECT_TRUE(file.open_dataset("d1").is_float());

  EXPECT_EQ(file.dataset_names(), (std::vector<std::string>{"b", "d1", "d2", "empty", "i", "u"}));
  EXPECT_EQ(file.group_names(), (std::vector<std::string>{"step_1"}));
  const gouge::H5Group group = file.open_group("step_1");
  EXPECT_EQ(group.path(), "/step_1");
  EXPECT_EQ(group.double_attribute("time"), 0.5);
  const gouge::H5Group inner = group.open_group("inner");
  const auto big = gouge::read_double_array(inner, "big");
  ASSERT_EQ(big.data.size(), 100000u);
  EXPECT_EQ(big.data[12345], std::sin(12345.0));
  EXPECT_EQ(inner.open_dataset("big").describe(), path() + ":/step_1/inner/big");
  EXPECT_TRUE(group.contains("inner"));
  EXPECT_FALSE(group.contains("outer"));
}

TEST_F(Hdf5, FailuresNameFileAndDataset) {
  EXPECT_CONTAINS(error_of([] { (void)H5File::open_read("/nonexistent/x.h5"); }),
                  "cannot open HDF5 file /nonexistent/x.h5 for reading");
  EXPECT_CONTAINS(error_of([] { (void)H5File::create("/nonexistent/x.h5"); }),
                  "cannot create HDF5 file /nonexistent/x.h5");
  H5File file = H5File::create(path());
  const std::vector<double> d{1, 2, 3};
  gouge::write_array(file, "d", d);
  EXPECT_CONTAINS(error_of([&] { gouge::write_array(file, "d", d); }), path() + ":/d: cannot create dataset");
  EXPECT_CONTAINS(error_of([&] {
                    gouge::write_array(file, "e", d, {2, 2});
                  }),
                  ":/e: the dimensions [2, 2] hold 4 elements, the data has 3");
  EXPECT_CONTAINS(error_of([&] { (void)gouge::read_doubles(file, "missing"); }),
                  path() + ":/missing: no such dataset");
  EXPECT_CONTAINS(error_of([&] { (void)gouge::read_int64s(file, "d"); }), ":/d: is not an integer dataset");
  EXPECT_CONTAINS(error_of([&] { (void)file.open_group("g"); }), ":/g: no such group");
  file.create_group("g");
  EXPECT_CONTAINS(error_of([&] { (void)file.create_group("g"); }), ":/g: cannot create group");
}

TEST_F(Hdf5, FileOpenedForReadingIsNotWritable) {
  const std::vector<double> d{1, 2, 3};
  gouge::write_array(H5File::create(path()), "d", d);
  H5File reader = H5File::open_read(path());
  EXPECT_CONTAINS(error_of([&] { gouge::write_array(reader, "x", d); }),
                  path() + ":/x: cannot create dataset");
  EXPECT_CONTAINS(error_of([&] { reader.set_double_attribute("a", 1.0); }),
                  path() + ":/: cannot write attribute a");
  EXPECT_EQ(gouge::read_doubles(reader, "d"), d);
}

TEST_F(Hdf5, TimeSeriesAppendsThousandRows) {
  constexpr std::size_t rows = 1000;
  constexpr std::size_t sensors = 5;
  {
    TimeSeriesWriter ts = TimeSeriesWriter::create(path());
    const auto time = ts.add_scalar("time", "s", "simulated time");
    const auto step = ts.add_int("step", "", "time step number");
    ts.add_scalar("friction_top", "1", "friction coefficient on the top plate");
    const auto x = ts.add_vector("sensor_x", sensors, "m", "x position of each sensor");
    ts.set_column_attribute(step, "note", "before the first row");
    std::vector<double> xs(sensors);
    for (std::size_t r = 0; r < rows; ++r) {
      ts.set_scalar(time, 1e-7 * static_cast<double>(r));
      ts.set_int(step, static_cast<std::int64_t>(10 * r));
      ts.set_scalar("friction_top", 0.5 + 1e-3 * static_cast<double>(r));
      for (std::size_t s = 0; s < sensors; ++s) xs[s] = static_cast<double>(r) + 0.1 * static_cast<double>(s);
      ts.set_vector(x, xs);
      ts.commit_row();
    }
    EXPECT_EQ(ts.rows(), rows);
    EXPECT_EQ(ts.columns(), 4u);
    ts.set_column_attribute(ts.column("time"), "note", "after the first row");
  }
  H5File file = H5File::open_read(path());
  EXPECT_EQ(file.string_attribute("gouge_version"), gouge::version_string);
  EXPECT_EQ(file.dataset_names(),
            (std::vector<std::string>{"_table", "friction_top", "sensor_x", "step", "time"}));
  const auto time = gouge::read_doubles(file, "time");
  const auto step = gouge::read_int64s(file, "step");
  const auto friction = gouge::read_doubles(file, "friction_top");
  const auto x = gouge::read_double_array(file, "sensor_x");
  ASSERT_EQ(time.size(), rows);
  ASSERT_EQ(step.size(), rows);
  ASSERT_EQ(friction.size(), rows);
  ASSERT_EQ(x.dims, (std::vector<std::size_t>{rows, sensors}));
  for (std::size_t r = 0; r < rows; ++r) {
    EXPECT_EQ(time[r], 1e-7 * static_cast<double>(r));
    EXPECT_EQ(step[r], static_cast<std::int64_t>(10 * r));
    EXPECT_EQ(friction[r], 0.5 + 1e-3 * static_cast<double>(r));
    EXPECT_EQ(x.data[r * sensors + 3], static_cast<double>(r) + 0.1 * 3.0);
  }
  const gouge::H5Dataset t = file.open_dataset("time");
  EXPECT_EQ(t.string_attribute("unit"), "s");
  EXPECT_EQ(t.string_attribute("description"), "simulated time");
  EXPECT_EQ(t.max_dims(), (std::vector<std::size_t>{gouge::H5Dataset::unlimited}));
  EXPECT_EQ(file.open_dataset("sensor_x").max_dims(),
            (std::vector<std::size_t>{gouge::H5Dataset::unlimited, sensors}));
  EXPECT_TRUE(file.open_dataset("step").is_integer());
  EXPECT_EQ(file.open_dataset("step").string_attribute("unit"), "");
  EXPECT_EQ(file.open_dataset("step").string_attribute("note"), "before the first row");
  EXPECT_EQ(file.open_dataset("time").string_attribute("note"), "after the first row");
  // The storage table holds the columns side by side: time, step, friction_top, sensor_x[5].
  const auto table = gouge::read_double_array(file, TimeSeriesWriter::table_name);
  ASSERT_EQ(table.dims, (std::vector<std::size_t>{rows, 3 + sensors}));
  EXPECT_EQ(table.data[7 * (3 + sensors) + 1], 70.0);
}

TEST_F(Hdf5, TimeSeriesErrors) {
  TimeSeriesWriter ts = TimeSeriesWriter::create(path());
  EXPECT_CONTAINS(error_of([&] { ts.commit_row(); }), "no time-series columns");
  const auto time = ts.add_scalar("time", "s", "simulated time");
  const auto step = ts.add_int("step", "", "step");
  const auto x = ts.add_vector("sensor_x", 3, "m", "sensor x");
  EXPECT_CONTAINS(error_of([&] { ts.add_scalar("bad name", "", ""); }), "A-Z a-z 0-9 _");
  EXPECT_CONTAINS(error_of([&] { ts.add_vector("w", 0, "", ""); }), "width of at least 1");
  EXPECT_CONTAINS(error_of([&] { ts.add_vector("time", 2, "", ""); }),
                  ":/time: exists as a scalar column of width 1");
  EXPECT_EQ(ts.add_scalar("time", "s", "again").index, time.index);  // same column
  ts.set_scalar(time, 1.0);
  ts.set_vector(x, std::vector<double>{1, 2, 3});
  EXPECT_CONTAINS(error_of([&] { ts.commit_row(); }), path() + ":/step: not set for row 0");
  EXPECT_CONTAINS(error_of([&] { ts.set_scalar(step, 1.0); }),
                  ":/step: is an integer column, set as a scalar");
  EXPECT_CONTAINS(error_of([&] { ts.set_int(time, 1); }), ":/time: is a scalar column, set as an integer");
  EXPECT_CONTAINS(error_of([&] {
                    ts.set_vector(x, std::vector<double>{1, 2});
                  }),
                  ":/sensor_x: has width 3, set with 2 values");
  EXPECT_CONTAINS(error_of([&] { ts.set_scalar("nothing", 1.0); }), "no time-series column nothing");
  EXPECT_CONTAINS(error_of([&] { ts.set_int(step, std::int64_t{1} << 54); }), "beyond 2^53");
  EXPECT_CONTAINS(error_of([&] { ts.add_scalar("_hidden", "", ""); }), "not start with _");
  EXPECT_CONTAINS(error_of([&] { ts.set_column_attribute(time, "unit", "m"); }), "set the unit with add_*");
  ts.set_int(step, 0);
  ts.commit_row();
  EXPECT_CONTAINS(error_of([&] { ts.commit_row(); }),
                  ":/time: not set for row 1");  // values do not carry over
  EXPECT_CONTAINS(error_of([&] { ts.add_scalar("late", "", ""); }), "before the first row");
}

TEST_F(Hdf5, TimeSeriesCrossesChunkBoundariesAndResumesInsideAChunk) {
  constexpr std::size_t width = 600;  // a 602-wide table: chunks of 256 rows
  const auto value = [](std::size_t r, std::size_t j) { return static_cast<double>(r * 1000 + j); };
  std::vector<double> xs(width);
  {
    TimeSeriesWriter ts = TimeSeriesWriter::create(path());
    ts.add_int("step", "", "step");
    ts.add_vector("wide", width, "m", "a wide vector");
    ts.add_scalar("time", "s", "simulated time");
    for (std::size_t r = 0; r < 1000; ++r) {
      ts.set_int("step", static_cast<std::int64_t>(r));
      for (std::size_t j = 0; j < width; ++j) xs[j] = value(r, j);
      ts.set_vector("wide", xs);
      ts.set_scalar("time", 0.25 * static_cast<double>(r));
      ts.commit_row();
    }
  }
  {
    TimeSeriesWriter ts = TimeSeriesWriter::resume(path(), 300);
    for (std::size_t r = 300; r < 310; ++r) {
      ts.set_int("step", static_cast<std::int64_t>(r));
      for (std::size_t j = 0; j < width; ++j) xs[j] = -value(r, j);
      ts.set_vector("wide", xs);
      ts.set_scalar("time", -0.25 * static_cast<double>(r));
      ts.commit_row();
    }
  }
  H5File file = H5File::open_read(path());
  const auto wide = gouge::read_double_array(file, "wide");
  const auto step = gouge::read_int64s(file, "step");
  const auto time = gouge::read_doubles(file, "time");
  ASSERT_EQ(wide.dims, (std::vector<std::size_t>{310, width}));
  ASSERT_EQ(step.size(), 310u);
  ASSERT_EQ(time.size(), 310u);
  for (std::size_t r = 0; r < 310; ++r) {
    const double sign = r < 300 ? 1.0 : -1.0;
    EXPECT_EQ(step[r], static_cast<std::int64_t>(r));
    EXPECT_EQ(time[r], sign * 0.25 * static_cast<double>(r));
    EXPECT_EQ(wide.data[r * width], sign * value(r, 0));
    EXPECT_EQ(wide.data[r * width + width - 1], sign * value(r, width - 1));
  }
}

TEST_F(Hdf5, TimeSeriesRefusesNamesTakenInTheFile) {
  H5File file = H5File::create(path());
  gouge::write_array(file, "time", std::vector<double>{1.0});
  TimeSeriesWriter ts(std::move(file));
  EXPECT_CONTAINS(error_of([&] { ts.add_scalar("time", "s", ""); }),
                  ":/time: the file already has an object");
}

TEST_F(Hdf5, TimeSeriesResumeCutsAndAppends) {
  {
    TimeSeriesWriter ts = TimeSeriesWriter::create(path());
    ts.add_scalar("time", "s", "simulated time");
    ts.add_int("step", "", "step");
    ts.add_vector("sensor_x", 2, "m", "sensor x");
    for (int r = 0; r < 10; ++r) {
      ts.set_scalar("time", r);
      ts.set_int("step", r);
      ts.set_vector("sensor_x", std::vector<double>{1.0 * r, 2.0 * r});
      ts.commit_row();
    }
    gouge::write_array(ts.file(), "not_a_column", std::vector<double>{1, 2});
  }
  {
    TimeSeriesWriter ts = TimeSeriesWriter::resume(path(), 6);
    EXPECT_EQ(ts.rows(), 6u);
    ts.add_scalar("time", "s", "simulated time");  // re-declared: the existing column
    EXPECT_CONTAINS(error_of([&] { ts.add_int("time", "", ""); }), "exists as a scalar column");
    EXPECT_CONTAINS(error_of([&] { ts.set_scalar("not_a_column", 1.0); }),
                    "no time-series column not_a_column");
    ts.set_scalar("time", 60.0);
    ts.set_int("step", 60);
    ts.set_vector("sensor_x", std::vector<double>{-1, -2});
    ts.commit_row();
  }
  EXPECT_CONTAINS(error_of([&] { (void)TimeSeriesWriter::resume(path(), 8); }),
                  "has 7 rows, fewer than the 8 to resume from");
  H5File file = H5File::open_read(path());
  EXPECT_EQ(gouge::read_doubles(file, "time"), (std::vector<double>{0, 1, 2, 3, 4, 5, 60}));
  EXPECT_EQ(gouge::read_int64s(file, "step"), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 60}));
  const auto x = gouge::read_double_array(file, "sensor_x");
  EXPECT_EQ(x.dims, (std::vector<std::size_t>{7, 2}));
  EXPECT_EQ(x.data[12], -1.0);
  EXPECT_EQ(x.data[11], 10.0);
}

}  // namespace
