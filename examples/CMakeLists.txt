# examples/CMakeLists.txt — programs that use an installed ringpatch as an outside project does:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build ...
cmake_minimum_required(VERSION 3.25)
project(ringpatch_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ringpatch 0.1 CONFIG REQUIRED)

# ring_epicycles: a random ring built in code, one orbit, every epicycle back where it started.
# custom_force: a ForceModule of our own (a constant radial pull) against Hill's equations.
foreach(example IN ITEMS ring_epicycles custom_force)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE ringpatch::ringpatch)
endforeach()
