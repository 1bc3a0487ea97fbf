// Triangle-to-point penalty contact with Coulomb friction (G18 eqs. 2-4; PHYSICS.md 4.2), with the
// linear-cost detection of PHYSICS.md 5.2, as a ForceContributor of the Stepper:
//
//   gouge::ContactParams params;               // [contact]: penalty, friction, points per edge, skin
//   params.validate();
//   gouge::ContactModel contact(model.mesh, model.thickness, params);
//   gouge::Stepper stepper(model, state, dt);
//   stepper.add_contributor(contact);          // the stepper calls add_forces once per step
//
// One evaluation (add_forces):
//  1. Skin check: if the largest move of one body's contact nodes since the pairs were built plus
//     the largest of any other body's exceeds the skin (or no pairs were built yet), the candidate
//     pairs are rebuilt (broad_phase.hpp). Candidates whose build distance exceeds the two bodies'
//     moves since then are skipped in step 2 (Candidate::gap).
//  2. Every contact triangle T is a target: points_per_edge points on each of its boundary edges,
//     tested against every candidate triangle C paired with T, so that each pair is evaluated in
//     both roles exactly once. Per point and contactor body the deepest containing triangle (all
//     barycentric coordinates > 0, largest lambda_min) gives the contact: normal force
//     A E_p lambda_min t along the outward unit normal of C's edge opposite the smallest lambda,
//     friction per friction_update() with the history of the (T, edge, point, contactor body).
//     A target with no contact, whose points were at least d from every candidate triangle, is
//     not visited again until the bounds on the moves since then (of every node, or of its body's
//     and its candidates' body's nodes) let the two sides close in by d (asleep): it cannot touch
//     a candidate before that, so the results are those of visiting it every step.
//  3. The force F on the point goes to the target edge's nodes with weights (1 - s, s) and -F to
//     C's nodes with weights lambda_i: linear and angular momentum are conserved exactly.
// Forces are computed in parallel (OpenMP, per-thread buffers in target order) and added to the
// nodes in one serial pass in target order: the forces are bitwise the same for any number of
// threads.
//
// Friction history: a slip d per (target point, contactor body), measured along the tangent of
// its reference edge, the contacting edge (C, e*). It survives pair rebuilds; when the point's
// contacting element or edge changes within the same body, d is projected onto the new tangent,
// d <- d (t_old . t_new), with both tangents in the current configuration; it is dropped as soon
// as the point is inside no contact triangle of that body. Where e* is an interior edge of the
// contactor body (a point within about one penetration depth of a surface node, in the element
// whose vertex touches the surface there) and the history already has a boundary edge, that
// boundary edge stays the reference of the friction (its tangent and length l_c), so that passing
// a surface node does not turn the slip through 90 degrees and lose it; the normal force still
// uses e*. Storage: one compact list of (point, body, edge, slip) in target order, at most
// history_slots per point; no node-based containers.
//
// Energies: potential_energy() = sum over active points of (1/2) k_p h^2 (PHYSICS.md 7.5);
// dissipated_last_step() = the work done against the tangential forces, sum of f_T v_r dt, with
// v_r averaged over the step as the Stepper's ledger does for every other work,
// f^n (v^{n-1/2} + v^{n+1/2})/2 dt; the half with v^{n+1/2} is added by the next call (half a step
// late), so the energy balance holds to the accuracy of the integrator. It is positive while
// sliding; while sticking it includes the elastic work of the tangential springs, which the
// return map dissipates when the contact ends.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "gouge/contact/broad_phase.hpp"
#include "gouge/contact/contact_params.hpp"
#include "gouge/contact/contact_triangles.hpp"
#include "gouge/core/blob.hpp"
#include "gouge/core/per_thread.hpp"
#include "gouge/solver/force_contributor.hpp"

namespace gouge {

// One active contact of the last evaluation: a target point on edge (a, b) of a target triangle,
// at a - > b parameter s, inside contactor triangle (c[0], c[1], c[2]) with barycentric coordinates
// lambda. `force` acts on the target point (its opposite on the contactor).
struct ContactPoint {
  Index a = 0, b = 0;
  std::array<Index, 3> c{};
  Index target = 0;     // contact-triangle index of the target
  Index contactor = 0;  // contact-triangle index of the contactor
  double s = 0.0;
  std::array<double, 3> lambda{};
  Vec2 normal;                    // outward unit normal of the contacting edge
  double normal_force = 0.0;      // f_N (N)
  double tangential_force = 0.0;  // f_T (N), with the sign of the slip d
  Vec2 friction;                  // tangential force on the target point, -f_T t_T (N)
  Vec2 force;                     // on the target point, f_N n + friction (N)
  double energy = 0.0;            // (1/2) k_p h^2 (J)
};

// The split of the narrow phase among parts that add their forces one after the other, each once
// its own narrow phase and the part before it are done (ContactModel): shares (sum 1) of the
// candidates such that each part's narrow phase ends as the part before has added its forces,
// from each part's narrow-phase seconds, adding seconds and candidates over the same evaluations.
// With equal speeds, part k gets (1 + d/c)^k times part 0's share (d/c: adding over narrow time).
// No other split finishes sooner while a later part adds a candidate's forces faster than an
// earlier part's narrow phase takes a candidate (adding is about a tenth of the narrow time).
// Empty where a time or count is not positive and finite.
std::vector<double> chain_part_shares(std::span<const double> narrow_seconds,
                                      std::span<const double> add_seconds,
                                      std::span<const double> candidates);

// Summed contact force between two bodies in the last evaluation.
struct BodyPairForce {
  Index body_a = 0, body_b = 0;  // body_a < body_b
  Vec2 force;                    // on body_a from body_b (N); on body_b it is -force
  Index points = 0;              // active target points of both roles
};

// force[a][b]: total contact force on the bodies of kind a from the bodies of kind b (N);
// points[a][b] (= points[b][a]): active target points between them. Contacts between bodies of
// one kind are in force[a][a] (their sum is zero: the forces are internal). energy[a][b]
// (= energy[b][a]): the penalty energy (1/2) k_p h^2 of those points (J); largest_energy: the
// largest of one point (J), with its normalised penetration lambda_min.
struct KindPairForces {
  std::array<std::array<Vec2, body_kind_count>, body_kind_count> force{};
  std::array<std::array<Index, body_kind_count>, body_kind_count> points{};
  std::array<std::array<double, body_kind_count>, body_kind_count> energy{};
  double largest_energy = 0.0;
  double largest_lambda = 0.0;
};

class ContactModel final : public ForceContributor {
 public:
  // Validates params (gouge::Error naming contact.<key>) and collects the contact triangles of the
  // finalized mesh. thickness: the out-of-plane thickness t (m).
  ContactModel(const Mesh& mesh, double thickness, const ContactParams& params);

  // ForceContributor: one evaluation at positions view.x/y and velocities view.vx/vy (v^{n-1/2}),
  // adding the contact forces to view.fx/fy and advancing the friction history by dt.
  // Through the Stepper the skin check of step 1 above reads the contact nodes only when a bound on
  // their moves since the last check could exceed its threshold, or has grown by skin/8 since
  // (after_update); the rebuilds happen at exactly the same steps as with a check at every step.
  void add_forces(const State& state, const NodeView& view, double dt) override;
  // Adds moves.max_move to the bound on the contact nodes' moves since the pairs were built, and the
  // step's moves to the travels of the sleeping targets (travel_, body_travel_), if this follows the
  // add_forces call of the step just taken (state.step one more) on the same arrays.
  void after_update(const State& state, const StepMoves& moves) override;
  double potential_energy() const override { return potential_; }
  double dissipated_last_step() const override { return dissipated_; }
  // With the Stepper's split of the nodes among the threads (a team of `threads`), the targets go
  // to the parts by their nodes' threads (prepare_parts_by_threads) instead of by candidate counts.
  void set_node_threads(std::span<const std::uint8_t> node_thread, int threads) override;

  // The same as add_forces, without a State (tests, tools): the skin check always reads every
  // contact node.
  void evaluate(const NodeView& view, double dt);
  // Forgets the bound on the nodes' moves, so that the next evaluation checks every contact node:
  // for code that moves nodes between Stepper steps other than by Stepper::step.
  void forget_move_bound() { bound_step_ = no_bound; }

  // Fixes the split of the narrow phase among the threads: shares[k], the fraction of the candidate
  // pairs for thread k (as many as threads, positive), from the next build on; an empty vector
  // returns to the split balanced by measured speed. Results do not depend on it (for tests).
  void set_part_shares(std::vector<double> shares);
  const std::vector<double>& part_shares() const { return part_share_; }

  // Changes the friction coefficient of a pair of body kinds from the next evaluation on.
  void set_friction(BodyKind a, BodyKind b, double mu);
  const ContactParams& params() const { return params_; }
  // The skin in use (m): params.skin, or, when params.skin is 0, the automatic value: 0.1 x the
  // mean boundary-edge length, widened up to 3 times that while rebuilds come less than 250
  // evaluations apart (adapt_skin). The contact forces do not depend on it.
  double skin() const { return skin_; }

  // Statistics.
  std::uint64_t evaluations() const { return evaluations_; }
  // Evaluations whose skin check read the contact nodes (the others were skipped by the bound).
  std::uint64_t skin_checks() const { return skin_checks_; }
  // Targets (contact triangles with candidates) the narrow phase visited, all evaluations: those
  // asleep (too far from every candidate to touch it yet) are not visited.
  std::uint64_t target_visits() const { return visits_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  std::size_t pair_count() const { return pairs_.size(); }
  // (target, contactor) roles of the pairs that the narrow phase tests: those with a target point
  // within the skin of the contactor triangle when the pairs were built.
  std::size_t candidate_count() const { return adjacency_.size(); }
  std::size_t active_point_count() const;
  // Contacts that found every history slot of their target point taken (their slip restarts from
  // zero at the next step); expected to stay 0.
  std::uint64_t history_overflows() const { return history_overflows_; }
  const ContactTriangles& triangles() const { return ct_; }
  const std::vector<CandidatePair>& pairs() const { return pairs_; }

  // Observers of the last evaluation (computed when called; they do not change the state).
  std::vector<ContactPoint> contact_points() const;     // in target order
  std::vector<BodyPairForce> body_pair_forces() const;  // sorted by (body_a, body_b)
  KindPairForces kind_pair_forces() const;
  // Total force on `body` from every body of kind `from` (N), and the active points.
  Vec2 force_on_body(Index body, BodyKind from) const;

  // Restart state (the friction history and the counters) for checkpoints: arrays named
  // contact_history_* and contact_counters. restore() checks that the arrays fit this model (same
  // mesh and points per edge) and restores the candidate pairs; a restored run computes the same
  // forces, bit for bit, as the uninterrupted one.
  // `view` holds the velocities after the last step (v^{n+1/2}): the half of the last step's
  // frictional work that is booked in the next evaluation is computed from them and saved, so that
  // a resumed run books exactly the same work. The candidate pairs and the positions they were
  // built at are saved too, so that a resumed run rebuilds when the uninterrupted one does.
  // Without `view` that half is not saved (the resumed run then books it as zero).
  void save(Blob& blob, const NodeView* view = nullptr) const;
  void restore(const Blob& blob);

  static constexpr int history_slots = 4;  // contactor bodies remembered per target point

 private:
  // Contactor geometry of one step: vertex 0 and G^-1, G = [x1 - x0 | x2 - x0], the triangle's
  // nodes and its index: one cache line, the narrow phase's only random read per candidate.
  struct alignas(64) Frame {
    double x0, y0, a, b, c, d;
    Tri3 nodes;
    Index triangle;
  };
  // slot: the contactor's frame in the list of the part that holds this candidate's target.
  // gap: the smallest distance of a target point from the contactor triangle at the build (m,
  // rounded down). The points cannot be inside the triangle while the gap exceeds the sum of the
  // two bodies' largest node moves since the build: such candidates are skipped (body_moved_).
  struct Candidate {
    Index triangle;
    Index body;
    Index slot;
    float gap;
  };
  // What the narrow phase reads of each target, in one place: its boundary edges and candidates
  // (ContactTriangles::edge_begin, adjacency_begin_), its body and kind, and the one body of all
  // its candidates (several_bodies if they belong to several).
  struct ActiveTarget {
    Index triangle;
    Index body;
    float gap;
    Index first_edge;
    Index adjacency_begin, adjacency_end;
    Index candidate_body;
    std::uint8_t edges;
    std::uint8_t kind;
  };
  struct History {
    Index point = 0;  // target point: points_per_edge * (boundary edge) + k
    Index body = 0;   // contactor body
    Index edge = 0;   // 4 * contactor triangle + vertex opposite the contacting edge
    double slip = 0.0;
  };

  // Edge codes 4 c + i name the edge of contact triangle c opposite its vertex i.
  bool is_boundary_edge(Index code) const {
    return (ct_.boundary_mask[code / 4] >> ((code % 4 + 1) % 3)) & 1u;
  }
  Vec2 edge_vector(Index code, const double* x, const double* y) const {
    const Tri3& t = ct_.nodes[code / 4];
    const Index u1 = t[(code % 4 + 1) % 3], u2 = t[(code % 4 + 2) % 3];
    return {x[u2] - x[u1], y[u2] - y[u1]};
  }
  static double tangential_dissipation(const ContactPoint& p, const NodeView& view, double dt);
  void rebuild(const double* x, const double* y);
  // Sets body_moved_: each body's largest contact-node move since the last build (m).
  void measure_body_moves(const double* x, const double* y);
  // The skin check and any rebuild; use_bound: the bound moved_ may stand in for reading the nodes.
  void check_skin(const double* x, const double* y, bool use_bound);
  // add_forces and evaluate after their skin checks.
  void evaluate_checked(const NodeView& view, double dt);
  // Bound on every contact node's move since the last build (m), valid for the positions of step
  // bound_step_ in the array bound_x_ (no_bound: none).
  static constexpr std::uint64_t no_bound = ~std::uint64_t{0};
  double moved_ = 0.0;
  std::uint64_t bound_step_ = no_bound;
  const double* bound_x_ = nullptr;
  std::uint64_t skin_checks_ = 0;
  // The contacts the narrow phase finds, computed four at a time in the lanes of a vector, in the
  // order found: what evaluate_target knows of each (its point, the contactor triangle and its
  // coordinates, the edges and history of the friction), then flush() computes the forces with
  // the arithmetic of one contact per lane and writes the records, work and history in order.
  struct Batch {
    static constexpr int lanes = 4;
    int n = 0;
    Index a[lanes], b[lanes];    // target edge
    long long vertex[lanes];     // the contactor's vertex (0, 1, 2) opposite its contacting edge
    Index o1[lanes], o2[lanes];  // the history's edge (e* where it has none or the same)
    Index t[lanes], c[lanes], point[lanes], body[lanes], reference[lanes];
    Tri3 cn[lanes];
    double s[lanes], l0[lanes], l1[lanes], l2[lanes], lmin[lanes], det[lanes], slip[lanes], mu[lanes],
        penalty[lanes];
    long long keep_old[lanes], project[lanes];  // all bits set or none (vector masks)
    bool write[lanes];                          // into the history (a slot was free)
  };
  void flush(Batch& batch, const NodeView& view, double dt, std::vector<ContactPoint>& out,
             std::vector<double>& work, std::vector<History>& history_out) const;
  // old: the thread's position in history_ (advanced past this target's entries); old_end: its end.
  // extra: the growth of the bound on the moves since the last reading of the nodes, plus a margin.
  // Returns a lower bound on the distance of the target's points from every candidate triangle
  // (m), or -1 if a point is inside one (a contact).
  double evaluate_target(const ActiveTarget& target, const Frame* frames, const NodeView& view, double dt,
                         double extra, const History*& old, const History* old_end, Batch& batch,
                         std::vector<ContactPoint>& out, std::vector<double>& work,
                         std::vector<History>& history_out, std::uint64_t& overflows);
  // Targets asleep: a target with no contact, whose points were at least d from every candidate
  // triangle, cannot touch one before its nodes and the contactors' have closed in by d. Until
  // then it is not visited (part_wake_): the contacts, forces and history are those of a visit,
  // bit for bit. The bounds on the moves since the visit: travel_, the sum of dt |v|max over the
  // steps (every node), and body_travel_[b], the same sum over the nodes of body b. A
  // target whose candidates are all of one body c sleeps while body_travel_[its body] +
  // body_travel_[c] has grown by less than d; one with candidates of several bodies while
  // 2 travel_ has. Each step adds its moves with a margin for the rounding of the positions
  // (after_update); after an evaluation without those bounds (wake_all_) every target is visited.
  static constexpr double travel_margin = 1e-14;  // per step (m): far above the positions' rounding
  static constexpr Index several_bodies = ~Index{0};
  double travel_ = 0.0;
  std::vector<double> body_travel_;
  std::vector<Index> body_node_begin_, body_node_end_;  // per body with contact nodes: its nodes
  void reset_travel();
  bool wake_all_ = true;
  std::uint64_t visits_ = 0;  // targets visited by the narrow phase, all evaluations

  double thickness_;
  ContactParams params_;
  double skin_ = 0.0;  // the skin the current pairs were built with (m)
  // The automatic skin (params.skin = 0): base_skin_ = 0.1 x the mean boundary-edge length; at
  // each rebuild it is widened by skin_factor (up to skin_widest x base_skin_) when the pairs
  // lasted fewer than skin_short_interval evaluations, narrowed by skin_factor (down to
  // base_skin_) when they lasted more than skin_long_interval (adapt_skin).
  static constexpr double skin_factor = 1.25;
  static constexpr double skin_widest = 3.0;
  static constexpr std::uint64_t skin_short_interval = 250;
  static constexpr std::uint64_t skin_long_interval = 1000;
  double base_skin_ = 0.0;
  bool adaptive_skin_ = false;
  std::uint64_t last_rebuild_ = 0;  // evaluations_ at the last build
  void adapt_skin();
  ContactTriangles ct_;
  BroadPhase broad_;
  std::vector<CandidatePair> pairs_;
  std::vector<float> role_gaps_;   // per pair: the gaps of the two roles (negative: not possible)
  std::vector<float> target_gap_;  // per target: the smallest gap of its candidates
  // Per body: its contact nodes' largest move since the build at the last reading of the nodes
  // (m); moved_at_check_: moved_ then. Every node of body b has moved at most
  // body_moved_[b] + moved_ - moved_at_check_ since the build.
  std::vector<Index> body_slot_begin_;  // the contact-node slots of body b: [begin[b], begin[b + 1])
  std::vector<double> body_moved_;
  double moved_at_check_ = 0.0;
  double first_at_check_ = 0.0, second_at_check_ = 0.0;  // the two largest of body_moved_ then
  std::vector<Index> contact_slot_;                      // per node: its index in ct_.contact_nodes
  std::array<double, 16> point_s_{};                     // s_k of the target points
  // Per target point p of a triangle (p = points_per_edge * edge + k): its edge and its s_k.
  static constexpr int max_target_points = 3 * 16;
  std::array<std::uint8_t, max_target_points> point_edge_{};
  std::array<double, max_target_points> point_param_{};
  std::vector<Index> adjacency_begin_;
  // First target of part k of `parts` contiguous ranges with equal numbers of candidates.
  Index candidate_split(int k, int parts) const;  // by part_share_ when it has `parts` entries
  std::vector<Candidate> adjacency_;
  std::vector<double> x_build_, y_build_;  // contact-node positions at the last build
  // The targets in `parts_` contiguous ranges (part k: targets [part_begin_[k], part_begin_[k+1]),
  // equal numbers of candidates), one thread each, in thread order. Each part computes the frames
  // of its own contactors (part_contactors_[k], frames in part_frames_[k]) before its narrow
  // phase, so that a thread reads frames it wrote itself: with one shared array computed by a
  // parallel loop, the second thread's targets (the plates') read lines the first thread's core
  // held, which made its narrow phase twice as slow. Set up by prepare_parts() after a build or
  // when the thread count changes.
  //
  // The ranges are balanced by measured speed: each part's narrow phase and the adding of its
  // forces are timed, and the split gives each part the candidates that chain_part_shares finds
  // from those timings (part_share_, smoothed and kept within a factor 2 of an equal split): the
  // parts add their forces one after the other, so the later parts get more of the narrow phase.
  // A core that the host slows down then gets less of the work. The split is made again at every
  // build, and between builds after 64 evaluations and then every resplit_every where a share
  // would change by more than 0.01; a thread count used before starts from its last split.
  // Results do not depend on the split: the buffers are joined in target order whatever the ranges.
  int parts_ = 0;
  std::vector<Index> part_begin_;
  std::vector<PerThread<Index>> part_contactors_;
  std::vector<PerThread<Frame>> part_frames_;
  // Per part and target of part_targets_: asleep while 2 travel_ is below part_wake_ and, where
  // its candidates are all of one body (part_wake_body_; several_bodies: not), while the sum of
  // its body's and that body's travels is below part_wake_own_ (m, rounded down; see travel_).
  std::vector<PerThread<float>> part_wake_;
  std::vector<PerThread<float>> part_wake_own_;
  std::vector<PerThread<Index>> part_wake_body_;
  std::vector<PerThread<Index>> part_awake_;          // per part: its targets awake (part_targets_ index)
  std::vector<PerThread<std::uint8_t>> part_needed_;  // per part and contactor: its frame is needed
  std::vector<PerThread<Index>> part_list_;           // per part: the contactors whose frames are needed
  // Per part: its targets that have candidates, in order, with their smallest gap and body (the
  // narrow phase visits these only, not every contact triangle of its range).
  std::vector<PerThread<ActiveTarget>> part_targets_;
  std::vector<double> part_share_;                      // fraction of the candidates for each part, sum 1
  std::vector<double> part_seconds_;                    // narrow-phase time of each part since prepare_parts
  std::vector<double> part_scatter_seconds_;            // time of each part adding its forces since then
  std::map<int, std::vector<double>> shares_by_parts_;  // the last split for each part count
  static constexpr std::uint64_t resplit_every = 4096;  // evaluations between checks of the split
  std::vector<double> target_part_shares() const;
  std::vector<double> part_candidates_;  // candidates of each part at prepare_parts
  std::uint64_t part_steps_ = 0;         // evaluations since prepare_parts
  bool fixed_shares_ = false;            // set_part_shares
  void prepare_parts(int parts);
  // Parts by the nodes' threads: the targets in runs of one thread (the thread of a target's first
  // node; runs shorter than min_thread_run targets join the run before), each run a part, the
  // parts numbered so that part k falls to thread k % threads in the ordered loop (empty parts
  // between where needed). Each thread then computes the contacts of the targets in its slab,
  // which read and load mostly its own nodes; the parts' forces still join in target order.
  void prepare_parts_by_threads();
  void setup_parts();  // the parts' lists for part_begin_
  static constexpr Index min_thread_run = 32;
  std::vector<std::uint8_t> node_thread_;  // set_node_threads
  int node_threads_ = 0;
  bool parts_by_threads_ = false;
  void update_part_shares();
  std::vector<std::uint8_t> body_kind_;  // per body
  // Friction history of the last evaluation: one entry per (target point, contactor body) in
  // contact, in target order (the entries of one target together, as written: contactor body by
  // body, point by point), at most history_slots per point. Compact, so that the narrow phase
  // reads it in order instead of one cache line per active point scattered over every target point
  // of the model. Each thread writes its own list (history_new_), joined in thread order, i.e.
  // target order, at the end of the evaluation.
  std::vector<History> history_;
  std::vector<History> history_next_;             // joined in part order while the parts run
  std::vector<PerThread<History>> history_new_;   // per thread
  std::size_t point_count_ = 0;                   // target points of the model
  std::vector<PerThread<ContactPoint>> records_;  // per thread, in target order
  std::vector<PerThread<double>> work_;           // per record: the early half of its frictional work (J)
  std::vector<PerThread<double>> late_work_;      // per record of the last evaluation: the late half (J)
  double potential_ = 0.0, dissipated_ = 0.0;
  std::uint64_t evaluations_ = 0, rebuilds_ = 0, history_overflows_ = 0;
  bool built_ = false;
  double last_dt_ = 0.0;
  bool restored_ = false;          // the next evaluation follows a restore
  double restored_pending_ = 0.0;  // late half of the frictional work of the step before the restore
  void build_adjacency();
  // Largest lambda_min of each of the npoints target points over the candidates from
  // adjacency_[begin] on that belong to its body, and which contactor gives it (best 0: inside
  // none); `any` is set if a point is inside. Returns the end of that body's candidates (at most
  // end). deepest_containing3: the same
  // for the common case of 3 points, vectorised.
  // best_c: the slot of the contactor's frame in `frames` (the part's list). Candidates whose gap
  // exceeds `limit` are skipped.
  Index deepest_containing(const Frame* frames, const double* px, const double* py, int npoints, Index begin,
                           Index end, double limit, double* best, Index* best_c, bool& any) const;
  Index deepest_containing3(const Frame* frames, const double* px, const double* py, Index begin, Index end,
                            double limit, double* best, Index* best_c, bool& any) const;
  // Lower bound on the distance of the npoints points from each of the candidates [begin, end),
  // none of which holds one of them (m); limit as in deepest_containing.
  double candidate_distance(const Frame* frames, const double* px, const double* py, int npoints, Index begin,
                            Index end, double limit) const;
  // The gap of the role (see Candidate), or -1 if no target point came within the skin.
  float role_gap(Index target, Index contactor) const;
};

}  // namespace gouge
