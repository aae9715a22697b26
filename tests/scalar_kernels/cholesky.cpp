// ampc::Cholesky as a target without SIMD (a Cortex-M FPU) compiles it: this module is built
// with EIGEN_DONT_VECTORIZE (tests/CMakeLists.txt), which selects the factorization's
// scalar branch (the N³/6 multiply-adds of the triangle instead of whole fixed-size columns).
#include <ampc_test_support.hpp>
#include <cholesky_checks.hpp>

namespace scalar_kernels_cholesky_test {

static_assert(!Eigen::internal::packet_traits<double>::Vectorizable &&
                  !Eigen::internal::packet_traits<float>::Vectorizable,
              "this suite must be compiled with EIGEN_DONT_VECTORIZE");

TEST_CASE_TEMPLATE("Cholesky without SIMD: L Lᵀ = m and m⁻¹b on random SPD matrices", Scalar,
                   double, float) {
  ampc::test::check_cholesky_on_random_matrices<Scalar>();
}

}  // namespace scalar_kernels_cholesky_test
