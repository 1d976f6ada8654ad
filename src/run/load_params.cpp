// src/run/load_params.cpp — a parameter file read on rank 0 and parsed on every rank.
#include <fstream>
#include <sstream>

#include "ringpatch/core/error.hpp"
#include "ringpatch/run/commands.hpp"

namespace ringpatch::run {

config::Params load_params(const parallel::Communicator& comm, const std::string& path,
                           const std::vector<std::string>& overrides) {
  std::string text;
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw input_error("parameter file '" + path + "' does not exist or is not readable");
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  });
  comm.broadcast(text);
  return config::Params::parse(text, path, overrides);
}

}  // namespace ringpatch::run
