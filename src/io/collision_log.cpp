// src/io/collision_log.cpp — writing the collision log tables.
#include "ringpatch/io/collision_log.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <tuple>

#include "ringpatch/io/hdf5_handle.hpp"
#include "ringpatch/io/state_file.hpp"

namespace ringpatch::io {

std::string collision_log_name(std::int64_t step) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "collision_log_%010lld.h5", static_cast<long long>(step));
  return buffer;
}

void write_collision_log(const parallel::Communicator& comm, const std::string& path,
                         std::vector<collide::LoggedCollision> events, double from_time,
                         double to_time) {
  std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
    return std::tie(a.time, a.first_id, a.second_id) < std::tie(b.time, b.first_id, b.second_id);
  });
  const std::vector<std::uint64_t> counts = comm.all_gather(std::uint64_t{events.size()});
  const std::uint64_t total = std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
  const std::uint64_t first =
      std::accumulate(counts.begin(), counts.begin() + comm.rank(), std::uint64_t{0});
  std::vector<double> time, speed;
  std::vector<std::uint64_t> first_id, second_id;
  std::vector<std::int64_t> outcome, image;
  for (const auto& e : events) {
    time.push_back(e.time);
    speed.push_back(e.normal_speed);
    first_id.push_back(e.first_id);
    second_id.push_back(e.second_id);
    outcome.push_back(e.outcome);
    image.push_back(e.image_x);
  }
  write_hdf5_atomically(comm, path, [&](hid_t file, hid_t xfer) {
    Hdf5Handle g(H5Gcreate2(file, "/Collisions", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw std::runtime_error("cannot create group /Collisions");
    write_attribute(g.get(), "FromTime", from_time);
    write_attribute(g.get(), "ToTime", to_time);
    write_attribute(g.get(), "Count", static_cast<std::int64_t>(total));
    write_rows(g.get(), "Time", total, 1, first, time, xfer);
    write_rows(g.get(), "FirstID", total, 1, first, first_id, xfer);
    write_rows(g.get(), "SecondID", total, 1, first, second_id, xfer);
    write_rows(g.get(), "NormalSpeed", total, 1, first, speed, xfer);
    write_rows(g.get(), "Outcome", total, 1, first, outcome, xfer);
    write_rows(g.get(), "ImageX", total, 1, first, image, xfer);
  });
}

}  // namespace ringpatch::io
