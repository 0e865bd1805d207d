// shearzone command-line entry point; the commands live in src/cli/.
#include "cli/app.hpp"
#include "io/runtime_env.hpp"
#include "parallel/communicator.hpp"
#include "run/simulation.hpp"

int main(int argc, char** argv) {
  shz::io::reexec_with_runtime_defaults(argv);  // OpenMP waiting, huge pages (io/runtime_env.hpp)
  shz::parallel::Session ranks(argc, argv);      // MPI, when started by mpirun or srun (docs/mpi.md)
  const int rc = shz::cli::main(argc, argv);
  // A rank that fails while the others may wait for it in a collective
  // takes them all down; the checkpoints on disk stay as they were (each is
  // written atomically). An interrupt is agreed by every rank: no abort.
  if (shz::parallel::size() > 1 && rc != 0 && rc != shz::run::kExitInterrupted)
    shz::parallel::abort_all("exit status " + std::to_string(rc) + "; ending every rank");
  return rc;
}
