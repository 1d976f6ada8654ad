# The ringpatch library: one folder per concept (docs/ARCHITECTURE.md).
add_library(ringpatch
  aggregate/aggregates.cpp
  aggregate/body_energy.cpp
  aggregate/drift_bodies.cpp
  aggregate/loads.cpp
  aggregate/rigid_body.cpp
  aggregate/rigid_impact.cpp
  aggregate/rotation.cpp
  aggregate/sticking_rules.cpp
  analysis/body_sizes.cpp
  analysis/gap_profile.cpp
  analysis/patch_grid.cpp
  analysis/power_law_fit.cpp
  analysis/ring_structure.cpp
  analysis/snapshot_analysis.cpp
  analysis/touching_groups.cpp
  analysis/wake_spectrum.cpp
  core/particle_store.cpp
  core/progress.cpp
  core/random.cpp
  core/units.cpp
  ${CMAKE_BINARY_DIR}/generated/build_info.cpp
  collide/brute_force.cpp
  collide/cell_grid.cpp
  collide/collisions.cpp
  collide/energy_ledger.cpp
  collide/event_drift.cpp
  collide/hard_sphere.cpp
  collide/known_set.cpp
  collide/overlap_repulsion.cpp
  collide/overlaps.cpp
  collide/kept_predictions.cpp
  collide/prediction_bound.cpp
  collide/restitution.cpp
  config/aggregate_model.cpp
  config/params.cpp
  config/schema.cpp
  scene/random_ring.cpp
  scene/random_wrap.cpp
  scene/scene.cpp
  scene/sheared_boundary.cpp
  gravity/direct_sum.cpp
  gravity/essential_tree.cpp
  gravity/float_walk.cpp
  gravity/kd_tree.cpp
  gravity/perturber.cpp
  gravity/replicas.cpp
  gravity/self_gravity.cpp
  gravity/tree_walk.cpp
  integrate/leapfrog.cpp
  integrate/simulation.cpp
  parallel/communicator.cpp
  parallel/hdf5_access.cpp
  parallel/migration.cpp
  parallel/orb_decomposition.cpp
  io/collision_log.cpp
  io/hdf5_handle.cpp
  io/run_directory.cpp
  io/ss_file.cpp
  io/state_file.cpp
  run/analyze_command.cpp
  run/assemble_modules.cpp
  run/convert_command.cpp
  run/info_command.cpp
  run/initial_state.cpp
  run/load_params.cpp
  run/output_writer.cpp
  run/params_command.cpp
  run/run_command.cpp
  run/run_report.cpp
  run/stop_monitor.cpp
  run/validate_command.cpp
)
add_library(ringpatch::ringpatch ALIAS ringpatch)
# The float gravity kernels are written as plain a * b + c: let them be fused (FMA).
set_source_files_properties(gravity/float_walk.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
target_include_directories(ringpatch PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# mpi.h from C++ would pull in the deprecated C++ bindings; we use the C API only.
target_compile_definitions(ringpatch PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
# Installed consumers get every dependency from ringpatchConfig.cmake (cmake/); the warning,
# -march=native and sanitizer options are this build's own (BUILD_INTERFACE: never exported).
target_link_libraries(ringpatch
  PUBLIC Eigen3::Eigen MPI::MPI_C HDF5::HDF5 tomlplusplus::tomlplusplus
  PRIVATE $<BUILD_INTERFACE:ringpatch_options> GSL::gsl PkgConfig::FFTW3 OpenMP::OpenMP_CXX)
