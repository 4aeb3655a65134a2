# walkcompass Python package: the extension module walkcompass._walkcompass (pybind11).
# Built by setup.py (`pip install --no-build-isolation ./python`), which configures this
# directory on its own; or from the top-level build with add_subdirectory(python).
cmake_minimum_required(VERSION 3.25)
project(walkcompass_python LANGUAGES CXX)

if(NOT TARGET walkcompass::walkcompass)
  # Standalone (setup.py): the library from the checkout above, without its tool and tests.
  set(WALKCOMPASS_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(WALKCOMPASS_BUILD_TOOL OFF CACHE BOOL "" FORCE)
  set(WALKCOMPASS_BUILD_BENCH OFF CACHE BOOL "" FORCE)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. walkcompass EXCLUDE_FROM_ALL)
endif()

set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (minutes of linking for nothing measurable here).
pybind11_add_module(walkcompass_python MODULE NO_EXTRAS src/module.cpp src/settings.cpp)
set_target_properties(walkcompass_python PROPERTIES OUTPUT_NAME _walkcompass)
target_compile_features(walkcompass_python PRIVATE cxx_std_20)
target_link_libraries(walkcompass_python PRIVATE walkcompass::walkcompass)
if(DEFINED WALKCOMPASS_WARNINGS)
  target_compile_options(walkcompass_python PRIVATE ${WALKCOMPASS_WARNINGS})
endif()
