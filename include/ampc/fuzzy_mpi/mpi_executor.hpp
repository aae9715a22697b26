#pragma once
/// @file
/// The MPI executor of the transformation method (target ampc::fuzzy_mpi): the ranks of an MPI
/// job evaluate the grid points, rank 0 gathers them. Only this directory includes <mpi.h>.

#include <ampc/fuzzy/executor.hpp>
#include <ampc/fuzzy/status.hpp>

#include <mpi.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <span>
#include <thread>
#include <vector>

/// @namespace ampc::fuzzy::mpi
/// The transformation method on the ranks of an MPI job (target ampc::fuzzy_mpi).
namespace ampc::fuzzy::mpi {

/// MPI_Init_thread / MPI_Finalize for a program's lifetime. Asks for MPI_THREAD_FUNNELED:
/// rank 0 evaluates points on a helper thread while its main thread serves the other ranks.
/// Leaves MPI alone when it is already initialized.
class Environment {
 public:
  /// Initializes MPI with the program's arguments.
  Environment(int& argc, char**& argv) noexcept {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (initialized == 0) {
      MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided_);
      owner_ = true;
    } else {
      MPI_Query_thread(&provided_);
    }
  }
  /// Finalizes MPI if this object initialized it.
  ~Environment() {
    if (owner_) MPI_Finalize();
  }
  Environment(const Environment&) = delete;             ///< one per program
  Environment& operator=(const Environment&) = delete;  ///< one per program

  /// The thread level MPI provides (MPI_THREAD_SINGLE … MPI_THREAD_MULTIPLE).
  [[nodiscard]] int thread_level() const noexcept { return provided_; }

  /// Ends every rank of MPI_COMM_WORLD with exit code @p code (mpirun reports it): for an error
  /// on one rank while the others wait for work.
  [[noreturn]] static void abort(int code) noexcept {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();  // MPI_Abort does not return; this says so to the compiler
  }

 private:
  int provided_ = MPI_THREAD_SINGLE;
  bool owner_ = false;
};

/// An @ref ampc::fuzzy::Executor over the ranks of an MPI communicator. Every rank calls the
/// transformation with the same arguments. Rank 0 holds the results (and the checkpoint): it
/// hands out grid points one at a time to whichever rank asks (dynamic load balancing: a slow
/// closed loop does not hold up the others), two in flight per rank so that no rank waits for
/// rank 0's answer, and evaluates points itself on a helper thread. Each outcome travels as
/// its Scalar's bytes, so the result is bit-identical to the serial one for any number of
/// ranks. MPI errors abort the job (MPI's default error handler).
class MpiExecutor {
 public:
  /// Executor on @p comm (MPI must be initialized, e.g. by an @ref Environment).
  explicit MpiExecutor(MPI_Comm comm = MPI_COMM_WORLD) noexcept : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
    int level = MPI_THREAD_SINGLE;
    MPI_Query_thread(&level);
    root_thread_ = level >= MPI_THREAD_FUNNELED;
  }

  /// True on rank 0.
  [[nodiscard]] bool holds_results() const noexcept { return rank_ == 0; }
  /// This process's rank.
  [[nodiscard]] int rank() const noexcept { return rank_; }
  /// Number of ranks.
  [[nodiscard]] int size() const noexcept { return size_; }

  /// Evaluates @p work's points on every rank; returns when all are completed on rank 0 and
  /// every other rank has been told to stop.
  template <GridWork W>
  void run(W& work) const {
    if (rank_ != 0) {
      serve(work);
    } else if (size_ == 1) {
      detail::drain(work);
    } else {
      dispatch(work);
    }
  }

 private:
  enum Tag : int { point_tag = 1, stop_tag = 2, result_tag = 3 };
  static constexpr int in_flight = 2;  // points per rank awaiting evaluation
  static constexpr std::chrono::milliseconds poll_interval{1};  // hidden by in_flight

  // Ranks > 0: evaluate the points rank 0 sends until it says stop. A result message is
  // [point, status, K values' bytes].
  template <GridWork W>
  void serve(const W& work) const {
    using Scalar = typename W::scalar_type;
    std::vector<Scalar> y;
    std::vector<std::byte> message;
    for (;;) {
      std::uint64_t point = 0;
      MPI_Request request;
      MPI_Irecv(&point, 1, MPI_UINT64_T, 0, MPI_ANY_TAG, comm_, &request);
      // Test and sleep rather than MPI_Recv's busy-wait: on a shared node a rank waiting for
      // rank 0 would otherwise burn the core rank 0's threads need.
      MPI_Status status;
      int arrived = 0;
      MPI_Test(&request, &arrived, &status);
      while (arrived == 0) {
        std::this_thread::sleep_for(poll_interval);
        MPI_Test(&request, &arrived, &status);
      }
      if (status.MPI_TAG == stop_tag) return;
      const auto outcome = static_cast<std::uint64_t>(work.evaluate(point, y));
      message.resize(2 * sizeof(std::uint64_t) + y.size() * sizeof(Scalar));
      std::memcpy(message.data(), &point, sizeof point);
      std::memcpy(message.data() + sizeof point, &outcome, sizeof outcome);
      std::memcpy(message.data() + 2 * sizeof point, y.data(), y.size() * sizeof(Scalar));
      MPI_Send(message.data(), static_cast<int>(message.size()), MPI_BYTE, 0, result_tag, comm_);
    }
  }

  // Rank 0: hands out points, receives results; its helper thread drains the same work. The
  // main thread polls (MPI_Iprobe, then 1 ms of sleep; two points in flight per rank hide that
  // latency) rather than blocking in MPI_Recv, whose busy-wait would take a core from the
  // helper thread.
  template <GridWork W>
  void dispatch(W& work) const {
    using Scalar = typename W::scalar_type;
    std::optional<std::jthread> local;  // none without MPI_THREAD_FUNNELED: rank 0 only dispatches
    if (root_thread_) local.emplace([&work] { detail::drain(work); });

    std::vector<int> outstanding(static_cast<std::size_t>(size_), 0);
    int active = size_ - 1;
    const auto feed = [&](int rank) {
      if (const std::optional<std::size_t> p = work.next()) {
        const auto point = static_cast<std::uint64_t>(*p);
        MPI_Send(&point, 1, MPI_UINT64_T, rank, point_tag, comm_);
        ++outstanding[static_cast<std::size_t>(rank)];
      } else if (outstanding[static_cast<std::size_t>(rank)] == 0) {
        const std::uint64_t none = 0;
        MPI_Send(&none, 1, MPI_UINT64_T, rank, stop_tag, comm_);
        --active;
      }
    };
    for (int rank = 1; rank < size_; ++rank) {
      for (int k = 0; k < in_flight && outstanding[static_cast<std::size_t>(rank)] == k; ++k) {
        feed(rank);
      }
    }

    std::vector<std::byte> message;
    std::vector<Scalar> y;
    while (active > 0) {
      int arrived = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, result_tag, comm_, &arrived, &status);
      if (arrived == 0) {
        std::this_thread::sleep_for(poll_interval);
        continue;
      }
      int bytes = 0;
      MPI_Get_count(&status, MPI_BYTE, &bytes);
      message.resize(static_cast<std::size_t>(bytes));
      MPI_Recv(message.data(), bytes, MPI_BYTE, status.MPI_SOURCE, result_tag, comm_,
               MPI_STATUS_IGNORE);
      std::uint64_t point = 0, outcome = 0;
      std::memcpy(&point, message.data(), sizeof point);
      std::memcpy(&outcome, message.data() + sizeof point, sizeof outcome);
      y.resize((message.size() - 2 * sizeof point) / sizeof(Scalar));
      std::memcpy(y.data(), message.data() + 2 * sizeof point, y.size() * sizeof(Scalar));
      --outstanding[static_cast<std::size_t>(status.MPI_SOURCE)];
      work.complete(static_cast<std::size_t>(point), static_cast<FuzzyStatus>(outcome),
                    std::span<const Scalar>(y));
      feed(status.MPI_SOURCE);
    }
  }  // the helper thread joins here

  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
  bool root_thread_ = false;
};

static_assert(Executor<MpiExecutor>);

}  // namespace ampc::fuzzy::mpi
