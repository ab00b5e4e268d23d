#include "cluster.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef MARSATT_HAVE_MPI
#include <mpi.h>
#endif

namespace marsatt::app {

namespace {

// A launcher sets one of these (Open MPI's mpirun, PMIx, MPICH's Hydra and Slurm's srun via PMI).
bool started_by_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

}  // namespace

bool Cluster::built_with_mpi() {
#ifdef MARSATT_HAVE_MPI
  return true;
#else
  return false;
#endif
}

Cluster::Cluster(int& argc, char**& argv, bool wanted) {
#ifdef MARSATT_HAVE_MPI
  if (!wanted || !started_by_launcher()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
#else
  (void)argc;
  (void)argv;
  (void)wanted;
  (void)started_by_launcher;
#endif
}

Cluster::~Cluster() {
#ifdef MARSATT_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

std::vector<double> Cluster::gather(const std::vector<double>& mine) const {
  if (!active_) return mine;
#ifdef MARSATT_HAVE_MPI
  const int n = static_cast<int>(mine.size());
  if (mine.size() > static_cast<std::size_t>(1) << 30) throw std::runtime_error("a rank's results exceed 2^30 numbers");
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<double> all;
  if (rank_ == 0) {
    long long total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += counts[static_cast<std::size_t>(r)];
    }
    if (total > (1LL << 31) - 1) throw std::runtime_error("the gathered results exceed 2^31 numbers");
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return all;
#else
  return mine;
#endif
}

std::vector<std::string> Cluster::gather(const std::string& mine) const {
  if (!active_) return {mine};
#ifdef MARSATT_HAVE_MPI
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank_ == 0) {
    int total = 0;
    for (int r = 0; r < size_; ++r) offsets[static_cast<std::size_t>(r)] = total, total += counts[static_cast<std::size_t>(r)];
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (rank_ == 0)
    for (int r = 0; r < size_; ++r)
      out.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                               static_cast<std::size_t>(counts[static_cast<std::size_t>(r)])));
  return out;
#else
  return {mine};
#endif
}

}  // namespace marsatt::app
