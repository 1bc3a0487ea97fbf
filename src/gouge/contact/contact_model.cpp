#include "gouge/contact/contact_model.hpp"

#include <omp.h>
#if defined(__AVX__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <map>

#include "gouge/contact/contact_law.hpp"
#include "gouge/contact/proximity.hpp"
#include "gouge/core/error.hpp"
#include "gouge/solver/state.hpp"

namespace gouge {

namespace {

// Four doubles and four masks (GCC/Clang vector extension; AVX2 with -march=x86-64-v3).
using v4d = double __attribute__((vector_size(32)));
using v4l = long long __attribute__((vector_size(32)));

// Lane by lane the correctly rounded square root, as std::sqrt.
v4d sqrt4(v4d v) {
#if defined(__AVX__)
  return std::bit_cast<v4d>(_mm256_sqrt_pd(std::bit_cast<__m256d>(v)));
#else
  return v4d{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

// The largest float not above v (the gaps and wakes are stored as floats and must not exceed
// the distances they stand for).
float float_below(double v) {
  const float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -INFINITY) : f;
}

// The wake pass of the narrow phase (ContactModel::evaluate_checked), over every target with
// candidates of a part, without branches: which targets are asleep follows no pattern. A target
// is asleep while 2 travel_ is below its wake, or, where its candidates are all of one body
// (wake_body), while the sum of its body's and that body's travels is below wake_own; awake but
// with every candidate too far to touch (its smallest gap above B(its body) + bmax), it is
// skipped and its wakes reset to -inf, so that it is tested again at the next step. Writes the
// indices of the others to `awake` and returns their number. The wakes are floats rounded down
// (a target may wake early); a travel that is not a number wakes it.
// Not inlined: in its own function the loop keeps its values in registers.
template <class Target>
__attribute__((noinline)) std::size_t wake_pass(const Target* targets, std::size_t n, const Index* wake_body,
                                                float* wake, float* wake_own, const double* body_travel,
                                                const double* body_moved, double travel2, double extra,
                                                double bmax, bool wake_all, Index* awake) {
  constexpr Index several_bodies = ~Index{0};            // = ContactModel::several_bodies
  constexpr std::uint32_t minus_infinity = 0xff800000u;  // the bits of -inf (float)
  const std::uint32_t may_sleep = wake_all ? 0u : ~0u;
  std::size_t na = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const Index c = wake_body[j];
    const Index body = targets[j].body;
    // Masks instead of conditions (all bits set or none), so that no branch is taken at random.
    const std::uint32_t one_body = c != several_bodies ? ~0u : 0u;
    const Index other = (c & one_body) | (body & ~one_body);  // a valid index in both cases
    const double own = body_travel[body] + body_travel[other];
    const std::uint32_t by_all = travel2 < static_cast<double>(wake[j]) ? ~0u : 0u;
    const std::uint32_t by_own = own < static_cast<double>(wake_own[j]) ? one_body : 0u;
    const std::uint32_t asleep = (by_all | by_own) & may_sleep;
    const std::uint32_t far =
        static_cast<double>(targets[j].gap) > body_moved[body] + extra + bmax ? ~0u : 0u;
    const std::uint32_t reset = far & ~asleep;
    wake[j] =
        std::bit_cast<float>((std::bit_cast<std::uint32_t>(wake[j]) & ~reset) | (minus_infinity & reset));
    wake_own[j] =
        std::bit_cast<float>((std::bit_cast<std::uint32_t>(wake_own[j]) & ~reset) | (minus_infinity & reset));
    awake[na] = static_cast<Index>(j);
    na += ~(asleep | far) & 1u;
  }
  return na;
}

constexpr int max_points_per_triangle = 3 * 16;  // = ContactModel::max_target_points
// Loops shorter than this run on one thread (a parallel region costs more than they do).
constexpr Index parallel_threshold = 2048;

}  // namespace

ContactModel::ContactModel(const Mesh& mesh, double thickness, const ContactParams& params)
    : thickness_(thickness), params_(params) {
  params_.validate();
  if (!(thickness > 0.0) || !std::isfinite(thickness))
    fail("contact: thickness = {} m: must be > 0", thickness);
  ct_ = build_contact_triangles(mesh);
  skin_ = params_.skin;
  if (skin_ == 0.0) {
    double length = 0.0;
    for (const BoundaryEdge& e : mesh.boundary_edges)
      length += norm(mesh.reference(e.b) - mesh.reference(e.a));
    base_skin_ =
        mesh.boundary_edges.empty() ? 0.0 : 0.1 * length / static_cast<double>(mesh.boundary_edges.size());
    skin_ = base_skin_;
    adaptive_skin_ = base_skin_ > 0.0;
  }
  body_kind_.resize(mesh.bodies.size());
  for (std::size_t b = 0; b < mesh.bodies.size(); ++b)
    body_kind_[b] = static_cast<std::uint8_t>(mesh.bodies[b].kind);
  point_count_ = static_cast<std::size_t>(ct_.boundary_edge_count()) * params_.points_per_edge;
  contact_slot_.assign(mesh.node_count(), 0);
  for (Index k = 0; k < ct_.contact_nodes.size(); ++k) contact_slot_[ct_.contact_nodes[k]] = k;
  // The contact nodes ascend, and each body's nodes are contiguous: each body's contact nodes are
  // one range of slots.
  body_slot_begin_.assign(mesh.bodies.size() + 1, 0);
  for (Index v : ct_.contact_nodes) ++body_slot_begin_[mesh.node_body[v] + 1];
  for (std::size_t b = 0; b < mesh.bodies.size(); ++b) body_slot_begin_[b + 1] += body_slot_begin_[b];
  for (Index k = 0; k < ct_.contact_nodes.size(); ++k) {
    const Index b = mesh.node_body[ct_.contact_nodes[k]];
    if (k < body_slot_begin_[b] || k >= body_slot_begin_[b + 1])
      fail("contact: the nodes of body {} are not contiguous", b);
  }
  body_moved_.assign(mesh.bodies.size(), 0.0);
  body_node_begin_.assign(mesh.bodies.size(), 0);
  body_node_end_.assign(mesh.bodies.size(), 0);
  for (std::size_t b = 0; b < mesh.bodies.size(); ++b) {
    if (body_slot_begin_[b + 1] == body_slot_begin_[b]) continue;
    body_node_begin_[b] = mesh.bodies[b].node_begin;
    body_node_end_[b] = mesh.bodies[b].node_end;
  }
  for (int k = 0; k < params_.points_per_edge; ++k)
    point_s_[k] = target_point_parameter(k, params_.points_per_edge);
  static_assert(max_points_per_triangle == max_target_points);
  for (int p = 0; p < max_target_points; ++p) {
    point_edge_[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(p / params_.points_per_edge);
    point_param_[static_cast<std::size_t>(p)] =
        point_s_[static_cast<std::size_t>(p % params_.points_per_edge)];
  }
}

void ContactModel::set_friction(BodyKind a, BodyKind b, double mu) {
  ContactParams p = params_;
  p.set_friction(a, b, mu);
  p.validate();
  params_ = p;
}

std::size_t ContactModel::active_point_count() const {
  std::size_t n = 0;
  for (const auto& r : records_) n += r.size();
  return n;
}

void ContactModel::measure_body_moves(const double* x, const double* y) {
  const Index n = static_cast<Index>(ct_.contact_nodes.size());
  const Index bodies = static_cast<Index>(body_moved_.size());
  const Index* nodes = ct_.contact_nodes.data();
  const Index* first = body_slot_begin_.data();
  const double* xb = x_build_.data();
  const double* yb = y_build_.data();
  double* moved = body_moved_.data();
  // Body by body (dynamic: a plate has thousands of contact nodes, a grain a dozen).
#pragma omp parallel for schedule(dynamic, 16) if (n > parallel_threshold)
  for (Index b = 0; b < bodies; ++b) {
    double w = 0.0;
    for (Index k = first[b]; k < first[b + 1]; ++k) {
      const double dx = x[nodes[k]] - xb[k], dy = y[nodes[k]] - yb[k];
      w = std::max(w, dx * dx + dy * dy);
    }
    moved[b] = std::sqrt(w);
  }
}

void ContactModel::check_skin(const double* x, const double* y, bool use_bound) {
  // The pairs stay complete while no two bodies' contact nodes have closed in by more than the
  // skin: while the largest move of one body's nodes since the build plus the largest of any other
  // body's stays within it (broad_phase.hpp, proximity.hpp). One body moving fast (a ringing plate
  // edge) then does not force rebuilds while the others stay still.
  // The bound: every node has moved at most body_moved_ + (moved_ - moved_at_check_), so the two
  // largest moves are at most first_at_check_ + second_at_check_ + 2 (moved_ - moved_at_check_).
  // Skipped only with a margin far above the rounding of the positions' updates since the last
  // check (about 1e-17 m per step), so that the bound cannot mask a move the check would see.
  // Also read when the bound has grown by more than skin/8 since the last reading, so that the
  // bodies' moves stay close to the truth for the gap test of the narrow phase.
  const double growth = moved_ - moved_at_check_;
  if (built_ && use_bound && first_at_check_ + second_at_check_ + 2.0 * growth <= skin_ * (1.0 - 1e-6) &&
      growth <= 0.125 * skin_)
    return;
  ++skin_checks_;
  double first = INFINITY, second = INFINITY;
  if (built_) {
    measure_body_moves(x, y);
    // The two largest moves of different bodies (NaN positions compare false: a rebuild, which fails).
    first = second = 0.0;
    for (double m : body_moved_) {
      if (!(m <= first)) {
        second = first;
        first = m;
      } else if (!(m <= second)) {
        second = m;
      }
    }
  }
  if (!(first + second <= skin_)) {
    rebuild(x, y);
    first = second = 0.0;
    std::fill(body_moved_.begin(), body_moved_.end(), 0.0);
  }
  moved_ = moved_at_check_ = first;
  first_at_check_ = first;
  second_at_check_ = second;
}

void ContactModel::adapt_skin() {
  // The automatic skin follows the rebuilds it causes: rebuilds that come in quick succession (a
  // node ringing with an amplitude near half the skin rebuilds the pairs every few dozen steps)
  // widen it for the next build, a long quiet spell narrows it again. The skin only decides how
  // many candidates are kept, never which contacts are found, so the forces do not depend on it;
  // it depends on the evaluation count alone, so a run is reproducible, and it is checkpointed.
  if (!adaptive_skin_ || !built_) return;
  const std::uint64_t interval = evaluations_ - last_rebuild_;
  if (interval < skin_short_interval) {
    skin_ = std::min(skin_ * skin_factor, skin_widest * base_skin_);
  } else if (interval > skin_long_interval) {
    skin_ = std::max(skin_ / skin_factor, base_skin_);
  }
}

void ContactModel::rebuild(const double* x, const double* y) {
  adapt_skin();
  last_rebuild_ = evaluations_;
  broad_.find_pairs(ct_, x, y, skin_, pairs_);
  const std::size_t m = ct_.contact_nodes.size();
  x_build_.resize(m);
  y_build_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    x_build_[k] = x[ct_.contact_nodes[k]];
    y_build_[k] = y[ct_.contact_nodes[k]];
  }
  build_adjacency();
  built_ = true;
  ++rebuilds_;
}

float ContactModel::role_gap(Index target, Index contactor) const {
  // Positions at the last build (x_build_, y_build_ by contact-node slot).
  auto at = [&](Index node) {
    const Index k = contact_slot_[node];
    return Vec2{x_build_[k], y_build_[k]};
  };
  const Tri3& c = ct_.nodes[contactor];
  const std::array<Vec2, 3> tri{at(c[0]), at(c[1]), at(c[2])};
  const double x0 = std::min({tri[0].x, tri[1].x, tri[2].x}) - skin_,
               x1 = std::max({tri[0].x, tri[1].x, tri[2].x}) + skin_;
  const double y0 = std::min({tri[0].y, tri[1].y, tri[2].y}) - skin_,
               y1 = std::max({tri[0].y, tri[1].y, tri[2].y}) + skin_;
  const double reach = skin_ * skin_;
  double nearest = INFINITY;  // smallest squared distance of a target point within the skin
  for (Index e = ct_.edge_begin[target]; e < ct_.edge_begin[target + 1]; ++e) {
    const Vec2 a = at(ct_.edge_nodes[e][0]), b = at(ct_.edge_nodes[e][1]);
    // Quick rejection by the bounding box of the triangle grown by the skin.
    if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 ||
        std::min(a.y, b.y) > y1) {
      continue;
    }
    // Each target point (not the whole edge: the edge's ends carry no points).
    for (int k = 0; k < params_.points_per_edge; ++k) {
      const double s = point_s_[static_cast<std::size_t>(k)];
      const Vec2 p{(1.0 - s) * a.x + s * b.x, (1.0 - s) * a.y + s * b.y};
      if (p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1) continue;
      const double d2 = point_triangle_distance2(p, tri);
      if (d2 < reach) nearest = std::min(nearest, d2);
    }
  }
  if (!(nearest < reach)) return -1.0f;
  // Rounded down, so that the gap never exceeds the distance.
  return float_below(std::sqrt(nearest));
}

void ContactModel::build_adjacency() {
  // Keep the roles with a target point that came within the skin of the contactor triangle at the
  // build: only those can give a contact before the next build (proximity.hpp). Filtering by the
  // points rather than their whole edge keeps about 30 % fewer roles in dense packings.
  const Index n = ct_.size();
  const std::size_t m = pairs_.size();
  role_gaps_.resize(2 * m);
#pragma omp parallel for schedule(static) if (m > parallel_threshold)
  for (std::size_t k = 0; k < m; ++k) {
    const CandidatePair& p = pairs_[k];
    role_gaps_[2 * k] = role_gap(p.first, p.second);
    role_gaps_[2 * k + 1] = role_gap(p.second, p.first);
  }
  adjacency_begin_.assign(n + 1, 0);
  for (std::size_t k = 0; k < m; ++k) {
    if (role_gaps_[2 * k] >= 0.0f) ++adjacency_begin_[pairs_[k].first + 1];
    if (role_gaps_[2 * k + 1] >= 0.0f) ++adjacency_begin_[pairs_[k].second + 1];
  }
  for (Index i = 0; i < n; ++i) adjacency_begin_[i + 1] += adjacency_begin_[i];
  adjacency_.resize(adjacency_begin_[n]);
  std::vector<Index> fill(adjacency_begin_.begin(), adjacency_begin_.end() - 1);
  for (std::size_t k = 0; k < m; ++k) {
    const CandidatePair& p = pairs_[k];
    if (role_gaps_[2 * k] >= 0.0f)
      adjacency_[fill[p.first]++] = {p.second, ct_.body[p.second], 0, role_gaps_[2 * k]};
    if (role_gaps_[2 * k + 1] >= 0.0f)
      adjacency_[fill[p.second]++] = {p.first, ct_.body[p.first], 0, role_gaps_[2 * k + 1]};
  }
  target_gap_.assign(n, INFINITY);
#pragma omp parallel for schedule(dynamic, 256) if (n > parallel_threshold)
  for (Index i = 0; i < n; ++i) {
    std::sort(adjacency_.begin() + adjacency_begin_[i], adjacency_.begin() + adjacency_begin_[i + 1],
              [](const Candidate& u, const Candidate& v) {
                return u.body != v.body ? u.body < v.body : u.triangle < v.triangle;
              });
    for (Index h = adjacency_begin_[i]; h < adjacency_begin_[i + 1]; ++h)
      target_gap_[i] = std::min(target_gap_[i], adjacency_[h].gap);
  }
  parts_ = 0;  // the parts and their frame slots follow the new candidates (prepare_parts)
}

void ContactModel::set_part_shares(std::vector<double> shares) {
  double sum = 0.0;
  for (double share : shares) {
    if (!(share > 0.0) || !std::isfinite(share)) fail("contact: part share {} must be > 0", share);
    sum += share;
  }
  for (double& share : shares) share /= sum;
  fixed_shares_ = !shares.empty();
  part_share_ = std::move(shares);
  parts_ = 0;  // split again at the next evaluation
}

std::vector<double> chain_part_shares(std::span<const double> narrow_seconds,
                                      std::span<const double> add_seconds,
                                      std::span<const double> candidates) {
  // Part k's narrow phase ends as part k - 1 has added its forces, so that no part waits and the
  // last finishes first: with c_k and d_k the seconds per candidate of part k's narrow phase and
  // of its adding, x_k its candidates and F_k the time part k has added its forces by,
  // c_k x_k = F_{k-1} and F_k = F_{k-1} + d_k x_k = F_{k-1} (1 + d_k / c_k); so x_k is
  // proportional to F_{k-1} / c_k (F_{-1} = 1), equal narrow times when adding costs nothing.
  const std::size_t np = candidates.size();
  if (np == 0 || narrow_seconds.size() != np || add_seconds.size() != np) return {};
  std::vector<double> x(np, 0.0);
  double f = 1.0, sum = 0.0;
  for (std::size_t k = 0; k < np; ++k) {
    if (!(narrow_seconds[k] > 0.0) || !(candidates[k] > 0.0) || !(add_seconds[k] >= 0.0) ||
        !std::isfinite(narrow_seconds[k]) || !std::isfinite(add_seconds[k]))
      return {};
    x[k] = f * candidates[k] / narrow_seconds[k];
    f *= 1.0 + add_seconds[k] / narrow_seconds[k];
    sum += x[k];
  }
  for (double& v : x) v /= sum;
  return x;
}

std::vector<double> ContactModel::target_part_shares() const {
  if (part_steps_ < 64) return {};  // too few evaluations since the split for a timing that means anything
  return chain_part_shares(part_seconds_, part_scatter_seconds_, part_candidates_);
}

void ContactModel::update_part_shares() {
  const std::size_t np = static_cast<std::size_t>(parts_);
  if (fixed_shares_ && part_share_.size() == np) return;
  if (part_share_.size() != np) {
    // Back to a thread count used before: its last split.
    const auto known = shares_by_parts_.find(parts_);
    if (known != shares_by_parts_.end()) {
      part_share_ = known->second;
    } else {
      part_share_.assign(np, 1.0 / static_cast<double>(np));
    }
    return;
  }
  const std::vector<double> target = target_part_shares();
  if (target.empty()) return;
  const double equal = 1.0 / static_cast<double>(np);
  double total = 0.0;
  for (std::size_t k = 0; k < np; ++k) {
    const double share = 0.25 * part_share_[k] + 0.75 * target[k];
    part_share_[k] = std::clamp(share, 0.5 * equal, 2.0 * equal);
    total += part_share_[k];
  }
  for (double& share : part_share_) share /= total;
  shares_by_parts_[parts_] = part_share_;
}

void ContactModel::set_node_threads(std::span<const std::uint8_t> node_thread, int threads) {
  if (!node_thread.empty() && node_thread.size() != contact_slot_.size())
    fail("contact: a thread for {} nodes, the mesh has {}", node_thread.size(), contact_slot_.size());
  node_thread_.assign(node_thread.begin(), node_thread.end());
  node_threads_ = node_thread.empty() ? 0 : threads;
  parts_ = 0;  // split again at the next evaluation
}

void ContactModel::prepare_parts(int parts) {
  const std::size_t np = static_cast<std::size_t>(parts);
  parts_ = parts;
  parts_by_threads_ = false;
  update_part_shares();
  part_begin_.resize(np + 1);
  for (int k = 0; k <= parts; ++k) part_begin_[static_cast<std::size_t>(k)] = candidate_split(k, parts);
  setup_parts();
}

void ContactModel::prepare_parts_by_threads() {
  const Index n = ct_.size();
  const int threads = node_threads_;
  // Runs of targets of one thread, the short ones joined to the run before.
  std::vector<std::pair<Index, std::uint8_t>> runs;  // (first target, thread)
  for (Index t = 0; t < n;) {
    const std::uint8_t owner = node_thread_[ct_.nodes[t][0]];
    Index end = t + 1;
    while (end < n && node_thread_[ct_.nodes[end][0]] == owner) ++end;
    if (runs.empty() || (end - t >= min_thread_run && runs.back().second != owner))
      runs.push_back({t, owner});
    t = end;
  }
  part_begin_.assign(1, 0);
  int part = 0;  // the part of the current run: thread part % threads
  for (const auto& [first, owner] : runs) {
    while (part % threads != owner) {
      ++part;
      part_begin_.push_back(first);
    }
  }
  part_begin_.push_back(n);
  parts_ = part + 1;
  parts_by_threads_ = true;
  setup_parts();
}

void ContactModel::setup_parts() {
  const Index n = ct_.size();
  const std::size_t np = static_cast<std::size_t>(parts_);
  const int parts = parts_;
  part_seconds_.assign(np, 0.0);
  part_scatter_seconds_.assign(np, 0.0);
  part_candidates_.resize(np);
  for (std::size_t k = 0; k < np; ++k)
    part_candidates_[k] =
        static_cast<double>(adjacency_begin_[part_begin_[k + 1]] - adjacency_begin_[part_begin_[k]]);
  part_steps_ = 0;
  reset_travel();  // every target awake (wake -inf)
  part_contactors_.resize(static_cast<std::size_t>(parts));
  part_frames_.resize(static_cast<std::size_t>(parts));
  part_awake_.resize(static_cast<std::size_t>(parts));
  part_wake_.resize(static_cast<std::size_t>(parts));
  part_wake_own_.resize(static_cast<std::size_t>(parts));
  part_wake_body_.resize(static_cast<std::size_t>(parts));
  part_needed_.resize(static_cast<std::size_t>(parts));
  part_list_.resize(static_cast<std::size_t>(parts));
  part_targets_.resize(static_cast<std::size_t>(parts));
  // Each part's distinct contactors, in the order its candidates first name them (the order its
  // narrow phase reads them), and each candidate's slot in that list.
  std::vector<Index> slot_of(n, 0);
  std::vector<int> seen_in(n, -1);
  for (int k = 0; k < parts; ++k) {
    std::vector<Index>& list = part_contactors_[static_cast<std::size_t>(k)];
    list.clear();
    const Index h0 = adjacency_begin_[part_begin_[static_cast<std::size_t>(k)]];
    const Index h1 = adjacency_begin_[part_begin_[static_cast<std::size_t>(k) + 1]];
    for (Index h = h0; h < h1; ++h) {
      const Index c = adjacency_[h].triangle;
      if (seen_in[c] != k) {
        seen_in[c] = k;
        slot_of[c] = static_cast<Index>(list.size());
        list.push_back(c);
      }
      adjacency_[h].slot = slot_of[c];
    }
    part_frames_[static_cast<std::size_t>(k)].resize(list.size());
    std::vector<ActiveTarget>& targets = part_targets_[static_cast<std::size_t>(k)];
    targets.clear();
    for (Index t = part_begin_[static_cast<std::size_t>(k)]; t < part_begin_[static_cast<std::size_t>(k) + 1];
         ++t) {
      const Index first_candidate = adjacency_begin_[t], end_candidate = adjacency_begin_[t + 1];
      if (first_candidate == end_candidate) continue;
      // The candidates are sorted by body: all of one body if the first and last are.
      const Index c0 = adjacency_[first_candidate].body, c1 = adjacency_[end_candidate - 1].body;
      targets.push_back({t, ct_.body[t], target_gap_[t], ct_.edge_begin[t], first_candidate, end_candidate,
                         c0 == c1 ? c0 : several_bodies,
                         static_cast<std::uint8_t>(ct_.edge_begin[t + 1] - ct_.edge_begin[t]),
                         body_kind_[ct_.body[t]]});
    }
    part_wake_[static_cast<std::size_t>(k)].assign(targets.size(), -INFINITY);
    part_wake_own_[static_cast<std::size_t>(k)].assign(targets.size(), -INFINITY);
    part_wake_body_[static_cast<std::size_t>(k)].assign(targets.size(), several_bodies);
  }
}

void ContactModel::add_forces(const State& state, const NodeView& view, double dt) {
  const bool chained = bound_step_ == state.step && bound_x_ == view.x;
  // Without the bound on the moves since the last evaluation, no target may stay asleep.
  if (!chained || !std::isfinite(travel_)) {
    wake_all_ = true;
    reset_travel();
  }
  check_skin(view.x, view.y, chained);
  bound_step_ = state.step;
  bound_x_ = view.x;
  evaluate_checked(view, dt);
}

void ContactModel::after_update(const State& state, const StepMoves& moves) {
  if (bound_step_ != no_bound && state.step == bound_step_ + 1 && state.x.data() == bound_x_) {
    const double max_move = moves.max_move;
    moved_ += max_move;
    travel_ += max_move * (1.0 + 1e-12) + travel_margin;
    // Each body's, from the largest speeds of the blocks of nodes it shares (a little larger than
    // its own), or the largest move of all where the Stepper gives no blocks. A velocity that is
    // not finite makes travel_ infinite: every target wakes at the next step.
    const Index bodies = static_cast<Index>(body_travel_.size());
    double* travel = body_travel_.data();
    if (moves.block_speed2 != nullptr && moves.block > 0) {
      const double* block = moves.block_speed2;
      const std::size_t size = moves.block;
      const double dt = moves.dt;
      for (Index b = 0; b < bodies; ++b) {
        if (body_node_end_[b] == body_node_begin_[b]) continue;  // no contact nodes
        double w = 0.0;
        for (std::size_t k = body_node_begin_[b] / size; k <= (body_node_end_[b] - 1) / size; ++k)
          w = std::max(w, block[k]);
        travel[b] += dt * std::sqrt(w) * (1.0 + 1e-12) + travel_margin;
      }
    } else {
      for (Index b = 0; b < bodies; ++b) travel[b] += max_move * (1.0 + 1e-12) + travel_margin;
    }
    bound_step_ = state.step;
  } else {
    bound_step_ = no_bound;
  }
}

void ContactModel::reset_travel() {
  travel_ = 0.0;
  body_travel_.assign(body_moved_.size(), 0.0);
}

void ContactModel::evaluate(const NodeView& view, double dt) {
  wake_all_ = true;
  reset_travel();
  check_skin(view.x, view.y, false);
  bound_step_ = no_bound;
  evaluate_checked(view, dt);
}

void ContactModel::evaluate_checked(const NodeView& view, double dt) {
  const double* x = view.x;
  const double* y = view.y;
  ++evaluations_;

  // The targets in contiguous parts, one per thread (prepare_parts).
  const Index n = ct_.size();
  if (node_threads_ > 1 && node_threads_ == omp_get_max_threads() && n > parallel_threshold / 4) {
    if (parts_ == 0 || !parts_by_threads_) prepare_parts_by_threads();
  } else {
    const int wanted = n > parallel_threshold / 4 ? omp_get_max_threads() : 1;
    if (wanted != parts_ || parts_by_threads_) prepare_parts(wanted);
  }
  const int parts = parts_;

  // Frictional work, by the trapezoidal rule of the Stepper's ledger: step m's tangential forces do
  // work f^m . (v^{m-1/2} + v^{m+1/2}) dt / 2. The half with v^{m+1/2} is only known now (these
  // are the velocities of this call), so it is added here, half a step late.
  double dissipated = 0.0;
  if (restored_) {
    dissipated = restored_pending_;
    restored_ = false;
    for (auto& r : records_) r.clear();
  } else if (records_.size() != static_cast<std::size_t>(parts)) {
    // The last evaluation had another number of parts (or none): its records' halves here, in order.
    for (const auto& buffer : records_) {
      for (const ContactPoint& p : buffer) dissipated += tangential_dissipation(p, view, dt);
    }
    for (auto& r : records_) r.clear();
  }
  // Otherwise each part computes the late halves of its own last records (random reads of the
  // velocities) before it overwrites them; they are summed in order below.
  last_dt_ = dt;

  // Targets in parallel, each part (a thread) a contiguous range of them, into its own buffers; the
  // ranges hold equal numbers of candidates (the narrow phase's work), not of targets, whose
  // candidates are spread unevenly (grains first, then plates, foams, bars). Contiguous ranges in
  // part order keep the buffers, and so the scatter below, in target order for any thread count.
  // Each part first books the late halves of its last records' work, then computes the frames of
  // its contactors, then runs its narrow phase.
  const std::size_t np = static_cast<std::size_t>(parts);
  records_.resize(np);
  history_new_.resize(np);
  work_.resize(np);
  late_work_.resize(np);
  std::uint64_t overflows = 0;
  const Index ppe = static_cast<Index>(params_.points_per_edge);
  // The gap test (Candidate::gap): every contact node of body b has moved at most
  // B(b) = body_moved_[b] + extra since the build, and no node more than bmax.
  const double extra = moved_ - moved_at_check_ + 1e-9 * skin_;  // margin far above the rounding
  const double bmax = moved_at_check_ + extra;
  const double* body_moved = body_moved_.data();
  double* fx = view.fx;
  double* fy = view.fy;
  double potential = 0.0;
  history_next_.clear();
  const bool timed = parts > 1;
  const bool wake_all = wake_all_;
  const double travel = travel_;
  const double* body_travel = body_travel_.data();
  // A target asleep until the travels' sum has grown by d, less a margin far above the rounding of
  // d and of the sums.
  const double wake_margin = 2e-9 * skin_;
  std::uint64_t visits = 0;
  // Each part's results (forces on the nodes, potential, late work, history) are added in part
  // order, in an ordered block as soon as the part is done and the one before it has added its
  // own: the first parts' scatter overlaps the last ones' narrow phase, and the sums are those of
  // one pass in target order.
#pragma omp parallel reduction(+ : overflows, visits) if (parts > 1)
  {
#pragma omp for ordered schedule(static, 1)
    for (int part = 0; part < parts; ++part) {
      using clock = std::chrono::steady_clock;
      const clock::time_point start = timed ? clock::now() : clock::time_point{};
      const std::size_t k = static_cast<std::size_t>(part);
      std::vector<ContactPoint>& out = records_[k];
      std::vector<History>& history_out = history_new_[k];
      std::vector<double>& work = work_[k];
      std::vector<double>& late = late_work_[k];
      late.clear();
      for (const ContactPoint& p : out) late.push_back(tangential_dissipation(p, view, dt));
      out.clear();
      history_out.clear();
      work.clear();
      // The targets awake, and the contactors whose frames their candidates need: those that pass
      // the gap test of deepest_containing.
      const std::vector<Index>& contactors = part_contactors_[k];
      std::vector<ActiveTarget>& targets = part_targets_[k];
      std::vector<Index>& awake = part_awake_[k];
      std::vector<std::uint8_t>& needed = part_needed_[k];
      float* wake = part_wake_[k].data();
      float* wake_own = part_wake_own_[k].data();
      Index* wake_body = part_wake_body_[k].data();
      const std::size_t nt = targets.size();
      awake.resize(nt);
      const double travel2 = 2.0 * travel;
      const std::size_t na = wake_pass(targets.data(), nt, wake_body, wake, wake_own, body_travel, body_moved,
                                       travel2, extra, bmax, wake_all, awake.data());
      awake.resize(na);
      // The contactors whose frames their candidates need, in the order first needed (a pass with no
      // branch taken at random), then their frames of this configuration.
      needed.assign(contactors.size(), 0);
      std::vector<Index>& list = part_list_[k];
      list.resize(contactors.size());
      std::size_t nf = 0;
      for (std::size_t q = 0; q < na; ++q) {
        const ActiveTarget& target = targets[awake[q]];
        const double limit = body_moved[target.body] + 2.0 * extra;
        for (Index h = target.adjacency_begin; h < target.adjacency_end; ++h) {
          const Candidate& cand = adjacency_[h];
          const bool use = !(cand.gap > limit + body_moved[cand.body]);
          list[nf] = cand.slot;
          nf += static_cast<std::size_t>(use & (needed[cand.slot] == 0));
          needed[cand.slot] |= static_cast<std::uint8_t>(use);
        }
      }
      Frame* frames = part_frames_[k].data();
      for (std::size_t m = 0; m < nf; ++m) {
        const Index q = list[m];
        const Index i = contactors[q];
        const Tri3& t = ct_.nodes[i];
        const double x0 = x[t[0]], y0 = y[t[0]];
        const double g11 = x[t[1]] - x0, g12 = x[t[2]] - x0;
        const double g21 = y[t[1]] - y0, g22 = y[t[2]] - y0;
        const double inv = 1.0 / (g11 * g22 - g12 * g21);
        frames[q] = {x0, y0, g22 * inv, -g12 * inv, -g21 * inv, g11 * inv, t, i};
      }
      const Index first = part_begin_[k];
      // The last evaluation's entries of this range start at its first target's first point.
      const Index first_point = ct_.edge_begin[first] * ppe;
      const History* old_end = history_.data() + history_.size();
      const History* old = std::partition_point(static_cast<const History*>(history_.data()), old_end,
                                                [&](const History& h) { return h.point < first_point; });
      // The frames were just computed, in the order the targets first need them: no prefetch of
      // them ahead (a prefetch of the frames of the targets 24 ahead gained nothing since then).
      // The targets awake (the others have no contacts: their history entries, if any, are
      // dropped, as the next target's call steps past them).
      Batch batch;
      for (std::size_t j = 0; j < awake.size(); ++j) {
        const ActiveTarget& target = targets[awake[j]];
        ++visits;
        const double d = evaluate_target(target, frames, view, dt, extra, old, old_end, batch, out, work,
                                         history_out, overflows);
        const Index c = target.candidate_body;
        const double reach = d * (1.0 - 1e-9) - wake_margin;
        const bool far = d >= 0.0;
        wake[awake[j]] = far ? float_below(travel2 + reach) : -INFINITY;
        wake_own[awake[j]] = far && c != several_bodies
                                 ? float_below(body_travel[target.body] + body_travel[c] + reach)
                                 : -INFINITY;
        wake_body[awake[j]] = c;
      }
      flush(batch, view, dt, out, work, history_out);
      if (timed) part_seconds_[k] += std::chrono::duration<double>(clock::now() - start).count();
#pragma omp ordered
      {
        const clock::time_point added = timed ? clock::now() : clock::time_point{};
        for (double w : late) dissipated += w;
        for (const ContactPoint& p : out) {
          const double wa = 1.0 - p.s, wb = p.s;
          fx[p.a] += wa * p.force.x;
          fy[p.a] += wa * p.force.y;
          fx[p.b] += wb * p.force.x;
          fy[p.b] += wb * p.force.y;
          for (int i = 0; i < 3; ++i) {
            fx[p.c[i]] -= p.lambda[i] * p.force.x;
            fy[p.c[i]] -= p.lambda[i] * p.force.y;
          }
          potential += p.energy;
        }
        history_next_.insert(history_next_.end(), history_out.begin(), history_out.end());
        if (timed) part_scatter_seconds_[k] += std::chrono::duration<double>(clock::now() - added).count();
      }
    }
  }
  ++part_steps_;
  // Split again between builds where the timings call for another split: after 64 evaluations
  // (the first usable timing), then every resplit_every, when a part's share would change by more
  // than 1 % of the candidates. (Results do not depend on the split.)
  if (parts > 1 && !fixed_shares_ && !parts_by_threads_ &&
      (part_steps_ == 64 || part_steps_ % resplit_every == 0)) {
    const std::vector<double> target = target_part_shares();
    for (std::size_t k = 0; k < target.size() && k < part_share_.size(); ++k) {
      if (std::abs(target[k] - part_share_[k]) > 0.01) {
        parts_ = 0;  // prepare_parts at the next evaluation
        break;
      }
    }
  }
  history_overflows_ += overflows;
  visits_ += visits;
  wake_all_ = false;
  history_.swap(history_next_);
  // The early halves after all the late ones, in target order (the order of the sums before the
  // parts' results were added as they finished).
  for (const auto& work : work_) {
    for (double w : work) dissipated += w;
  }
  potential_ = potential;
  dissipated_ = dissipated;
}

Index ContactModel::candidate_split(int k, int parts) const {
  const Index n = ct_.size();
  if (k <= 0) return 0;
  if (k >= parts) return n;
  // The first target whose candidates begin at or after the share of them all of the parts
  // before k (k/parts without shares).
  const std::uint64_t total = adjacency_begin_[n];
  Index goal = static_cast<Index>(total * static_cast<std::uint64_t>(k) / static_cast<std::uint64_t>(parts));
  if (part_share_.size() == static_cast<std::size_t>(parts)) {
    double before = 0.0;
    for (int j = 0; j < k; ++j) before += part_share_[static_cast<std::size_t>(j)];
    goal = static_cast<Index>(std::min(1.0, before) * static_cast<double>(total));
  }
  const auto it = std::lower_bound(adjacency_begin_.begin(), adjacency_begin_.begin() + n, goal);
  return static_cast<Index>(it - adjacency_begin_.begin());
}

double ContactModel::tangential_dissipation(const ContactPoint& p, const NodeView& view, double dt) {
  // -F_t . (v_target - v_contactor) dt / 2, F_t the tangential part of the force on the point.
  const Vec2 ft = p.friction;
  const double* vx = view.vx;
  const double* vy = view.vy;
  const Vec2 vt{(1.0 - p.s) * vx[p.a] + p.s * vx[p.b], (1.0 - p.s) * vy[p.a] + p.s * vy[p.b]};
  const Vec2 vc{p.lambda[0] * vx[p.c[0]] + p.lambda[1] * vx[p.c[1]] + p.lambda[2] * vx[p.c[2]],
                p.lambda[0] * vy[p.c[0]] + p.lambda[1] * vy[p.c[1]] + p.lambda[2] * vy[p.c[2]]};
  return -0.5 * dt * dot(ft, vt - vc);
}

Index ContactModel::deepest_containing(const Frame* frames, const double* px, const double* py, int npoints,
                                       Index begin, Index end, double limit, double* best, Index* best_c,
                                       bool& any) const {
  double b[max_points_per_triangle];
  Index bc[max_points_per_triangle];
  for (int p = 0; p < npoints; ++p) {
    b[p] = 0.0;
    bc[p] = 0;
  }
  const Index body = adjacency_[begin].body;
  Index h = begin;
  for (; h < end && adjacency_[h].body == body; ++h) {
    if (adjacency_[h].gap > limit) continue;  // too far to touch (its frame may be stale)
    const Index c = adjacency_[h].slot;
    const Frame f = frames[c];
    for (int p = 0; p < npoints; ++p) {
      const double dx = px[p] - f.x0, dy = py[p] - f.y0;
      const double l1 = f.a * dx + f.b * dy;
      const double l2 = f.c * dx + f.d * dy;
      const double l0 = 1.0 - l1 - l2;
      const double lmin = std::min(l0, std::min(l1, l2));
      // Branch-free: almost every test fails.
      const bool deeper = lmin > b[p];
      bc[p] = deeper ? c : bc[p];
      b[p] = deeper ? lmin : b[p];
    }
  }
  for (int p = 0; p < npoints; ++p) {
    best[p] = b[p];
    best_c[p] = bc[p];
    any |= b[p] > 0.0;
  }
  return h;
}

Index ContactModel::deepest_containing3(const Frame* frames, const double* px, const double* py, Index begin,
                                        Index end, double limit, double* best, Index* best_c,
                                        bool& any) const {
  // The three points in the lanes of one 4-wide vector (GCC/Clang vector extension; AVX2 with
  // -march=x86-64-v3); lane 3 repeats point 0 and is ignored.
  const v4d lx = {px[0], px[1], px[2], px[0]}, ly = {py[0], py[1], py[2], py[0]};
  v4d b = {0.0, 0.0, 0.0, 0.0};
  v4l bc = {0, 0, 0, 0};
  const Index body = adjacency_[begin].body;
  Index h = begin;
  for (; h < end && adjacency_[h].body == body; ++h) {
    if (adjacency_[h].gap > limit) continue;  // too far to touch (its frame may be stale)
    const Index c = adjacency_[h].slot;
    const Frame f = frames[c];
    const v4d dx = lx - f.x0, dy = ly - f.y0;
    const v4d l1 = f.a * dx + f.b * dy;
    const v4d l2 = f.c * dx + f.d * dy;
    const v4d l0 = 1.0 - l1 - l2;
    const v4d m12 = l1 < l2 ? l1 : l2;
    const v4d lmin = l0 < m12 ? l0 : m12;
    const v4l deeper = lmin > b;
    const long long cc = c;
    const v4l cv = {cc, cc, cc, cc};
    bc = deeper ? cv : bc;
    b = deeper ? lmin : b;
  }
  for (int p = 0; p < 3; ++p) {
    best[p] = b[p];
    best_c[p] = static_cast<Index>(bc[p]);
    any |= b[p] > 0.0;
  }
  return h;
}

double ContactModel::evaluate_target(const ActiveTarget& target, const Frame* frames, const NodeView& view,
                                     double dt, double extra, const History*& old, const History* old_end,
                                     Batch& batch, std::vector<ContactPoint>& out, std::vector<double>& work,
                                     std::vector<History>& history_out, std::uint64_t& overflows) {
  const double* x = view.x;
  const double* y = view.y;
  const int ppe = params_.points_per_edge;
  const Index t = target.triangle;
  const Index first_edge = target.first_edge;
  const int edges = target.edges;
  const Index point_base = first_edge * static_cast<Index>(ppe);
  const int npoints = edges * ppe;

  // This target's entries of the last evaluation: [old_first, old).
  const Index point_end = point_base + static_cast<Index>(npoints);
  while (old != old_end && old->point < point_base) ++old;
  const History* const old_first = old;
  while (old != old_end && old->point < point_end) ++old;
  const History* const old_last = old;
  std::uint8_t written[max_points_per_triangle] = {};  // entries written per point of this target
  const Index adj_begin = target.adjacency_begin, adj_end = target.adjacency_end;

  // The target points of this triangle, edge by edge.
  double px[max_points_per_triangle], py[max_points_per_triangle];
  if (edges == 1 && ppe == 3) {  // the common case, unrolled
    const auto [a, b] = ct_.edge_nodes[first_edge];
    const double xa = x[a], ya = y[a], xb = x[b], yb = y[b];
    for (int k = 0; k < 3; ++k) {
      const double s = point_s_[static_cast<std::size_t>(k)];
      px[k] = (1.0 - s) * xa + s * xb;
      py[k] = (1.0 - s) * ya + s * yb;
    }
  } else {
    for (int e = 0, p = 0; e < edges; ++e) {
      const auto [a, b] = ct_.edge_nodes[first_edge + static_cast<Index>(e)];
      for (int k = 0; k < ppe; ++k, ++p) {
        const double s = point_s_[static_cast<std::size_t>(k)];
        px[p] = (1.0 - s) * x[a] + s * x[b];
        py[p] = (1.0 - s) * y[a] + s * y[b];
      }
    }
  }
  const BodyKind target_kind = static_cast<BodyKind>(target.kind);
  // Candidates of contactor body b farther than B(target body) + B(b) are skipped (gap test).
  const double limit = body_moved_[target.body] + 2.0 * extra;
  double best[max_points_per_triangle];
  Index best_c[max_points_per_triangle];

  double distance = INFINITY;  // lower bound on the distance from the candidates (no contact)
  bool touched = false;
  for (Index g = adj_begin; g < adj_end;) {
    // One contactor body: candidates [g, h).
    const Index body = adjacency_[g].body;
    const double body_limit = limit + body_moved_[body];
    bool any = false;
    // The common case (one boundary edge with 3 points), vectorised.
    const Index h =
        npoints == 3 ? deepest_containing3(frames, px, py, g, adj_end, body_limit, best, best_c, any)
                     : deepest_containing(frames, px, py, npoints, g, adj_end, body_limit, best, best_c, any);
    if (!any) {
      if (!touched)
        distance = std::min(distance, candidate_distance(frames, px, py, npoints, g, h, body_limit));
      g = h;
      continue;
    }
    g = h;
    touched = true;

    const double mu = params_.friction_between(target_kind, static_cast<BodyKind>(body_kind_[body]));
    const double penalty = params_.penalty_between(target_kind, static_cast<BodyKind>(body_kind_[body]));
    for (int p = 0; p < npoints; ++p) {
      if (!(best[p] > 0.0)) continue;
      const Frame& f = frames[best_c[p]];
      const Index c = f.triangle;
      const Tri3& cn = f.nodes;
      const double dx = px[p] - f.x0, dy = py[p] - f.y0;
      const double l1 = f.a * dx + f.b * dy;
      const double l2 = f.c * dx + f.d * dy;
      const std::array<double, 3> lambda{1.0 - l1 - l2, l1, l2};
      const int i = smallest_coordinate(lambda);
      const int e = point_edge_[static_cast<std::size_t>(p)];
      const auto [a, b] = ct_.edge_nodes[first_edge + static_cast<Index>(e)];
      const int k = batch.n;
      batch.a[k] = a;
      batch.b[k] = b;
      batch.vertex[k] = i;
      batch.t[k] = t;
      batch.c[k] = c;
      batch.cn[k] = cn;
      batch.s[k] = point_param_[static_cast<std::size_t>(p)];
      batch.l0[k] = lambda[0];
      batch.l1[k] = l1;
      batch.l2[k] = l2;
      batch.lmin[k] = lambda[static_cast<std::size_t>(i)];
      batch.det[k] = f.a * f.d - f.b * f.c;
      batch.mu[k] = mu;
      batch.penalty[k] = penalty;

      // Friction history of (point, contactor body). The friction acts along its reference edge:
      // the contacting edge e*, except where e* is an interior edge of the contactor body (within
      // about one penetration depth of a surface node) and the history has a boundary edge, which
      // then stays the reference. Otherwise, where the edge changed, the slip is projected.
      const Index point = point_base + static_cast<Index>(p);
      Index reference = 4 * c + static_cast<Index>(i);
      double slip = 0.0;
      bool keep_old = false, project = false;
      batch.o1[k] = cn[static_cast<std::size_t>((i + 1) % 3)];
      batch.o2[k] = cn[static_cast<std::size_t>((i + 2) % 3)];
      for (const History* o = old_first; o != old_last; ++o) {
        if (o->point != point || o->body != body) continue;  // (point, body) is unique in a list
        slip = o->slip;
        if (o->edge != reference) {
          const Tri3& ot = ct_.nodes[o->edge / 4];
          batch.o1[k] = ot[(o->edge % 4 + 1) % 3];
          batch.o2[k] = ot[(o->edge % 4 + 2) % 3];
          if (!is_boundary_edge(reference) && is_boundary_edge(o->edge)) {
            reference = o->edge;
            keep_old = true;
          } else {
            project = true;  // moved into another element or onto another edge of the same body
          }
        }
        break;
      }
      batch.point[k] = point;
      batch.body[k] = body;
      batch.reference[k] = reference;
      batch.slip[k] = slip;
      batch.keep_old[k] = keep_old ? -1 : 0;
      batch.project[k] = project ? -1 : 0;
      if (written[p] < history_slots) {
        batch.write[k] = true;
        ++written[p];
      } else {
        batch.write[k] = false;
        ++overflows;
      }
      if (++batch.n == Batch::lanes) flush(batch, view, dt, out, work, history_out);
    }
  }
  return touched ? -1.0 : distance;
}

void ContactModel::flush(Batch& q, const NodeView& view, double dt, std::vector<ContactPoint>& out,
                         std::vector<double>& work, std::vector<History>& history_out) const {
  // One contact per lane (GCC/Clang vector extension, as in deepest_containing3), with the
  // arithmetic of the scalar code it stands for, operation by operation; lanes past q.n repeat
  // lane 0 and are ignored.
  const int n = q.n;
  if (n == 0) return;
  for (int k = n; k < Batch::lanes; ++k) {
    q.a[k] = q.a[0];
    q.b[k] = q.b[0];
    q.vertex[k] = q.vertex[0];
    q.o1[k] = q.o1[0];
    q.o2[k] = q.o2[0];
    q.cn[k] = q.cn[0];
    q.s[k] = q.s[0];
    q.l0[k] = q.l0[0];
    q.l1[k] = q.l1[0];
    q.l2[k] = q.l2[0];
    q.lmin[k] = q.lmin[0];
    q.det[k] = q.det[0];
    q.slip[k] = q.slip[0];
    q.mu[k] = q.mu[0];
    q.penalty[k] = q.penalty[0];
    q.keep_old[k] = q.keep_old[0];
    q.project[k] = q.project[0];
  }
  auto load = [](const double* v) { return v4d{v[0], v[1], v[2], v[3]}; };
  auto gather = [](const double* v, const Index* i) { return v4d{v[i[0]], v[i[1]], v[i[2]], v[i[3]]}; };
  auto gather_c = [&](const double* v, int j) {
    return v4d{v[q.cn[0][j]], v[q.cn[1][j]], v[q.cn[2][j]], v[q.cn[3][j]]};
  };
  const double* x = view.x;
  const double* y = view.y;
  const double* vx = view.vx;
  const double* vy = view.vy;
  const double th = thickness_;
  const int ppe = params_.points_per_edge;

  const v4d l0 = load(q.l0), l1 = load(q.l1), l2 = load(q.l2), lmin = load(q.lmin), s = load(q.s);
  const v4d penalty = load(q.penalty);
  // The contactor's vertices, and its contacting edge e* (v1, v2), opposite vertex i: v1 = (i + 1) % 3,
  // v2 = (i + 2) % 3, selected from them lane by lane.
  const v4d x0 = gather_c(x, 0), x1 = gather_c(x, 1), x2 = gather_c(x, 2);
  const v4d y0 = gather_c(y, 0), y1 = gather_c(y, 1), y2 = gather_c(y, 2);
  const v4l vertex = {q.vertex[0], q.vertex[1], q.vertex[2], q.vertex[3]};
  const v4l opposite0 = vertex == 0, opposite1 = vertex == 1;
  const v4d xv1 = opposite0 ? x1 : (opposite1 ? x2 : x0), yv1 = opposite0 ? y1 : (opposite1 ? y2 : y0);
  const v4d xv2 = opposite0 ? x2 : (opposite1 ? x0 : x1), yv2 = opposite0 ? y2 : (opposite1 ? y0 : y1);
  // The contacting edge, its outward normal and the triangle's height over it.
  const v4d ex = xv2 - xv1, ey = yv2 - yv1;
  const v4d lc = sqrt4(ex * ex + ey * ey);
  const v4d nx = ey / lc, ny = -ex / lc;
  const v4d twice_area = 1.0 / load(q.det);
  const v4d height = twice_area / lc;
  // A = l_t / n_t, the length the point stands for.
  const v4d tx_ = gather(x, q.b) - gather(x, q.a), ty_ = gather(y, q.b) - gather(y, q.a);
  const v4d area = sqrt4(tx_ * tx_ + ty_ * ty_) / static_cast<double>(ppe);
  // contact.potential = "triangle": the energy's height is one for the contactor triangle, its
  // height over its boundary edge (the mean over its boundary edges where it has several), and the
  // force its gradient, scaled by that height over the height on e* (ContactPotential).
  v4d scale = {1.0, 1.0, 1.0, 1.0}, energy_height = height;
  if (params_.potential == ContactPotential::triangle) {
    // Local edge j runs from vertex j to vertex j + 1 (ContactTriangles::boundary_mask).
    const v4d l01 = sqrt4((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0));
    const v4d l12 = sqrt4((x2 - x1) * (x2 - x1) + (y2 - y1) * (y2 - y1));
    const v4d l20 = sqrt4((x0 - x2) * (x0 - x2) + (y0 - y2) * (y0 - y2));
    v4d w0, w1, w2;
    for (int k = 0; k < Batch::lanes; ++k) {
      const std::uint8_t mask = ct_.boundary_mask[q.c[k < n ? k : 0]];
      w0[k] = (mask & 1) != 0 ? 1.0 : 0.0;
      w1[k] = (mask & 2) != 0 ? 1.0 : 0.0;
      w2[k] = (mask & 4) != 0 ? 1.0 : 0.0;
    }
    const v4d mean_inverse = (w0 / l01 + w1 / l12 + w2 / l20) / (w0 + w1 + w2);
    scale = lc * mean_inverse;
    energy_height = twice_area * mean_inverse;
  }
  const v4d fn = area * penalty * lmin * th * scale;  // penalty_normal_force (x scale)
  // The history's edge: kept as the reference, or the slip projected onto the new edge.
  const v4l keep = {q.keep_old[0], q.keep_old[1], q.keep_old[2], q.keep_old[3]};
  const v4l project = {q.project[0], q.project[1], q.project[2], q.project[3]};
  // Its edge read only where a lane uses it (keep_old or project; other lanes select e*).
  v4d ox = ex, oy = ey, old_length = lc;
  const v4l used = keep | project;
  if ((used[0] | used[1] | used[2] | used[3]) != 0) {
    ox = gather(x, q.o2) - gather(x, q.o1);
    oy = gather(y, q.o2) - gather(y, q.o1);
    old_length = sqrt4(ox * ox + oy * oy);
  }
  const v4d rx = keep ? ox : ex, ry = keep ? oy : ey;
  const v4d ref_length = keep ? old_length : lc;
  const v4d slip0 = load(q.slip);
  const v4d slip = project ? slip0 * ((ox * ex + oy * ey) / (old_length * lc)) : slip0;
  const v4d inv = 1.0 / ref_length;
  const v4d tanx = inv * rx, tany = inv * ry;
  // Relative velocity of the target point against the contactor's material point.
  const v4d vtx = (1.0 - s) * gather(vx, q.a) + s * gather(vx, q.b);
  const v4d vty = (1.0 - s) * gather(vy, q.a) + s * gather(vy, q.b);
  const v4d vcx = l0 * gather_c(vx, 0) + l1 * gather_c(vx, 1) + l2 * gather_c(vx, 2);
  const v4d vcy = l0 * gather_c(vy, 0) + l1 * gather_c(vy, 1) + l2 * gather_c(vy, 2);
  const v4d rvx = vtx - vcx, rvy = vty - vcy;
  const v4d slip_rate = rvx * tanx + rvy * tany;
  const v4d kt = area * penalty * th / ref_length;
  const v4d cap = load(q.mu) * fn;
  // friction_update, both branches and a select.
  const v4d d = slip + slip_rate * dt;
  const v4d trial = kt * d;
  const v4l magnitude = ~(v4l{} + (1LL << 63)), sign = v4l{} + (1LL << 63);
  const v4l sliding = std::bit_cast<v4d>(std::bit_cast<v4l>(trial) & magnitude) > cap;  // |trial| > cap
  const v4d slide_force =
      std::bit_cast<v4d>((std::bit_cast<v4l>(cap) & magnitude) | (std::bit_cast<v4l>(d) & sign));  // copysign
  const v4d zero = {0.0, 0.0, 0.0, 0.0};
  const v4d slide_slip = cap > zero ? slide_force / kt : zero;
  const v4d force_t = sliding ? slide_force : trial;
  const v4d new_slip = sliding ? slide_slip : d;
  const v4d mf = -force_t;
  const v4d frx = mf * tanx, fry = mf * tany;
  const v4d fx = fn * nx + frx, fy = fn * ny + fry;
  const v4d energy = 0.5 * area * penalty * th * energy_height * lmin * lmin;  // penalty_energy
  const v4d early = -0.5 * dt * (frx * rvx + fry * rvy);

  for (int k = 0; k < n; ++k) {
    if (q.write[k]) history_out.push_back({q.point[k], q.body[k], q.reference[k], new_slip[k]});
    // The record, built in place (a 136-byte copy per point otherwise).
    out.emplace_back(q.a[k], q.b[k], q.cn[k], q.t[k], q.c[k], q.s[k],
                     std::array<double, 3>{q.l0[k], q.l1[k], q.l2[k]}, Vec2{nx[k], ny[k]}, fn[k], force_t[k],
                     Vec2{frx[k], fry[k]}, Vec2{fx[k], fy[k]}, energy[k]);
    // The early half of its frictional work (velocities of this call; tangential_dissipation).
    work.push_back(early[k]);
  }
  q.n = 0;
}

double ContactModel::candidate_distance(const Frame* frames, const double* px, const double* py, int npoints,
                                        Index begin, Index end, double limit) const {
  double distance = INFINITY;
  for (Index h = begin; h < end; ++h) {
    const Candidate& cand = adjacency_[h];
    if (cand.gap > limit) {
      // Skipped by the gap test: now at least gap - limit away (limit bounds both bodies' moves
      // since the build, when the points were at least gap away).
      distance = std::min(distance, static_cast<double>(cand.gap) - limit);
      continue;
    }
    // The gradients of lambda_1 and lambda_2 are the rows of G^-1, that of lambda_0 minus their sum.
    const Frame& f = frames[cand.slot];
    const double g1 = std::sqrt(f.a * f.a + f.b * f.b), g2 = std::sqrt(f.c * f.c + f.d * f.d);
    const double g0 = std::sqrt((f.a + f.c) * (f.a + f.c) + (f.b + f.d) * (f.b + f.d));
    for (int p = 0; p < npoints; ++p) {
      const double dx = px[p] - f.x0, dy = py[p] - f.y0;
      const double l1 = f.a * dx + f.b * dy;
      const double l2 = f.c * dx + f.d * dy;
      const double l0 = 1.0 - l1 - l2;
      distance = std::min(distance, barycentric_distance_bound(l0, l1, l2, g0, g1, g2));
    }
  }
  return distance;
}

void ContactModel::save(Blob& blob, const NodeView* view) const {
  if (view != nullptr) {
    double pending = 0.0;
    for (const auto& buffer : records_) {
      for (const ContactPoint& p : buffer) pending += tangential_dissipation(p, *view, last_dt_);
    }
    blob.doubles["contact_pending_dissipation"] = {pending};
  }
  blob.doubles["contact_x_build"] = x_build_;
  blob.doubles["contact_y_build"] = y_build_;
  std::vector<std::int64_t> pairs;
  pairs.reserve(2 * pairs_.size());
  for (const CandidatePair& p : pairs_) {
    pairs.push_back(p.first);
    pairs.push_back(p.second);
  }
  blob.ints["contact_pairs"] = std::move(pairs);
  blob.ints["contact_built"] = {built_ ? 1 : 0};
  // The skin the pairs were built with and the evaluation of that build (the automatic skin adapts).
  blob.doubles["contact_skin"] = {skin_};
  blob.ints["contact_last_rebuild"] = {static_cast<std::int64_t>(last_rebuild_)};
  // By point, each point's entries in the order written (the order of the earlier fixed-slot
  // layout, so the files are the same).
  std::vector<History> sorted = history_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const History& a, const History& b) { return a.point < b.point; });
  std::vector<std::int64_t> point, body, edge;
  std::vector<double> slip;
  for (const History& h : sorted) {
    point.push_back(h.point);
    body.push_back(h.body);
    edge.push_back(h.edge);
    slip.push_back(h.slip);
  }
  blob.ints["contact_history_point"] = std::move(point);
  blob.ints["contact_history_body"] = std::move(body);
  blob.ints["contact_history_edge"] = std::move(edge);
  blob.doubles["contact_history_slip"] = std::move(slip);
  blob.ints["contact_counters"] = {static_cast<std::int64_t>(evaluations_),
                                   static_cast<std::int64_t>(rebuilds_),
                                   static_cast<std::int64_t>(history_overflows_),
                                   static_cast<std::int64_t>(point_count_), params_.points_per_edge};
}

void ContactModel::restore(const Blob& blob) {
  const auto& counters = blob.get_ints("contact_counters");
  const auto& point = blob.get_ints("contact_history_point");
  const auto& body = blob.get_ints("contact_history_body");
  const auto& edge = blob.get_ints("contact_history_edge");
  const auto& slip = blob.get_doubles("contact_history_slip");
  const std::size_t points = point_count_;
  if (counters.size() != 5 || counters[3] != static_cast<std::int64_t>(points) ||
      counters[4] != params_.points_per_edge) {
    fail("checkpoint: the contact history does not fit this model ({} target points, {} per edge)", points,
         params_.points_per_edge);
  }
  if (body.size() != point.size() || edge.size() != point.size() || slip.size() != point.size()) {
    fail("checkpoint: the contact history arrays have different lengths");
  }
  history_.clear();
  for (std::size_t k = 0; k < point.size(); ++k) {
    const std::int64_t p = point[k];
    if (p < 0 || static_cast<std::size_t>(p) >= points || body[k] < 0 || edge[k] < 0 ||
        static_cast<std::size_t>(edge[k] / 4) >= ct_.size() || edge[k] % 4 > 2) {
      fail("checkpoint: contact history entry {} is out of range", k);
    }
    history_.push_back(
        {static_cast<Index>(p), static_cast<Index>(body[k]), static_cast<Index>(edge[k]), slip[k]});
  }
  // Target order (by point), and at most history_slots entries per point.
  std::stable_sort(history_.begin(), history_.end(),
                   [](const History& a, const History& b) { return a.point < b.point; });
  for (std::size_t k = history_slots; k < history_.size(); ++k) {
    if (history_[k].point == history_[k - history_slots].point)
      fail("checkpoint: contact history point {} has too many entries", history_[k].point);
  }
  evaluations_ = static_cast<std::uint64_t>(counters[0]);
  rebuilds_ = static_cast<std::uint64_t>(counters[1]);
  history_overflows_ = static_cast<std::uint64_t>(counters[2]);
  for (auto& r : records_) r.clear();
  potential_ = dissipated_ = 0.0;
  built_ = blob.get_int("contact_built") != 0;
  // The skin the saved pairs were built with. Checkpoints before the adaptive skin (2026-12-19) do
  // not hold it: their pairs were built with the start value, and the interval since the last
  // build counts from the restart. Pairs built with a skin this model would not use (another
  // contact.skin, or an automatic skin outside its range) are rebuilt at the next evaluation; the
  // forces do not depend on the skin, only the rebuild counter does.
  skin_ = adaptive_skin_ ? base_skin_ : params_.skin;
  last_rebuild_ = evaluations_;
  bool other_skin = false;
  if (const auto it = blob.ints.find("contact_last_rebuild");
      it != blob.ints.end() && it->second.size() == 1) {
    if (it->second[0] < 0 || static_cast<std::uint64_t>(it->second[0]) > evaluations_)
      fail("checkpoint: contact_last_rebuild = {} is not within 0 to {} evaluations", it->second[0],
           evaluations_);
    last_rebuild_ = static_cast<std::uint64_t>(it->second[0]);
  }
  if (const auto it = blob.doubles.find("contact_skin"); it != blob.doubles.end() && it->second.size() == 1) {
    const double saved = it->second[0];
    const double lo = skin_, hi = adaptive_skin_ ? skin_widest * base_skin_ : params_.skin;
    if (saved >= lo * (1.0 - 1e-12) && saved <= hi * (1.0 + 1e-12)) {
      skin_ = saved;
    } else {
      other_skin = true;
    }
  }
  if (other_skin) built_ = false;  // no adjacency to build for pairs that are rebuilt anyway
  bound_step_ = no_bound;
  const auto& pairs = blob.get_ints("contact_pairs");
  pairs_.clear();
  for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) {
    const auto a = static_cast<Index>(pairs[k]), b = static_cast<Index>(pairs[k + 1]);
    if (a >= b || b >= ct_.size()) fail("checkpoint: contact pair ({}, {}) does not fit this model", a, b);
    pairs_.push_back({a, b});
  }
  if (built_) {
    x_build_ = blob.get_doubles("contact_x_build");
    y_build_ = blob.get_doubles("contact_y_build");
    if (x_build_.size() != ct_.contact_nodes.size() || y_build_.size() != ct_.contact_nodes.size()) {
      fail("checkpoint: the contact build positions do not fit this model");
    }
    build_adjacency();
  }
  const auto pending = blob.doubles.find("contact_pending_dissipation");
  restored_ = pending != blob.doubles.end();
  restored_pending_ = restored_ ? pending->second.at(0) : 0.0;
}

std::vector<ContactPoint> ContactModel::contact_points() const {
  std::vector<ContactPoint> all;
  for (const auto& r : records_) all.insert(all.end(), r.begin(), r.end());
  return all;
}

std::vector<BodyPairForce> ContactModel::body_pair_forces() const {
  std::map<std::pair<Index, Index>, BodyPairForce> sums;
  for (const auto& buffer : records_) {
    for (const ContactPoint& p : buffer) {
      const Index bt = ct_.body[p.target], bc = ct_.body[p.contactor];
      const bool first = bt < bc;
      BodyPairForce& s = sums[first ? std::pair{bt, bc} : std::pair{bc, bt}];
      s.body_a = first ? bt : bc;
      s.body_b = first ? bc : bt;
      s.force += first ? p.force : -p.force;
      ++s.points;
    }
  }
  std::vector<BodyPairForce> out;
  out.reserve(sums.size());
  for (const auto& [key, value] : sums) out.push_back(value);
  return out;
}

KindPairForces ContactModel::kind_pair_forces() const {
  KindPairForces k;
  for (const auto& buffer : records_) {
    for (const ContactPoint& p : buffer) {
      const int kt = body_kind_[ct_.body[p.target]], kc = body_kind_[ct_.body[p.contactor]];
      k.force[kt][kc] += p.force;
      k.force[kc][kt] -= p.force;
      ++k.points[kt][kc];
      k.energy[kt][kc] += p.energy;
      if (kt != kc) {
        ++k.points[kc][kt];
        k.energy[kc][kt] += p.energy;
      }
      if (p.energy > k.largest_energy) {
        k.largest_energy = p.energy;
        k.largest_lambda = std::min({p.lambda[0], p.lambda[1], p.lambda[2]});
      }
    }
  }
  return k;
}

Vec2 ContactModel::force_on_body(Index body, BodyKind from) const {
  Vec2 f;
  const auto kind = static_cast<std::uint8_t>(from);
  for (const auto& buffer : records_) {
    for (const ContactPoint& p : buffer) {
      const Index bt = ct_.body[p.target], bc = ct_.body[p.contactor];
      if (bt == body && body_kind_[bc] == kind) f += p.force;
      if (bc == body && body_kind_[bt] == kind) f -= p.force;
    }
  }
  return f;
}

}  // namespace gouge
