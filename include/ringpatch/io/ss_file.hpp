// ringpatch/io/ss_file.hpp — pkdgrav's "ss" particle files (docs/file_formats.md, "pkdgrav ss
// files"): big-endian XDR, a 16-byte header (double time, int32 count, int32 magic: -1 standard,
// -10101 reduced) and one record per particle — standard: double mass, radius, pos[3], vel[3],
// spin[3], int32 color, int32 org_idx (96 bytes); reduced: float mass, radius, pos[3], int32 color,
// org_idx (28 bytes). org_idx < 0 marks aggregate membership (aggregate = -1 - org_idx). Units:
// G = 1 with length 1 AU and time 1 yr / 2 pi (Julian year), mass derived from G.
#pragma once

#include <cstdint>
#include <string>

#include "ringpatch/core/particle_store.hpp"

namespace ringpatch::io {

struct SsUnits {
  static constexpr double length = 1.495978707e11;                      // m (IAU 2012 au)
  static constexpr double time = 365.25 * 86400.0 / 6.283185307179586;  // s (yr / 2 pi)
  static double mass();                                                 // kg: length^3 / (G time^2)
  static double velocity() { return length / time; }
};

struct SsFile {
  double time = 0;  // s
  bool reduced = false;
  ParticleStore particles;  // SI; ids are the record index; aggregate ids from org_idx
};

// Throws Error(no_input / io) naming the file and what is wrong (size, magic, count).
SsFile read_ss_file(const std::string& path);
// Written through a temporary name and renamed. Free particles keep their id as org_idx.
void write_ss_file(const std::string& path, const SsFile& file);

}  // namespace ringpatch::io
