# Cross build for aarch64 (arm64) Linux from an x86-64 Debian 12 host: Debian's cross compiler
# (g++-aarch64-linux-gnu, which brings its own arm64 C and C++ runtime for compiling and linking)
# and the arm64 packages of the dependencies unpacked into a sysroot folder. scripts/test-arm64.sh
# fills the sysroot and runs the binaries with qemu-user; by hand:
#
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64-linux-gnu.cmake \
#         -DSSAO_ARM64_SYSROOT=$PWD/build-arm64/sysroot -DSSAO_GLSL=OFF -DSSAO_BUILD_BENCH=OFF
#
# SSAO_ARM64_SYSROOT: a folder holding the arm64 packages' files (usr/include, usr/lib/aarch64-
# linux-gnu, lib/aarch64-linux-gnu), as `dpkg -x PACKAGE.deb FOLDER` leaves them.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

if(NOT SSAO_ARM64_SYSROOT AND DEFINED ENV{SSAO_ARM64_SYSROOT})
  set(SSAO_ARM64_SYSROOT "$ENV{SSAO_ARM64_SYSROOT}")
endif()
if(NOT SSAO_ARM64_SYSROOT OR NOT IS_DIRECTORY "${SSAO_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu")
  message(FATAL_ERROR "SSAO_ARM64_SYSROOT='${SSAO_ARM64_SYSROOT}' is not a folder of unpacked "
                      "arm64 packages (scripts/test-arm64.sh makes one)")
endif()
set(SSAO_ARM64_SYSROOT "${SSAO_ARM64_SYSROOT}" CACHE PATH "unpacked arm64 dependency packages")
# try_compile projects get the setting too.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES SSAO_ARM64_SYSROOT)

# Libraries, headers and CMake packages from the sysroot only, programs from the host.
set(CMAKE_FIND_ROOT_PATH "${SSAO_ARM64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (OpenImageIO): the sysroot's .pc files, their paths prefixed with the sysroot.
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${SSAO_ARM64_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR}
    "${SSAO_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${SSAO_ARM64_SYSROOT}/usr/share/pkgconfig")

# The linker resolves the dependencies' own dependencies in the sysroot.
set(_ssao_arm64_libs
    "${SSAO_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu:${SSAO_ARM64_SYSROOT}/lib/aarch64-linux-gnu")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${_ssao_arm64_libs}")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-Wl,-rpath-link,${_ssao_arm64_libs}")

# Test commands (add_test with a target) run under user-mode emulation, with the sysroot as the
# root of the dynamic loader and the libraries.
find_program(SSAO_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(SSAO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${SSAO_QEMU_AARCH64};-L;${SSAO_ARM64_SYSROOT}")
endif()
