// The float controllers (outer_controllers.hpp) and their closed-loop run, compiled once into
// the pendulum_controllers library next to the double ones (its own translation unit, so the
// two instantiations compile in parallel): the host reference of the embedded targets'
// arithmetic (tests/pendulum/float_controllers.cpp, examples/pendulum/embedded).
#include <pendulum/controllers.hpp>
#include <pendulum/outer_controllers_impl.hpp>

namespace pendulum {

template BasicParameterConstraints<float> parameter_constraints(const BasicParameterModel<float>&,
                                                                const EstimatorTuning&);
template class BasicNominalController<float>;
template class BasicAdaptiveController<float>;
template class BasicDisturbanceRejectionController<float>;
template class BasicAdaptiveDisturbanceRejectionController<float>;
template RunResult run_closed_loop<float>(const RunConfig&, ControllerKind,
                                          const ControllerSettings&);

}  // namespace pendulum
