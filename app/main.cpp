/// pendular: wet binary collisions of liquid-coated spheres. Exit status 0 on success, 2 for bad
/// input (the message names the field, its value and the allowed range), 1 for a numerical
/// failure (with the solver's own diagnosis).
#include <cstdlib>
#include <iostream>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <gsl/gsl_errno.h>
#include <hdf5.h>

#include "pendular/version.hpp"
#include "app/commands.hpp"
#include "app/ranks.hpp"
#include "pendular/errors.hpp"

namespace {

/// The message of a failure, printed once: by the only process or by the root of an MPI run
/// (every rank fails alike, with the same status).
void report(const char* kind, const char* what) {
  if (pendular::cli::Ranks::world().root()) std::cerr << "pendular: " << kind << what << '\n';
}

/// For the SPH commands, OpenMP's threads sleep rather than spin while they wait between the
/// parallel loops. Spinning, two runs sharing the two cores of a machine at two threads each were
/// 4x slower than at one thread each; sleeping, 1.1x (and an idle 10 um collision on two threads
/// 2.5 % slower than spinning). libgomp reads OMP_WAIT_POLICY once, as it is loaded, before main:
/// when it is unset, pendular sets it and executes itself again, once (a policy the user set is
/// kept, and then nothing is executed again: e.g. under valgrind, set it).
void wait_passively_in_openmp(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  // the command is the first argument that is not an option (mpirun passes none before it)
  const std::string command = argc > 1 ? argv[1] : "";
  if (command != "sph" && command != "sph-study") return;
  if (setenv("OMP_WAIT_POLICY", "passive", 0) != 0) return;
  execv("/proc/self/exe", argv);  // returns only if it failed: then the policy stays as it was
  unsetenv("OMP_WAIT_POLICY");    // (so that the summary does not record a policy libgomp never read)
}

}  // namespace

int main(int argc, char** argv) {
  wait_passively_in_openmp(argc, argv);
  const pendular::cli::Ranks::Session mpi(argc, argv);
  gsl_set_error_handler_off();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  CLI::App app{"pendular: wet binary collisions of liquid-coated spheres, e(St) and St_c", "pendular"};
  app.set_version_flag("--version", std::string(pendular::build::version) + " (" + pendular::build::git_revision +
                                        "; " + pendular::cli::mpi_description() + ")");
  app.require_subcommand(1);
  pendular::cli::register_commands(app);
  if (argc == 1) {  // bare `pendular`: what it can do
    std::cout << app.help();
    return 0;
  }
  const pendular::cli::Ranks& ranks = pendular::cli::Ranks::world();
  if (const std::string command = argv[1];
      ranks.size() > 1 && command.front() != '-' && command != "table" && command != "sph-study") {
    report("bad input: ",
           ("under mpirun only table and sph-study divide their work across ranks; `pendular " + command +
            "` would run whole on each of the " + std::to_string(ranks.size()) + " ranks: run it without mpirun")
               .c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    report("", e.what());
    return 2;
  } catch (const pendular::InputError& e) {
    report("bad input: ", e.what());
    return 2;
  } catch (const pendular::NumericalError& e) {
    report("numerical failure: ", e.what());
    return 1;
  } catch (const std::exception& e) {
    report("error: ", e.what());
    return 1;
  }
  return 0;
}
