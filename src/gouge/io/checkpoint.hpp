// Checkpoints (DESIGN.md 3 and 6): exactly a State, the Stepper's and the Case's restart state,
// the number of time-series rows and snapshots written so far, and a hash of the Model they
// belong to. Written atomically: to a temporary file, flushed to disk (fsync), then renamed, so a
// run killed while writing keeps its previous checkpoint. `gouge run --resume DIR` reads it back
// and the run continues bit for bit as if it had not stopped.
#pragma once

#include <cstdint>
#include <string>

#include "gouge/core/blob.hpp"
#include "gouge/solver/model.hpp"
#include "gouge/solver/state.hpp"

namespace gouge {

struct Checkpoint {
  State state;
  Blob stepper;
  Blob case_state;
  std::uint64_t rows = 0;       // time-series rows written
  std::uint64_t snapshots = 0;  // snapshots written
  std::string model_hash;
};

// FNV-1a hash of everything that defines the model: node coordinates, elements, bodies,
// materials, thickness, constraints and groups (hex string).
std::string model_hash(const Model& model);

void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// Reads a checkpoint; throws gouge::Error if it is missing, incomplete or of another format.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace gouge
