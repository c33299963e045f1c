# Fails when an executable links a library it must not, directly or through another library: the rasterizer's
# tests must not pull in the command-line tool (and with it camera capture), nor must the benchmarks, the tools
# or the kiosk. Run by ctest as `cmake -P`; reads the link statements Ninja was given, which list every static
# library of each executable's transitive closure.
#
#   -DNINJA_FILE=build.ninja -DEXECUTABLE=test_raster -DFORBIDDEN=liburushi_cli.a   one executable
#   -DNINJA_FILE=build.ninja -DEXECUTABLE=* -DALLOWED=urushi -DFORBIDDEN=...        all but ALLOWED
cmake_minimum_required(VERSION 3.25)  # a script's policies: IN_LIST
foreach(var NINJA_FILE EXECUTABLE FORBIDDEN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "link_check.cmake: -D${var}=... is required")
  endif()
endforeach()

file(STRINGS "${NINJA_FILE}" lines)

# The link statement of each executable: "build <out>: CXX_EXECUTABLE_LINKER__<target>_<config> ..." and its
# indented variable lines.
set(targets "")
set(current "")
foreach(line IN LISTS lines)
  if(line MATCHES "^build .*: CXX_EXECUTABLE_LINKER__([^ ]+)_[A-Za-z]+ ")
    set(current "${CMAKE_MATCH_1}")
    list(APPEND targets "${current}")
    set(block_${current} "${line}")
  elseif(current AND line MATCHES "^  ")
    string(APPEND block_${current} "\n${line}")
  else()
    set(current "")
  endif()
endforeach()

if(EXECUTABLE STREQUAL "*")
  set(checked "${targets}")
  if(DEFINED ALLOWED)
    list(REMOVE_ITEM checked ${ALLOWED})
  endif()
  if(checked STREQUAL "")
    message(FATAL_ERROR "no executable's link statement found in ${NINJA_FILE}")
  endif()
else()
  if(NOT EXECUTABLE IN_LIST targets)
    message(FATAL_ERROR "${EXECUTABLE}: no link statement in ${NINJA_FILE} (was the target renamed?)")
  endif()
  set(checked "${EXECUTABLE}")
endif()

set(offenders "")
foreach(target IN LISTS checked)
  string(FIND "${block_${target}}" "/${FORBIDDEN}" at)
  if(at EQUAL -1)
    string(FIND "${block_${target}}" " ${FORBIDDEN}" at)
  endif()
  if(NOT at EQUAL -1)
    list(APPEND offenders "${target}")
  endif()
endforeach()
if(offenders)
  list(JOIN offenders ", " named)
  message(FATAL_ERROR "linked with ${FORBIDDEN}, directly or through a library: ${named}; what a test, a "
                      "benchmark or the other program needs belongs in core/ (ARCHITECTURE.md)")
endif()
list(LENGTH checked count)
message(STATUS "${count} executables checked: none links ${FORBIDDEN}")
