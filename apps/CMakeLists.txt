# The `ringpatch` executable.
add_executable(ringpatch_app ringpatch.cpp)
set_target_properties(ringpatch_app PROPERTIES OUTPUT_NAME ringpatch)
target_link_libraries(ringpatch_app PRIVATE ringpatch::ringpatch CLI11::CLI11 ringpatch_options)
