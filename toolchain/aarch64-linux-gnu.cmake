# Cross-compiles for aarch64 Linux with Debian's g++-aarch64-linux-gnu against Debian's
# arm64 (multi-arch) libraries; the tests run under qemu-aarch64-static. Set up by
# `scripts/install-deps.sh --cross`; see toolchain/README.md.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# yaml-cpp's arm64 package cannot be installed beside the amd64 one (no Multi-Arch field),
# so install-deps.sh unpacks it here.
set(PURKINJE_ARM64_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../build/sysroot-arm64" CACHE PATH
  "Folder holding the unpacked arm64 packages that are not multi-arch (yaml-cpp)")
get_filename_component(PURKINJE_ARM64_SYSROOT "${PURKINJE_ARM64_SYSROOT}" ABSOLUTE)
if(NOT EXISTS "${PURKINJE_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/cmake/yaml-cpp")
  message(WARNING "toolchain/aarch64-linux-gnu.cmake: no arm64 yaml-cpp under PURKINJE_ARM64_SYSROOT="
    "${PURKINJE_ARM64_SYSROOT} (the program needs it); run scripts/install-deps.sh --cross")
endif()

# "/" is searched through CMAKE_LIBRARY_ARCHITECTURE (/usr/lib/aarch64-linux-gnu), where
# the multi-arch arm64 packages (Cyclone DDS, GoogleTest) put their libraries.
set(CMAKE_FIND_ROOT_PATH "${PURKINJE_ARM64_SYSROOT}" /usr/aarch64-linux-gnu /)
# Host tools: idlc (cyclonedds-tools, amd64) generates the DDS types.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# -L / and not -L /usr/aarch64-linux-gnu: the latter mixes the cross libc with the
# multi-arch one that libddsc was linked against, and hangs.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L /)
