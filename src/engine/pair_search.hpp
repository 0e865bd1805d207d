#pragma once
// The Verlet list's build, step by step (Engine::rebuild runs them): the
// particles wrapped back into the wedge, the periodic images of those near
// its faces, and the search of a cell grid over both for every pair within
// R_i + R_j + skin. The same list for any number of threads.
#include <cstdint>
#include <vector>

#include "engine/candidate_filter.hpp"
#include "engine/cell_grid.hpp"
#include "engine/pair_list.hpp"
#include "engine/particles.hpp"
#include "geometry/wedge.hpp"

namespace shz {

// Every particle that left the wedge's sector turned back into it, with
// everything vectorial it carries (x, v, w, f, t, wall histories); wrap[i]:
// the turns applied to particle i (0 for nearly all).
void wrap_into_wedge(Particles& p, const Wedge& wedge, std::vector<std::int8_t>& wrap);

// The periodic images of the particles within `cut` of a wedge face (or of
// the axis): image k is particle src[k] turned by turn[k] wedge angles.
struct WedgeImages {
  std::vector<Vec3> x;
  std::vector<std::int32_t> src;
  std::vector<std::int8_t> turn;
};
void wedge_images(const std::vector<Vec3>& x, const Wedge& wedge, double cut, WedgeImages& out);

// The pairs of the particles and the images closer than R_i + R_j + skin,
// not both glued, into list.a, list.b, list.image (its other arrays are
// left alone): per particle in index order, as PairList::generator says, a
// the smaller id. `cell` is the grid's cell size, at least 2 R_max + skin;
// `filter` the candidate test (engine/candidate_filter.hpp).
// `grid`: the grid to bin on (null: around the particles and images); MPI
// ranks pass the whole cell's, so that a rank's stencils visit the cells
// in the one-process order (engine/rank_domain.hpp).
void search_pairs(const Particles& p, const WedgeImages& images, double cell, double skin, CandidateFilterFn filter,
                  PairList& list, const CellGrid* grid = nullptr);

}  // namespace shz
