#pragma once
// The settled packing for the peer codes (bench/lammps, bench/liggghts): a
// LAMMPS data file (atom_style sphere) and the matching model parameters as
// LAMMPS variables, so that both codes time the same particles.
#include <string>

#include "core/data_bundle.hpp"
#include "run/model.hpp"

namespace shz::run {

// A periodic wedge's state turned into the full cell: 360/alpha rotated copies
// of its particles (contact histories start from zero, as they do in a peer
// code reading the data file), the disk turning. A full cell is returned as is.
// `copies` receives the number of copies (1 for a full cell).
DataBundle replicate_to_full_cell(const Model& m, const DataBundle& state, int& copies);

// FILE: LAMMPS data file of a full-cell state (types 1 A free, 2 A glued
// rotating, 3 A glued still, 4 B free, 5 B rotating, 6 B still; velocities
// included); FILE.params: dt, skin, omega, Ro, Rs, Rin, gravity, nu and the
// per-pair E, kt, mu and eta as LAMMPS variables (bench/lammps/README.md
// explains the mapping). Throws std::runtime_error if a file cannot be written.
void write_lammps_data(const std::string& file, const Model& m, const DataBundle& full, const std::string& title);

}  // namespace shz::run
