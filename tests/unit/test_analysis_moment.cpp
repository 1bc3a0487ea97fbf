// Tests of the seismic moment (G18 eqs 7-13) on hand-built sensor motions whose M, N, X, R, C and
// class were worked out by hand (values in the comments).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "gouge/analysis/seismic_moment.hpp"
#include "gouge/core/error.hpp"

namespace {

using namespace gouge::analysis;

constexpr std::size_t ns = 10;
constexpr double spacing = 2.4e-3;  // m, the paper's tooth pitch

// Records of 10 sensors at x0_i = i * spacing, moved by `motions[j]` (one vector of 10 per sample).
std::vector<double> records(const std::vector<std::vector<double>>& motions, double direction = 1.0) {
  std::vector<double> x(ns);
  for (std::size_t i = 0; i < ns; ++i) x[i] = static_cast<double>(i) * spacing;
  std::vector<double> all = x;
  for (const auto& m : motions) {
    for (std::size_t i = 0; i < ns; ++i) x[i] += direction * m[i];
    all.insert(all.end(), x.begin(), x.end());
  }
  return all;
}

std::vector<std::vector<double>> hand_motions() {
  std::vector<std::vector<double>> m(5, std::vector<double>(ns, 0.0));
  // Sample 1: sensors 2, 3, 4 move 5 um; sensor 7 moves 1 um (< delta), sensor 8 moves back 4 um.
  m[0][2] = m[0][3] = m[0][4] = 5e-6;
  m[0][7] = 1e-6;
  m[0][8] = -4e-6;
  // Sample 2: sensors 0 and 9 move 4 um.
  m[1][0] = m[1][9] = 4e-6;
  // Sample 3: all ten move 2 um.
  for (double& v : m[2]) v = 2e-6;
  // Sample 4: nothing moves. Sample 5: sensor 5 moves 10 um.
  m[4][5] = 1e-5;
  return m;
}

MomentParams params() {
  MomentParams p;
  p.noise_threshold = 1.8e-6;
  p.sensor_spacing = spacing;
  return p;
}

TEST(AnalysisMoment, HandBuiltSensorMotions) {
  const std::vector<double> x = records(hand_motions());
  const MomentSeries m = seismic_moments(x, 6, ns, params());
  ASSERT_EQ(m.moment.size(), 5u);
  const double tol = 1e-12;

  // Sample 1: N = 3, M = 15 um, X = 3 spacing, R = spacing sqrt(2/3), C = sqrt(12) sqrt(2/3)/3 = sqrt(8)/3,
  // M/N = 5 um > 3 um: coherent.
  EXPECT_EQ(m.active[0], 3);
  EXPECT_NEAR(m.moment[0], 15e-6, tol);
  EXPECT_NEAR(m.centroid[0], 3.0 * spacing, tol);
  EXPECT_NEAR(m.gyration[0], spacing * std::sqrt(2.0 / 3.0), tol);
  EXPECT_NEAR(m.coherence[0], std::sqrt(8.0) / 3.0, 1e-9);
  EXPECT_NEAR(m.mean_slip[0], 5e-6, tol);
  EXPECT_EQ(m.event_class[0], MomentClass::coherent);
  std::printf(
      "sample 1: M = %.6g m (15e-6), N = %lld (3), X = %.6g m (%.6g), R = %.6g m (%.6g), C = %.6f (%.6f)\n",
      m.moment[0], static_cast<long long>(m.active[0]), m.centroid[0], 3.0 * spacing, m.gyration[0],
      spacing * std::sqrt(2.0 / 3.0), m.coherence[0], std::sqrt(8.0) / 3.0);

  // Sample 2: N = 2, M = 8 um, X = 4.5 spacing, R = 4.5 spacing, C = sqrt(12) 4.5 / 2 = 7.794: NC.
  EXPECT_EQ(m.active[1], 2);
  EXPECT_NEAR(m.moment[1], 8e-6, tol);
  EXPECT_NEAR(m.centroid[1], 4.5 * spacing, tol);
  EXPECT_NEAR(m.gyration[1], 4.5 * spacing, 1e-11);
  EXPECT_NEAR(m.coherence[1], std::sqrt(12.0) * 4.5 / 2.0, 1e-8);
  EXPECT_EQ(m.event_class[1], MomentClass::non_coherent);

  // Sample 3: N = 10, M = 20 um, X = 4.5 spacing, R = spacing sqrt(99/12), C = sqrt(1 - 1/100);
  // compact but M/N = 2 um < 3 um: NC.
  EXPECT_EQ(m.active[2], 10);
  EXPECT_NEAR(m.moment[2], 20e-6, tol);
  EXPECT_NEAR(m.centroid[2], 4.5 * spacing, tol);
  EXPECT_NEAR(m.gyration[2], spacing * std::sqrt(99.0 / 12.0), 1e-11);
  EXPECT_NEAR(m.coherence[2], std::sqrt(0.99), 1e-8);
  EXPECT_EQ(m.event_class[2], MomentClass::non_coherent);

  // Sample 4: no motion, no event.
  EXPECT_EQ(m.active[3], 0);
  EXPECT_EQ(m.moment[3], 0.0);
  EXPECT_TRUE(std::isnan(m.coherence[3]));
  EXPECT_EQ(m.event_class[3], MomentClass::none);

  // Sample 5: one sensor: R = 0, C = 0, M/N = 10 um: coherent.
  EXPECT_EQ(m.active[4], 1);
  EXPECT_NEAR(m.gyration[4], 0.0, 1e-12);
  EXPECT_NEAR(m.coherence[4], 0.0, 1e-9);
  EXPECT_EQ(m.event_class[4], MomentClass::coherent);

  // Reference positions are those of the first record.
  EXPECT_DOUBLE_EQ(m.reference[9], 9.0 * spacing);
}

TEST(AnalysisMoment, LiteralCoherenceUsesMillimetres) {
  MomentParams p = params();
  p.coherence = Coherence::literal;
  const MomentSeries m = seismic_moments(records(hand_motions()), 6, ns, p);
  // Sample 1: R = 2.4 sqrt(2/3) mm = 1.9596 mm; C = R / (sqrt(12) 3) = 0.18856; sample 2: R = 10.8 mm,
  // C = 10.8 / (sqrt(12) 2) = 1.5588 < 2, and M/N = 4 um > 3 um: coherent in the literal reading.
  EXPECT_NEAR(m.coherence[0], 2.4 * std::sqrt(2.0 / 3.0) / (std::sqrt(12.0) * 3.0), 1e-9);
  EXPECT_NEAR(m.coherence[1], 10.8 / (std::sqrt(12.0) * 2.0), 1e-8);
  EXPECT_EQ(m.event_class[1], MomentClass::coherent);
}

TEST(AnalysisMoment, DriveDirectionFollowsTheShearVelocity) {
  MomentParams p = params();
  p.drive_direction = -1.0;
  const MomentSeries m = seismic_moments(records(hand_motions(), -1.0), 6, ns, p);
  EXPECT_EQ(m.active[0], 3);
  EXPECT_NEAR(m.moment[0], 15e-6, 1e-12);
  EXPECT_EQ(m.event_class[0], MomentClass::coherent);
  // The same records read with the drive the other way have only the backward sensor 8 moving forward.
  const MomentSeries w = seismic_moments(records(hand_motions(), -1.0), 6, ns, params());
  EXPECT_EQ(w.active[0], 1);
  EXPECT_NEAR(w.moment[0], 4e-6, 1e-12);
}

TEST(AnalysisMoment, RejectsInconsistentInput) {
  EXPECT_THROW(seismic_moments(std::vector<double>(7), 2, 4, params()), gouge::Error);
  MomentParams p = params();
  p.sensor_spacing = 0.0;
  EXPECT_THROW(seismic_moments(std::vector<double>(8), 2, 4, p), gouge::Error);
  EXPECT_EQ(coherence_from_name("literal"), Coherence::literal);
  EXPECT_THROW(coherence_from_name("paper"), gouge::Error);
}

}  // namespace
