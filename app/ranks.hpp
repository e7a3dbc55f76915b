#pragma once
/// The processes of one run: a single one, or the ranks of `mpirun -n N pendular ...` when the
/// program was built with MPI. MPI is started only when a launcher started the program (its
/// environment says so), so that a plain `pendular` never touches it.
#include <string>
#include <vector>

namespace pendular::cli {

class Ranks {
 public:
  /// This process's view of the run (one rank without MPI or without a launcher).
  static const Ranks& world();

  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] bool root() const noexcept { return rank_ == 0; }
  /// The ranks on this machine (they share its cores).
  [[nodiscard]] int local_size() const noexcept { return local_size_; }

  /// Every rank's `bytes`, in rank order, on the root; an empty list elsewhere. Collective.
  [[nodiscard]] std::vector<std::string> gather(const std::string& bytes) const;
  /// The root's `bytes` on every rank. Collective.
  [[nodiscard]] std::string broadcast(const std::string& bytes) const;
  /// Waits for every rank. Collective.
  void barrier() const;

  /// Starts MPI if a launcher started this process (and the build has MPI); ends it when the
  /// returned guard goes out of scope. Call once, first thing in main.
  class Session {
   public:
    Session(int& argc, char**& argv);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

   private:
    bool started_ = false;
  };

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

/// "MPI (OpenMPI 4.1.4)" or "no MPI in this build", for --version and the README's checks.
std::string mpi_description();

}  // namespace pendular::cli
