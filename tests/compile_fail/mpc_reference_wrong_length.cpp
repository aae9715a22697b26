// expect: the reference y_ref must be a vector of P\*Ny entries
// A reference preview of one step's outputs instead of the whole horizon's (P·Ny) stops the build
// with ampc's message, not Eigen's size assertion from inside a conversion.
#include <ampc/mpc/linear_mpc.hpp>

int main() {
  ampc::LinearMpc<2, 1, 1, 10, 3> mpc;
  const ampc::Vector<2> x = ampc::Vector<2>::Zero();
  const ampc::Vector<1> set_point = ampc::Vector<1>::Ones();
  return static_cast<int>(mpc.step(x, set_point).status);
}
