// Quickstart: model a double integrator, discretize it exactly (zero-order hold) and
// simulate a step of its input.  x = [position; velocity], u = force/mass, y = position.
//   continuous:  ẋ = [0 1; 0 0] x + [0; 1] u,   y = [1 0] x
//   discrete:    x⁺ = A_d x + B_d u with A_d = [1 dt; 0 1], B_d = [dt²/2; dt]
#include <ampc/ampc.hpp>

#include <cstdio>

int main() {
  ampc::StateSpace<2, 1, 1> plant;
  plant.A << 0.0, 1.0, 0.0, 0.0;
  plant.B << 0.0, 1.0;
  plant.C << 1.0, 0.0;

  const auto discrete = ampc::discretize_zoh(plant, 0.1);
  if (!discrete) {
    std::printf("discretization failed: %s\n", ampc::to_string(discrete.status));
    return 1;
  }
  const auto& model = discrete.value;
  std::printf("A_d = [%g %g; %g %g], B_d = [%g; %g]\n", model.A(0, 0), model.A(0, 1), model.A(1, 0),
              model.A(1, 1), model.B(0), model.B(1));

  ampc::Vector<2> x = ampc::Vector<2>::Zero();
  const ampc::Vector<1> u = ampc::Vector<1>::Constant(1.0);
  for (int k = 1; k <= 10; ++k) {
    x = model.next_state(x, u);
    std::printf("t = %.1f s  y = %.4f (exact %.4f)\n", 0.1 * k, model.output(x, u)(0),
                0.5 * (0.1 * k) * (0.1 * k));
  }
  return 0;
}
