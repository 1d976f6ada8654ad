// apps/ringpatch.cpp — the `ringpatch` command line. Parses arguments with
// CLI11 and hands over to ringpatch::run; maps errors to the documented exit codes.
#include <CLI/CLI.hpp>

#include <iostream>

#include "ringpatch/core/error.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/run/commands.hpp"

int main(int argc, char** argv) {
  using namespace ringpatch;
  parallel::MpiSession mpi(argc, argv);
  const parallel::Communicator comm = parallel::Communicator::world();

  CLI::App app{"ringpatch: local (sliding patch) N-body simulations of dense planetary rings"};
  app.require_subcommand(1);
  run::RunRequest request;
  std::string restart, output;

  auto* run_cmd = app.add_subcommand("run", "Run a simulation");
  run_cmd->add_option("params", request.params_path, "Parameter file (TOML)")->required();
  run_cmd->add_option("--set", request.overrides, "Override a parameter: section.key=value");
  run_cmd->add_option("--output", output, "Output directory (overrides output.dir)");
  run_cmd->add_option("--restart", restart,
                      "Continue from a checkpoint file, or 'auto' for the newest");
  run_cmd->add_flag("--dry-run", request.dry_run, "Resolve parameters and report the plan only");

  std::string validate_path;
  std::vector<std::string> validate_overrides;
  auto* validate_cmd =
      app.add_subcommand("validate", "Check a parameter file, print the resolved set");
  validate_cmd->add_option("params", validate_path, "Parameter file (TOML)")->required();
  validate_cmd->add_option("--set", validate_overrides, "Override a parameter: section.key=value");

  bool markdown = false;
  auto* params_cmd = app.add_subcommand("params", "List every parameter key");
  params_cmd->add_flag("--markdown", markdown, "Markdown reference (docs/parameters.md)");

  std::string info_path;
  auto* info_cmd = app.add_subcommand("info", "Summarise a snapshot file");
  info_cmd->add_option("snapshot", info_path, "Snapshot (HDF5)")->required();

  run::AnalyzeRequest analyze_request;
  double equilibrium_start = -1;
  auto* analyze_cmd = app.add_subcommand(
      "analyze", "One row of population and ring statistics per snapshot (Perrine (2011) §3.2)");
  analyze_cmd->add_option("snapshots", analyze_request.snapshots, "Snapshots (HDF5)")->required();
  analyze_cmd->add_option("--out", analyze_request.out,
                          "Table (CSV; the same columns in its .h5 twin); stdout if not given");
  analyze_cmd->add_option("--equilibrium-start", equilibrium_start,
                          "Also the time averages (mean, 1 sigma) from this time on (orbits)");
  analyze_cmd->add_option("--rays", analyze_request.rays,
                          "Vertical test rays for the physical optical depth (default 100000)");
  analyze_cmd->add_option("--wake-cell", analyze_request.wake_cell,
                          "Cell of the surface-density grid of the wake spectrum (m, default 2)");
  analyze_cmd->add_option("--tau-cell", analyze_request.tau_cell,
                          "Cell of the local optical depth histogram (m, default 10)");
  analyze_cmd->add_option("--bodies", analyze_request.bodies,
                          "Bodies in the .h5 twin: all (default), aggregates or none");
  analyze_cmd->add_flag("--gap", analyze_request.gap,
                        "Also a moonlet's gap edges, half-width and edge-wave wavelengths "
                        "(Perrine (2011) §5.1.2)");
  analyze_cmd->add_option("--gap-centre", analyze_request.gap_centre,
                          "Radial position of the moonlet for --gap (m, default 0)");
  analyze_cmd->add_flag("--maps", analyze_request.maps,
                        "Also each snapshot's wake power spectrum and autocorrelation (.h5 twin)");
  analyze_cmd->add_option("--split", analyze_request.split,
                          "How ranks share the work: snapshots (each rank reads whole snapshots), "
                          "particles (all ranks share each snapshot: large snapshots) or auto "
                          "(default: particles when there are fewer snapshots than ranks)");

  run::ConvertRequest convert_request;
  auto* convert_cmd = app.add_subcommand(
      "convert", "pkdgrav ss file (.ss, standard or reduced) to a snapshot (.h5), or back");
  convert_cmd->add_option("in", convert_request.in, "Input (.ss or .h5)")->required();
  convert_cmd->add_option("out", convert_request.out, "Output (.h5 or .ss)")->required();
  convert_cmd->add_option("--params", convert_request.params,
                          "Parameter file giving the patch (Omega, lx, ly) for an ss input");
  convert_cmd->add_flag("--reduced", convert_request.reduced,
                        "Write the reduced ss format (floats, no velocities or spins)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    if (comm.is_root()) app.exit(e);
    return 0;
  } catch (const CLI::CallForAllHelp& e) {
    if (comm.is_root()) app.exit(e);
    return 0;
  } catch (const CLI::ParseError& e) {
    if (comm.is_root())
      std::cerr << "ringpatch: usage error: " << e.what() << " (see 'ringpatch --help')\n";
    return static_cast<int>(ExitCode::usage);
  }

  try {
    if (*run_cmd) {
      if (!output.empty()) request.output_dir = output;
      if (!restart.empty()) request.restart = restart;
      return run::run(comm, request);
    }
    if (*validate_cmd) return run::validate(comm, validate_path, validate_overrides);
    if (*params_cmd) return run::list_params(comm, markdown);
    if (*info_cmd) return run::info(comm, info_path);
    if (*convert_cmd) return run::convert(comm, convert_request);
    if (*analyze_cmd) {
      if (equilibrium_start >= 0) analyze_request.equilibrium_start = equilibrium_start;
      return run::analyze(comm, analyze_request);
    }
  } catch (const Error& e) {
    if (comm.is_root()) std::cerr << "ringpatch: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "ringpatch: internal error on rank " << comm.rank() << ": " << e.what() << "\n";
    if (comm.size() > 1) comm.abort(static_cast<int>(ExitCode::internal));
    return static_cast<int>(ExitCode::internal);
  }
  return 0;
}
