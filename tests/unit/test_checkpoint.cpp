// Checkpoints round-trip a State and the restart blobs exactly, refuse a file that is not a
// checkpoint, and the model hash changes when the model does.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gouge/core/error.hpp"
#include "gouge/core/rng.hpp"
#include "gouge/io/checkpoint.hpp"
#include "gouge/mesh/generators.hpp"

namespace {

using namespace gouge;

Model small_model(double e = 1e6) {
  Model m;
  Material mat;
  mat.name = "m";
  mat.density = 1000.0;
  mat.youngs_modulus = e;
  mat.poisson_ratio = 0.3;
  m.materials.push_back(mat);
  m.mesh.add_body("block", BodyKind::block, 0, rectangle_tri3(0.1, 0.05, 4, 2));
  m.prepare();
  return m;
}

TEST(Checkpoint, RoundTripIsExact) {
  const Model m = small_model();
  Checkpoint c;
  c.state = State::at_rest(m);
  Rng rng(3);
  for (std::size_t i = 0; i < c.state.x.size(); ++i) {
    c.state.x[i] += rng.uniform(-1e-3, 1e-3);
    c.state.vy[i] = rng.uniform(-1.0, 1.0);
  }
  c.state.step = 123456789;
  c.state.time = 0.1234567890123;
  c.state.ledger = {1.0 / 3.0, 2.0 / 7.0, 1e-300, 5.5, -0.0};
  c.stepper.doubles["a"] = {1.0, 2.0, 3.0 / 11.0};
  c.stepper.doubles["empty"] = {};
  c.case_state.ints["phase"] = {3};
  c.case_state.ints["many"] = {-1, 0, 1LL << 60};
  c.rows = 42;
  c.snapshots = 7;
  c.model_hash = model_hash(m);
  const std::string path = (std::filesystem::temp_directory_path() / "gouge_test_checkpoint.h5").string();
  write_checkpoint(path, c);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Checkpoint r = read_checkpoint(path);
  EXPECT_EQ(r.state.x, c.state.x);
  EXPECT_EQ(r.state.y, c.state.y);
  EXPECT_EQ(r.state.vx, c.state.vx);
  EXPECT_EQ(r.state.vy, c.state.vy);
  EXPECT_EQ(r.state.step, c.state.step);
  EXPECT_EQ(r.state.time, c.state.time);
  EXPECT_EQ(r.state.ledger.external_work, c.state.ledger.external_work);
  EXPECT_EQ(r.state.ledger.viscous_dissipation, c.state.ledger.viscous_dissipation);
  EXPECT_EQ(r.stepper.doubles.at("a"), c.stepper.doubles.at("a"));
  EXPECT_TRUE(r.stepper.doubles.at("empty").empty());
  EXPECT_EQ(r.case_state.ints.at("many"), c.case_state.ints.at("many"));
  EXPECT_EQ(r.rows, 42u);
  EXPECT_EQ(r.snapshots, 7u);
  EXPECT_EQ(r.model_hash, c.model_hash);
  std::filesystem::remove(path);
}

TEST(Checkpoint, ModelHashChangesWithTheModel) {
  EXPECT_EQ(model_hash(small_model()), model_hash(small_model()));
  EXPECT_NE(model_hash(small_model()), model_hash(small_model(2e6)));
}

TEST(Checkpoint, RefusesMissingOrForeignFiles) {
  EXPECT_THROW(read_checkpoint("/nonexistent/checkpoint.h5"), Error);
  const std::string path = (std::filesystem::temp_directory_path() / "gouge_test_not_checkpoint.h5").string();
  std::ofstream(path) << "not hdf5";
  EXPECT_THROW(read_checkpoint(path), Error);
  std::filesystem::remove(path);
}

}  // namespace
