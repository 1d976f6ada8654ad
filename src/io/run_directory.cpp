// src/io/run_directory.cpp — output directory layout, the XDMF sidecar, which checkpoint
// `--restart auto` takes and which ones output.keep_checkpoints deletes.
#include "ringpatch/io/run_directory.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "ringpatch/core/error.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::io {
namespace fs = std::filesystem;

namespace {
std::string indexed_name(const char* prefix, std::int64_t index) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%s_%05lld.h5", prefix, static_cast<long long>(index));
  return buffer;
}
}  // namespace

std::string snapshot_name(std::int64_t index) {
  return indexed_name("snapshot", index);
}
std::string checkpoint_name(std::int64_t index) {
  return indexed_name("checkpoint", index);
}

void prepare_output_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io_error("cannot create output directory '" + dir.string() + "': " + ec.message());
  const fs::path probe = dir / ".ringpatch_write_test";
  {
    std::ofstream out(probe);
    if (!out || !(out << "ok") || !(out.flush()))
      throw io_error("output directory '" + dir.string() + "' is not writable");
  }
  fs::remove(probe, ec);
}

std::vector<std::pair<std::int64_t, fs::path>> list_indexed(const fs::path& dir,
                                                            const std::string& prefix) {
  std::vector<std::pair<std::int64_t, fs::path>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  const std::regex pattern(prefix + "_([0-9]{5,})\\.h5");
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, pattern)) out.emplace_back(std::stoll(m[1].str()), entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<fs::path> latest_whole_checkpoint(const fs::path& dir, std::ostream& warnings) {
  const auto all = list_indexed(dir, "checkpoint");
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    try {
      verify_checkpoint(parallel::Communicator::self(), it->second.string());
      return it->second;
    } catch (const Error& e) {
      warnings << "warning: --restart auto: " << e.what() << "; passing over it" << std::endl;
    }
  }
  if (all.empty()) return std::nullopt;
  const std::string what = all.size() == 1
                               ? "the only checkpoint in '" + dir.string() + "' does not read whole"
                               : "none of the " + std::to_string(all.size()) + " checkpoints in '" +
                                     dir.string() + "' reads whole";
  throw io_error("--restart auto: " + what +
                 " (see the warnings above); not starting afresh over them: restore a good one, "
                 "or remove them (or give another --output) to start a new run");
}

std::vector<fs::path> prune_checkpoints(const fs::path& dir, std::int64_t keep,
                                        const fs::path& written) {
  std::vector<fs::path> removed;
  if (keep <= 0) return removed;
  const auto all = list_indexed(dir, "checkpoint");
  const auto newest = std::find_if(all.begin(), all.end(), [&](const auto& entry) {
    return entry.second.filename() == written.filename();
  });
  if (newest == all.end()) return removed;
  // The just written one counts as the first kept; older ones beyond the rest of `keep` go.
  const auto older = newest - all.begin();
  for (std::ptrdiff_t k = 0; k < older - (keep - 1); ++k) {
    const fs::path& path = all[static_cast<std::size_t>(k)].second;
    std::error_code ec;
    fs::remove(path, ec);
    if (ec)
      throw io_error("output.keep_checkpoints: cannot delete the old checkpoint '" + path.string() +
                     "': " + ec.message());
    removed.push_back(path);
  }
  return removed;
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out || !(out << text) || !out.flush()) {
      std::error_code ec;
      fs::remove(temporary, ec);
      throw io_error("cannot write '" + path.string() + "'");
    }
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) throw io_error("cannot rename '" + temporary.string() + "': " + ec.message());
}

void write_xdmf_index(const fs::path& dir) {
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"ringpatch\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [index, path] : list_indexed(dir, "snapshot")) {
    const StateHeader h = read_header(path.string());
    const std::string file = path.filename().string();
    const std::string n = std::to_string(h.particle_count);
    auto item = [&](const char* name, const char* type, const char* number, int precision,
                    int width) {
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << type
        << "\" Center=\"Node\">\n"
        << "     <DataItem Dimensions=\"" << n << (width > 1 ? " " + std::to_string(width) : "")
        << "\" NumberType=\"" << number << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
        << file << ":/PartType1/" << name << "</DataItem>\n    </Attribute>\n";
    };
    x << "   <Grid Name=\"snapshot_" << index << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << h.time << "\" />\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" />\n"
      << "    <Geometry GeometryType=\"XYZ\">\n     <DataItem Dimensions=\"" << n
      << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file
      << ":/PartType1/Coordinates</DataItem>\n    </Geometry>\n";
    item("Velocities", "Vector", "Float", 8, 3);
    item("Spins", "Vector", "Float", 8, 3);
    item("Masses", "Scalar", "Float", 8, 1);
    item("Radii", "Scalar", "Float", 8, 1);
    item("AggregateIDs", "Scalar", "Int", 8, 1);
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_atomically(dir / "snapshots.xmf", x.str());
}

}  // namespace ringpatch::io
