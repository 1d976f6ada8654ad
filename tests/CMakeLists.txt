# Tests (ctest labels: unit, physics, mpi, regression, validation) and kernel benchmarks.
