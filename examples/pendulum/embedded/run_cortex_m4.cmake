# ctest script: `cmake --workflow --preset cortex-m4` in SOURCE_DIR (the firmware's cross build
# in build/cortex-m4, then its QEMU runs), or "ampc: skipped" (the test's skip expression) with
# the packages to install when the Arm toolchain, its C++ library or QEMU is missing.
set(packages "gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib libstdc++-arm-none-eabi-dev qemu-system-arm")
find_program(arm_cxx arm-none-eabi-g++)
find_program(qemu qemu-system-arm)
set(missing "")
if(NOT arm_cxx)
  set(missing "arm-none-eabi-g++")
else()
  # newlib-nano and libstdc++ for the target: the compiler alone cannot link the firmware.
  execute_process(COMMAND ${arm_cxx} -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
                          --specs=nano.specs -print-file-name=libstdc++_nano.a
                  OUTPUT_VARIABLE libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${libstdcxx}")
    set(missing "the target's newlib-nano libstdc++")
  endif()
endif()
if(NOT qemu)
  list(APPEND missing "qemu-system-arm")
endif()
if(missing)
  list(JOIN missing ", " missing)
  message("ampc: skipped: ${missing} not found; to build and run the Cortex-M4 firmware install\n"
          "  sudo apt-get install -y ${packages}")
  return()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --workflow --preset cortex-m4
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "ampc: the cortex-m4 workflow failed (${result})")
endif()
