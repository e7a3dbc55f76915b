#pragma once
/// The one way pendular runs gnuplot (Debian's gnuplot-nox) on a script it wrote beside its data.
///
/// The rule: gnuplot is started directly (posix_spawnp, no shell), with the plot's folder as its
/// working directory and the script's bare file name as its one argument. Nothing is ever pasted
/// into a shell command line, so a folder name may hold any character (a quote, a space, a `$`)
/// and needs no quoting at all; the scripts name their data files relative to that folder.
/// gnuplot's own output goes to /dev/null, so stdout stays clean for `--json`. Inside a script,
/// texts (titles, file names) are written in gnuplot's single quotes through gnuplot_quoted.
#include <filesystem>
#include <string>
#include <string_view>

namespace pendular::io {

/// Whether an executable `gnuplot` is on PATH.
[[nodiscard]] bool gnuplot_installed();

/// Runs `gnuplot script_name` in `folder` (the rule above). Returns true when gnuplot ran and
/// exited 0. Otherwise it prints one warning on stderr naming the script and returns false:
/// gnuplot is not installed (the script stays for later) or it failed on the script.
bool run_gnuplot(const std::filesystem::path& folder, const std::string& script_name);

/// `text` as a gnuplot single-quoted string, quotes included: 'it''s' for it's (in single quotes
/// gnuplot reads '' as one quote and nothing else as special; a line break becomes a space).
[[nodiscard]] std::string gnuplot_quoted(std::string_view text);

}  // namespace pendular::io
