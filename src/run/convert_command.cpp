// src/run/convert_command.cpp — `ringpatch convert`: pkdgrav ss files to snapshots and back.
#include <filesystem>
#include <iostream>

#include "ringpatch/core/error.hpp"
#include "ringpatch/io/ss_file.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/run/commands.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::run {
namespace fs = std::filesystem;

int convert(const parallel::Communicator& comm, const ConvertRequest& request) {
  auto ends = [](const std::string& path, const char* suffix) {
    return fs::path(path).extension() == suffix;
  };
  const bool to_snapshot = ends(request.in, ".ss") && ends(request.out, ".h5");
  const bool to_ss = ends(request.in, ".h5") && ends(request.out, ".ss");
  if (!to_snapshot && !to_ss)
    throw Error(ExitCode::usage, "convert " + request.in + " " + request.out +
                                     ": expected IN.ss OUT.h5 (pkdgrav to ringpatch) or IN.h5 "
                                     "OUT.ss (ringpatch to pkdgrav)");
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    const parallel::Communicator self = parallel::Communicator::self();
    if (to_ss) {
      const io::StateFile state = io::read_state_file(self, request.in);
      io::SsFile ss{state.header.time, request.reduced, state.particles};
      io::write_ss_file(request.out, ss);
      std::cout << "convert: " << ss.particles.size() << " particles of " << request.in << " -> "
                << request.out << (request.reduced ? " (reduced)" : " (standard)") << "\n";
      return;
    }
    io::SsFile ss = io::read_ss_file(request.in);
    const config::Params params =
        request.params.empty() ? config::Params::defaults() : load_params(self, request.params, {});
    const Scene scene = Scene::from(params);
    io::StateHeader header;
    header.time = ss.time;
    header.particle_count = ss.particles.size();
    if (!request.params.empty() && scene.frame == Frame::patch) {
      header.omega = scene.omega;
      header.lx = scene.lx;
      header.ly = scene.ly;
      // Perrine (2011) eq. (2.2): the canonical azimuthal momentum of the patch frame.
      for (std::size_t i = 0; i < ss.particles.size(); ++i)
        ss.particles.momentum_y[i] =
            ss.particles.velocity[1][i] + 2 * scene.omega * ss.particles.position[0][i];
    }
    io::write_state_file(self, request.out, header, ss.particles, params);
    std::cout << "convert: " << ss.particles.size() << " particles of " << request.in << " ("
              << (ss.reduced ? "reduced" : "standard") << ") -> " << request.out << "\n";
  });
  return 0;
}

}  // namespace ringpatch::run
