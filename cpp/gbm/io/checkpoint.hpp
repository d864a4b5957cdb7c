// The engine's checkpoint: every value of the Model and the State as a named dataset (format 2),
// so a restored Simulation continues bit for bit. The Workspace (cell grid, history buffer,
// partial sums, stiffness bound) is scratch and is rebuilt as it is used; the CSR adjacencies
// follow from the pair tables and are rebuilt on load.
//
// Datasets, under the caller's prefix ("engine/" in a gbmpp file):
//   format_version                          (1) int, 2
//   particles/<field>                       one per field of gbm::visit_fields, (N) or (N×2)
//   particles/rtag, particles/next_tag      tag → row, and the next tag to issue
//   particles/positions_at_build            (N×2) m, positions at the last list build
//   model/<name>                            one per gbm::visit_model entry, (1) or (1×2)
//   walls/<field>                           one per gbm::visit_wall_fields entry, (W) or (W×2)
//   contacts/<column>, wall_contacts/<column>, bonds/<column>, joints/<column>
//                                           one per table column; a struct column (bond
//                                           params and section, joint params and vars) is a
//                                           group of one dataset per member
//   cracks/<field>, energy/<name>, clock/<name>
// Files written by gbmpp 0.1.0 (format 1: positional records such as model/real[0..11]) are
// translated to these names on load (io/checkpoint_v1.cpp).
#pragma once

#include <string>

#include "gbm/core/model.hpp"
#include "gbm/engine_state.hpp"
#include "gbm/io/hdf5_file.hpp"

namespace gbm::io {

constexpr std::int64_t kCheckpointFormat = 2;

/// Write the model and the state as datasets named `prefix` + "particles/positions" and so on.
void save_state(const Model& model, const State& state, FileContents& out,
                const std::string& prefix);

/// Read a state written by save_state (any format version) into `model` and `state`. Shapes,
/// indices and the model's rules are checked first (InputError naming the dataset): a damaged
/// file changes nothing.
void load_state(const FileContents& in, const std::string& prefix, Model& model, State& state);

/// A format-1 checkpoint (gbmpp 0.1.0) under `prefix`, rewritten with format-2 names; other
/// datasets are copied unchanged. InputError names a positional record of the wrong shape.
FileContents translate_format_1(const FileContents& in, const std::string& prefix);

}  // namespace gbm::io
