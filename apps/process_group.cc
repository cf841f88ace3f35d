#include "apps/process_group.h"

#include <cstdlib>

#include "core/error.h"

#ifdef MOCAP_HAVE_MPI
#include <mpi.h>
#endif

namespace mocap::apps {

bool LaunchedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef MOCAP_HAVE_MPI
namespace {
struct MpiSession {
  ProcessGroup group;
  MpiSession() {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &group.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &group.size);
    char version[MPI_MAX_LIBRARY_VERSION_STRING];
    int length = 0;
    MPI_Get_library_version(version, &length);
    std::string v(version, length);
    group.kind = "MPI (" + v.substr(0, v.find(',')) + ")";
  }
  ~MpiSession() { MPI_Finalize(); }
};
}  // namespace
#endif

const ProcessGroup& Processes() {
  static const ProcessGroup single;
  if (!LaunchedByMpirun()) return single;
#ifdef MOCAP_HAVE_MPI
  static MpiSession session;
  return session.group;
#else
  throw Error("mpirun", "", "this mocap was built without MPI (install libopenmpi-dev and rebuild)");
#endif
}

void ProcessGroup::SumToRoot([[maybe_unused]] std::vector<double>& values) const {
  if (size == 1) return;
#ifdef MOCAP_HAVE_MPI
  std::vector<double> sum(values.size());
  MPI_Reduce(values.data(), sum.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM, 0,
             MPI_COMM_WORLD);
  if (rank == 0) values = std::move(sum);
#endif
}

std::vector<double> ProcessGroup::GatherToRoot([[maybe_unused]] double value) const {
  if (size == 1) return {value};
  std::vector<double> all(size);
#ifdef MOCAP_HAVE_MPI
  MPI_Gather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
#endif
  return all;
}

}  // namespace mocap::apps
