#pragma once
// Pair-parameter table for a sample: species pairs and species–wall pairs.
#include <vector>

#include "contact/contact_params.hpp"
#include "contact/pair_params.hpp"
#include "geometry/cell_params.hpp"

namespace shz {

// Wall material of the walls touching a particle of species s: the configured
// wall values, each defaulting to the particle's own (SPEC §3).
Material wall_material_for(const Species& s, const WallMaterialParams& w);

// A_n per pair: the configured A_n, or — with contact.restitution set — the A_n
// that gives that head-on restitution at contact.restitution_speed (default
// `default_speed`, omega_o R_s) for spheres of the two species' mean diameters.
PairTable build_pair_table(const std::vector<Species>& species, const ContactParams& c, const WallMaterialParams& w,
                           double default_speed);

}  // namespace shz
