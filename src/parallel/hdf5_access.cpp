// src/parallel/hdf5_access.cpp — MPI-IO property lists for parallel HDF5.
#include "ringpatch/parallel/hdf5_access.hpp"

#include <mpi.h>

#include <cstring>

namespace ringpatch::parallel {

hid_t collective_file_access(const Communicator& comm) {
  MPI_Comm mpi_comm;
  std::memcpy(&mpi_comm, comm.native(), sizeof mpi_comm);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, mpi_comm, MPI_INFO_NULL);
  return fapl;
}

hid_t collective_transfer() {
  const hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  return dxpl;
}

}  // namespace ringpatch::parallel
