// src/io/ss_file.cpp — pkdgrav ss files, standard and reduced (docs/file_formats.md).
#include "ringpatch/io/ss_file.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/io/run_directory.hpp"

namespace ringpatch::io {

namespace {

constexpr std::int32_t standard_magic = -1, reduced_magic = -10101;
constexpr std::size_t header_bytes = 16, standard_bytes = 96, reduced_bytes = 28;

// XDR is big-endian.
template <class T>
T big_endian(T value) {
  if constexpr (std::endian::native == std::endian::big) return value;
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  U bits;
  std::memcpy(&bits, &value, sizeof bits);
  if constexpr (sizeof(T) == 8)
    bits = __builtin_bswap64(bits);
  else
    bits = __builtin_bswap32(bits);
  std::memcpy(&value, &bits, sizeof bits);
  return value;
}

class Reader {
 public:
  explicit Reader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <class T>
  T take() {
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return big_endian(value);
  }

 private:
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

class Writer {
 public:
  template <class T>
  void put(T value) {
    value = big_endian(value);
    const char* p = reinterpret_cast<const char*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof value);
  }
  std::string bytes;
};

}  // namespace

double SsUnits::mass() {
  return length * length * length / (constants::gravitational_constant * time * time);
}

SsFile read_ss_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error("'" + path + "' does not exist or is not readable");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  if (bytes.size() < header_bytes)
    throw input_error("'" + path + "': " + std::to_string(bytes.size()) +
                      " bytes, shorter than the 16-byte ss header");
  Reader r(bytes);
  SsFile out;
  out.time = r.take<double>() * SsUnits::time;
  const std::int32_t count = r.take<std::int32_t>(), magic = r.take<std::int32_t>();
  if (magic != standard_magic && magic != reduced_magic)
    throw input_error("'" + path + "': magic number " + std::to_string(magic) +
                      " in the ss header; expected -1 (standard) or -10101 (reduced)");
  out.reduced = magic == reduced_magic;
  const std::size_t record = out.reduced ? reduced_bytes : standard_bytes;
  if (count < 0 || bytes.size() != header_bytes + static_cast<std::size_t>(count) * record)
    throw input_error("'" + path + "': the header promises " + std::to_string(count) + " " +
                      (out.reduced ? "reduced" : "standard") + " records (" +
                      std::to_string(header_bytes + static_cast<std::size_t>(count) * record) +
                      " bytes), the file has " + std::to_string(bytes.size()) + " bytes");
  const double m = SsUnits::mass(), l = SsUnits::length, v = SsUnits::velocity();
  for (std::int32_t k = 0; k < count; ++k) {
    ParticleRecord p{};
    p.id = static_cast<std::uint64_t>(k);
    if (out.reduced) {
      p.mass = r.take<float>() * m;
      p.radius = r.take<float>() * l;
      for (double& x : p.position) x = r.take<float>() * l;
    } else {
      p.mass = r.take<double>() * m;
      p.radius = r.take<double>() * l;
      for (double& x : p.position) x = r.take<double>() * l;
      for (double& x : p.velocity) x = r.take<double>() * v;
      for (double& x : p.spin) x = r.take<double>() / SsUnits::time;
    }
    r.take<std::int32_t>();  // colour: display only
    const std::int32_t org_idx = r.take<std::int32_t>();
    p.aggregate_id = org_idx < 0 ? -1 - static_cast<std::int64_t>(org_idx) : -1;
    p.momentum_y = p.velocity[1];  // the reader of initial conditions sets eq. (2.2) from the frame
    out.particles.append(p);
  }
  return out;
}

void write_ss_file(const std::string& path, const SsFile& file) {
  const ParticleStore& p = file.particles;
  Writer w;
  w.put(file.time / SsUnits::time);
  w.put(static_cast<std::int32_t>(p.size()));
  w.put(file.reduced ? reduced_magic : standard_magic);
  const double m = SsUnits::mass(), l = SsUnits::length, v = SsUnits::velocity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::int64_t a = p.aggregate_id[i];
    // pkdgrav colours: 3 (green) for free particles, 4 + aggregate id mod 12 for members.
    const auto colour = static_cast<std::int32_t>(a < 0 ? 3 : 4 + a % 12);
    const auto org_idx =
        static_cast<std::int32_t>(a < 0 ? static_cast<std::int64_t>(p.id[i]) : -1 - a);
    if (file.reduced) {
      w.put(static_cast<float>(p.mass[i] / m));
      w.put(static_cast<float>(p.radius[i] / l));
      for (int k = 0; k < 3; ++k) w.put(static_cast<float>(p.position[k][i] / l));
    } else {
      w.put(p.mass[i] / m);
      w.put(p.radius[i] / l);
      for (int k = 0; k < 3; ++k) w.put(p.position[k][i] / l);
      for (int k = 0; k < 3; ++k) w.put(p.velocity[k][i] / v);
      for (int k = 0; k < 3; ++k) w.put(p.spin[k][i] * SsUnits::time);
    }
    w.put(colour);
    w.put(org_idx);
  }
  write_text_atomically(path, w.bytes);
}

}  // namespace ringpatch::io
