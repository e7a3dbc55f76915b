#include "app/ranks.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef PENDULAR_WITH_MPI
#define OMPI_SKIP_MPICXX 1  // the C interface only (OpenMPI would pull in its C++ bindings)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace pendular::cli {
namespace {

Ranks& mutable_world() {
  static Ranks world;
  return world;
}

#ifdef PENDULAR_WITH_MPI
/// Started by mpirun/mpiexec (OpenMPI, MPICH's Hydra) or srun (PMI, PMIx).
bool started_by_a_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

void check(int status, const char* call) {
  if (status != MPI_SUCCESS) throw std::runtime_error(std::string(call) + " failed");
}
#endif

}  // namespace

const Ranks& Ranks::world() { return mutable_world(); }

#ifdef PENDULAR_WITH_MPI
Ranks::Session::Session(int& argc, char**& argv) {
  if (!started_by_a_launcher()) return;
  check(MPI_Init(&argc, &argv), "MPI_Init");
  started_ = true;
  Ranks& w = mutable_world();
  check(MPI_Comm_rank(MPI_COMM_WORLD, &w.rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &w.size_), "MPI_Comm_size");
  MPI_Comm node = MPI_COMM_NULL;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, w.rank_, MPI_INFO_NULL, &node),
        "MPI_Comm_split_type");
  check(MPI_Comm_size(node, &w.local_size_), "MPI_Comm_size");
  MPI_Comm_free(&node);
}

Ranks::Session::~Session() {
  if (started_) MPI_Finalize();
}

std::vector<std::string> Ranks::gather(const std::string& bytes) const {
  if (size_ == 1) return {bytes};
  const int mine = static_cast<int>(bytes.size());
  std::vector<int> sizes(root() ? size_ : 0), offsets(root() ? size_ : 0);
  check(MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::string all;
  if (root()) {
    int total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[r] = total;
      total += sizes[r];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  check(
      MPI_Gatherv(bytes.data(), mine, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD),
      "MPI_Gatherv");
  std::vector<std::string> parts;
  for (int r = 0; r < static_cast<int>(sizes.size()); ++r) parts.push_back(all.substr(offsets[r], sizes[r]));
  return parts;
}

std::string Ranks::broadcast(const std::string& bytes) const {
  if (size_ == 1) return bytes;
  int n = static_cast<int>(bytes.size());
  check(MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = root() ? bytes : std::string(static_cast<std::size_t>(n), '\0');
  check(MPI_Bcast(out.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
}

void Ranks::barrier() const {
  if (size_ > 1) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

std::string mpi_description() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string s(text, static_cast<std::size_t>(length));
  const auto comma = s.find(',');
  return "MPI: " + (comma == std::string::npos ? s : s.substr(0, comma));
}
#else
Ranks::Session::Session(int& /*argc*/, char**& /*argv*/) {}
Ranks::Session::~Session() = default;
std::vector<std::string> Ranks::gather(const std::string& bytes) const { return {bytes}; }
std::string Ranks::broadcast(const std::string& bytes) const { return bytes; }
void Ranks::barrier() const {}
std::string mpi_description() { return "no MPI in this build"; }
#endif

}  // namespace pendular::cli
