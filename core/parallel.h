// core/parallel.h — the parallel loops of every stage, on one scheduler (TBB), with one process-wide limit.
//
// Thread count: all cores, or MOCAP_THREADS=N in the environment (N >= 1; read once, at the first parallel
// call). Results never depend on it: work is split by fixed block sizes, not by the number of threads, so one
// thread and two give byte-identical outputs (tests/apps/integration/determinism_test.cc).
//
// Built with MOCAP_TSAN (the ThreadSanitizer preset) the same calls run on std::threads instead of TBB:
// Debian's libtbb is not instrumented, so ThreadSanitizer cannot see its synchronisation and reports every
// hand-over between its workers as a race. On std::threads it sees ours, which is what that build checks.
#pragma once

#include <functional>

namespace mocap {

// The process-wide limit: MOCAP_THREADS when set, else the number of cores. A value of MOCAP_THREADS that is
// not a positive integer is ignored with a warning on stderr.
int MaxThreads();

// Runs body(i) for every i in [begin, end), on up to max_threads threads (0: MaxThreads()), in any order; the
// calling thread takes part. The first exception thrown by a body is rethrown here after the others finish
// (bodies not yet started may be skipped).
void ParallelFor(int begin, int end, const std::function<void(int)>& body, int max_threads = 0);

// Runs `background` on another thread while `foreground` runs on this one, and returns when both are done;
// with a limit of one thread, one after the other (foreground first). An exception from either is rethrown
// (the foreground's first) once both have finished.
void RunConcurrently(const std::function<void()>& background, const std::function<void()>& foreground);

}  // namespace mocap
