# Compile options shared by every urushi target. No -march=native: the same binary must run on any
# x86-64 or ARM64 kiosk; vector kernels are compiled once per target and picked at run time instead
# (core/base/simd_targets.h).
add_library(urushi_options INTERFACE)
add_library(urushi::options ALIAS urushi_options)
target_compile_options(urushi_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough
  # lrint() compiles to one rounding instruction only when it need not set errno.
  -fno-math-errno
  # No multiply-add is fused unless the source says so: GCC's default for C++ contracts a·b + c into an FMA
  # wherever the target has one (every ARM64, x86-64 with FMA), and the pictures must be the same bits on all.
  -ffp-contract=off)
if(URUSHI_WARNINGS_AS_ERRORS)
  target_compile_options(urushi_options INTERFACE -Werror)
endif()
