#include "parallel/communicator.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#ifdef SHZ_HAVE_MPI
#include <mpi.h>
#endif

namespace shz::parallel {

namespace {
bool g_active = false;  // MPI was initialised by a Session
int g_rank = 0, g_size = 1;

#ifdef SHZ_HAVE_MPI
// Started by a launcher: OpenMPI's mpirun, PMIx (srun) or PMI.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}
int as_int(std::size_t n) {
  if (n > 2147483647u) abort_all("a message of more than 2 GiB between ranks");
  return static_cast<int>(n);
}
#endif
}  // namespace

Session::Session(int& argc, char**& argv) {
#ifdef SHZ_HAVE_MPI
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // A rank that throws or dies takes the others down with it (MPI_Abort);
  // errors in MPI calls end the run rather than return codes nobody checks.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_active = true;
#else
  (void)argc;
  (void)argv;
  // Started by mpirun with several ranks, a build without MPI would run
  // that many separate copies of the cell into one run directory.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* k = std::getenv(v);
    if (k != nullptr && std::atoi(k) > 1) {
      std::fprintf(stderr, "shearzone: error: started as one of %s MPI ranks, but built without MPI (CMake found "
                           "none: docs/mpi.md)\n", k);
      std::exit(2);
    }
  }
#endif
}

Session::~Session() {
#ifdef SHZ_HAVE_MPI
  if (g_active) MPI_Finalize();
#endif
  g_active = false;
}

bool built_with_mpi() {
#ifdef SHZ_HAVE_MPI
  return true;
#else
  return false;
#endif
}
int rank() { return g_rank; }
int size() { return g_size; }

#ifdef SHZ_HAVE_MPI
#define SHZ_REDUCE(T, MT, OP)                                         \
  if (!g_active || g_size == 1) return v;                            \
  T out = v;                                                         \
  MPI_Allreduce(&v, &out, 1, MT, OP, MPI_COMM_WORLD);                \
  return out;
#else
#define SHZ_REDUCE(T, MT, OP) return v;
#endif

double max_all(double v) { SHZ_REDUCE(double, MPI_DOUBLE, MPI_MAX) }
double min_all(double v) { SHZ_REDUCE(double, MPI_DOUBLE, MPI_MIN) }
long max_all(long v) { SHZ_REDUCE(long, MPI_LONG, MPI_MAX) }
long sum_all(long v) { SHZ_REDUCE(long, MPI_LONG, MPI_SUM) }
double sum_all(double v) { SHZ_REDUCE(double, MPI_DOUBLE, MPI_SUM) }
bool any_rank(bool v) { return max_all(v ? 1L : 0L) != 0; }

bool root_says(bool v) {
#ifdef SHZ_HAVE_MPI
  if (!g_active || g_size == 1) return v;
  int x = v ? 1 : 0;
  MPI_Bcast(&x, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return x != 0;
#else
  return v;
#endif
}

long root_value(long v) {
#ifdef SHZ_HAVE_MPI
  if (!g_active || g_size == 1) return v;
  MPI_Bcast(&v, 1, MPI_LONG, 0, MPI_COMM_WORLD);
#endif
  return v;
}

void barrier() {
#ifdef SHZ_HAVE_MPI
  if (g_active && g_size > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void abort_all(const std::string& why) {
  std::cerr << "shearzone: rank " << g_rank << " of " << g_size << ": fatal: " << why << std::endl;
#ifdef SHZ_HAVE_MPI
  if (g_active) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
  std::abort();
}

#ifdef SHZ_HAVE_MPI
namespace {

// The displacements of a v-collective's blocks from their byte counts;
// returns the total.
std::size_t offsets(const std::vector<int>& counts, std::vector<int>& displ) {
  std::size_t t = 0;
  displ.resize(counts.size());
  for (std::size_t r = 0; r < counts.size(); ++r) {
    displ[r] = as_int(t);
    t += static_cast<std::size_t>(counts[r]);
  }
  return t;
}

// A received buffer cut back into its ranks' blocks.
std::vector<std::vector<char>> split(const std::vector<char>& buf, const std::vector<int>& counts,
                                     const std::vector<int>& displ) {
  std::vector<std::vector<char>> out(counts.size());
  for (std::size_t r = 0; r < counts.size(); ++r)
    out[r].assign(buf.begin() + displ[r], buf.begin() + displ[r] + counts[r]);
  return out;
}

}  // namespace
#endif

std::vector<std::vector<char>> all_to_all(const std::vector<std::vector<char>>& send) {
  if (!g_active || g_size == 1) return send;
#ifdef SHZ_HAVE_MPI
  const int k = g_size;
  std::vector<int> sc(k), rc(k), sd, rd;
  for (int r = 0; r < k; ++r) sc[r] = as_int(send[r].size());
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<char> sb;
  sb.reserve(offsets(sc, sd));
  for (const auto& s : send) sb.insert(sb.end(), s.begin(), s.end());
  std::vector<char> rb(offsets(rc, rd));
  MPI_Alltoallv(sb.data(), sc.data(), sd.data(), MPI_BYTE, rb.data(), rc.data(), rd.data(), MPI_BYTE, MPI_COMM_WORLD);
  return split(rb, rc, rd);
#else
  return {};  // not reached: one rank returned above
#endif
}

std::vector<std::vector<char>> all_gather(const std::vector<char>& send) {
  if (!g_active || g_size == 1) return {send};
#ifdef SHZ_HAVE_MPI
  const int k = g_size;
  int n = as_int(send.size());
  std::vector<int> rc(k), rd;
  MPI_Allgather(&n, 1, MPI_INT, rc.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<char> rb(offsets(rc, rd));
  MPI_Allgatherv(send.data(), n, MPI_BYTE, rb.data(), rc.data(), rd.data(), MPI_BYTE, MPI_COMM_WORLD);
  return split(rb, rc, rd);
#else
  return {};  // not reached: one rank returned above
#endif
}

std::vector<std::vector<char>> gather_to_root(const std::vector<char>& send) {
  if (!g_active || g_size == 1) return {send};
#ifdef SHZ_HAVE_MPI
  const int k = g_size;
  int n = as_int(send.size());
  std::vector<int> rc(k), rd;
  MPI_Gather(&n, 1, MPI_INT, rc.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  const std::size_t t = offsets(rc, rd);  // only rank 0's counts are filled
  std::vector<char> rb(g_rank == 0 ? t : 0);
  MPI_Gatherv(send.data(), n, MPI_BYTE, rb.data(), rc.data(), rd.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
  if (g_rank != 0) return {};
  return split(rb, rc, rd);
#else
  return {};  // not reached: one rank returned above
#endif
}

std::vector<char> scatter_from_root(const std::vector<std::vector<char>>& out) {
  if (!g_active || g_size == 1) return out.empty() ? std::vector<char>{} : out[0];
#ifdef SHZ_HAVE_MPI
  const int k = g_size;
  std::vector<int> sc(k, 0), sd(k, 0);
  std::vector<char> sb;
  if (g_rank == 0) {
    std::size_t t = 0;
    for (int r = 0; r < k; ++r) {
      sc[r] = as_int(out[r].size());
      sd[r] = as_int(t);
      t += out[r].size();
      sb.insert(sb.end(), out[r].begin(), out[r].end());
    }
  }
  int n = 0;
  MPI_Scatter(sc.data(), 1, MPI_INT, &n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<char> rb(static_cast<std::size_t>(n));
  MPI_Scatterv(sb.data(), sc.data(), sd.data(), MPI_BYTE, rb.data(), n, MPI_BYTE, 0, MPI_COMM_WORLD);
  return rb;
#else
  return {};  // not reached: one rank returned above
#endif
}

void exchange(const std::vector<int>& peers, const std::vector<std::vector<char>>& sends,
              std::vector<std::vector<char>>& recvs) {
#ifdef SHZ_HAVE_MPI
  if (!g_active) return;
  std::vector<MPI_Request> req;
  req.reserve(2 * peers.size());
  for (std::size_t k = 0; k < peers.size(); ++k) {
    req.emplace_back();
    MPI_Irecv(recvs[k].data(), as_int(recvs[k].size()), MPI_BYTE, peers[k], 29, MPI_COMM_WORLD, &req.back());
  }
  for (std::size_t k = 0; k < peers.size(); ++k) {
    req.emplace_back();
    MPI_Isend(sends[k].data(), as_int(sends[k].size()), MPI_BYTE, peers[k], 29, MPI_COMM_WORLD, &req.back());
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
#else
  (void)peers;
  (void)sends;
  (void)recvs;
#endif
}

}  // namespace shz::parallel
