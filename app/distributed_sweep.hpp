#pragma once
/// A table's sweep divided across the ranks of an MPI run: rank r solves the points r, r + N,
/// r + 2N, ... (neighbouring St cost alike, so the shares balance), the outcomes travel to the
/// root as bytes and are put back in order, so the root's table is the serial one to the last
/// bit. A failure on any rank is raised on every rank, with the failing point's message.
#include <vector>

#include "app/ranks.hpp"
#include "sweep/sweep.hpp"

namespace pendular::cli {

/// Every outcome, in the order of `speeds`, on the root; an empty list on the other ranks.
std::vector<Outcome> distributed_sweep(const Case& c, const std::vector<double>& speeds, SolverKind solver,
                                       const Progress& progress, const Ranks& ranks);

}  // namespace pendular::cli
