cmake_minimum_required(VERSION 3.25)
project(walkcompass VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "Walking direction from a phone's sensors, held any way (WalkCompass, MobiSys 2014)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WALKCOMPASS_WERROR "Treat warnings as errors" OFF)
option(WALKCOMPASS_BUILD_TESTS "Build the tests" ON)
option(WALKCOMPASS_BUILD_TOOL "Build the walkcompass command" ON)
option(WALKCOMPASS_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)

option(WALKCOMPASS_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WALKCOMPASS_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies the sanitizers)" OFF)

# ---- sanitizers and fuzzing (docs/fuzzing.md) ------------------------------------------------
# Set before any target so that the library, the tool, the tests and the fuzz targets all get
# them. -fno-sanitize-recover=all: the first UBSan report aborts (a failing test, not a log line).
if(WALKCOMPASS_SANITIZE OR WALKCOMPASS_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WALKCOMPASS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WALKCOMPASS_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Coverage instrumentation everywhere; the fuzz targets link libFuzzer's main (fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(WALKCOMPASS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(WALKCOMPASS_WERROR)
  list(APPEND WALKCOMPASS_WARNINGS -Werror)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports false -Wrestrict in libstdc++'s std::string at -O3 (GCC bug 105329).
    list(APPEND WALKCOMPASS_WARNINGS -Wno-restrict)
  endif()
endif()

# ---- libraries -------------------------------------------------------------------------------
# Three layers, each depending only on the one below:
#   walkcompass::core   the streaming estimator, no I/O: types, ring buffer, attitude, gait, local,
#                       global, the geomagnetic model, settings validation and the C API (what a
#                       phone links; Eigen only)
#   walkcompass::io     readers of every recording format, trace files, meta.json (nlohmann_json,
#                       private), the .COF reader of magnetic models
#   walkcompass::eval   accuracy against ground truth and the walk simulator
#   walkcompass::walkcompass  all three (an INTERFACE target, for the consumers of the one library)
# Every module folder under src/ contributes its .cpp files; *_test.cpp files beside them are the
# unit tests. Shared builds (BUILD_SHARED_LIBS) get VERSION / SOVERSION from the project version.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(WALKCOMPASS_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})  # 0.x: minor breaks
else()
  set(WALKCOMPASS_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/walkcompass/version.h @ONLY)

file(GLOB_RECURSE WALKCOMPASS_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER WALKCOMPASS_SOURCES EXCLUDE REGEX "_test\\.cpp$")
set(WALKCOMPASS_IO_SOURCES ${WALKCOMPASS_SOURCES})
list(FILTER WALKCOMPASS_IO_SOURCES INCLUDE REGEX "^src/(io/|geomag/cof_reader\\.cpp$)")
set(WALKCOMPASS_EVAL_SOURCES ${WALKCOMPASS_SOURCES})
list(FILTER WALKCOMPASS_EVAL_SOURCES INCLUDE REGEX "^src/(eval|sim|report)/")
set(WALKCOMPASS_CORE_SOURCES ${WALKCOMPASS_SOURCES})
list(REMOVE_ITEM WALKCOMPASS_CORE_SOURCES ${WALKCOMPASS_IO_SOURCES} ${WALKCOMPASS_EVAL_SOURCES})

function(walkcompass_add_library name)
  add_library(walkcompass_${name} ${ARGN})
  add_library(walkcompass::${name} ALIAS walkcompass_${name})
  target_include_directories(walkcompass_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Internal headers shared across modules (src/util/, src/capi/), never installed.
  target_include_directories(walkcompass_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(walkcompass_${name} PUBLIC cxx_std_20)
  target_compile_options(walkcompass_${name} PRIVATE ${WALKCOMPASS_WARNINGS})
  set_target_properties(walkcompass_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
    EXPORT_NAME ${name} VERSION ${PROJECT_VERSION} SOVERSION ${WALKCOMPASS_SOVERSION})
endfunction()

walkcompass_add_library(core ${WALKCOMPASS_CORE_SOURCES})
target_link_libraries(walkcompass_core PUBLIC Eigen3::Eigen)
# A C program that links the core (the C API) with the C compiler's driver needs the C++ runtime
# the C++ driver adds (GCC: stdc++ and m): given here for C links, and in walkcompass.pc.
set(WALKCOMPASS_CXX_RUNTIME ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
list(REMOVE_ITEM WALKCOMPASS_CXX_RUNTIME ${CMAKE_C_IMPLICIT_LINK_LIBRARIES})
target_link_libraries(walkcompass_core INTERFACE "$<$<LINK_LANGUAGE:C>:${WALKCOMPASS_CXX_RUNTIME}>")

walkcompass_add_library(io ${WALKCOMPASS_IO_SOURCES})
target_link_libraries(walkcompass_io PUBLIC walkcompass_core)
walkcompass_add_library(eval ${WALKCOMPASS_EVAL_SOURCES})
target_link_libraries(walkcompass_eval PUBLIC walkcompass_core)
# meta.json and the eval report's JSON: nlohmann/json (header-only, private to the libraries).
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(walkcompass_io PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(walkcompass_eval PRIVATE nlohmann_json::nlohmann_json)

add_library(walkcompass INTERFACE)
add_library(walkcompass::walkcompass ALIAS walkcompass)
target_link_libraries(walkcompass INTERFACE walkcompass_core walkcompass_io walkcompass_eval)
# Zipped exports (phyphox, Sensor Logger) are read with libzip (Debian libzip-dev) when present;
# without it a zip is refused with "unzip first" (src/io/zip_export.cpp).
# (Found by file: Debian's libzip CMake package names tools of another package.)
find_path(WALKCOMPASS_LIBZIP_INCLUDE zip.h)
find_library(WALKCOMPASS_LIBZIP_LIBRARY zip)
if(WALKCOMPASS_LIBZIP_INCLUDE AND WALKCOMPASS_LIBZIP_LIBRARY)
  target_link_libraries(walkcompass_io PRIVATE ${WALKCOMPASS_LIBZIP_LIBRARY})
  set_source_files_properties(src/io/zip_export.cpp PROPERTIES COMPILE_DEFINITIONS
    WALKCOMPASS_HAVE_LIBZIP=1)
endif()

# ---- command-line tool -----------------------------------------------------------------------
if(WALKCOMPASS_BUILD_TOOL)
  find_package(CLI11 REQUIRED)
  find_package(Threads REQUIRED)  # batch and eval --jobs
  file(GLOB WALKCOMPASS_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/walkcompass/*.cpp)
  add_executable(walkcompass_cli ${WALKCOMPASS_TOOL_SOURCES})
  set_target_properties(walkcompass_cli PROPERTIES OUTPUT_NAME walkcompass)
  target_link_libraries(walkcompass_cli PRIVATE walkcompass::walkcompass CLI11::CLI11 nlohmann_json::nlohmann_json
    Threads::Threads)
  target_compile_options(walkcompass_cli PRIVATE ${WALKCOMPASS_WARNINGS})
  # --version: the generated walkcompass/version.h (installed with the headers).
  set_source_files_properties(tools/walkcompass/main.cpp PROPERTIES
    INCLUDE_DIRECTORIES ${PROJECT_BINARY_DIR}/include)
  install(TARGETS walkcompass_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The placement classifier's features per step, for scripts/fit_placement.py (not installed).
  add_executable(walkcompass_placement_features tools/placement_features/main.cpp)
  target_link_libraries(walkcompass_placement_features PRIVATE walkcompass::walkcompass)
  target_compile_options(walkcompass_placement_features PRIVATE ${WALKCOMPASS_WARNINGS})
  # The attitude filter's tilt error against a motion-capture truth (docs/research/north.md).
  add_executable(walkcompass_tilt_error tools/tilt_error/main.cpp)
  target_link_libraries(walkcompass_tilt_error PRIVATE walkcompass::walkcompass)
  target_compile_options(walkcompass_tilt_error PRIVATE ${WALKCOMPASS_WARNINGS})
endif()

# ---- install / package ----------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS walkcompass_core walkcompass_io walkcompass_eval walkcompass
  EXPORT walkcompassTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/walkcompass DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/walkcompass/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/walkcompass)
install(EXPORT walkcompassTargets NAMESPACE walkcompass:: FILE walkcompassTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkcompass)
configure_package_config_file(cmake/walkcompassConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkcompass)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkcompass)

# The code's licence and the bundled data's notices (data/ keeps its sources' licences; the
# WMM2025 coefficients compiled into the core are public domain: data/geomag/NOTICE.md).
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES data/NOTICE.md data/LICENCE-inria-attitude-CeCILL-2.1
  DESTINATION ${CMAKE_INSTALL_DOCDIR}/data)
install(FILES data/geomag/NOTICE.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/data/geomag)
install(FILES data/formats/NOTICE.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/data/formats)
install(FILES data/formats/ms-ilc/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR}/data/formats/ms-ilc)
install(FILES data/formats/inria-android/LICENCE
  DESTINATION ${CMAKE_INSTALL_DOCDIR}/data/formats/inria-android)
install(FILES data/formats/inria-ios/LICENCE
  DESTINATION ${CMAKE_INSTALL_DOCDIR}/data/formats/inria-ios)

# pkg-config (the core and its C API). The prefix is found from the .pc file's own place, so
# that an install moved elsewhere (or made with cmake --install --prefix) still points right.
file(RELATIVE_PATH WALKCOMPASS_PC_PREFIX_FROM_PCDIR
  /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" WALKCOMPASS_PC_PREFIX_FROM_PCDIR "${WALKCOMPASS_PC_PREFIX_FROM_PCDIR}")
list(JOIN WALKCOMPASS_CXX_RUNTIME " -l" WALKCOMPASS_PC_RUNTIME)
if(WALKCOMPASS_PC_RUNTIME)
  set(WALKCOMPASS_PC_RUNTIME "-l${WALKCOMPASS_PC_RUNTIME}")
endif()
if(BUILD_SHARED_LIBS)  # the .so brings the C++ runtime itself
  set(WALKCOMPASS_PC_LIBS "")
  set(WALKCOMPASS_PC_LIBS_PRIVATE "${WALKCOMPASS_PC_RUNTIME}")
else()  # a C link of the static library needs it
  set(WALKCOMPASS_PC_LIBS "${WALKCOMPASS_PC_RUNTIME}")
  set(WALKCOMPASS_PC_LIBS_PRIVATE "")
endif()
configure_file(cmake/walkcompass.pc.in ${CMAKE_CURRENT_BINARY_DIR}/walkcompass.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/walkcompass.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- tests ----------------------------------------------------------------------------------
if(WALKCOMPASS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/c_api/CMakeLists.txt)
    add_subdirectory(tests/c_api)
  endif()
endif()

# ---- examples (built and run as tests) ----------------------------------------------------
option(WALKCOMPASS_BUILD_EXAMPLES "Build the examples in examples/" ON)
if(WALKCOMPASS_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# ---- fuzz targets ---------------------------------------------------------------------------
if(WALKCOMPASS_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- benchmarks -----------------------------------------------------------------------------
if(WALKCOMPASS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
