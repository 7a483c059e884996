#include "study/parallel.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <thread>

#ifdef FRAGSIM_HAVE_MPI
#include <mpi.h>
#endif

namespace fragsim {

namespace {

void run_on_threads(const std::vector<std::string>& tasks, int jobs, const TaskFn& work, const ConsumeFn& consume,
                    const IdleFn& idle) {
  struct Done {
    std::size_t index = 0;
    std::string result, error;
  };
  std::mutex mu;
  std::condition_variable cv;
  std::deque<Done> finished;
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      Done d;
      d.index = i;
      try {
        d.result = work(tasks[i]);
      } catch (const std::exception& e) {
        d.error = e.what();
        if (d.error.empty()) d.error = "unknown error";
      }
      {
        std::lock_guard<std::mutex> lock(mu);
        finished.push_back(std::move(d));
      }
      cv.notify_one();
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(tasks.size())));
  std::vector<std::thread> threads;
  for (int k = 0; k < n; ++k) threads.emplace_back(worker);
  std::exception_ptr failed;
  for (std::size_t got = 0; got < tasks.size(); ++got) {
    Done d;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] { return !finished.empty(); });
      d = std::move(finished.front());
      finished.pop_front();
    }
    try {
      consume(d.index, d.result, d.error);
      if (idle) {
        bool waiting = false;
        {
          std::lock_guard<std::mutex> lock(mu);
          waiting = !finished.empty();
        }
        if (!waiting) idle();
      }
    } catch (...) {
      // E.g. the store failed (a full disk): hand out no more tasks, let the workers finish
      // the ones they hold, and stop. Waiting for every task here would wait for tasks that
      // no worker will ever start.
      failed = std::current_exception();
      next = tasks.size();
      break;
    }
  }
  for (auto& t : threads) t.join();
  if (failed) std::rethrow_exception(failed);
}

#ifdef FRAGSIM_HAVE_MPI
constexpr int kTagTask = 1, kTagResult = 2, kTagStop = 3;
bool g_mpi = false;

std::string recv_string(int source, int tag, MPI_Status* st) {
  MPI_Probe(source, tag, MPI_COMM_WORLD, st);
  int n = 0;
  MPI_Get_count(st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st->MPI_SOURCE, st->MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}

void send_string(const std::string& s, int dest, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

/// Rank 0: hands tasks to the workers, one at a time each, and consumes the results.
/// A result message is "0" + result or "1" + error text.
void run_on_ranks(const std::vector<std::string>& tasks, const ConsumeFn& consume, const IdleFn& idle) {
  const int size = mpi_size();
  std::vector<std::size_t> holding(static_cast<std::size_t>(size), 0);
  std::size_t next = 0, in_flight = 0;
  for (int r = 1; r < size && next < tasks.size(); ++r) {
    holding[r] = next;
    send_string(tasks[next++], r, kTagTask);
    ++in_flight;
  }
  std::exception_ptr failed;
  while (in_flight > 0) {
    MPI_Status st;
    const std::string msg = recv_string(MPI_ANY_SOURCE, kTagResult, &st);
    --in_flight;
    const int r = st.MPI_SOURCE;
    const std::size_t index = holding[r];
    if (!failed && next < tasks.size()) {
      holding[r] = next;
      send_string(tasks[next++], r, kTagTask);
      ++in_flight;
    }
    if (failed) continue;
    try {
      const bool ok = !msg.empty() && msg[0] == '0';
      consume(index, ok ? msg.substr(1) : std::string(), ok ? std::string() : msg.substr(1));
      if (idle) {
        int waiting = 0;
        MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &waiting, MPI_STATUS_IGNORE);
        if (!waiting) idle();
      }
    } catch (...) {
      failed = std::current_exception();
    }
  }
  if (failed) std::rethrow_exception(failed);
}
#endif

}  // namespace

void run_tasks(const std::vector<std::string>& tasks, int jobs, const TaskFn& work, const ConsumeFn& consume,
               const IdleFn& idle) {
  if (tasks.empty()) return;
#ifdef FRAGSIM_HAVE_MPI
  if (g_mpi && mpi_size() > 1) {
    run_on_ranks(tasks, consume, idle);
    return;
  }
#endif
  run_on_threads(tasks, jobs, work, consume, idle);
}

void run_tasks_here(const std::vector<std::string>& tasks, int jobs, const TaskFn& work, const ConsumeFn& consume,
                    const IdleFn& idle) {
  if (!tasks.empty()) run_on_threads(tasks, jobs, work, consume, idle);
}

#ifdef FRAGSIM_HAVE_MPI
bool mpi_built() { return true; }

int mpi_init(int* argc, char*** argv) {
  // Only when started by mpirun (OpenMPI or MPICH set these): a plain `fragsim` stays MPI-free.
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return 0;
  MPI_Init(argc, argv);
  g_mpi = true;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int mpi_size() {
  if (!g_mpi) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

void mpi_serve(const TaskFn& work) {
  if (!g_mpi) return;
  while (true) {
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (st.MPI_TAG == kTagStop) {
      MPI_Recv(nullptr, 0, MPI_CHAR, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return;
    }
    const std::string task = recv_string(0, kTagTask, &st);
    std::string reply;
    try {
      reply = '0';  // (appending, not "0" + ..., sidesteps a false -Wrestrict of GCC 12)
      reply += work(task);
    } catch (const std::exception& e) {
      reply = std::string("1") + e.what();
    }
    send_string(reply, 0, kTagResult);
  }
}

void mpi_finish() {
  if (!g_mpi) return;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    for (int r = 1; r < mpi_size(); ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, kTagStop, MPI_COMM_WORLD);
  }
  MPI_Finalize();
  g_mpi = false;
}
#else
bool mpi_built() { return false; }
int mpi_init(int*, char***) { return 0; }
int mpi_size() { return 1; }
void mpi_serve(const TaskFn&) {}
void mpi_finish() {}
#endif

}  // namespace fragsim
