// Only ampc::fuzzy_mpi's headers include MPI: neither the control library nor the fuzzy module
// may pull <mpi.h> into a program that does not link MPI.
#include <ampc/ampc.hpp>
#include <ampc/fuzzy/fuzzy.hpp>

#if defined(MPI_VERSION) || defined(OMPI_MPI_H)
#error "<ampc/ampc.hpp> or <ampc/fuzzy/fuzzy.hpp> includes <mpi.h>"
#endif
