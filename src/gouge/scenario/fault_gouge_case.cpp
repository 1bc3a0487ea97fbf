#include "gouge/scenario/fault_gouge_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "gouge/contact/contact_model.hpp"
#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"
#include "gouge/solver/time_step.hpp"

namespace gouge {

double inertial_number(double v, double h, double d, double p, double rho) {
  return (v / h) * d / std::sqrt(p / rho);
}

namespace {

class FaultGougeCase final : public Case {
 public:
  explicit FaultGougeCase(const FaultGougeParams& p) : p_(p) {
    FaultGougeModel fm = build_fault_gouge(p.geometry, p.materials);
    model = std::move(fm.model);
    fm.model = Model{};
    meta_ = std::move(fm);
    model.prepare();
    contact_ = std::make_unique<ContactModel>(model.mesh, model.thickness, p.contact);

    const StableStep el = element_stable_time_step(model);
    const StableStep co = contact_stable_time_step(model, p.contact);
    stable_ = el.dt < co.dt ? el : co;
    if (!(p.dt > 0.0)) fail("time.dt = {} s: must be > 0", p.dt);
    if (p.dt > stable_.dt) {
      fail("time.dt = {:.4g} s: above the stable limit {:.4g} s set by {}", p.dt, stable_.dt,
           stable_.limited_by);
    }
    if (p.dt > 0.8 * stable_.dt) {
      logger()->warn("time.dt = {:.4g} s is {:.2f} of the stable limit {:.4g} s ({})", p.dt,
                     p.dt / stable_.dt, stable_.dt, stable_.limited_by);
    }
    // Penalty springs far stiffer than both bodies of a pair: G18 (after Tatone & Grasselli 2015)
    // takes E_p 1-2 orders above the Young's modulus; between the soft plates and foams the
    // grains' 4 GPa is three orders above both, and the plate's face nodes chatter on the foams in
    // impacts of 2-3 steps that create energy (docs/contact.md, "Penalty per pair of body kinds").
    // The pairs of kinds that touch in this model (the bars are held to their plates, the two
    // foams and the two plates are kept apart by the gouge).
    const auto modulus = [&](BodyKind k) {
      return k == BodyKind::grain   ? p.materials.grain.youngs_modulus
             : k == BodyKind::plate ? p.materials.plate.youngs_modulus
                                    : p.materials.foam.youngs_modulus;
    };
    const std::array<std::pair<BodyKind, BodyKind>, 4> touching = {{{BodyKind::grain, BodyKind::grain},
                                                                    {BodyKind::grain, BodyKind::plate},
                                                                    {BodyKind::grain, BodyKind::foam},
                                                                    {BodyKind::plate, BodyKind::foam}}};
    for (const auto& [a, b] : touching) {
      const double stiffer = std::max(modulus(a), modulus(b));
      const double ep = p.contact.penalty_between(a, b);
      if (ep > 100.0 * stiffer) {
        logger()->warn(
            "contact: E_p = {:.3g} Pa between {} and {} is {:.0f} x the stiffer Young's modulus of the pair "
            "({:.3g} Pa), above the 10-100 x of G18; such springs chatter and create energy: set "
            "contact.pair_penalty.{} (docs/contact.md)",
            ep, body_kind_name(a), body_kind_name(b), ep / stiffer, stiffer,
            ContactParams::friction_key(a, b));
      }
    }
    // Consolidation ends when the stress on the top bar reaches its target. Each bar closes at
    // v/2 and starts a compression wave in its plate that carries rho c v/2 at once (c the plane-
    // stress P-wave speed sqrt(E / (rho (1 - nu^2)))): at or above the target the wave alone ends
    // consolidation before the gouge is compacted (docs/fault_model.md, "A faster consolidation").
    const Material& plate = p.materials.plate;
    const double impedance = std::sqrt(plate.density * plate.youngs_modulus /
                                       (1.0 - plate.poisson_ratio * plate.poisson_ratio));  // Pa s/m
    const double target =
        p.protocol.consolidation_stress > 0.0 ? p.protocol.consolidation_stress : p.protocol.normal_load;
    const double wave = 0.5 * p.protocol.consolidation_velocity * impedance;
    if (wave >= target) {
      logger()->warn(
          "protocol.consolidation_velocity = {} m/s: each bar's compression wave in its plate carries "
          "rho*c*v/2 = {:.3g} Pa (rho*c = {:.4g} Pa s/m), at or above the consolidation stress {:.4g} Pa, so "
          "consolidation will end on that wave, not on the compacted gouge; below {:.3g} m/s it does not",
          p.protocol.consolidation_velocity, wave, impedance, target, 2.0 * target / impedance);
    }
    // Multi-rate plates: the held forces advance the plates with the step k dt, which must stay
    // within the composite elements' own stable limit.
    composite_stable_ = composite_stable_time_step(model);
    composite_most_ = std::max(1, static_cast<int>(std::floor(composite_stable_.dt / p.dt)));
    if (p.composite_every > 1) {
      const StableStep& cs = composite_stable_;
      const int most = composite_most_;
      if (p.composite_every > most) {
        fail(
            "time.composite_every = {}: the plates' forces held for {} steps of {:.4g} s ({:.4g} s) exceed "
            "the composite elements' stable limit {:.4g} s set by {}; allowed: 1 to {}",
            p.composite_every, p.composite_every, p.dt, p.composite_every * p.dt, cs.dt, cs.limited_by, most);
      }
      if (p.composite_every * p.dt > 0.8 * cs.dt) {
        logger()->warn(
            "time.composite_every = {}: {:.4g} s is {:.2f} of the composite elements' stable limit "
            "{:.4g} s ({})",
            p.composite_every, p.composite_every * p.dt, p.composite_every * p.dt / cs.dt, cs.dt,
            cs.limited_by);
      }
    }
    dt = p.dt;
    composite_every = p.composite_every;
    record_every = p.record_every;
    snapshot_every = p.snapshot_every;
    checkpoint_every = p.checkpoint_every;
    // The protocol sets the stepper's k per phase (time.composite_from): it takes k from here.
    ProtocolParams protocol = p.protocol;
    protocol.composite_every = p.composite_every;
    protocol_ = std::make_unique<FaultProtocol>(protocol, p.geometry.plate_width, p.geometry.thickness);
    // Closing distance for the estimate: the initial clearance plus about 20% of the gouge thickness.
    closing_ = 2.0 * p.geometry.clearance + 0.2 * p.geometry.rows * p.geometry.grid;
    total_steps = protocol_->estimated_steps(dt, closing_);
  }

  std::string name() const override { return p_.preset; }
  std::string description() const override {
    const FaultGougeGeometry& g = p_.geometry;
    return fmt::format(
        "sheared fault gouge: {} x {} grains ({} of {} mm, {} of {} mm) between {} x {} mm plates "
        "with {} teeth each, P = {:.4g} Pa, V = {:.4g} m/s",
        g.rows, g.columns, meta_.small_grains, g.small_diameter * 1e3, meta_.large_grains,
        g.large_diameter * 1e3, g.plate_width * 1e3, g.plate_height * 1e3, meta_.teeth_per_plate,
        p_.protocol.normal_load, p_.protocol.shear_velocity);
  }

  double model_height() const { return 2.0 * p_.geometry.plate_height + meta_.gap; }
  double mean_diameter() const { return 0.5 * (p_.geometry.small_diameter + p_.geometry.large_diameter); }
  double inertial() const {
    return inertial_number(p_.protocol.shear_velocity, model_height(), mean_diameter(),
                           p_.protocol.normal_load, p_.materials.grain.density);
  }

  std::vector<std::string> info_lines() const override {
    std::vector<std::string> out;
    const Mesh& mesh = model.mesh;
    std::size_t grain_tri = 0, foam_tri = 0, plate_tri6 = 0;
    for (const Body& b : mesh.bodies) {
      if (b.kind == BodyKind::grain) grain_tri += b.tri3_end - b.tri3_begin;
      if (b.kind == BodyKind::foam) foam_tri += b.tri3_end - b.tri3_begin;
      if (b.kind == BodyKind::plate) plate_tri6 += b.tri6_end - b.tri6_begin;
    }
    out.push_back(fmt::format("{:<44} {:>12} {:>12}", "", "this model", "G18 paper"));
    out.push_back(fmt::format("{:<44} {:>12} {:>12}", "grains", meta_.grain_count, 2817));
    out.push_back(fmt::format("{:<44} {:>12} {:>12}", "3-node triangles (grains and foams)",
                              grain_tri + foam_tri, 67800));
    out.push_back(
        fmt::format("{:<44} {:>12} {:>12}", "6-node composite triangles (plates)", plate_tri6, 12940));
    out.push_back(fmt::format("{:<44} {:>12} {:>12}", "sensors per row", meta_.sensors_top.size(), 143));
    out.push_back(fmt::format("contact triangles {}, stable time step {:.4g} s (limited by {})",
                              contact_->triangles().size(), stable_.dt, stable_.limited_by));
    out.push_back(
        fmt::format("plates: composite elements' stable step {:.4g} s ({}); their forces every {} step{}{} "
                    "(time.composite_every, 1 to {} allowed at this dt)",
                    composite_stable_.dt, composite_stable_.limited_by, p_.composite_every,
                    p_.composite_every == 1 ? "" : "s",
                    p_.composite_every > 1 && p_.protocol.composite_from_shear
                        ? " from the start of shear, every step before (time.composite_from = \"shear\")"
                        : "",
                    composite_most_));
    out.push_back(fmt::format(
        "teeth per plate {} (pitch {:.3g} mm), mean sensor spacing {:.4g} mm, gouge {:.4g} mm x "
        "{:.4g} mm before consolidation",
        meta_.teeth_per_plate, (p_.geometry.tooth_diameter + p_.geometry.tooth_gap) * 1e3,
        meta_.sensor_spacing * 1e3, meta_.gouge_length * 1e3, p_.geometry.rows * p_.geometry.grid * 1e3));
    out.push_back(
        fmt::format("inertial number I = (V/H_m) d / sqrt(P/rho) = {:.3g} with V = {} m/s, H_m = {:.4g} m, "
                    "d = {:.4g} m, P = {} Pa, rho = {} kg/m^3 (quasi-static below 1e-3)",
                    inertial(), p_.protocol.shear_velocity, model_height(), mean_diameter(),
                    p_.protocol.normal_load, p_.materials.grain.density));
    return out;
  }

  void start(Stepper& stepper, State& state) override {
    state_ = &state;
    stepper.add_contributor(*contact_);
    protocol_->apply(stepper, state.time);
  }

  void before_step(Stepper& stepper, const State& state) override { protocol_->before_step(stepper, state); }
  bool finished(const State& /*state*/) const override { return protocol_->finished(); }
  std::uint64_t remaining_steps(const State& state) const override {
    return protocol_->remaining_steps(state.time, dt, closing_);
  }
  std::string phase(const State& /*state*/) const override { return phase_name(protocol_->phase()); }
  std::vector<std::string> phase_names() const override {
    return {"consolidate", "load", "relax", "shear", "done"};
  }

  std::vector<std::pair<std::string, double>> file_attributes() const override {
    return {{"shear_velocity", p_.protocol.shear_velocity},
            {"normal_load", p_.protocol.normal_load},
            {"mean_grain_diameter", mean_diameter()},
            {"model_height", model_height()},
            {"grain_density", p_.materials.grain.density},
            {"sensor_spacing", meta_.sensor_spacing},
            {"sensors_per_row", static_cast<double>(meta_.sensors_top.size())},
            {"gouge_length", meta_.gouge_length},
            {"bar_length", p_.geometry.plate_width},
            {"inertial_number", inertial()}};
  }

  std::vector<SeriesSpec> extra_series() const override {
    const int n = static_cast<int>(meta_.sensors_top.size());
    return {
        {"phase_time", "s", "time since the current phase began (shear time in the shear phase)", 0},
        {"friction_top", "1", "macroscopic friction of the top plate: -F_x/F_y of the grains' force on it",
         0},
        {"friction_bottom", "1",
         "macroscopic friction of the bottom plate: -F_x/F_y of the grains' force on it", 0},
        {"shear_force_top", "N", "x-force of the grains on the top plate", 0},
        {"normal_force_top", "N", "y-force of the grains on the top plate", 0},
        {"shear_force_bottom", "N", "x-force of the grains on the bottom plate", 0},
        {"normal_force_bottom", "N", "y-force of the grains on the bottom plate", 0},
        {"kinetic_energy_grain", "J", "kinetic energy of the grains", 0},
        {"kinetic_energy_plate", "J", "kinetic energy of the plates", 0},
        {"kinetic_energy_foam", "J", "kinetic energy of the foams", 0},
        {"kinetic_energy_bar", "J", "kinetic energy of the bars", 0},
        {"gouge_thickness", "m", "mean y of the top sensor row minus the mean y of the bottom row", 0},
        {"normal_stress_top", "Pa", "normal stress on the top bar: -reaction_y / (bar length x thickness)",
         0},
        {"bottom_bar_load", "N", "y-force of the bottom plate on the bottom bar", 0},
        {"top_bar_x", "m", "x displacement of the top bar", 0},
        {"bottom_bar_y", "m", "y displacement of the bottom bar", 0},
        {"contact_points", "", "active contact points", 0},
        {"contact_energy_grain_grain", "J", "penalty energy of the grain-grain contact points", 0},
        {"contact_energy_grain_plate", "J", "penalty energy of the grain-plate contact points", 0},
        {"contact_energy_grain_foam", "J", "penalty energy of the grain-foam contact points", 0},
        {"contact_energy_plate_foam", "J", "penalty energy of the plate-foam contact points", 0},
        {"contact_energy_other", "J",
         "penalty energy of the other contact points (plate-plate, foam-foam, with the bars)", 0},
        {"contact_energy_largest_point", "J", "the largest penalty energy of one contact point", 0},
        {"contact_lambda_largest_point", "1",
         "normalised penetration h/H (lambda_min) of the point with the largest penalty energy", 0},
        {"contact_rebuilds", "", "broad-phase rebuilds so far", 0},
        {"sensor_top_x", "m", "x of the top-row sensors", n},
        {"sensor_top_y", "m", "y of the top-row sensors", n},
        {"sensor_bottom_x", "m", "x of the bottom-row sensors", n},
        {"sensor_bottom_y", "m", "y of the bottom-row sensors", n},
    };
  }

  void record_extra(const State& state, const Stepper& stepper,
                    std::vector<std::vector<double>>& v) override {
    const Vec2 top = contact_->force_on_body(meta_.top_plate, BodyKind::grain);
    const Vec2 bottom = contact_->force_on_body(meta_.bottom_plate, BodyKind::grain);
    const EnergySample& e = stepper.last_sample();
    auto friction = [](Vec2 f) { return f.y != 0.0 ? -f.x / f.y : 0.0; };
    double yt = 0.0, yb = 0.0;
    for (Index i : meta_.sensors_top) yt += state.y[i];
    for (Index i : meta_.sensors_bottom) yb += state.y[i];
    yt /= static_cast<double>(meta_.sensors_top.size());
    yb /= static_cast<double>(meta_.sensors_bottom.size());
    const Index tb = model.mesh.bodies[meta_.top_bar].node_begin;
    const Index bb = model.mesh.bodies[meta_.bottom_bar].node_begin;
    std::size_t k = 0;
    v[k++] = {state.time - protocol_->phase_start_time()};
    v[k++] = {friction(top)};
    v[k++] = {friction(bottom)};
    v[k++] = {top.x};
    v[k++] = {top.y};
    v[k++] = {bottom.x};
    v[k++] = {bottom.y};
    v[k++] = {e.kinetic_by_kind[static_cast<int>(BodyKind::grain)]};
    v[k++] = {e.kinetic_by_kind[static_cast<int>(BodyKind::plate)]};
    v[k++] = {e.kinetic_by_kind[static_cast<int>(BodyKind::foam)]};
    v[k++] = {e.kinetic_by_kind[static_cast<int>(BodyKind::bar)]};
    v[k++] = {yt - yb};
    v[k++] = {-stepper.reaction("top_bar").y / (p_.geometry.plate_width * p_.geometry.thickness)};
    v[k++] = {stepper.group_load("bottom_bar").y};
    v[k++] = {state.x[tb] - model.mesh.x0[tb]};
    v[k++] = {state.y[bb] - model.mesh.y0[bb]};
    v[k++] = {static_cast<double>(contact_->active_point_count())};
    {
      const KindPairForces pairs = contact_->kind_pair_forces();
      constexpr int g = static_cast<int>(BodyKind::grain), pl = static_cast<int>(BodyKind::plate),
                    fo = static_cast<int>(BodyKind::foam);
      double all = 0.0;
      for (int a = 0; a < body_kind_count; ++a) {
        for (int b = a; b < body_kind_count; ++b) all += pairs.energy[a][b];
      }
      const double named[4] = {pairs.energy[g][g], pairs.energy[g][pl], pairs.energy[g][fo],
                               pairs.energy[pl][fo]};
      for (double part : named) {
        v[k++] = {part};
        all -= part;
      }
      v[k++] = {all};
      v[k++] = {pairs.largest_energy};
      v[k++] = {pairs.largest_lambda};
    }
    v[k++] = {static_cast<double>(contact_->rebuilds())};
    auto fill = [&](const std::vector<Index>& nodes, const std::vector<double>& a) {
      std::vector<double> out(nodes.size());
      for (std::size_t i = 0; i < nodes.size(); ++i) out[i] = a[nodes[i]];
      return out;
    };
    v[k++] = fill(meta_.sensors_top, state.x);
    v[k++] = fill(meta_.sensors_top, state.y);
    v[k++] = fill(meta_.sensors_bottom, state.x);
    v[k++] = fill(meta_.sensors_bottom, state.y);
  }

  void save(Blob& blob) const override {
    const FaultProtocol::Snapshot s = protocol_->snapshot();
    blob.ints["protocol_phase"] = {s.phase};
    blob.ints["protocol_window_step"] = {static_cast<std::int64_t>(s.window_step)};
    blob.doubles["protocol"] = {s.phase_start,
                                s.start_stress,
                                s.ke_peak,
                                s.ke_window,
                                s.top_stress,
                                s.record.consolidation_stress,
                                s.record.relaxed_load,
                                s.record.shear_load_sum,
                                s.record.shear_applied_sum};
    blob.ints["protocol_shear_steps"] = {static_cast<std::int64_t>(s.record.shear_steps)};
    blob.doubles["protocol_shear_start"] = {s.shear_start};
    const NodeView view{state_->x.data(),  state_->y.data(), state_->vx.data(),
                        state_->vy.data(), nullptr,          nullptr};
    contact_->save(blob, &view);
  }

  void restore(const Blob& blob) override {
    FaultProtocol::Snapshot s;
    s.phase = static_cast<int>(blob.get_int("protocol_phase"));
    s.window_step = static_cast<std::uint64_t>(blob.get_int("protocol_window_step"));
    const auto& d = blob.get_doubles("protocol");
    if (d.size() != 9) fail("checkpoint: array 'protocol' has {} values, expected 9", d.size());
    s.phase_start = d[0];
    s.start_stress = d[1];
    s.ke_peak = d[2];
    s.ke_window = d[3];
    s.top_stress = d[4];
    s.record.consolidation_stress = d[5];
    s.record.relaxed_load = d[6];
    s.record.shear_load_sum = d[7];
    s.record.shear_applied_sum = d[8];
    s.record.shear_steps = static_cast<std::uint64_t>(blob.get_int("protocol_shear_steps"));
    // Checkpoints written before 2026-12-20 hold no shear start. In the shear phase it is the phase's
    // start; a finished run's phase start is when it finished, and its sums counted every shear step
    // up to and including that one (one per step of dt).
    bool counted = false;
    if (blob.doubles.count("protocol_shear_start") != 0) {
      const auto& start = blob.get_doubles("protocol_shear_start");
      if (start.size() != 1)
        fail("checkpoint: array 'protocol_shear_start' has {} values, expected 1", start.size());
      s.shear_start = start[0];
    } else if (s.phase == static_cast<int>(Phase::shear)) {
      s.shear_start = s.phase_start;
    } else if (s.phase == static_cast<int>(Phase::done)) {
      s.shear_start = s.phase_start - static_cast<double>(s.record.shear_steps) * dt;
      counted = true;
    }
    protocol_->restore(s, counted);
    contact_->restore(blob);
  }

  // The protocol's promises, measured (issue 4): consolidation stopped at the target stress, the
  // relaxed plate balances P x length x thickness on the bottom bar, and keeps it during shear.
  std::vector<CheckResult> finish(const State& /*state*/) override {
    const FaultProtocol::Record& r = protocol_->record();
    const ProtocolParams& q = protocol_->params();
    const double force = q.normal_load * p_.geometry.plate_width * p_.geometry.thickness;
    std::vector<CheckResult> out;
    out.push_back({"normal stress on the top bar when consolidation ended", "Pa", r.consolidation_stress,
                   q.consolidation_stress > 0.0 ? q.consolidation_stress : q.normal_load, 0.01});
    out.push_back({"push of the plate on the bottom bar after relaxation", "N", r.relaxed_load, force, 0.01});
    if (r.shear_steps > 0) {
      const double n = static_cast<double>(r.shear_steps);
      out.push_back(
          {"mean push of the plate on the bottom bar during shear", "N", r.shear_load_sum / n, force, 0.01});
      out.push_back(
          {"mean applied force on the bottom bar during shear", "N", r.shear_applied_sum / n, force, 1e-9});
    }
    return out;
  }

  const FaultGougeModel& meta() const { return meta_; }

 private:
  FaultGougeParams p_;
  FaultGougeModel meta_;
  std::unique_ptr<ContactModel> contact_;
  std::unique_ptr<FaultProtocol> protocol_;
  double closing_ = 0.0;  // m, closing distance assumed by the progress estimate
  StableStep stable_;
  StableStep composite_stable_;   // the plates' own limit (time.composite_every)
  int composite_most_ = 1;        // the largest time.composite_every it allows at dt
  const State* state_ = nullptr;  // the run's state (set by start), for the contact restart data
};

}  // namespace

std::unique_ptr<Case> make_fault_gouge(const FaultGougeParams& params) {
  return std::make_unique<FaultGougeCase>(params);
}

}  // namespace gouge
