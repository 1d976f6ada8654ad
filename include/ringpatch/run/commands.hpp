// ringpatch/run/commands.hpp — the subcommands of the `ringpatch` program (run, validate, params,
// info, analyze, convert; one file each in src/run/). Each returns the process exit code;
// apps/ringpatch.cpp only parses the command line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ringpatch/config/params.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::run {

struct RunRequest {
  std::string params_path;
  std::vector<std::string> overrides;
  std::optional<std::string> output_dir;
  std::optional<std::string> restart;  // a checkpoint path, or "auto"
  bool dry_run = false;
};

// Reads the parameter file on rank 0, shares its text, and parses it on every rank.
config::Params load_params(const parallel::Communicator& comm, const std::string& path,
                           const std::vector<std::string>& overrides);

int run(const parallel::Communicator& comm, const RunRequest& request);
int validate(const parallel::Communicator& comm, const std::string& path,
             const std::vector<std::string>& overrides);
int list_params(const parallel::Communicator& comm, bool markdown);
int info(const parallel::Communicator& comm, const std::string& snapshot);

// `ringpatch analyze`: one row per snapshot (snapshots shared out over the ranks), as CSV on
// stdout or in `out` (+ the same columns in OUT's .h5 twin); with an equilibrium start (orbits)
// also the time averages (printed, and in OUT_averages.csv).
struct AnalyzeRequest {
  std::vector<std::string> snapshots;
  std::string out;
  std::optional<double> equilibrium_start;
  std::uint64_t rays = 100000;
  double wake_cell = 2.0, tau_cell = 10.0;  // m
  std::string bodies = "all";               // all | aggregates | none (the /Bodies tables)
  bool maps = false;                        // /Wakes power spectra and autocorrelations
  bool gap = false;       // a moonlet's gap and edge waves (Perrine (2011) §5.1.2)
  double gap_centre = 0;  // m
  // snapshots: snapshot k is read whole by rank k mod size; particles: every rank reads a part of
  // every snapshot (its memory is then a share of the largest); auto: particles when there are
  // fewer snapshots than ranks.
  std::string split = "auto";
};
int analyze(const parallel::Communicator& comm, const AnalyzeRequest& request);

// `ringpatch convert IN OUT`: a pkdgrav ss file (.ss) to a snapshot (.h5) or back; `params`
// gives the patch (Omega, lx, ly) an ss file does not carry; `reduced` writes the reduced format.
struct ConvertRequest {
  std::string in, out, params;
  bool reduced = false;
};
int convert(const parallel::Communicator& comm, const ConvertRequest& request);

}  // namespace ringpatch::run
