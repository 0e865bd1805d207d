#pragma once
// The ranks of one run (MPI's world) as the layers above see them, without
// MPI in any header: who this process is, and the few collective answers the
// run driver needs so that every rank takes the same decisions (docs/mpi.md).
// Built without MPI, or started without mpirun, there is one rank and every
// call is a no-op that returns its argument.
#include <cstdint>
#include <string>
#include <vector>

namespace shz::parallel {

// MPI_Init_thread (funneled: only the master thread calls MPI, outside the
// parallel regions) when the process was started by mpirun/srun, and
// MPI_Finalize at the end of its scope. Start-up without a launcher stays
// free of MPI (no singleton start-up for the plain command line).
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

bool built_with_mpi();
int rank();  // 0 without MPI
int size();  // 1 without MPI
inline bool is_root() { return rank() == 0; }

double max_all(double v);
double min_all(double v);
long max_all(long v);
long sum_all(long v);
double sum_all(double v);
bool any_rank(bool v);     // true on every rank when it is true on one
bool root_says(bool v);    // rank 0's value on every rank
long root_value(long v);   // rank 0's value on every rank
void barrier();
// Ends every rank of the run with `why` on stderr (MPI_Abort); without MPI,
// std::abort after the message.
[[noreturn]] void abort_all(const std::string& why);

// Byte buffers between ranks (the building blocks' messages): every rank's
// `send` to every rank; out[r] is what rank r sent to this one. Counts are
// exchanged first; empty buffers cost nothing but their count.
std::vector<std::vector<char>> all_to_all(const std::vector<std::vector<char>>& send);
// Every rank's buffer to every rank, in rank order.
std::vector<std::vector<char>> all_gather(const std::vector<char>& send);
// Rank 0 receives every rank's buffer (others get an empty list); then
// scatter: rank 0's out[r] to rank r.
std::vector<std::vector<char>> gather_to_root(const std::vector<char>& send);
std::vector<char> scatter_from_root(const std::vector<std::vector<char>>& out);

// Point-to-point exchange of one step's ghost data: sends[k] to peers[k],
// receives recvs[k] (already sized) from peers[k], all at once.
void exchange(const std::vector<int>& peers, const std::vector<std::vector<char>>& sends,
              std::vector<std::vector<char>>& recvs);

}  // namespace shz::parallel
