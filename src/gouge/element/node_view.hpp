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
};

// A contiguous range of a kernel's elements that share one colour and one set of law constants.
struct ElementBatch {
  unsigned begin = 0, end = 0;
  unsigned law = 0;  // index into the model's LawConstants
};

}  // namespace gouge
