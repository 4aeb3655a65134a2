# A C++ consumer of the installed package: every layer through walkcompass::walkcompass.
cmake_minimum_required(VERSION 3.25)
project(walkcompass_cpp_consumer LANGUAGES CXX)
find_package(walkcompass 0.1 REQUIRED)
add_executable(heading_cpp ${EXAMPLE_SOURCE})
target_link_libraries(heading_cpp PRIVATE walkcompass::walkcompass)
