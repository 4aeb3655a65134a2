# The layers hold (ctest: layers.core_includes): no source of walkcompass::core and no header
# outside include/walkcompass/{io,eval,sim}/ includes a header of the io, eval or sim layers, nor
# src/io's private ones. The core's sources are listed in CORE_SOURCES_FILE (one a line, relative
# to SOURCE_DIR), written at configure time from the top-level CMakeLists.txt's list.
#
#   cmake -DSOURCE_DIR=... -DCORE_SOURCES_FILE=... -P layers.cmake
cmake_minimum_required(VERSION 3.25)
file(STRINGS ${CORE_SOURCES_FILE} sources)
file(GLOB_RECURSE headers RELATIVE ${SOURCE_DIR}
  ${SOURCE_DIR}/include/walkcompass/*.hpp ${SOURCE_DIR}/include/walkcompass/*.h)
list(FILTER headers EXCLUDE REGEX "^include/walkcompass/(io|eval|sim|report)/")
set(upper "#include [\"<](walkcompass/(io|eval|sim|report)/|io/|readers/|(\\.\\./)+io/)")
set(bad "")
foreach(f IN LISTS sources headers)
  file(STRINGS ${SOURCE_DIR}/${f} lines REGEX "${upper}")
  if(lines)
    string(APPEND bad "  ${f}: ${lines}\n")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "the core includes headers of a higher layer:\n${bad}")
endif()
list(LENGTH sources n_sources)
list(LENGTH headers n_headers)
message(STATUS "core: ${n_sources} sources and ${n_headers} headers, none includes io, eval or sim")
