// <ampc/ampc.hpp> is the control library: it must not pull the threading headers (and their
// compile cost) into a control program; the fuzzy analysis that uses threads is separate
// (<ampc/fuzzy/fuzzy.hpp>, target ampc::fuzzy). (std::function's header comes with Eigen.)
// Nor MPI, which only ampc::fuzzy_mpi's header includes.
#include <ampc/ampc.hpp>

#if defined(_GLIBCXX_THREAD) || defined(_GLIBCXX_MUTEX) || defined(_GLIBCXX_CONDITION_VARIABLE) || \
    defined(_GLIBCXX_FUTURE) || defined(_LIBCPP_THREAD) || defined(_LIBCPP_MUTEX)
#error "<ampc/ampc.hpp> includes a threading header"
#endif
#if defined(MPI_VERSION) || defined(OMPI_MPI_H)
#error "<ampc/ampc.hpp> includes <mpi.h>"
#endif
