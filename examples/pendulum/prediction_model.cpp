// The prediction model's construction (prediction_model.hpp), compiled once into the
// pendulum_controllers library: AutoDiff linearization and the ZOH cost GCC seconds per TU.
#include <pendulum/prediction_model.hpp>

#include <ampc/core/discretize.hpp>
#include <ampc/core/linearize.hpp>

#include <type_traits>

namespace pendulum {

ampc::StateSpace<4, 4, 2> linearized_reduced_model(const Parameters& p) {
  const auto f = [&p](const auto& x, const auto& v) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    const ampc::Vector<2, T> q2 = x.template head<2>();
    const ampc::Vector<2, T> qd2 = x.template tail<2>();
    const ampc::Vector<2, T> acceleration = v.template tail<2>();
    ampc::Vector<4, T> dx;
    dx << qd2, reduced_accelerations(p, q2, qd2, acceleration);
    return dx;
  };
  const auto h = [&p](const auto& x, const auto& v) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    const ampc::Vector<4, T> q(v(0), v(1), x(0), x(1));
    return ampc::Vector<2, T>(sphere_position(p, q).template head<2>());
  };
  const ampc::Vector<4> rest = ampc::Vector<4>::Zero();
  return ampc::linearize(f, h, rest, rest);
}

ampc::TransferFunction<2> axis_transfer_function(const ampc::StateSpace<4, 4, 2>& lin, int axis) {
  const int angle = axis == 0 ? 1 : 0;
  const int rate = angle + 2;
  const int acceleration = 2 + axis;
  const double a11 = lin.A(angle, angle), a12 = lin.A(angle, rate);
  const double a21 = lin.A(rate, angle), a22 = lin.A(rate, rate);
  const double b1 = lin.B(angle, acceleration), b2 = lin.B(rate, acceleration);
  const double c1 = lin.C(axis, angle), c2 = lin.C(axis, rate);
  const double d = lin.D(axis, axis);
  // det(sI − A₂) = s² + den1 s + den2 and c adj(sI − A₂) b = n1 s + n0 with n1 = c·b = 0.
  const double den1 = -(a11 + a22);
  const double den2 = a11 * a22 - a12 * a21;
  const double n0 = -c1 * a22 * b1 + c1 * a12 * b2 + c2 * a21 * b1 - c2 * a11 * b2;
  ampc::TransferFunction<2> tf;
  tf.denominator << 1.0, den1, den2;
  tf.numerator << d + n0, d * den1, d * den2;
  return tf;
}

ampc::ModelResult<PredictionModel> make_prediction_model(const Parameters& p, double dt) {
  ampc::ModelResult<PredictionModel> result;
  PredictionModel& model = result.value;
  model.linearization = linearized_reduced_model(p);
  model.axes = {axis_transfer_function(model.linearization, 0),
                axis_transfer_function(model.linearization, 1)};
  const auto x_axis = ampc::controllable_canonical(model.axes[0]);
  const auto y_axis = ampc::controllable_canonical(model.axes[1]);
  if (!x_axis || !y_axis) {
    result.status = x_axis ? y_axis.status : x_axis.status;
    return result;
  }
  // block_diagonal gives [z₁ˣ, z₂ˣ, z₁ʸ, z₂ʸ]; interleave to [z₁ˣ, z₁ʸ, z₂ˣ, z₂ʸ].
  Eigen::PermutationMatrix<4, 4, int> interleave;
  interleave.indices() << 0, 2, 1, 3;
  model.continuous =
      ampc::permute_states(ampc::block_diagonal(x_axis.value, y_axis.value), interleave);
  const auto discrete = ampc::discretize_zoh(model.continuous, dt);
  result.status = discrete.status;
  model.discrete = discrete.value;
  return result;
}

}  // namespace pendulum
