# Fails naming every object of the project's code (core, platform, kiosk) whose machine code holds a fused
# multiply-add: -ffp-contract=off (cmake/UrushiWarnings.cmake) must reach every target and every Highway kernel,
# or x86-64 (SSE2, no FMA at the baseline) and ARM64 (FMA everywhere) round a·b + c differently and the pictures
# differ. Run by ctest as `cmake -P` with the build's own objdump, so it reads ARM64 objects in the cross build.
#
#   -DOBJDUMP=/usr/bin/objdump -DBUILD_DIR=build/release
cmake_minimum_required(VERSION 3.25)
foreach(var OBJDUMP BUILD_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "fused_multiply_add_check.cmake: -D${var}=... is required")
  endif()
endforeach()

file(GLOB_RECURSE objects "${BUILD_DIR}/core/*.o" "${BUILD_DIR}/platform/*.o" "${BUILD_DIR}/kiosk/*.o")
if(NOT objects)
  message(FATAL_ERROR "fused_multiply_add_check.cmake: no objects under ${BUILD_DIR}")
endif()
# x86-64's vfmadd/vfmsub/vfnmadd... (FMA3, AVX-512); ARM64's fmadd/fmsub/fnmadd/fnmsub (scalar), fmla/fmls
# (NEON, SVE) and SVE's fmad/fmsb/fnmla/fnmls/fnmad/fnmsb.
set(fused "[ \t](vfn?m(add|sub)[0-9a-z]*|fn?madd|fn?msub|fn?ml[as]|fn?mad|fn?msb)[ \t]")
set(found "")
foreach(object IN LISTS objects)
  execute_process(COMMAND "${OBJDUMP}" -d --no-show-raw-insn "${object}" OUTPUT_VARIABLE code RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fused_multiply_add_check.cmake: ${OBJDUMP} cannot read ${object}")
  endif()
  if(code MATCHES "${fused}")
    string(STRIP "${CMAKE_MATCH_1}" instruction)
    file(RELATIVE_PATH name "${BUILD_DIR}" "${object}")
    list(APPEND found "${name} (${instruction})")
  endif()
endforeach()
list(LENGTH objects count)
if(found)
  list(JOIN found ", " found)
  message(FATAL_ERROR "fused multiply-adds in: ${found}")
endif()
message(STATUS "no fused multiply-add in ${count} objects")
