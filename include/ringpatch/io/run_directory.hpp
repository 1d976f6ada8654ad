// ringpatch/io/run_directory.hpp — the files of an output directory (docs/command_line.md):
// snapshot_NNNNN.h5, checkpoint_NNNNN.h5, snapshots.xmf (XDMF sidecar for ParaView) and the
// user's STOP file. Serial helpers: call them on rank 0.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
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

// `--restart auto`: the newest checkpoint of `dir` that reads whole (verify_checkpoint on this
// rank alone), after a warning line on `warnings` for every newer one that does not, naming it
// and why; nullopt when `dir` holds no checkpoint (a fresh start). Throws Error(io) when it holds
// checkpoints but none reads whole: a requeued job should stop there, not start its run afresh.
std::optional<std::filesystem::path> latest_whole_checkpoint(const std::filesystem::path& dir,
                                                             std::ostream& warnings);

// output.keep_checkpoints: with keep > 0, deletes the checkpoints of `dir` older (by index) than
// `written`, the one just written and renamed into place, except the keep - 1 newest of them;
// `written` and any later-indexed file are never deleted. Returns what it deleted. Throws
// Error(io) naming a file it cannot delete.
std::vector<std::filesystem::path> prune_checkpoints(const std::filesystem::path& dir,
                                                     std::int64_t keep,
                                                     const std::filesystem::path& written);

// Rewrites snapshots.xmf to list every snapshot in `dir` (temporary file + rename).
void write_xdmf_index(const std::filesystem::path& dir);

// Writes `text` to `path` through a temporary file and a rename. Throws Error(io).
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace ringpatch::io
