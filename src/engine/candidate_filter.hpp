#pragma once
// The candidate test of the neighbour search (engine/pair_search.hpp): of
// runs [t0, t1) of the grid's binned items (the rows of particle i's
// stencil), those that become pairs of i, in the order of the runs and of
// their items. An item does when it lies within
// R_i + R_j + skin of i, when the pair is listed from i's side (item j > i,
// or for a wedge image j != i and id_i <= id_j: every pair once), and when
// not both are glued.
//
// It comes in three widths with the same results (the same IEEE operations
// per item; only the comparisons take another form): one item at a time, 4
// at a time on AVX2 and 8 at a time on AVX-512, picked together with the
// pair kernel. Why the wide ones: one item at a time, the test was most of
// a rebuild (docs/performance.md, "The neighbour search").
#include <cstdint>
#include <vector>

#include "engine/pair_kernel.hpp"

namespace shz {

// The grid's items in bin order (cell by cell), one array per field. The
// arrays are kPad items longer than the count, zeroed there, so that the wide
// test may load a whole pack at the end of a run.
struct BinnedItems {
  static constexpr std::size_t kPad = 8;
  std::vector<double> x, y, z;     // position (of the image, for an image)
  std::vector<double> radius;
  std::vector<std::int64_t> id;    // the particle's persistent id
  std::vector<std::int32_t> j;     // the particle's index
  std::vector<std::int8_t> image;  // 0, or the image's wedge turn (+1 / -1)
  std::vector<std::uint8_t> free;  // 1: motion == Free
  void resize(std::size_t n);
};

// What the test reads of BinnedItems.
struct BinnedView {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  const double* radius = nullptr;
  const std::int64_t* id = nullptr;
  const std::int32_t* j = nullptr;
  const std::int8_t* image = nullptr;
  const std::uint8_t* free = nullptr;
  explicit BinnedView(const BinnedItems& b)
      : x(b.x.data()), y(b.y.data()), z(b.z.data()), radius(b.radius.data()), id(b.id.data()), j(b.j.data()),
        image(b.image.data()), free(b.free.data()) {}
};

// Particle i, whose partners are sought.
struct CandidateQuery {
  double x = 0, y = 0, z = 0, radius = 0;
  double skin = 0;
  std::int64_t id = 0;
  std::int32_t i = 0;
  bool free = true;
};

// Runs k = 0 .. n_runs - 1 are [runs[2k], runs[2k + 1]). Writes the passing
// items' positions t to sel[0 .. m) and returns m; sel has room for all the
// runs' items plus kSelPad (the 4-wide test stores a whole pack of 4
// positions, kept ones first, and may write up to 3 past the last kept
// one). (One call per particle, not per run: the calls and the broadcasts of
// the query were a tenth of the search.)
inline constexpr int kSelPad = 4;
using CandidateFilterFn = int (*)(const BinnedView& b, const CandidateQuery& q, const int* runs, int n_runs,
                                  std::int32_t* sel);

// One item at a time, without branches: branching on each test
// mispredicted about once per passing item.
inline int filter_candidates_scalar(const BinnedView& b, const CandidateQuery& q, const int* runs, int n_runs,
                                    std::int32_t* sel) {
  int m = 0;
  for (int k = 0; k < n_runs; ++k) {
    for (int t = runs[2 * k]; t < runs[2 * k + 1]; ++t) {
      const double dx = b.x[t] - q.x, dy = b.y[t] - q.y, dz = b.z[t] - q.z;
      const double rc = q.radius + b.radius[t] + q.skin;
      const bool near = !(dx * dx + dy * dy + dz * dz > rc * rc);
      const bool ordered = b.image[t] == 0 ? b.j[t] > q.i : (b.j[t] != q.i) & (q.id <= b.id[t]);
      sel[m] = t;
      m += static_cast<int>(near & ordered & (q.free | (b.free[t] != 0)));
    }
  }
  return m;
}

// 8 items at a time (candidate_filter_avx512.cpp); only where the CPU has
// AVX-512F and the build compiled it (filter_candidates_w8_built).
int filter_candidates_w8(const BinnedView& b, const CandidateQuery& q, const int* runs, int n_runs,
                         std::int32_t* sel);
bool filter_candidates_w8_built();
// 4 items at a time (candidate_filter_avx2.cpp); only where the CPU has AVX2
// and the build compiled it (filter_candidates_w4_built).
int filter_candidates_w4(const BinnedView& b, const CandidateQuery& q, const int* runs, int n_runs,
                         std::int32_t* sel);
bool filter_candidates_w4_built();

// The 8-wide test for the AVX-512 pair kernel, the 4-wide one for the AVX2
// kernel, the scalar one for the others (k resolved: never Auto).
CandidateFilterFn candidate_filter_function(PairKernel k);

}  // namespace shz
