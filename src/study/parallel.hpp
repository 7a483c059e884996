#pragma once
// Where the tasks of a study run: on threads of this process, or on the ranks of an MPI
// job (rank 0 hands out tasks and writes the store; the other ranks compute). A task and
// its result are JSON text, so both paths run the same code and store identical results.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fragsim/study/study.hpp"

namespace fragsim {

/// Computes one task (JSON text) into its result (JSON text); the same on every rank.
using TaskFn = std::function<std::string(const std::string& task)>;
/// Receives each result on the calling thread (rank 0), in completion order. An empty
/// `error` means success.
using ConsumeFn = std::function<void(std::size_t index, const std::string& result, const std::string& error)>;

/// Called on the calling thread after a result was consumed when no other result is waiting:
/// the consumer would be idle, so a batch of results held back can be written now.
using IdleFn = std::function<void()>;

/// Runs every task on `jobs` threads, or on the MPI workers when this process is rank 0
/// of an MPI job with more than one rank. Tasks are handed out in the order given.
void run_tasks(const std::vector<std::string>& tasks, int jobs, const TaskFn& work, const ConsumeFn& consume,
               const IdleFn& idle = {});
/// Runs every task on `jobs` threads of this process, MPI or not.
void run_tasks_here(const std::vector<std::string>& tasks, int jobs, const TaskFn& work, const ConsumeFn& consume,
                    const IdleFn& idle = {});

// --- MPI (all no-ops in a build without MPI; mpi_built, mpi_init, mpi_size and mpi_finish
// are declared in fragsim/study/study.hpp) ---
/// On ranks > 0: serves tasks from rank 0 until it says stop.
void mpi_serve(const TaskFn& work);

}  // namespace fragsim
