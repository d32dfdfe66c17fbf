// The MPI path of `steplab sweep` (docs/sweeps.md): under `mpirun -n K`
// each rank runs shard rank/K in its own process and rank 0 gathers the
// rows' text. Built in when CMake finds MPI (STEPLAB_WITH_MPI); outside
// mpirun nothing here initialises MPI. Header-only.
#ifndef STEPLAB_CLI_SWEEP_MPI_H_
#define STEPLAB_CLI_SWEEP_MPI_H_

#include <cstdlib>
#include <string>
#include <vector>

#ifdef STEPLAB_WITH_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only (no deprecated C++ bindings)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace steplab::cli::sweep {

// True when this process was started by an MPI launcher (OpenMPI's mpirun
// sets OMPI_COMM_WORLD_SIZE; PMIx launchers such as srun set PMIX_RANK).
inline bool LaunchedByMpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

inline constexpr bool kBuiltWithMpi =
#ifdef STEPLAB_WITH_MPI
    true;
#else
    false;
#endif

#ifdef STEPLAB_WITH_MPI

// The calls go to the PMPI_ entry points (the MPI standard's profiling names
// of the same functions): Debian's sequential MUMPS (libdmumps_seq, under
// Ipopt) exports dummy C MPI_Init, MPI_Comm_rank and MPI_Finalize, which come
// before libmpi in the executable's symbol lookup, so MPI_Init would be
// MUMPS's no-op and the real MPI_Comm_size would abort ("called before
// MPI_INIT"). MUMPS has no PMPI_ symbols.

// MPI_Init on construction, MPI_Finalize on destruction.
class MpiSession {
 public:
  MpiSession() {
    PMPI_Init(nullptr, nullptr);
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() { PMPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

// Every rank's `text`, on rank 0 (in rank order); empty on the others.
inline std::vector<std::string> GatherText(const std::string& text, const MpiSession& mpi) {
  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(mpi.rank() == 0 ? mpi.size() : 0);
  PMPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> displacements(lengths.size(), 0);
  int total = 0;
  for (size_t r = 0; r < lengths.size(); ++r) {
    displacements[r] = total;
    total += lengths[r];
  }
  std::string all(static_cast<size_t>(total), '\0');
  PMPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), displacements.data(),
              MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> texts;
  for (size_t r = 0; r < lengths.size(); ++r) {
    texts.push_back(all.substr(displacements[r], lengths[r]));
  }
  return texts;
}

#endif  // STEPLAB_WITH_MPI

}  // namespace steplab::cli::sweep

#endif  // STEPLAB_CLI_SWEEP_MPI_H_
