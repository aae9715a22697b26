// Startup, semihosting, timer, stack painting and the heap traps of the MPS2-AN386 firmware
// (board.hpp). The vector table holds the initial stack pointer and the handlers; the reset
// handler enables the FPU, copies .data, clears .bss, runs the static constructors and main.
#include "board.hpp"

#include <cstddef>

extern "C" {
// The linker script's symbols (mps2_an386.ld).
extern std::uint32_t data_start, data_end, data_load, bss_start, bss_end;
extern std::uint32_t stack_limit, stack_top;
extern void (*init_array_start[])();
extern void (*init_array_end[])();
}

namespace {

enum : int { sys_write0 = 0x04, sys_exit = 0x18 };
enum : std::uintptr_t { application_exit = 0x20026, run_time_error = 0x20023 };

std::uintptr_t semihost(int operation, std::uintptr_t argument) noexcept {
  register int r0 asm("r0") = operation;
  register std::uintptr_t r1 asm("r1") = argument;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return static_cast<std::uintptr_t>(r0);
}

// CMSDK APB timer 0: CTRL, VALUE (counts down), RELOAD.
volatile std::uint32_t* const timer0 = reinterpret_cast<volatile std::uint32_t*>(0x40000000);
// Coprocessor access control: CP10 and CP11 (the FPU) full access.
volatile std::uint32_t* const cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88);

constexpr std::uint32_t paint = 0xA5A5A5A5;

std::uint32_t* stack_pointer() noexcept {
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

[[noreturn]] void fault() noexcept {
  board::fail("hard fault");
}

}  // namespace

namespace board {

void write(const char* text) noexcept {
  semihost(sys_write0, reinterpret_cast<std::uintptr_t>(text));
}

void exit(bool success) noexcept {
  semihost(sys_exit, success ? application_exit : run_time_error);
  for (;;) {
  }
}

void fail(const char* why) noexcept {
  write("FAIL: ");
  write(why);
  write("\n");
  exit(false);
}

std::uint32_t ticks() noexcept {
  return ~timer0[1];
}

void paint_stack() noexcept {
  std::uint32_t* const below_sp = stack_pointer() - 16;
  for (std::uint32_t* p = &stack_limit; p < below_sp; ++p) *p = paint;
}

std::uint32_t stack_used() noexcept {
  const std::uint32_t* p = &stack_limit;
  while (p < &stack_top && *p == paint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&stack_top) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

std::uint32_t stack_size() noexcept {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&stack_top) -
                                    reinterpret_cast<std::uintptr_t>(&stack_limit));
}

}  // namespace board

extern "C" {

[[noreturn]] void reset_handler() {
  *cpacr |= 0xFu << 20;
  asm volatile("dsb\n isb" ::: "memory");
  const std::uint32_t* from = &data_load;
  for (std::uint32_t* to = &data_start; to < &data_end;) *to++ = *from++;
  for (std::uint32_t* p = &bss_start; p < &bss_end;) *p++ = 0;
  timer0[2] = 0xFFFFFFFF;  // RELOAD
  timer0[1] = 0xFFFFFFFF;  // VALUE
  timer0[0] = 1;           // CTRL: enable
  for (auto* f = init_array_start; f < init_array_end; ++f) (*f)();
  board::exit(board::application() == 0);
}

// Cortex-M4 vector table: initial SP, reset, NMI, hard fault, MemManage, BusFault, UsageFault.
__attribute__((section(".vectors"), used)) void (*const vector_table[])() = {
    reinterpret_cast<void (*)()>(&stack_top), reset_handler, fault, fault, fault, fault, fault};

// No heap: every allocation entry point of newlib-nano and libstdc++'s operator new (which calls
// malloc) ends the run.
void* malloc(std::size_t) {
  board::fail("malloc called (heap use in the firmware)");
}
void* calloc(std::size_t, std::size_t) {
  board::fail("calloc called");
}
void* realloc(void*, std::size_t) {
  board::fail("realloc called");
}
void free(void*) {
  board::fail("free called");
}
void* _malloc_r(void*, std::size_t) {
  board::fail("_malloc_r called");
}
void* _calloc_r(void*, std::size_t, std::size_t) {
  board::fail("_calloc_r called");
}
void* _realloc_r(void*, void*, std::size_t) {
  board::fail("_realloc_r called");
}
void _free_r(void*, void*) {
  board::fail("_free_r called");
}
void* _sbrk(std::ptrdiff_t) {
  board::fail("_sbrk called");
}
[[noreturn]] void _exit(int status) {
  board::exit(status == 0);
}
[[noreturn]] void abort() {
  board::fail("abort");
}
}
