# Fails when an executable links a library it must not, directly or through another library: the rasterizer's
# tests must not pull in the command-line tool (and with it camera capture), nor must the benchmarks or the
# kiosk. Run by ctest as `cmake -P`; reads the link statement Ninja was given for the executable, which lists
# every static library of the transitive closure.
#
#   -DNINJA_FILE=build.ninja  -DTARGET=test_raster  -DFORBIDDEN=liburushi_cli.a
foreach(var NINJA_FILE TARGET FORBIDDEN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "link_check.cmake: -D${var}=... is required")
  endif()
endforeach()

file(STRINGS "${NINJA_FILE}" lines)
set(in_block FALSE)
set(found FALSE)
foreach(line IN LISTS lines)
  if(line MATCHES "^build .*: CXX_EXECUTABLE_LINKER__${TARGET}_")
    set(in_block TRUE)
    set(found TRUE)
    set(block "${line}")
  elseif(in_block AND line MATCHES "^  ")
    string(APPEND block "\n${line}")
  elseif(in_block)
    break()
  endif()
endforeach()

if(NOT found)
  message(FATAL_ERROR "${TARGET}: no link statement in ${NINJA_FILE} (was the target renamed?)")
endif()
string(FIND "${block}" "/${FORBIDDEN}" at)
if(at EQUAL -1)
  string(FIND "${block}" " ${FORBIDDEN}" at)
endif()
if(NOT at EQUAL -1)
  message(FATAL_ERROR "${TARGET} links ${FORBIDDEN}, directly or through a library it links; what it needs "
                      "belongs in core/ (ARCHITECTURE.md)")
endif()
message(STATUS "${TARGET} does not link ${FORBIDDEN}")
