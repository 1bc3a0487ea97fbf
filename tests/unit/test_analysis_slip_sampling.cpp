// Tests of the slip rule's sample interval (analysis.interval, docs/analysis.md): block means and
// decimation by hand, the refusals of bad intervals, and a noisy synthetic sawtooth recorded every
// 50 us whose slips, drops and recurrence are recovered at a 2 ms interval (with the tolerances
// derived below) while the noise makes false slips at interval 0 and with decimation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "../support/errors.hpp"
#include "gouge/analysis/slip_events.hpp"
#include "gouge/analysis/slip_sampling.hpp"
#include "gouge/core/error.hpp"

namespace {

using namespace gouge::analysis;
using gouge::test::error_of;

TEST(AnalysisSlipSampling, BlockMeansAndDecimationByHand) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6, 7};
  // (1+2+3)/3 = 2, (4+5+6)/3 = 5; the 7 fills no block.
  EXPECT_EQ(block_means(v, 3), (std::vector<double>{2, 5}));
  EXPECT_EQ(block_means(v, 1), v);
  EXPECT_EQ(block_means(v, 8), std::vector<double>{});
  EXPECT_EQ(decimate(v, 3), (std::vector<double>{1, 4, 7}));
  EXPECT_EQ(decimate(v, 7), (std::vector<double>{1}));

  // Records at 0, 0.1, ..., 0.6 s: blocks of 3 at the mean times 0.1 and 0.4 s.
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const std::vector<double> mu = {0.30, 0.33, 0.36, 0.20, 0.23, 0.26, 0.29};
  const std::vector<double> ek = {1e-6, 1e-6, 1e-6, 4e-6, 3e-6, 2e-6, 1e-6};
  const std::vector<double> h = {10e-3, 10.1e-3, 10.2e-3, 9.9e-3, 10e-3, 10.1e-3, 10.2e-3};
  const SlipSeries m = slip_series(t, mu, ek, h, 3, 0.1, SamplingMethod::mean);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m.time[0], 0.1, 1e-15);
  EXPECT_NEAR(m.time[1], 0.4, 1e-15);
  EXPECT_NEAR(m.friction[0], 0.33, 1e-15);
  EXPECT_NEAR(m.friction[1], 0.23, 1e-15);
  EXPECT_NEAR(m.kinetic_energy[0], 1e-6, 1e-21);
  EXPECT_NEAR(m.kinetic_energy[1], 3e-6, 1e-21);
  EXPECT_NEAR(m.thickness[1], 10e-3, 1e-17);
  EXPECT_NEAR(m.sample_interval, 0.3, 1e-15);
  EXPECT_EQ(m.records_per_sample, 3u);
  EXPECT_EQ(m.records_left_out, 1u);
  // The slip rule on the two block means: one slip of 0.10 with 2e-6 J and -0.1 mm.
  const SlipAnalysis a = analyse_slips(m.time, m.friction, m.kinetic_energy, m.thickness, SlipParams{});
  ASSERT_EQ(a.slips.time.size(), 1u);
  EXPECT_NEAR(a.slips.friction_drop[0], 0.10, 1e-12);
  EXPECT_NEAR(a.slips.kinetic_energy_release[0], 2e-6, 1e-18);
  EXPECT_NEAR(a.slips.thickness_drop[0], 10.1e-3 - 10e-3, 1e-15);

  const SlipSeries d = slip_series(t, mu, ek, h, 3, 0.1, SamplingMethod::sample);
  EXPECT_EQ(d.time, (std::vector<double>{0.0, 0.3, 0.6}));
  EXPECT_EQ(d.friction, (std::vector<double>{0.30, 0.20, 0.29}));
  EXPECT_EQ(d.records_left_out, 0u);
  // One record per sample: the records themselves, whichever the method.
  EXPECT_EQ(slip_series(t, mu, ek, h, 1, 0.1, SamplingMethod::mean).friction, mu);
  EXPECT_EQ(slip_series(t, mu, ek, h, 1, 0.1, SamplingMethod::sample).time, t);
  // Too few samples for the slip rule.
  EXPECT_CONTAINS(error_of([&] { slip_series(t, mu, ek, h, 4, 0.1, SamplingMethod::mean); }), "at least 2");
}

TEST(AnalysisSlipSampling, RecordsPerSampleAndRefusals) {
  EXPECT_EQ(records_per_sample(0.0, 5e-5), 1u);
  EXPECT_EQ(records_per_sample(5e-5, 5e-5), 1u);
  EXPECT_EQ(records_per_sample(2e-3, 5e-5), 40u);  // 2e-3 / 5e-5 = 40.000000000000004 in doubles
  EXPECT_EQ(records_per_sample(7e-3, 5e-5), 140u);
  const std::string neg = error_of([] { records_per_sample(-1e-3, 5e-5); });
  EXPECT_CONTAINS(neg, "analysis.interval = -0.001 s");
  EXPECT_CONTAINS(neg, "0 (every record)");
  EXPECT_CONTAINS(error_of([] { records_per_sample(2e-5, 5e-5); }),
                  "shorter than the record interval 5e-05 s");
  const std::string odd = error_of([] { records_per_sample(1.2e-4, 5e-5); });
  EXPECT_CONTAINS(odd, "not a whole multiple of the record interval 5e-05 s");
  EXPECT_CONTAINS(odd, "nearest: 0.0001 s");
  EXPECT_CONTAINS(error_of([] { records_per_sample(std::nan(""), 5e-5); }), "analysis.interval");
  EXPECT_CONTAINS(error_of([] { sampling_method_from_name("median"); }), "\"mean\"");
}

// A stick-slip sawtooth recorded every dr = 50 us (the mini preset's records), with noise faster
// than the 2 ms interval. Stick: mu rises at r = 10 /s, h at q; a slip lasts 4 records and drops mu
// by D = r P and h by H = q P (a stationary sawtooth of period P = 421 records = 21.05 ms, not a
// multiple of the 40-record interval, so the slips fall at every phase of the blocks); the kinetic
// energy jumps by A at the slip's start and decays with tau = 1 ms.
// Noise: mu: 0.03 sin (period 8 records: 5 periods per block, block mean exactly 0) + 0.01 sin
// (period 7 records: block gain |sin(40 pi/7)| / (40 sin(pi/7)) <= 1/(40 sin(pi/7)) = 0.058) +
// Gaussian sigma 0.02 (seed 5); E_k: 1e-6 J sin (5 records) + Gaussian 2e-7 J; h: 2 um sin (10 records)
// + Gaussian 0.5 um.
struct NoisySawtooth {
  static constexpr double dr = 5e-5;    // s between records
  static constexpr std::size_t n = 40;  // records per 2 ms
  static constexpr std::size_t period = 421;
  static constexpr std::size_t lead = 200;  // records before the first slip
  static constexpr std::size_t cycles = 12;
  static constexpr std::size_t slip_records = 4;
  static constexpr double r = 10.0;  // 1/s
  static constexpr double drop = r * period * dr;
  static constexpr double q = 9.5e-4;  // m/s
  static constexpr double compact = q * period * dr;
  static constexpr double k0 = 5e-6, burst = 2e-5, tau = 1e-3;  // J, J, s
  static constexpr double sigma_mu = 0.02, sigma_k = 2e-7, sigma_h = 0.5e-6;
  std::vector<double> time, mu, ek, h;

  NoisySawtooth() {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const std::size_t rows = lead + cycles * period + 200;
    const double two_pi = 2.0 * std::numbers::pi;
    for (std::size_t i = 0; i < rows; ++i) {
      const double t = static_cast<double>(i) * dr;
      double done = 0.0, kin = k0;  // slips completed (fractionally) and the bursts
      for (std::size_t c = 0; c < cycles; ++c) {
        const double start = static_cast<double>(lead + c * period);
        done += std::clamp((static_cast<double>(i) - start + 1.0) / slip_records, 0.0, 1.0);
        if (static_cast<double>(i) >= start) kin += burst * std::exp(-(t - start * dr) / tau);
      }
      const double x = static_cast<double>(i);
      time.push_back(t);
      mu.push_back(0.3 + r * t - drop * done + 0.03 * std::sin(two_pi * x / 8.0 + 0.3) +
                   0.01 * std::sin(two_pi * x / 7.0 + 1.1) + sigma_mu * gauss(rng));
      ek.push_back(kin + 1e-6 * std::sin(two_pi * x / 5.0 + 0.7) + sigma_k * gauss(rng));
      h.push_back(0.0117 + q * t - compact * done + 2e-6 * std::sin(two_pi * x / 10.0) +
                  sigma_h * gauss(rng));
    }
  }
  double slip_start(std::size_t c) const { return static_cast<double>(lead + c * period) * dr; }
};

TEST(AnalysisSlipSampling, NoisySawtoothRecoveredAtTheInterval) {
  const NoisySawtooth s;
  const double T = NoisySawtooth::n * NoisySawtooth::dr;
  const double rT = NoisySawtooth::r * T, qT = NoisySawtooth::q * T;
  // Tolerances. A friction drop over an event telescopes to mean(block a) - mean(block b): the
  // Gaussian part of that difference has sigma sqrt(2/n) sigma_mu (allow 5 sigma), the 7-record sine
  // at most 2 x 0.01 x 0.058, the 8-record sine nothing. Same for h (its 10-record sine: nothing).
  const double tol_mu = 5.0 * std::sqrt(2.0 / NoisySawtooth::n) * NoisySawtooth::sigma_mu +
                        2.0 * 0.01 / (NoisySawtooth::n * std::sin(std::numbers::pi / 7.0));
  const double tol_h = 5.0 * std::sqrt(2.0 / NoisySawtooth::n) * NoisySawtooth::sigma_h;
  const SlipSeries ss = slip_series(s.time, s.mu, s.ek, s.h, records_per_sample(T, NoisySawtooth::dr),
                                    NoisySawtooth::dr, SamplingMethod::mean);
  ASSERT_EQ(ss.records_per_sample, NoisySawtooth::n);
  SlipParams sp;
  sp.take_spread_drop = true;  // as the analysis sets it for block means
  const SlipAnalysis a = analyse_slips(ss.time, ss.friction, ss.kinetic_energy, ss.thickness, sp);

  // One event per slip. A slip of 4 records starting in block c spans blocks c and c+1 at most; an
  // event's drop telescopes to X (F_b - F_a) - x (b - a) T for a drop X on a loading rate x (D, r for
  // mu; H, q for h), from its onset block a to its last block b, F the block-averaged fraction of the
  // slip done. a = c - 1 (F_a = 0), or a = c when the first sample is no slip (D F_c - rT <= 3e-5, so
  // F_a <= eps = (rT + 3e-5)/D); b = c when the sample into c+1 is not taken in (its drop
  // D (1 - F_c) - rT <= 3e-5: 1 - F_b <= eps), else b = c+1 (slip or spread sample: 1 - F_b <= beta =
  // 1.5/n, the slip's last 3 records in c+1); b - a is 1 or 2. So X (1 - beta - eps) - 2 x T <= drop
  // <= X - x T, plus the noise.
  const double eps = (rT + 3e-5) / NoisySawtooth::drop;
  const double beta = 1.5 / static_cast<double>(NoisySawtooth::n);
  const SlipEvents& e = a.events;
  ASSERT_EQ(e.count(), NoisySawtooth::cycles);
  double dk_min = 1.0;
  for (std::size_t i = 0; i < e.count(); ++i) {
    EXPECT_GE(e.friction_drop[i], NoisySawtooth::drop * (1.0 - beta - eps) - 2.0 * rT - tol_mu) << i;
    EXPECT_LE(e.friction_drop[i], NoisySawtooth::drop - rT + tol_mu) << i;
    EXPECT_GE(e.thickness_drop[i], NoisySawtooth::compact * (1.0 - beta - eps) - 2.0 * qT - tol_h) << i;
    EXPECT_LE(e.thickness_drop[i], NoisySawtooth::compact - qT + tol_h) << i;
    // Kinetic energy, summed over the slip samples (not the spread one): at most the burst A (a block
    // mean of a decaying burst is below its peak). At least: if sample c (into the block where the slip
    // starts, m records before its end) is a slip, D F_c > rT + 3e-5 needs F_c = (m - 1.5)/40 > eps,
    // m >= 6, and K_c - K_0 >= (A/40) sum_{i<6} e^{-i dr/tau} = 0.133 A (a second slip sample only
    // adds); if only sample c+1 is (m <= 5), K_{c+1} - K_c >= (A/40) (e^{-5 dr/tau} 17.7 - 4.5) = 0.23 A.
    EXPECT_LE(e.kinetic_energy_release[i], NoisySawtooth::burst) << i;
    EXPECT_GE(e.kinetic_energy_release[i], 0.1 * NoisySawtooth::burst) << i;
    dk_min = std::min(dk_min, e.kinetic_energy_release[i]);
    EXPECT_GE(e.slip_intervals[i], 1);
    EXPECT_LE(e.slip_intervals[i], 2);
    // The onset is the centre of the block before the first slip sample: within [t_s - 1.5 T, t_s + 0.5 T].
    EXPECT_GE(e.onset_time[i], s.slip_start(i) - 1.5 * T - 1e-12) << i;
    EXPECT_LE(e.onset_time[i], s.slip_start(i) + 0.5 * T + 1e-12) << i;
    EXPECT_EQ(e.large[i], 1);
  }
  EXPECT_GE(a.slips.time.size(), NoisySawtooth::cycles);
  EXPECT_LE(a.slips.time.size(), 2 * NoisySawtooth::cycles);
  // Recurrence: 10 values (first event dropped, none cut), each within P +- 2T; their mean telescopes
  // to (last onset - second onset)/10, within 2T/10 of P.
  const double P = static_cast<double>(NoisySawtooth::period) * NoisySawtooth::dr;
  ASSERT_EQ(a.recurrence_time.size(), NoisySawtooth::cycles - 2);
  double sum = 0.0;
  for (double t : a.recurrence_time) {
    EXPECT_NEAR(t, P, 2.0 * T + 1e-12);
    sum += t;
  }
  const double mean_tr = sum / static_cast<double>(a.recurrence_time.size());
  EXPECT_NEAR(mean_tr, P, 2.0 * T / static_cast<double>(a.recurrence_time.size()) + 1e-12);

  // Interval 0 (every record): the noise makes slips out of a large share of the 5,452 records.
  const SlipAnalysis raw = analyse_slips(s.time, s.mu, s.ek, s.h, SlipParams{});
  EXPECT_GT(raw.slips.time.size(), 50 * NoisySawtooth::cycles);
  EXPECT_GT(raw.events.count(), 10 * NoisySawtooth::cycles);
  // Decimation at the same 2 ms keeps the Gaussian noise (sigma sqrt 2 x 0.02 on a stick sample's
  // -rT = -0.02) and aliases the 7-record sine: false slips besides the true ones.
  const SlipSeries dec =
      slip_series(s.time, s.mu, s.ek, s.h, NoisySawtooth::n, NoisySawtooth::dr, SamplingMethod::sample);
  const SlipAnalysis d =
      analyse_slips(dec.time, dec.friction, dec.kinetic_energy, dec.thickness, SlipParams{});
  // (about P(N(0, 0.028) > 0.02) x P(dK > 3e-8) = 0.24 x 0.46 of the ~100 stick samples are false
  // slips, some next to a true one and merged with it; measured: 20 slip samples, 16 events).
  EXPECT_GT(d.slips.time.size(), a.slips.time.size());
  EXPECT_GT(d.events.count(), NoisySawtooth::cycles);
  // Without taking in the spread sample the block means lose the part of a drop that falls into the
  // next sample when the kinetic energy decays there: some events fall below the lower bound.
  const SlipAnalysis no_spread =
      analyse_slips(ss.time, ss.friction, ss.kinetic_energy, ss.thickness, SlipParams{});
  double lowest_no_spread = 1.0;
  for (double v : no_spread.events.friction_drop) lowest_no_spread = std::min(lowest_no_spread, v);
  EXPECT_LT(lowest_no_spread, NoisySawtooth::drop * (1.0 - beta - eps) - 2.0 * rT - tol_mu);
  std::printf(
      "noisy sawtooth (%zu cycles, P = %.5g s): 2 ms block means: %zu slip samples, %zu events, drops "
      "%.4g-%.4g (expected %.4g-%.4g +- %.2g), KE release >= %.3g J (0.1 A = %.3g J), mean recurrence "
      "%.6g s (expected %.6g +- %.2g s); %zu events took in the spread sample (without: lowest drop %.4g); "
      "every record: %zu slips, %zu events; 2 ms decimation: %zu slips, "
      "%zu events\n",
      NoisySawtooth::cycles, P, a.slips.time.size(), e.count(),
      *std::min_element(e.friction_drop.begin(), e.friction_drop.end()),
      *std::max_element(e.friction_drop.begin(), e.friction_drop.end()),
      NoisySawtooth::drop * (1.0 - beta - eps) - 2.0 * rT, NoisySawtooth::drop - rT, tol_mu, dk_min,
      0.1 * NoisySawtooth::burst, mean_tr, P, 2.0 * T / static_cast<double>(a.recurrence_time.size()),
      static_cast<std::size_t>(std::count(e.spread.begin(), e.spread.end(), std::uint8_t{1})),
      lowest_no_spread, raw.slips.time.size(), raw.events.count(), d.slips.time.size(), d.events.count());
}

}  // namespace
