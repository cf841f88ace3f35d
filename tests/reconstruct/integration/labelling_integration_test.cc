// Labelling of the simulated sessions' takes with the full-body model and the static trial, scored against
// the truth (the acceptance: names right after gap filling, no swaps, few ghosts).
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/io/model_json.h"
#include "reconstruct/gap_filling.h"
#include "reconstruct/reconstruction.h"
#include "reconstruct/template_fit.h"
#include "reconstruct/track_labelling.h"
#include "sim/scenario.h"
#include "sim/session.h"
#include "tests/reconstruct/labelling_truth.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

struct LabelledTake {
  std::string name;
  testing::LabellingScore score;
};

// The scenario's static take fits the template (segment scales, marker places); every take in `takes` is
// reconstructed with the true rig, named, gap-filled (rigid, then spline) and scored.
std::vector<LabelledTake> LabelScenario(const std::string& scenario_name,
                                        const std::vector<std::string>& takes, double noise_px) {
  sim::Scenario scenario = sim::BuiltinScenario(scenario_name);
  std::erase_if(scenario.takes, [&](const sim::TakeSpec& t) {
    return t.name != "static" && std::find(takes.begin(), takes.end(), t.name) == takes.end();
  });
  scenario.observation.noise_px = noise_px;
  scenario.wand_enabled = scenario.lframe_enabled = false;
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  const sim::SimulatedSession session = sim::SimulateSession(scenario, quiet);
  const KinematicModel model = testing::FullBody();
  const sim::SimulatedTake* standing = nullptr;
  for (const sim::SimulatedTake& t : session.takes)
    if (t.name == "static") standing = &t;
  EXPECT_NE(standing, nullptr);
  if (!standing) return {};
  const Reconstruction s = ReconstructTake(standing->capture.observed.take, session.rig, {});
  const StaticCloud cloud = StaticCloudFromTracks(s.trajectories);
  TemplateFitOptions fit_options;
  fit_options.fit_segment_scales = true;
  const TemplateFit fit = FitTemplateToCloud(model, cloud.points, {}, fit_options);
  std::printf("static: %zu points, %zu unplaced, rms %.2f mm\n", cloud.points.size(), fit.unplaced.size(),
              fit.rms_m * 1e3);
  EXPECT_TRUE(fit.unplaced.empty());
  const KinematicModel subject = SubjectTemplate(model, cloud.points, fit);
  std::vector<LabelledTake> out;
  for (const sim::SimulatedTake& t : session.takes) {
    if (t.name == "static") continue;
    const Reconstruction r = ReconstructTake(t.capture.observed.take, session.rig, {});
    TrackLabelling l = LabelTracks(r.trajectories, subject, fit.q, {});
    GapFillingOptions fill;
    fill.rigid_groups = RigidGroupsFromModel(subject);
    FillGaps(l.markers, fill);
    LabelledTake lt{t.name, testing::ScoreLabelling(l.markers, t.capture.markers)};
    std::printf(
        "%s: %d tracks, %d named, %lld unnamed samples, %d pose fits, %d template fits (mean rms %.2f mm), "
        "%.2f s; correct %.5f, wrong %.5f (%lld of %lld), RMS %.3f mm\n",
        t.name.c_str(), l.summary.num_tracks, l.summary.num_named_tracks, l.summary.num_unnamed_samples,
        l.summary.num_pose_fits, l.summary.num_template_fits, l.summary.mean_fit_rms_m * 1e3,
        l.summary.elapsed_s, lt.score.CorrectFraction(), lt.score.WrongFraction(), lt.score.wrong,
        lt.score.samples, lt.score.rms_measured_error_m * 1e3);
    out.push_back(lt);
  }
  return out;
}

// The acceptance: at least 99.5% of the true marker-frames present and rightly named after gap filling; a
// wrong name or a ghost would be a sample far from its name's truth, and fewer than 0.1% may be; the named
// measured samples keep the reconstruction's error (0.40 mm against a predicted 0.39 mm for this walk,
// reconstruction_integration_test.cc), under the acceptance's 0.5 mm.
void ExpectAcceptance(const std::vector<LabelledTake>& takes, std::size_t num_takes) {
  ASSERT_EQ(takes.size(), num_takes);
  for (const LabelledTake& t : takes) {
    EXPECT_GT(t.score.CorrectFraction(), 0.995) << t.name;
    EXPECT_LT(t.score.WrongFraction(), 1e-3) << t.name;
    EXPECT_LT(t.score.rms_measured_error_m, 0.5e-3) << t.name;
  }
}

TEST(Labelling, WalkTakesAreNamedWithTheStaticTemplate) {
  ExpectAcceptance(LabelScenario("walk-two-speeds", {"rom", "walk_fast", "walk_slow"}, 0.15), 3);
}

// Jumping jacks, squats and knee-to-elbow: hands and knees come close.
TEST(Labelling, GymnasticsIsNamedWithTheStaticTemplate) {
  ExpectAcceptance(LabelScenario("gymnastics", {"gymnastics"}, 0.15), 1);
}

}  // namespace
}  // namespace mocap
