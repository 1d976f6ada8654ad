# cmake/install.cmake — what `cmake --install` puts under the prefix: the `ringpatch` program, the
# library with its headers, the CMake package (ringpatchConfig.cmake, version file, exported
# target ringpatch::ringpatch) and the pkg-config file ringpatch.pc. Included by the top level.
include(CMakePackageConfigHelpers)

set(RINGPATCH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ringpatch)

install(TARGETS ringpatch_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ringpatch EXPORT ringpatchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Every header: the umbrella <ringpatch/ringpatch.hpp> includes most of them transitively.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ringpatch DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

install(EXPORT ringpatchTargets NAMESPACE ringpatch:: DESTINATION ${RINGPATCH_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/ringpatchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ringpatchConfig.cmake INSTALL_DESTINATION ${RINGPATCH_INSTALL_CMAKEDIR})
# 0.x: a new minor version may change the public API, so only the same minor version matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ringpatchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ringpatchConfig.cmake
  ${PROJECT_BINARY_DIR}/ringpatchConfigVersion.cmake DESTINATION ${RINGPATCH_INSTALL_CMAKEDIR})

# --- ringpatch.pc ---
# pkg-config flags of CMake's libraries: /dir/libfoo.so -> -L/dir -lfoo, flags kept as they are.
function(ringpatch_pkg_config_libs out)
  set(flags "")
  foreach(lib IN LISTS ARGN)
    if(lib MATCHES "^-")
      list(APPEND flags "${lib}")
    elseif(lib MATCHES "^(.*)/lib([^/]+)\\.(so|a)(\\.[0-9.]+)?$")
      # The linker searches its own directories anyway; an explicit -L there would come first.
      if(NOT CMAKE_MATCH_1 IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
        list(APPEND flags "-L${CMAKE_MATCH_1}")
      endif()
      list(APPEND flags "-l${CMAKE_MATCH_2}")
    elseif(lib MATCHES "^/")
      list(APPEND flags "${lib}")
    elseif(NOT lib STREQUAL "")
      list(APPEND flags "-l${lib}")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES flags)
  list(JOIN flags " " flags)
  set(${out} "${flags}" PARENT_SCOPE)
endfunction()

# MPI and parallel HDF5 have no portable pkg-config names (hdf5-openmpi, hdf5-mpich, ompi-c,
# mpich, ...), so their flags are the ones this build found.
set(pc_cflags "")
foreach(dir IN LISTS HDF5_INCLUDE_DIRS MPI_C_INCLUDE_DIRS)
  string(APPEND pc_cflags " -I${dir}")
endforeach()
list(REMOVE_DUPLICATES HDF5_DEFINITIONS)
foreach(def IN LISTS HDF5_DEFINITIONS)
  string(APPEND pc_cflags " ${def}")
endforeach()
string(APPEND pc_cflags " -DOMPI_SKIP_MPICXX=1 -DMPICH_SKIP_MPICXX=1")
ringpatch_pkg_config_libs(pc_public_libs ${HDF5_C_LIBRARIES} ${MPI_C_LIBRARIES})
# A static libringpatch needs its private dependencies on the consumer's link line too.
get_target_property(ringpatch_type ringpatch TYPE)
if(ringpatch_type STREQUAL "STATIC_LIBRARY")
  set(pc_requires "eigen3 tomlplusplus gsl fftw3")
  set(pc_requires_private "")
  set(pc_libs "${pc_public_libs} ${OpenMP_CXX_FLAGS}")
  set(pc_libs_private "")
else()
  set(pc_requires "eigen3 tomlplusplus")
  set(pc_requires_private "gsl fftw3")
  set(pc_libs "${pc_public_libs}")
  set(pc_libs_private "${OpenMP_CXX_FLAGS}")
endif()
# The prefix relative to the .pc file, so `cmake --install --prefix P` gives a correct file.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  message(FATAL_ERROR "ringpatch.pc needs a relative CMAKE_INSTALL_LIBDIR, not ${CMAKE_INSTALL_LIBDIR}")
endif()
file(RELATIVE_PATH pc_prefix_from_pcfiledir "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" pc_prefix_from_pcfiledir "${pc_prefix_from_pcfiledir}")
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(pc_includedir "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(pc_includedir "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/ringpatch.pc.in ${PROJECT_BINARY_DIR}/ringpatch.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ringpatch.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
