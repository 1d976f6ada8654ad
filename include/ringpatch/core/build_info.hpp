// ringpatch/core/build_info.hpp — provenance written to /Code of every output file.
#pragma once

#include <string>

namespace ringpatch::build_info {

std::string version();
std::string git_revision();
std::string compiler();
std::string library_versions();

}  // namespace ringpatch::build_info
