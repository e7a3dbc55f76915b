#pragma once
/// Which solver can run which case: the one predicate that every solver checks before it starts
/// and every caller asks before it picks a solver (sweeps, the discrepancy workflow), built from
/// the capability flags of the switch and effect descriptors (src/switches.hpp, src/effects.hpp).
#include <optional>
#include <string>

#include "src/case.hpp"

namespace pendular {

/// Why `solver` cannot run `c` (a message naming the field and what to use instead), or nothing
/// when it can. The reference runs every valid case; the closed form needs a film integral, no
/// effects and no time; the fixed-step DEM keeps the seed's model (no effects).
[[nodiscard]] std::optional<std::string> unsupported(const Case& c, SolverKind solver);

/// Throws InputError with the reason unless `solver` can run `c`.
void require_supported(const Case& c, SolverKind solver);

}  // namespace pendular
