// The rebuild phase: new neighbour lists when a particle or wall has moved half a skin since the
// last build. Contact shear history survives by tag-pair key; the link tables get their current
// rows; the stability bound is taken over every spring that can act before the next rebuild.
#pragma once

#include <vector>

#include "gbm/core/model.hpp"
#include "gbm/engine_state.hpp"

namespace gbm {

/// Rebuild the contact, wall-contact and link-row tables for the current positions with Verlet
/// skin `skin` (m); returns the new stability limit (s; +∞ with no spring in range).
Real rebuild_lists(const Model& model, State& state, Workspace& work, Real skin);

/// Add every spring that can act before the next rebuild (contacts, wall contacts, bonds, joints,
/// flat joints, as the current tables hold them) to `bound`, after its reset.
void add_springs(const Model& model, const State& state, StiffnessBound& bound);

/// CSR adjacency of a pair table in ascending pair order (a fixed summation order for the
/// gather): start (N + 1) offsets, adj (2P) entries 2p + side (side 0: first row, 1: second);
/// `cursor` is scratch.
void build_adjacency(Index n, const std::vector<Index>& first, const std::vector<Index>& second,
                     std::vector<Index>& start, std::vector<Index>& adj,
                     std::vector<Index>& cursor);

/// Drop failed bonds and bonds of removed particles; refresh the others' rows from their tags.
void refresh_bond_rows(State& state, Workspace& work);

/// Drop joints of removed particles; refresh the others' rows from their tags.
void refresh_joint_rows(State& state, Workspace& work);

/// Drop flat joints of removed particles; refresh the others' rows from their tags.
void refresh_flat_joint_rows(State& state, Workspace& work);

}  // namespace gbm
