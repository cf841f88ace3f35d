#include "core/io/summary_json.h"

#include "core/io/json_util.h"

namespace mocap {

nlohmann::json StageSummaryToJson(const StageSummary& summary) {
  return {{"termination", TerminationName(summary.termination)},
          {"message", summary.message},
          {"warnings", summary.warnings},
          {"elapsed_s", summary.elapsed_s}};
}

StageSummary StageSummaryFromJson(const nlohmann::json& json, const std::string& source_name) {
  const JsonCursor root(json, source_name);
  StageSummary summary;
  const std::string name = root["termination"].String();
  const auto termination = TerminationFromName(name);
  if (!termination)
    root["termination"].Fail("expected converged, no_convergence or failed, got '" + name + "'");
  summary.termination = *termination;
  summary.message = root["message"].String();
  const JsonCursor warnings = root["warnings"];
  for (std::size_t i = 0; i < warnings.Size(); ++i) summary.warnings.push_back(warnings[i].String());
  summary.elapsed_s = root["elapsed_s"].Double();
  return summary;
}

}  // namespace mocap
