#pragma once
/// What the machine lets a run use, for the estimates every command makes before it starts.

namespace pendular {

/// The memory this process may use [bytes]: the smaller of the available memory (MemAvailable)
/// and the address-space limit (ulimit -v).
double usable_memory();

}  // namespace pendular
