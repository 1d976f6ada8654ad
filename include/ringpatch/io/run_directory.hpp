// ringpatch/io/run_directory.hpp — the files of an output directory (DESIGN.md contract):
// snapshot_NNNNN.h5, checkpoint_NNNNN.h5, snapshots.xmf (XDMF sidecar for ParaView) and the
// user's STOP file. Serial helpers: call them on rank 0.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ringpatch::io {

std::string snapshot_name(std::int64_t index);
std::string checkpoint_name(std::int64_t index);

// Creates the directory if needed and proves it writable. Throws Error(io) naming it.
void prepare_output_directory(const std::filesystem::path& dir);

// Files named prefix_NNNNN.h5 in `dir`, sorted by index.
std::vector<std::pair<std::int64_t, std::filesystem::path>> list_indexed(
    const std::filesystem::path& dir, const std::string& prefix);

std::optional<std::filesystem::path> latest_checkpoint(const std::filesystem::path& dir);

// Rewrites snapshots.xmf to list every snapshot in `dir` (temporary file + rename).
void write_xdmf_index(const std::filesystem::path& dir);

// Writes `text` to `path` through a temporary file and a rename. Throws Error(io).
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace ringpatch::io
