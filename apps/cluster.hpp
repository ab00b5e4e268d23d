#pragma once
// MPI for `marsatt sweep`, when marsatt was built with it and started by a launcher (mpirun,
// srun): the cases are split across ranks and rank 0 gathers them. Without either, one process.
#include <string>
#include <vector>

namespace marsatt::app {

class Cluster {
 public:
  /// Starts MPI when `wanted`, this build has MPI, and a launcher started the process.
  Cluster(int& argc, char**& argv, bool wanted);
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  int local_size() const { return local_size_; }  ///< ranks on this machine
  bool active() const { return active_; }

  /// Each rank's doubles, concatenated in rank order, at rank 0 (empty elsewhere).
  std::vector<double> gather(const std::vector<double>& mine) const;
  /// Each rank's text, in rank order, at rank 0.
  std::vector<std::string> gather(const std::string& mine) const;

  static bool built_with_mpi();

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  bool active_ = false;
};

}  // namespace marsatt::app
