// core/io/summary_json.h — the common part of every report.json: a StageSummary as
// {"termination": "converged" | "no_convergence" | "failed", "message": "...", "warnings": [...],
//  "elapsed_s": 1.23}. Stages add their own figures beside these keys.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/summary.h"

namespace mocap {

nlohmann::json StageSummaryToJson(const StageSummary& summary);
// Reads the keys above from a report; errors name source_name and the key (mocap::Error).
StageSummary StageSummaryFromJson(const nlohmann::json& json, const std::string& source_name);

}  // namespace mocap
