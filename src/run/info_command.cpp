// src/run/info_command.cpp — `ringpatch info`: a one-line summary of a snapshot's header.
#include <filesystem>
#include <sstream>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/run/commands.hpp"
#include "ringpatch/run/run_report.hpp"

namespace ringpatch::run {
namespace fs = std::filesystem;

int info(const parallel::Communicator& comm, const std::string& snapshot) {
  io::StateHeader h;
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    if (!fs::exists(snapshot)) throw input_error("'" + snapshot + "' does not exist");
    h = io::read_header(snapshot);
  });
  std::ostringstream s;
  s << snapshot << ": " << h.particle_count << " particles, t = " << h.time << " s";
  if (h.omega > 0) s << " (" << h.time * h.omega / constants::two_pi << " orbits)";
  s << ", step " << h.step << ", patch " << h.lx << " x " << h.ly << " m, Omega " << h.omega
    << " 1/s";
  say(comm, s.str());
  return 0;
}

}  // namespace ringpatch::run
