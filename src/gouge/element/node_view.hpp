// Non-owning view of the node arrays that the force kernels read and write.
#pragma once

namespace gouge {

struct NodeView {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* vx = nullptr;  // latest velocities (v^{n-1/2}), used by the viscous stress
  const double* vy = nullptr;
  double* fx = nullptr;  // forces are added, never overwritten
  double* fy = nullptr;
  // The velocities belong to the step that ended at x (v^{n-1/2} with x^n): the viscous stress
  // evaluates the velocity gradient L = W G^-1 on the configuration x - rate_lag * v. The Stepper
  // sets rate_lag = dt/2, the mid-step configuration x^{n-1/2} where v^{n-1/2} lives; then a rigid
  // rotation by any angle per step gives a skew L (the Cayley transform of the rotation), so D = 0
  // exactly (PHYSICS.md 2.4, 7.1 (c)). With L on x^n instead, a spin at rate omega shows a spurious
  // D = omega^2 dt/2 I. Zero: L on x itself (instantaneous velocities).
  double rate_lag = 0.0;  // s
};

// A contiguous range of a kernel's elements that share one colour and one set of law constants.
// Batches of one colour are adjacent; a kernel needs a barrier only where the colour changes.
struct ElementBatch {
  unsigned begin = 0, end = 0;
  unsigned law = 0;     // index into the model's LawConstants
  unsigned colour = 0;  // no two elements of one colour share a node
};

// Kernels run their loops on one thread below this many elements (an OpenMP team costs more than
// it saves on small meshes); the sets hold it so that tests can force the parallel path.
inline constexpr unsigned default_parallel_threshold = 2048;

}  // namespace gouge
