#pragma once
// The recorded input sequence that the firmware replays (tests/data/pendulum_replay.bin): the
// demo's 10 s pulse and circle runs of mpc, adaptive and dr in double, their measurements y_k and
// references r_d(t_k) rounded to float, the prediction model rounded to float, and the u_k that
// the host's float controllers compute from them (the embedded result must match these). The blob
// is the raw bytes of ReplayData: float and uint32 arrays only, so x86-64 and Cortex-M (both
// little-endian, 4-byte alignment) read the same layout. make_replay_data.cpp writes it.
// Portable: no I/O, no heap, no Boost (the firmware includes it).

#include <pendulum/outer_controllers.hpp>

#include <array>
#include <cstdint>

namespace pendulum::embedded {

/// Outer samples per recorded run: 10 s at Δt = 10 ms.
inline constexpr int replay_samples = 1000;
/// Reference samples per run: the last sample's preview reaches P − 1 samples past the run.
inline constexpr int replay_references = replay_samples + prediction_horizon - 1;
/// The recorded runs: 0 = pulse, 1 = circle.
inline constexpr int replay_scenarios = 2;
/// The controllers whose float u the blob holds: mpc, adaptive, dr (ControllerKind order).
inline constexpr int replay_controllers = 3;
/// First word of the blob ("AMPR"); a stale or foreign file fails on it.
inline constexpr std::uint32_t replay_magic = 0x52504d41;

/// One controller's recorded run: its measurements in the double closed loop, and the inputs
/// that the float controller computes from them.
struct ReplayRun {
  std::array<std::array<float, 2>, replay_samples> y;        ///< measured sphere position y_k
  std::array<std::array<float, 2>, replay_samples> u_float;  ///< host float controller's u_k
};

/// The whole blob.
struct ReplayData {
  std::uint32_t magic = replay_magic;      ///< replay_magic
  std::uint32_t samples = replay_samples;  ///< replay_samples (a format check)
  std::array<float, 16> A{};               ///< prediction model, column-major (eq. 4)
  std::array<float, 8> B{};                ///< input matrix, column-major
  std::array<float, 8> C{};                ///< output matrix, column-major (eq. 5)
  std::array<float, 4> D{};                ///< feedthrough, column-major
  float dt = 0;                            ///< sample time (s)
  /// r_d(t_k), k = 0 … N+P−2, per scenario (pulse, circle).
  std::array<std::array<std::array<float, 2>, replay_references>, replay_scenarios> reference{};
  /// [controller][scenario]: controller in ControllerKind order (mpc, adaptive, dr).
  std::array<std::array<ReplayRun, replay_scenarios>, replay_controllers> runs{};

  /// True when the header words match this format.
  [[nodiscard]] bool valid() const noexcept {
    return magic == replay_magic && samples == replay_samples;
  }
  /// The stored prediction model.
  [[nodiscard]] DiscreteModel<float> model() const noexcept {
    DiscreteModel<float> m;
    m.A = Eigen::Map<const ampc::Matrix<4, 4, float>>(A.data());
    m.B = Eigen::Map<const ampc::Matrix<4, 2, float>>(B.data());
    m.C = Eigen::Map<const ampc::Matrix<2, 4, float>>(C.data());
    m.D = Eigen::Map<const ampc::Matrix<2, 2, float>>(D.data());
    m.dt = dt;
    return m;
  }
  /// Sample @p k of the run of @p controller on @p scenario in @p Scalar: the measurement and
  /// the preview r_d(t_k … t_{k+P−1}).
  template <typename Scalar>
  void inputs(int controller, int scenario, int k, ampc::Vector<2, Scalar>& y,
              BasicReferencePreview<Scalar>& preview) const noexcept {
    const auto& measured = runs[controller][scenario].y[k];
    y << Scalar(measured[0]), Scalar(measured[1]);
    for (int i = 0; i < prediction_horizon; ++i) {
      const auto& r = reference[scenario][k + i];
      preview.template segment<2>(2 * i) << Scalar(r[0]), Scalar(r[1]);
    }
  }
};

}  // namespace pendulum::embedded
