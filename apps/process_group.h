// apps/process_group.h — the processes of one command: MPI's world when the binary is built with MPI
// (MOCAP_HAVE_MPI, OpenMPI from Debian) and was started by mpirun, else this process alone. MPI is
// initialised on first use only when mpirun's environment is there (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
// PMIX_RANK), so a plain `mocap ...` never starts it, and finalised at exit.
#pragma once

#include <string>
#include <vector>

namespace mocap::apps {

struct ProcessGroup {
  int rank = 0, size = 1;
  std::string kind = "single process";  // Or "MPI (OpenMPI 4.1)".
  bool IsRoot() const { return rank == 0; }
  // Element-wise sum over the processes, the result on rank 0 (others' values are left as they were).
  void SumToRoot(std::vector<double>& values) const;
  // Every process's value, on rank 0 (in rank order; {value} in a single process).
  std::vector<double> GatherToRoot(double value) const;
};

// True when the environment says mpirun started this process.
bool LaunchedByMpirun();
// The group; throws mocap::Error when mpirun started this process but the binary has no MPI.
const ProcessGroup& Processes();

}  // namespace mocap::apps
