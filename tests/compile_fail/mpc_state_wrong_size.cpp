// expect: the state x must be a vector of Nx entries
// An estimate of the augmented filter's state (here Nx + 1) passed to a controller of Nx states
// stops the build with ampc's message.
#include <ampc/mpc/adaptive_mpc.hpp>

int main() {
  ampc::AdaptiveMpc<2, 1, 1, 10, 3> mpc;
  const ampc::Vector<3> x_augmented = ampc::Vector<3>::Zero();
  const auto reference = decltype(mpc)::constant_reference(ampc::Vector<1>::Ones());
  return static_cast<int>(
      mpc.step(ampc::Matrix<2, 2>::Identity(), ampc::Matrix<2, 1>::Zero(), x_augmented, reference)
          .status);
}
