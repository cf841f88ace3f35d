#include "core/summary.h"

#include <sstream>

namespace mocap {

const char* TerminationName(Termination termination) {
  switch (termination) {
    case Termination::kConverged:
      return "converged";
    case Termination::kNoConvergence:
      return "no_convergence";
    case Termination::kFailed:
      break;
  }
  return "failed";
}

std::optional<Termination> TerminationFromName(const std::string& name) {
  for (Termination t : {Termination::kConverged, Termination::kNoConvergence, Termination::kFailed}) {
    if (name == TerminationName(t)) return t;
  }
  return std::nullopt;
}

std::string StageSummary::BriefReport(const std::string& what) const {
  std::ostringstream out;
  out.precision(3);
  out << what << ": " << TerminationName(termination) << " in " << elapsed_s << " s";
  if (!warnings.empty()) out << ", " << warnings.size() << (warnings.size() == 1 ? " warning" : " warnings");
  if (!message.empty()) out << " (" << message << ")";
  return out.str();
}

}  // namespace mocap
