# CMake toolchain file: bare-metal Arm Cortex-M4F (an STM32F4-class part; QEMU's mps2-an386)
# with the Debian packages gcc-arm-none-eabi, libnewlib-arm-none-eabi and
# libstdc++-arm-none-eabi-newlib. Single-precision FPU, hard-float ABI, no exceptions, no RTTI,
# newlib-nano; no startup files: the firmware brings its own vector table and reset handler
# (examples/pendulum/embedded/firmware/board.cpp). The optimization level is the targets'
# (-Os and -O2 side by side), not the build type's.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(AMPC_ARM_CXX arm-none-eabi-g++)
if(NOT AMPC_ARM_CXX)
  message(FATAL_ERROR
    "ampc: arm-none-eabi-g++ was not found. On Debian/Ubuntu install the toolchain with:\n"
    "  sudo apt-get install -y gcc-arm-none-eabi libnewlib-arm-none-eabi "
    "libstdc++-arm-none-eabi-newlib libstdc++-arm-none-eabi-dev")
endif()
set(CMAKE_CXX_COMPILER ${AMPC_ARM_CXX})
# The compiler check links a program: without startup files and a linker script that fails, so
# CMake checks with a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(AMPC_CORTEX_M4_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT
    "${AMPC_CORTEX_M4_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${AMPC_CORTEX_M4_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# Programs (the compiler, QEMU) from the host; libraries and headers of the target only, except
# header-only packages (Eigen's config file lives in the host's /usr/share).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
