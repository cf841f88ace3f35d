#include "core/summary.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/summary_json.h"

namespace mocap {
namespace {

TEST(Summary, TerminationNamesRoundTrip) {
  for (Termination t : {Termination::kConverged, Termination::kNoConvergence, Termination::kFailed}) {
    EXPECT_EQ(TerminationFromName(TerminationName(t)), t);
  }
  EXPECT_EQ(TerminationFromName("converge"), std::nullopt);
}

TEST(Summary, OnlyAFailedRunIsUnusable) {
  StageSummary summary;
  EXPECT_FALSE(summary.IsUsable());  // A summary says nothing good until the stage sets it.
  summary.termination = Termination::kNoConvergence;
  EXPECT_TRUE(summary.IsUsable());
  summary.termination = Termination::kConverged;
  EXPECT_TRUE(summary.IsUsable());
}

TEST(Summary, BriefReportSaysHowTheRunEnded) {
  StageSummary summary;
  summary.termination = Termination::kNoConvergence;
  summary.message = "50 iterations";
  summary.warnings = {"cam03 sees no marker"};
  summary.elapsed_s = 1.5;
  EXPECT_EQ(summary.BriefReport("calibrate"),
            "calibrate: no_convergence in 1.5 s, 1 warning (50 iterations)");
}

TEST(Summary, JsonRoundTripsAndNamesABadTermination) {
  StageSummary summary;
  summary.termination = Termination::kConverged;
  summary.warnings = {"a", "b"};
  summary.elapsed_s = 0.25;
  const nlohmann::json json = StageSummaryToJson(summary);
  EXPECT_EQ(json["termination"], "converged");
  const StageSummary back = StageSummaryFromJson(json, "report.json");
  EXPECT_EQ(back.termination, summary.termination);
  EXPECT_EQ(back.warnings, summary.warnings);
  EXPECT_EQ(back.elapsed_s, summary.elapsed_s);
  nlohmann::json bad = json;
  bad["termination"] = "done";
  try {
    StageSummaryFromJson(bad, "report.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("report.json:termination"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap
