// bench/bench.h — the registry behind `mocap bench <stage>|all [--json]`: each stage contributes a function
// that measures its kernels in one process (a fast path against a plain reference where one exists) and
// returns the figures. To add a stage: write bench/<stage>_bench.cc with a Run<Stage>Bench() declared here
// and add one line to BenchStages() in bench/bench_registry.cc.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mocap::bench {

// One measured figure: `work` units (cells, flops, bytes, ...) done in `seconds` (best of several runs). When
// a reference was timed on the same work, reference_seconds > 0 and the ratio is reference_seconds / seconds.
struct BenchFigure {
  std::string name;  // What ran, e.g. "d^p fast (1 thread)".
  double seconds = 0;
  double work = 0;
  std::string unit;       // Of work; the rate is work / seconds in unit/s.
  std::string reference;  // Name of the reference, empty when none.
  double reference_seconds = 0;
  std::string note;  // How it was measured (sizes, scaling, fraction of peak, ...).
  // Further named figures (e.g. "bytes_per_observation"), keys of the figure in --json.
  std::map<std::string, double> values = {};
  double Rate() const { return seconds > 0 ? work / seconds : 0; }
  double Ratio() const { return seconds > 0 && reference_seconds > 0 ? reference_seconds / seconds : 0; }
};

// What to run. The defaults are the sizes docs/BENCHMARKS.md reports; `quick` is a smoke run (small sizes,
// one repetition, well under a second) whose figures only show that every kernel runs.
struct BenchOptions {
  int frames = 0;      // Motion length for the similarity kernels; 0 = the stage's default (2000).
  bool quick = false;  // Small sizes (frames default 200), one timed run per figure.
  // Similarity: also two simulated 10-minute walks at two speeds (72,000 frames each at 120 Hz): the exact
  // path in a 2 GiB budget on 1 and 2 threads with its peak memory, and the multiscale path beside it (about
  // a minute).
  bool long_takes = false;
};

struct BenchStage {
  std::string name;
  std::string summary;
  std::function<std::vector<BenchFigure>(const BenchOptions&)> run;
};

// Every stage's benchmark, in the order `mocap bench all` runs them.
const std::vector<BenchStage>& BenchStages();

// printf-style text of up to three numbers, for figure names and notes.
std::string Format(const char* format, double a, double b = 0, double c = 0);

// Best wall time of `run` over repetitions (at least min_runs, until min_seconds have passed), seconds.
double BestTimeS(const std::function<void()>& run, int min_runs = 5, double min_seconds = 0.5);

std::vector<BenchFigure> RunSimilarityBench(const BenchOptions& options);   // bench/similarity_bench.cc
std::vector<BenchFigure> RunCoreBench(const BenchOptions& options);         // bench/core_bench.cc
std::vector<BenchFigure> RunReconstructBench(const BenchOptions& options);  // bench/reconstruct_bench.cc
std::vector<BenchFigure> RunCalibBench(const BenchOptions& options);        // bench/calib_bench.cc
std::vector<BenchFigure> RunIkBench(const BenchOptions& options);           // bench/ik_bench.cc
std::vector<BenchFigure> RunRetrievalBench(const BenchOptions& options);    // bench/retrieval_bench.cc

}  // namespace mocap::bench
