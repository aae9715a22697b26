// The pendulum controller on a Cortex-M4F: replays the recorded pulse and circle runs
// (replay.hpp) through one of the example's controllers in float (the one selected by
// PENDULUM_FIRMWARE_CONTROLLER: 0 mpc, 1 adaptive, 2 dr; ControllerKind order), and reports by
// semihosting, per run: the largest deviation of u from the host float controller's, the timer
// ticks per control cycle (filter + MPC step; mean and max), and the stack of the setup and of
// the cycles. Passes (exit status 0) when every cycle solved and every u is within
// u_tolerance of the host's. The plant is not here: the measurements are the recorded ones.
#include "board.hpp"

#include <pendulum/embedded/replay.hpp>
#include <pendulum/outer_controllers_impl.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <tuple>

#ifndef PENDULUM_FIRMWARE_CONTROLLER
#error "define PENDULUM_FIRMWARE_CONTROLLER (0 mpc, 1 adaptive, 2 dr)"
#endif

extern "C" const pendulum::embedded::ReplayData pendulum_replay_blob;

namespace {

using Controller = std::tuple_element_t<
    PENDULUM_FIRMWARE_CONTROLLER,
    std::tuple<pendulum::BasicNominalController<float>, pendulum::BasicAdaptiveController<float>,
               pendulum::BasicDisturbanceRejectionController<float>>>;
constexpr const char* controller_names[] = {"mpc", "adaptive", "dr"};
constexpr const char* scenario_names[] = {"pulse", "circle"};

/// Largest |u_embedded − u_host float| accepted (m): the two differ in rounding only (fused
/// multiply-adds here, SSE summation order on the host), and the controllers' feedback keeps
/// that from growing; 1e-4 m is 0.5 % of the 2 cm move limit.
constexpr float u_tolerance = 1e-4f;

// The controller lives in static RAM (.bss), constructed in place: no heap.
alignas(Controller) unsigned char controller_storage[sizeof(Controller)];

/// A line of text built without stdio (newlib's printf allocates).
class Line {
 public:
  Line& operator<<(const char* s) noexcept {
    while (*s && size_ + 1 < sizeof(text_)) text_[size_++] = *s++;
    text_[size_] = '\0';
    return *this;
  }
  Line& operator<<(std::uint32_t v) noexcept {
    char digits[11];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v);
    char s[12];
    for (int i = 0; i < n; ++i) s[i] = digits[n - 1 - i];
    s[n] = '\0';
    return *this << s;
  }
  /// Three significant digits in scientific notation, e.g. 1.23e-05.
  Line& operator<<(float v) noexcept {
    if (!std::isfinite(v)) return *this << "nan";
    if (v < 0) {
      *this << "-";
      v = -v;
    }
    int exponent = 0;
    if (v > 0) {
      while (v >= 10.0f) v /= 10.0f, ++exponent;
      while (v < 1.0f) v *= 10.0f, --exponent;
    }
    std::uint32_t mantissa = static_cast<std::uint32_t>(std::lround(v * 100.0f));
    if (mantissa >= 1000) mantissa /= 10, ++exponent;
    const char s[] = {static_cast<char>('0' + mantissa / 100),
                      '.',
                      static_cast<char>('0' + mantissa / 10 % 10),
                      static_cast<char>('0' + mantissa % 10),
                      'e',
                      exponent < 0 ? '-' : '+',
                      '\0'};
    *this << s;
    const std::uint32_t e = static_cast<std::uint32_t>(exponent < 0 ? -exponent : exponent);
    if (e < 10) *this << "0";
    return *this << e;
  }
  void flush() noexcept {
    *this << "\n";
    board::write(text_);
    size_ = 0;
  }

 private:
  char text_[160]{};
  unsigned size_ = 0;
};

/// Ticks of a loop of @p n iterations of two instructions (subs, bne): the calibration of
/// ticks to instructions under QEMU's -icount (1 instruction per 2^shift ns).
std::uint32_t calibration_ticks(std::uint32_t n) noexcept {
  const std::uint32_t start = board::ticks();
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b"
      : "+r"(n)::"cc");
  return board::ticks() - start;
}

}  // namespace

int board::application() noexcept {
  const pendulum::embedded::ReplayData& data = pendulum_replay_blob;
  if (!data.valid()) board::fail("replay data: wrong format");
  constexpr std::uint32_t loop_iterations = 1000000;
  Line line;
  line << "calibration: " << 2 * loop_iterations
       << " instructions = " << calibration_ticks(loop_iterations) << " ticks";
  line.flush();

  const pendulum::DiscreteModel<float> model = data.model();
  const pendulum::ControllerSettings settings{};
  constexpr int c = PENDULUM_FIRMWARE_CONTROLLER;
  bool passed = true;
  for (int s = 0; s < pendulum::embedded::replay_scenarios; ++s) {
    board::paint_stack();
    Controller* const controller = new (controller_storage) Controller(model, settings);
    const std::uint32_t setup_stack = board::stack_used();
    if (!controller->ok()) board::fail("controller setup");

    ampc::Vector<2, float> y;
    pendulum::BasicReferencePreview<float> preview;
    pendulum::BasicControlDecision<float> decision;
    std::uint64_t total_ticks = 0;
    std::uint32_t max_ticks = 0;
    std::uint32_t unsolved = 0;
    float max_deviation = 0;
    board::paint_stack();
    for (int k = 0; k < pendulum::embedded::replay_samples; ++k) {
      data.inputs(c, s, k, y, preview);
      const std::uint32_t start = board::ticks();
      controller->step(y, preview, decision);
      const std::uint32_t elapsed = board::ticks() - start;
      total_ticks += elapsed;
      max_ticks = std::max(max_ticks, elapsed);
      if (!decision.solved() || !decision.estimator_ok()) ++unsolved;
      const auto& expected = data.runs[c][s].u_float[k];
      max_deviation = std::max({max_deviation, std::abs(decision.u(0) - expected[0]),
                                std::abs(decision.u(1) - expected[1])});
    }
    const std::uint32_t cycle_stack = board::stack_used();
    controller->~Controller();

    const bool run_passed = unsolved == 0 && max_deviation <= u_tolerance;
    passed = passed && run_passed;
    line << controller_names[c] << " " << scenario_names[s] << ": "
         << static_cast<std::uint32_t>(pendulum::embedded::replay_samples)
         << " cycles, max |u - u_host_float| = " << max_deviation << " m (tolerance " << u_tolerance
         << "), failed cycles " << unsolved;
    line.flush();
    line << "  ticks per cycle: mean "
         << static_cast<std::uint32_t>(total_ticks / pendulum::embedded::replay_samples) << ", max "
         << max_ticks << "; stack: setup " << setup_stack << " B, cycle " << cycle_stack << " B of "
         << board::stack_size() << " B";
    line.flush();
    line << (run_passed ? "  PASS" : "  FAIL");
    line.flush();
  }
  return passed ? 0 : 1;
}
