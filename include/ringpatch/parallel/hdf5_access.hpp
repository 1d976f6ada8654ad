// ringpatch/parallel/hdf5_access.hpp — the MPI side of parallel HDF5: property lists that make
// file access and dataset transfers collective over a Communicator. Kept here so that io/ never
// touches an MPI handle.
#pragma once

#include <hdf5.h>

#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::parallel {

// A file-access property list using MPI-IO over `comm` (caller closes it with H5Pclose).
hid_t collective_file_access(const Communicator& comm);
// A dataset-transfer property list for collective MPI-IO (caller closes it).
hid_t collective_transfer();

}  // namespace ringpatch::parallel
