// core/summary.h — how a stage's run went: one shape for every stage, after ceres::Solver::Summary.
//
// Naming, settled for every stage: a `FooSummary` says how a run went (termination, message, warnings, time
// and the stage's own figures: errors in SI units, counts). It never holds the product. What a stage makes
// (a rig, trajectories, a motion, a simulated session) is returned in a type named for the product, which
// carries its summary as a member `summary`. The word "Result" is not used for types.
//
// A stage's summary derives from StageSummary and adds its figures; its JSON form (report.json) is written
// by core/io/summary_json.h plus the stage's own figures, never by the struct itself.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mocap {

enum class Termination {
  kConverged,      // The stage met its criteria: the product is usable.
  kNoConvergence,  // Stopped on a limit (iterations, a budget) first: the product is usable, `message` says
                   // what it lacks.
  kFailed,         // No usable product; `message` says why.
};

const char* TerminationName(Termination termination);  // "converged", "no_convergence", "failed".
std::optional<Termination> TerminationFromName(const std::string& name);

struct StageSummary {
  Termination termination = Termination::kFailed;
  std::string message;                // Why the run ended, in words; empty when it simply converged.
  std::vector<std::string> warnings;  // Problems that leave the product usable.
  double elapsed_s = 0;               // Wall time of the run.

  bool IsUsable() const { return termination != Termination::kFailed; }
  // One line: "<what>: converged in 1.23 s, 2 warnings" (the message follows when there is one).
  std::string BriefReport(const std::string& what) const;
};

}  // namespace mocap
