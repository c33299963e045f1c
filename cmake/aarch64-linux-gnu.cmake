# Cross-compiling for ARM64 on a Debian x86-64 host (tools/arm64.sh): Debian's aarch64 cross compilers, the
# project's dependencies as multiarch :arm64 packages, and qemu-user-static to run what was built.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# The cross toolchain's own files live under /usr/aarch64-linux-gnu; the :arm64 libraries in
# /usr/lib/aarch64-linux-gnu, which only the root `/` finds (with CMAKE_LIBRARY_ARCHITECTURE). Header-only
# packages (glm, nlohmann-json) are the native ones.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)

# `-L /`, not the cross sysroot: the libc6-arm64-cross loader and the :arm64 libc differ in version, and mixing
# them makes pthread_create spin forever, so every program that starts a thread would hang.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L /)
