# The pendulum firmware for the Cortex-M4F (the cortex-m4 preset: cmake/arm-none-eabi-cortex-m4
# toolchain). One image per controller (mpc, adaptive, dr) and flavour (-Os, -O2), so that each
# image's size is its controller's; each runs the replay in QEMU's mps2-an386 as a ctest.
set(AMPC_FIRMWARE_FLAVOURS Os O2)
set(AMPC_FIRMWARE_CONTROLLERS mpc adaptive dr)
set(AMPC_REPLAY_BLOB ${PROJECT_SOURCE_DIR}/tests/data/pendulum_replay.bin)

# -Wdouble-promotion: a double literal or call in float code would run in software (the FPU is
# single precision); it is an error here, as every warning.
set(AMPC_FIRMWARE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wdouble-promotion -Werror)

add_library(pendulum_replay_blob OBJECT replay_blob.cpp)
target_compile_definitions(pendulum_replay_blob PRIVATE
  "PENDULUM_REPLAY_BLOB=\"${AMPC_REPLAY_BLOB}\"")
set_property(SOURCE replay_blob.cpp APPEND PROPERTY OBJECT_DEPENDS ${AMPC_REPLAY_BLOB})

find_program(AMPC_QEMU_ARM qemu-system-arm)
find_program(AMPC_ARM_SIZE arm-none-eabi-size)

foreach(flavour IN LISTS AMPC_FIRMWARE_FLAVOURS)
  add_library(pendulum_board_${flavour} OBJECT board.cpp)
  target_compile_options(pendulum_board_${flavour} PRIVATE -${flavour} ${AMPC_FIRMWARE_WARNINGS})
  target_compile_features(pendulum_board_${flavour} PRIVATE cxx_std_20)
  foreach(controller IN LISTS AMPC_FIRMWARE_CONTROLLERS)
    list(FIND AMPC_FIRMWARE_CONTROLLERS ${controller} index)
    set(target pendulum_firmware_${controller}_${flavour})
    add_executable(${target} firmware.cpp)
    target_link_libraries(${target} PRIVATE ampc::ampc pendulum_board_${flavour}
                                            pendulum_replay_blob)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
    target_compile_definitions(${target} PRIVATE PENDULUM_FIRMWARE_CONTROLLER=${index} NDEBUG)
    # -fstack-usage: the per-function frames (*.su next to the objects) for the call-graph
    # bound in docs/embedded.md; the measured bound is the stack painting in the run.
    target_compile_options(${target} PRIVATE -${flavour} -fstack-usage ${AMPC_FIRMWARE_WARNINGS})
    target_link_options(${target} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
                        -Wl,-Map=$<TARGET_FILE:${target}>.map)
    set_target_properties(${target} PROPERTIES SUFFIX .elf
                          LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
    if(AMPC_ARM_SIZE)
      add_custom_command(TARGET ${target} POST_BUILD
                         COMMAND ${AMPC_ARM_SIZE} -A $<TARGET_FILE:${target}> VERBATIM)
    endif()
    if(AMPC_QEMU_ARM)
      # -icount shift=0: one guest instruction per ns of virtual time, which the board's 25 MHz
      # timer counts (the firmware calibrates ticks to instructions with a loop of known length).
      add_test(NAME ${target}
               COMMAND ${AMPC_QEMU_ARM} -machine mps2-an386 -cpu cortex-m4 -nographic
                       -monitor none -serial none -semihosting-config enable=on,target=native
                       -icount shift=0 -kernel $<TARGET_FILE:${target}>)
      set_tests_properties(${target} PROPERTIES TIMEOUT 300 LABELS qemu
                           FAIL_REGULAR_EXPRESSION "FAIL")
    endif()
  endforeach()
endforeach()

if(NOT AMPC_QEMU_ARM)
  message(WARNING "ampc: qemu-system-arm not found: the firmware builds, its QEMU runs are not "
                  "tests (Debian: sudo apt-get install -y qemu-system-arm)")
endif()
