/// pendular: wet binary collisions of liquid-coated spheres. Exit status 0 on success, 2 for bad
/// input (the message names the field, its value and the allowed range), 1 for a numerical
/// failure (with the solver's own diagnosis).
#include <iostream>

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

}  // namespace

int main(int argc, char** argv) {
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
