// Snapshots: the VTU file holds the mesh, the displacement and the stress; meshio (Debian's
// python3-meshio) reads it, and sigma_1 is the major principal stress with compression positive,
// checked against a uniform compression set up by hand.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "gouge/io/snapshot.hpp"
#include "gouge/mesh/generators.hpp"

namespace {

using namespace gouge;

TEST(Snapshot, UniformCompressionGivesSigma1AndMeshioReadsIt) {
  Model m;
  Material mat;
  mat.name = "m";
  mat.density = 1000.0;
  mat.youngs_modulus = 1e6;
  mat.poisson_ratio = 0.25;
  m.materials.push_back(mat);
  m.mesh.add_body("tri3", BodyKind::block, 0, rectangle_tri3(0.1, 0.05, 4, 2));
  m.mesh.add_body("tri6", BodyKind::plate, 0, rectangle_tri6(0.1, 0.05, 2, 2), {0.0, 0.1});
  m.prepare();
  State s = State::at_rest(m);
  // Uniaxial strain: x compressed by 1e-4 (about the origin), y unchanged.
  const double strain = 1e-4;
  for (std::size_t i = 0; i < s.x.size(); ++i) s.x[i] *= 1.0 - strain;
  const std::vector<Mat2> stress = triangle_stresses(m, s);
  const LawConstants c = law_constants(mat);
  // Small strain, plane stress: sigma_xx = -(lambda* + 2 mu) eps, sigma_yy = -lambda* eps.
  const double expected = (c.lambda + 2.0 * c.mu) * strain;
  for (const Mat2& sg : stress) {
    EXPECT_NEAR(major_principal_compression(sg), expected, 2e-4 * expected);
  }
  std::printf("sigma_1 measured %.6e expected %.6e Pa (small strain)\n",
              major_principal_compression(stress[0]), expected);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gouge_test_snapshot";
  std::filesystem::remove_all(dir);
  SnapshotWriter w(dir.string());
  const std::string vtu = w.write(m, s, "test");
  w.write(m, s, "again");
  EXPECT_TRUE(std::filesystem::exists(dir / "fields.pvd"));
  const std::string cmd = std::string(GOUGE_PYTHON) +
                          " -c \"import meshio,sys; m=meshio.read(sys.argv[1]); "
                          "n=len(m.points); c=sum(len(b.data) for b in m.cells); "
                          "s=m.cell_data['sigma_1'][0]; print(n, c, s.min(), s.max()); "
                          "assert n==int(sys.argv[2]) and c==int(sys.argv[3])\" " +
                          vtu + " " + std::to_string(m.mesh.node_count()) + " " +
                          std::to_string(m.mesh.triangles.size());
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // Resume keeps the entries up to the given time.
  SnapshotWriter again(dir.string());
  again.resume(s.time);
  EXPECT_EQ(again.count(), 2u);
  std::filesystem::remove_all(dir);
}

}  // namespace
