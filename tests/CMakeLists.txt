# Tests (ctest labels: unit, physics, mpi, regression, validation) and kernel benchmarks.
# mpirun as root (CI, containers) needs these two variables; beyond 2 ranks on 2 cores, oversubscribe.
set(RINGPATCH_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_library(ringpatch_test_main OBJECT tools/mpi_gtest_main.cpp)
target_link_libraries(ringpatch_test_main PUBLIC ringpatch::ringpatch GTest::gtest)

# ringpatch_gtest(NAME LABEL SOURCES... [RANKS n...]): one binary, run serially and under mpirun.
function(ringpatch_gtest name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;RANKS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:ringpatch_test_main>)
  target_link_libraries(${name} PRIVATE ringpatch::ringpatch GTest::gtest ringpatch_options)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${label}" ENVIRONMENT "${RINGPATCH_MPI_ENV}")
  foreach(np IN LISTS ARG_RANKS)
    add_test(NAME ${name}_np${np} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:${name}>)
    set_tests_properties(${name}_np${np} PROPERTIES LABELS "${label};mpi" ENVIRONMENT "${RINGPATCH_MPI_ENV}"
      PROCESSORS ${np})
  endforeach()
endfunction()

ringpatch_gtest(test_epicycles physics SOURCES physics/test_epicycles.cpp)
ringpatch_gtest(test_particle_store unit SOURCES unit/test_particle_store.cpp)
ringpatch_gtest(test_params unit SOURCES unit/test_params.cpp)
ringpatch_gtest(test_units unit SOURCES unit/test_units.cpp)
ringpatch_gtest(test_analysis unit SOURCES unit/test_analysis.cpp)
ringpatch_gtest(test_random_ring unit SOURCES unit/test_random_ring.cpp)
ringpatch_gtest(test_boundary unit SOURCES unit/test_boundary.cpp)
ringpatch_gtest(test_collide unit SOURCES unit/test_collide.cpp)
ringpatch_gtest(test_collisions physics SOURCES physics/test_collisions.cpp RANKS 2 3)
ringpatch_gtest(test_granular physics SOURCES physics/test_granular.cpp RANKS 2)
ringpatch_gtest(test_parallel unit SOURCES unit/test_parallel.cpp RANKS 2 3)

# Command-line regression tests (bash + h5diff from hdf5-tools).
function(ringpatch_script name labels)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/${name}.sh)
  set_tests_properties(${name} PROPERTIES LABELS "${labels}"
    ENVIRONMENT "RINGPATCH_EXE=$<TARGET_FILE:ringpatch_app>;MPIEXEC=${MPIEXEC_EXECUTABLE};RINGPATCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};${RINGPATCH_MPI_ENV}"
    PROCESSORS 2)
endfunction()
ringpatch_script(ranks_bitwise "regression;mpi")
ringpatch_script(restart_bitwise "regression;mpi")
ringpatch_script(bad_input "regression")
ringpatch_script(stop_resume "regression;mpi")
ringpatch_script(collisions_cli "regression;mpi")
ringpatch_script(cli "regression")
ringpatch_script(aggregates_cli "regression")
ringpatch_script(run_suite "regression")
ringpatch_script(analyze_cli "regression;mpi")
ringpatch_script(convert_cli "regression")

# Kernel benchmarks (not tests): build/release/bin/bench_leapfrog.
if(RINGPATCH_BUILD_BENCHMARKS)
  add_executable(bench_leapfrog benchmarks/bench_leapfrog.cpp)
  target_link_libraries(bench_leapfrog PRIVATE ringpatch::ringpatch benchmark::benchmark ringpatch_options)
  add_executable(bench_gravity_kernels benchmarks/bench_gravity_kernels.cpp)
  target_link_libraries(bench_gravity_kernels PRIVATE ringpatch::ringpatch benchmark::benchmark ringpatch_options)
  add_executable(bench_collisions benchmarks/bench_collisions.cpp)
  target_link_libraries(bench_collisions PRIVATE ringpatch::ringpatch ringpatch_options)
  add_executable(bench_rotation benchmarks/bench_rotation.cpp)
  target_link_libraries(bench_rotation PRIVATE ringpatch::ringpatch benchmark::benchmark GSL::gsl ringpatch_options)
  add_executable(bench_gravity benchmarks/bench_gravity.cpp)
  target_link_libraries(bench_gravity PRIVATE ringpatch::ringpatch ringpatch_options OpenMP::OpenMP_CXX)
endif()
ringpatch_gtest(test_gravity physics SOURCES physics/test_gravity.cpp RANKS 2 3)
ringpatch_gtest(test_rigid_bodies physics SOURCES physics/test_rigid_bodies.cpp)
target_link_libraries(test_rigid_bodies PRIVATE GSL::gsl)
ringpatch_gtest(test_aggregates physics SOURCES physics/test_aggregates.cpp RANKS 2 3)
ringpatch_gtest(test_moonlets physics SOURCES physics/test_moonlets.cpp RANKS 2)
# Long physics validations (ctest -L validation; not in CI).
add_test(NAME validation_aggregates COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/validation/aggregates.sh)
set_tests_properties(validation_aggregates PROPERTIES LABELS "validation" TIMEOUT 7200)
add_test(NAME validation_suite_small COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/validation/suite_small.sh)
set_tests_properties(validation_suite_small PROPERTIES LABELS "validation" TIMEOUT 10800)
