#include "cluster.hpp"

#include <algorithm>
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
  // Under mpirun every rank would run the whole sweep and write the same file: refuse, and name
  // the program that spreads it.
  if (wanted && started_by_launcher()) {
#ifdef MARSATT_MPI_SIBLING
    throw std::runtime_error("started by an MPI launcher: this marsatt runs one process; use " MARSATT_MPI_SIBLING
                             " under mpirun or srun (`mpirun -n 4 " MARSATT_MPI_SIBLING " sweep SPEC`)");
#else
    throw std::runtime_error("started by an MPI launcher, but marsatt was built without MPI (install "
                             "libopenmpi-dev and rebuild: that builds marsatt-mpi)");
#endif
  }
#endif
}

Cluster::~Cluster() {
#ifdef MARSATT_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

// Rank 0 receives every rank's numbers point to point, in messages of at most `chunk` doubles
// (MPI counts are int): no limit from 2^31 - 1 on a rank's share or on the total, which a
// single MPI_Gatherv had (about 6.9e7 mission cases, refused only after all had run).
// MARSATT_MPI_GATHER_CHUNK sets a smaller chunk, for the tests of the splitting.
std::vector<double> Cluster::gather(const std::vector<double>& mine) const {
  if (!active_) return mine;
#ifdef MARSATT_HAVE_MPI
  long long chunk = 1LL << 27;  // 1 GiB of doubles a message
  if (const char* c = std::getenv("MARSATT_MPI_GATHER_CHUNK")) chunk = std::max(1LL, std::atoll(c));
  const auto n = static_cast<long long>(mine.size());
  std::vector<long long> counts(static_cast<std::size_t>(size_));
  MPI_Gather(&n, 1, MPI_LONG_LONG, counts.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  constexpr int kTag = 17;
  if (rank_ != 0) {
    for (long long at = 0; at < n; at += chunk)
      MPI_Send(mine.data() + at, static_cast<int>(std::min(chunk, n - at)), MPI_DOUBLE, 0, kTag, MPI_COMM_WORLD);
    return {};
  }
  long long total = 0;
  for (long long c : counts) total += c;
  std::vector<double> all(static_cast<std::size_t>(total));
  std::copy(mine.begin(), mine.end(), all.begin());
  long long offset = n;
  for (int r = 1; r < size_; ++r) {
    const long long count = counts[static_cast<std::size_t>(r)];
    for (long long at = 0; at < count; at += chunk)
      MPI_Recv(all.data() + offset + at, static_cast<int>(std::min(chunk, count - at)), MPI_DOUBLE, r, kTag,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    offset += count;
  }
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
