#pragma once
// What the firmware needs of the MPS2-AN386 board (board.cpp): output and exit by semihosting
// (the debugger, here QEMU, services a BKPT 0xAB), a free-running 25 MHz timer, and stack
// painting. No heap: malloc, the allocator's internals and _sbrk trap (board.cpp), so a run
// that allocates fails instead of passing unnoticed.

#include <cstdint>

namespace board {

/// The firmware's program, defined by it and called by the reset handler (C++ forbids calling
/// main): 0 is success, the run's exit status.
int application() noexcept;

/// Writes a NUL-terminated string to the host's stdout (SYS_WRITE0).
void write(const char* text) noexcept;

/// Ends the run: exit status 0 when @p success, 1 otherwise (SYS_EXIT).
[[noreturn]] void exit(bool success) noexcept;

/// Writes "FAIL: <why>" and ends the run with status 1.
[[noreturn]] void fail(const char* why) noexcept;

/// Ticks of the CMSDK APB timer 0 (PCLK, 25 MHz on MPS2), counting up, wrapping at 2³².
[[nodiscard]] std::uint32_t ticks() noexcept;

/// Fills the unused stack (from the end of .bss to just below the current stack pointer) with
/// a pattern.
void paint_stack() noexcept;

/// Bytes of stack used since the last paint_stack: the deepest word that lost the pattern.
[[nodiscard]] std::uint32_t stack_used() noexcept;

/// Bytes of RAM left for the stack (64 KiB minus .data and .bss).
[[nodiscard]] std::uint32_t stack_size() noexcept;

}  // namespace board
