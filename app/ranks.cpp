#include "app/ranks.hpp"

#include <algorithm>
#include <cstdint>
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
/// Started by mpirun/mpiexec (OpenMPI, MPICH's Hydra) or by srun with an MPI plugin (PMI, PMIx).
/// Slurm's own variables do not count: a plain `pendular` in a batch script has them too.
bool started_by_a_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"}) {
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

/// Point to point, in pieces of at most 1 GiB: MPI counts are `int`, and a large table's outcomes
/// pass 2^31 bytes.
std::vector<std::string> Ranks::gather(const std::string& bytes) const {
  if (size_ == 1) return {bytes};
  constexpr std::size_t piece = std::size_t{1} << 30;
  const int tag = 7;
  if (!root()) {
    const std::uint64_t n = bytes.size();
    check(MPI_Send(&n, 1, MPI_UINT64_T, 0, tag, MPI_COMM_WORLD), "MPI_Send");
    for (std::size_t at = 0; at < bytes.size(); at += piece) {
      const int count = static_cast<int>(std::min(piece, bytes.size() - at));
      check(MPI_Send(bytes.data() + at, count, MPI_CHAR, 0, tag, MPI_COMM_WORLD), "MPI_Send");
    }
    return {};
  }
  std::vector<std::string> parts{bytes};
  for (int r = 1; r < size_; ++r) {
    std::uint64_t n = 0;
    check(MPI_Recv(&n, 1, MPI_UINT64_T, r, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    std::string part(static_cast<std::size_t>(n), '\0');
    for (std::size_t at = 0; at < part.size(); at += piece) {
      const int count = static_cast<int>(std::min(piece, part.size() - at));
      check(MPI_Recv(part.data() + at, count, MPI_CHAR, r, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    }
    parts.push_back(std::move(part));
  }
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
