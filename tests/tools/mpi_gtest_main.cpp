// tests/tools/mpi_gtest_main.cpp — GoogleTest main that brackets the tests with MPI_Init /
// MPI_Finalize, so the same test binaries run serially and under mpirun. Only rank 0 prints.
#include <gtest/gtest.h>

#include "ringpatch/parallel/communicator.hpp"

int main(int argc, char** argv) {
  ringpatch::parallel::MpiSession mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (ringpatch::parallel::Communicator::world().rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
