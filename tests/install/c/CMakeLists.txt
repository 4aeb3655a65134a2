# A pure-C consumer of the installed package: no C++ enabled, the C API through walkcompass::core
# (the C++ runtime comes with the target).
cmake_minimum_required(VERSION 3.25)
project(walkcompass_c_consumer LANGUAGES C)
find_package(walkcompass 0.1 REQUIRED)
add_executable(heading_c ${EXAMPLE_SOURCE})
set_target_properties(heading_c PROPERTIES C_STANDARD 99)
target_link_libraries(heading_c PRIVATE walkcompass::core)
