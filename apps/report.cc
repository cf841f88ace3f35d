#include "apps/report.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cost_matrix_image.h"
#include "apps/plot.h"
#include "apps/report_figures.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/markers_csv.h"
#include "core/io/model_json.h"
#include "core/io/motion_file.h"

namespace mocap::apps {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kAngleJoints[] = {"l_hip", "r_hip", "l_knee", "r_knee", "l_elbow", "r_elbow"};

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::string Number(const json& value) {
  if (value.is_number_integer() || value.is_number_unsigned()) return value.dump();
  if (value.is_number()) {
    char text[64];
    std::snprintf(text, sizeof text, "%.4g", value.get<double>());
    return text;
  }
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

std::string Percent(int part, int whole) { return whole > 0 ? Fixed(100.0 * part / whole, 1) : "-"; }

struct StageRow {
  std::string stage, take, command, message;
  int exit_code = 0;
  double seconds = 0;
};

class Builder {
 public:
  Builder(fs::path results, fs::path page_folder) : out_(std::move(results)), page_(std::move(page_folder)) {}

  ReportDocument Build() {
    ReadStages();
    doc_.title = "mocap report: " + out_.filename().string();
    doc_.notes.push_back("Results folder: " + out_.string() +
                         (session_.empty() ? "" : "; session: " + session_));
    doc_.notes.push_back(
        "Figures are drawn in C++ with PLplot (apps/plot.h) as PNG files, embedded in this page as base64 "
        "data "
        "URIs: the page is self-contained and opens from disk with no network. report.md links the same "
        "files "
        "in report/.");
    Overview();
    Calibration();
    Coverage();
    JointAngles();
    CostMatrices();
    Viewer();
    Validation();
    Stages();
    return std::move(doc_);
  }
  int problems() const { return problems_; }

 private:
  void Problem(ReportSection& s, const std::string& text) {
    s.Text(text);
    ++problems_;
  }

  // The JSON file, or nothing with the reason said in the section.
  std::optional<json> Json(ReportSection& s, const fs::path& path, const std::string& missing_why) {
    if (!fs::exists(path)) {
      Problem(s, "No " + Relative(path) + ": " + missing_why + ".");
      return std::nullopt;
    }
    try {
      return ReadJsonFile(path.string());
    } catch (const std::exception& e) {
      Problem(s, "Could not read " + Relative(path) + ": " + e.what());
      return std::nullopt;
    }
  }

  std::string Relative(const fs::path& path) const { return path.lexically_relative(out_).generic_string(); }

  // Whether report.json lists the stage (of that take), whatever its outcome.
  bool Ran(const std::string& stage, const std::string& take = "") const {
    for (const StageRow& r : stages_)
      if (r.stage == stage && r.take == take) return true;
    return false;
  }

  // Why a stage's outputs are missing: its failure in report.json, if any.
  std::string WhyMissing(const std::string& stage, const std::string& take) const {
    for (const StageRow& r : stages_)
      if (r.stage == stage && r.take == take && r.exit_code != 0)
        return "stage " + stage + (take.empty() ? "" : " of " + take) + " failed (" + r.message + ")";
    return "stage " + stage + (take.empty() ? "" : " of " + take) + " did not run or wrote nothing";
  }

  // Copies a stage's figure into the report folder under name; false (said in the section) when missing.
  bool CopyFigure(ReportSection& s, const fs::path& from, const std::string& name,
                  const std::string& caption) {
    if (!fs::exists(from)) {
      Problem(s, "No figure " + Relative(from) + ".");
      return false;
    }
    const std::string relative = std::string(kReportFigureFolder) + "/" + name;
    WriteFileAtomically(page_ / relative, ReadFileToString(from));
    s.Figure(relative, caption);
    return true;
  }

  // Draws a figure into the report folder; a figure that cannot be drawn is said in the section.
  void DrawFigure(ReportSection& s, const std::string& name, const PlotFigure& figure,
                  const std::string& caption) {
    const std::string relative = std::string(kReportFigureFolder) + "/" + name;
    try {
      WritePlotPng(page_ / relative, figure);
      s.Figure(relative, caption);
    } catch (const std::exception& e) {
      Problem(s, "Could not draw " + relative + ": " + e.what());
    }
  }

  void ReadStages() {
    const fs::path path = out_ / "report.json";
    stages_ok_ = false;
    if (!fs::exists(path)) {
      stages_problem_ = "No report.json: the pipeline did not finish, so the stage table is not available.";
      return;
    }
    try {
      const json report = ReadJsonFile(path.string());
      session_ = report.value("session", "");
      for (const json& s : report.at("stages")) {
        stages_.push_back({s.value("stage", ""), s.value("take", ""), s.value("command", ""),
                           s.value("message", ""), s.value("exit_code", 0), s.value("seconds", 0.0)});
      }
      stages_ok_ = true;
    } catch (const std::exception& e) {
      stages_problem_ = "Could not read report.json: " + std::string(e.what());
    }
  }

  std::vector<std::string> Takes() const {
    std::set<std::string> takes;
    if (fs::is_directory(out_ / "takes"))
      for (const fs::directory_entry& e : fs::directory_iterator(out_ / "takes"))
        if (e.is_directory()) takes.insert(e.path().filename().string());
    for (const StageRow& r : stages_)
      if ((r.stage == "reconstruct" || r.stage == "ik") && !r.take.empty()) takes.insert(r.take);
    return {takes.begin(), takes.end()};
  }

  void Overview() {
    ReportSection s{"Overview", {}};
    if (!stages_ok_) {
      Problem(s, stages_problem_);
    } else {
      double total = 0;
      std::vector<std::string> failed;
      for (const StageRow& r : stages_) {
        total += r.seconds;
        if (r.exit_code != 0)
          failed.push_back(r.stage + (r.take.empty() ? "" : " " + r.take) + " (" + r.message + ")");
      }
      s.Text(std::to_string(stages_.size()) + " stages in " + Fixed(total, 1) + " s, " +
             std::to_string(failed.size()) + " failed.");
      if (!failed.empty()) {
        std::string text = "Failed stages:";
        for (const std::string& f : failed) text += "\n" + f;
        s.Code(text);
        problems_ += static_cast<int>(failed.size());
      }
    }
    doc_.sections.push_back(std::move(s));
  }

  void Calibration() {
    ReportSection s{"Rig and reprojection errors", {}};
    const fs::path dir = out_ / "calibration";
    if (!fs::is_directory(dir)) {
      if (Ran("calibrate")) {
        Problem(s, "No calibration/: " + WhyMissing("calibrate", "") + ".");
      } else {
        s.Text("The session's own rig.json was used: this run has no calibration, no figures of it.");
      }
      doc_.sections.push_back(std::move(s));
      return;
    }
    CopyFigure(
        s, dir / "camera_layout.png", "calibration_camera_layout.png",
        "The rig from above (x to the right, z downwards) and from the side (x, y up): cameras in red with "
        "their optical axes, the calibration's points (the wand sweep: the capture volume) in blue; metres.");
    if (const std::optional<json> report = Json(s, dir / "report.json", WhyMissing("calibrate", ""))) {
      ReportTable t{{"camera", "points", "outliers", "RMS reprojection (px)", "coverage", "centre SD (m)"},
                    {}};
      for (const json& c : report->value("cameras", json::array()))
        t.rows.push_back({c.value("name", ""), Number(c.value("num_points", json())),
                          Number(c.value("num_outliers", json())),
                          Number(c.value("rms_reprojection_px", json())), Number(c.value("coverage", json())),
                          c.contains("centre_sd_m") ? Number(c["centre_sd_m"]) : "-"});
      s.Text("Overall RMS reprojection error " + Number(report->value("rms_reprojection_px", json())) +
             " px over " + Number(report->value("num_observations", json())) + " observations; wand length " +
             Number(report->value("wand_length_mean_m", json())) + " m (sd " +
             Number(report->value("wand_length_sd_m", json())) + " m).");
      if (report->value("largest_centre_error_median_m", 0.0) > 0)
        s.Text(
            "The noise leaves the rig's shape (each camera's centre relative to the others) uncertain by the "
            "centre SDs below (largest axis); the largest centre error over the cameras is " +
            Number(report->value("largest_centre_error_median_m", json())) + " m (median; 95% below " +
            Number(report->value("largest_centre_error_p95_m", json())) +
            " m), before the world frame adds its own placement.");
      s.Table(std::move(t));
    }
    CopyFigure(s, dir / "reprojection_histograms.png", "calibration_reprojection_histograms.png",
               "Per camera: the norms of the final inliers' reprojection errors (px), count upwards.");
    doc_.sections.push_back(std::move(s));
  }

  void Coverage() {
    ReportSection s{"Marker coverage", {}};
    ReportTable summary{{"take", "frames", "markers", "measured (%)", "gap-filled (%)", "missing (%)"}, {}};
    std::vector<std::pair<std::string, ReportTable>> tables;
    std::vector<std::string> figures;
    for (const std::string& take : Takes()) {
      const fs::path dir = out_ / "takes" / take / "reconstruct";
      if (!fs::exists(dir / "markers.csv")) {
        Problem(s, take + ": no markers: " + WhyMissing("reconstruct", take) + ".");
        continue;
      }
      int num_frames = -1;
      if (const std::optional<json> report = Json(s, dir / "report.json", WhyMissing("reconstruct", take)))
        num_frames = report->value("num_frames", -1);
      try {
        const MarkerCoverage c = CoverageOf(ReadMarkersCsv((dir / "markers.csv").string(), 1, num_frames));
        ReportTable t{{"index", "marker", "measured (%)", "gap-filled (%)", "missing (%)"}, {}};
        int measured = 0, filled = 0, missing = 0;
        for (int m = 0; m < static_cast<int>(c.marker_names.size()); ++m) {
          const int a = c.Count(m, SampleState::kMeasured), b = c.Count(m, SampleState::kFilled),
                    d = c.Count(m, SampleState::kMissing);
          measured += a, filled += b, missing += d;
          t.rows.push_back({std::to_string(m), c.marker_names[m], Percent(a, c.num_frames),
                            Percent(b, c.num_frames), Percent(d, c.num_frames)});
        }
        const int all = measured + filled + missing;
        summary.rows.push_back({take, std::to_string(c.num_frames), std::to_string(c.marker_names.size()),
                                Percent(measured, all), Percent(filled, all), Percent(missing, all)});
        if (c.marker_names.empty() || c.num_frames == 0) {
          Problem(s, take + ": markers.csv has no samples.");
          continue;
        }
        DrawFigure(s, "coverage_" + take + ".png", CoverageFigure(c, take),
                   "Marker coverage of " + take +
                       ": each marker (by index, see its table) in each frame, "
                       "measured (green), gap-filled (orange) or missing (red).");
        tables.emplace_back(take, std::move(t));
      } catch (const std::exception& e) {
        Problem(s, "Could not read " + Relative(dir / "markers.csv") + ": " + e.what());
      }
    }
    if (!summary.rows.empty())
      s.blocks.insert(s.blocks.begin(), {ReportBlock::Kind::kTable, "", summary, {}, {}});
    for (auto& [take, t] : tables) {
      s.Text("Markers of " + take + ":");
      s.Table(std::move(t));
    }
    doc_.sections.push_back(std::move(s));
  }

  void JointAngles() {
    ReportSection s{"Joint angles", {}};
    std::optional<KinematicModel> subject;
    const fs::path subject_path = out_ / "subject" / "subject.json";
    if (fs::exists(subject_path)) {
      try {
        subject = ReadModelJson(subject_path.string());
      } catch (const std::exception& e) {
        Problem(s, "Could not read subject/subject.json (the joint axes are taken from the BVH): " +
                       std::string(e.what()));
      }
    }
    ReportTable t{{"take", "frames", "solved", "marker RMS (mm)", "marker max (mm)"}, {}};
    bool any = false;
    for (const std::string& take : Takes()) {
      const fs::path dir = out_ / "takes" / take / "ik";
      if (!fs::is_directory(dir) && !Ran("ik", take)) continue;  // The static take has no IK.
      any = true;
      if (const std::optional<json> report = Json(s, dir / "report.json", WhyMissing("ik", take))) {
        auto mm = [&](const char* key) {
          const json v = report->value(key, json());
          return v.is_number() ? Fixed(1000 * v.get<double>(), 2) : std::string("-");
        };
        t.rows.push_back({take, Number(report->value("num_frames", json())),
                          Number(report->value("num_solved", json())), mm("marker_rms_m"),
                          mm("marker_max_m")});
      }
      if (!fs::exists(dir / "motion.bvh")) {
        Problem(s, take + ": no motion: " + WhyMissing("ik", take) + ".");
        continue;
      }
      try {
        const MotionFile file = ReadMotionFile((dir / "motion.bvh").string(), "");
        const std::vector<std::string> joints(std::begin(kAngleJoints), std::end(kAngleJoints));
        const std::vector<AngleCurve> curves =
            JointAngleCurves(subject ? *subject : file.model, file.motion, joints);
        DrawFigure(s, "angles_" + take + ".png", JointAngleFigure(curves, file.motion.FrameRateHz(), take),
                   "Joint angles of " + take +
                       " over time (deg): knees and elbows about their hinge axes "
                       "(flexion positive), hips about the pelvis' x axis (flexion negative); left blue, "
                       "right red.");
      } catch (const std::exception& e) {
        Problem(s, "Could not draw the joint angles of " + take + ": " + e.what());
      }
    }
    if (!t.rows.empty()) s.blocks.insert(s.blocks.begin(), {ReportBlock::Kind::kTable, "", t, {}, {}});
    if (!any)
      Problem(s, "No take has inverse kinematics: " + WhyMissing("calibrate-subject", "static") + ".");
    doc_.sections.push_back(std::move(s));
  }

  void CostMatrices() {
    ReportSection s{"Cost matrices and DTW paths", {}};
    std::vector<fs::path> dirs;
    if (fs::is_directory(out_ / "compare"))
      for (const fs::directory_entry& e : fs::directory_iterator(out_ / "compare"))
        if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    ReportTable t{{"A (vertical)", "B (horizontal)", "measure", "frames A x B", "DTW cost", "per path cell",
                   "path length", "B frames per A frame"},
                  {}};
    for (const StageRow& r : stages_)
      if (r.stage.rfind("compare", 0) == 0 && r.exit_code != 0)
        Problem(s, r.stage + " " + r.take + " failed (" + r.message + ").");
    for (const fs::path& dir : dirs) {
      const std::string name = dir.filename().string();
      const std::optional<json> report = Json(s, dir / "report.json", "compare did not finish");
      std::string caption = "Cost matrix " + name;
      if (report) {
        const std::string a = TakeName(report->value("a", "")), b = TakeName(report->value("b", ""));
        const json fa = report->value("a_frames", json()), fb = report->value("b_frames", json());
        const std::string ratio = fa.is_number() && fb.is_number() && fa.get<double>() > 0
                                      ? Fixed(fb.get<double>() / fa.get<double>(), 2)
                                      : "-";
        t.rows.push_back({a, b, report->value("measure", ""), Number(fa) + " x " + Number(fb),
                          Number(report->value("total_cost", json())),
                          Number(report->value("normalized_cost", json())),
                          Number(report->value("path_length", json())), ratio});
        caption = "Cost matrix (" + report->value("measure", std::string("?")) + ") of A = " + a +
                  " (vertical axis, frames from the bottom up) against B = " + b +
                  " (horizontal axis), with the DTW path in white. Matrices larger than " +
                  std::to_string(kMaxCostImageCells) + " cells a side are shown as means of blocks of cells.";
      }
      CopyFigure(s, dir / "cost.png", "compare_" + name + ".png", caption);
    }
    if (!t.rows.empty()) s.blocks.insert(s.blocks.begin(), {ReportBlock::Kind::kTable, "", t, {}, {}});
    bool any_selfsim = false;
    for (const std::string& take : Takes()) {
      const fs::path png = out_ / "takes" / take / "selfsim" / "selfsim.png";
      if (!fs::exists(png)) continue;
      any_selfsim = true;
      CopyFigure(s, png, "selfsim_" + take + ".png",
                 "Self-similarity of " + take +
                     ": the take against itself (A = B), frames on both axes; the dark "
                     "diagonals parallel to the main one are the repetitions (steps, cycles).");
    }
    for (const StageRow& r : stages_)
      if (r.stage == "selfsim" && r.exit_code != 0)
        Problem(s, "selfsim " + r.take + " failed (" + r.message + ").");
    if (dirs.empty() && !any_selfsim)
      Problem(s, "No comparisons: fewer than two motion takes have a motion.");
    doc_.sections.push_back(std::move(s));
  }

  // Links into the viewer's page of the results (kResultsViewerPage, written by the pipeline's view stage): one
  // per take and one per comparison; or why there is none, and the command that serves the same.
  void Viewer() {
    ReportSection s{"3-D viewer", {}};
    const fs::path page = out_ / kResultsViewerPage;
    if (!fs::exists(page)) {
      std::string why = "stage view did not run";
      for (const StageRow& r : stages_)
        if (r.stage == "view" && r.exit_code != 0) why = "stage view failed (" + r.message + ")";
      s.Text("No viewer page: " + why + ". The viewer serves the same from the results folder:");
    } else {
      const std::string href = fs::relative(page, page_).generic_string();
      s.Text("The takes and comparisons in the viewer (" + href +
             ", opens from disk): markers, skeleton and cameras in 3-D, two takes driven by their DTW path, "
             "the cost matrix with the current cell.");
      std::vector<ReportLink> links;
      if (fs::is_directory(out_ / "compare")) {
        std::vector<std::string> names;
        for (const fs::directory_entry& e : fs::directory_iterator(out_ / "compare"))
          if (fs::is_regular_file(e.path() / "path.csv")) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        for (const std::string& n : names)
          links.push_back({"compare " + n, href + "#compare=" + UrlEncoded(n)});
      }
      for (const std::string& take : Takes())
        links.push_back({"take " + take, href + "#take=" + UrlEncoded(take)});
      s.Links(std::move(links));
      s.Text("Or served, with takes streamed as they play:");
    }
    s.Code("mocap view " + out_.string());
    doc_.sections.push_back(std::move(s));
  }

  // Percent-encoding of everything but unreserved characters (RFC 3986).
  static std::string UrlEncoded(const std::string& text) {
    std::string out;
    for (unsigned char c : text) {
      if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
        out += static_cast<char>(c);
      } else {
        char hex[4];
        std::snprintf(hex, sizeof hex, "%%%02X", c);
        out += hex;
      }
    }
    return out;
  }

  void Validation() {
    ReportSection s{"Validation against the truth", {}};
    const fs::path path = out_ / "validation.json";
    if (!fs::exists(path)) {
      if (Ran("validate")) {
        Problem(s, "No validation.json: " + WhyMissing("validate", "") + ".");
      } else {
        s.Text("no truth: not validated");
      }
      doc_.sections.push_back(std::move(s));
      return;
    }
    const std::optional<json> v = Json(s, path, "");
    if (v && v->is_object()) {
      for (const auto& [key, value] : v->items()) JsonTables(s, key, value);
    } else if (v) {
      Problem(s, "validation.json is not a JSON object.");
    }
    doc_.sections.push_back(std::move(s));
  }

  // An object of scalars: a table of quantities. An object of objects (per take): one row per key, a column per
  // scalar member, and nested objects in tables of their own. Anything deeper is shown as JSON text.
  static void JsonTables(ReportSection& s, const std::string& name, const json& value) {
    if (!value.is_object()) {
      s.Table({{name, "value"}, {{"", Number(value)}}});
      return;
    }
    const bool rows_of_objects = !value.empty() && std::all_of(value.begin(), value.end(),
                                                               [](const json& v) { return v.is_object(); });
    if (!rows_of_objects) {
      ReportTable t{{name, "value"}, {}};
      for (const auto& [k, v] : value.items()) t.rows.push_back({k, v.is_object() ? v.dump() : Number(v)});
      s.Table(std::move(t));
      return;
    }
    std::vector<std::string> columns, nested;
    for (const auto& [row, members] : value.items())
      for (const auto& [k, v] : members.items()) {
        std::vector<std::string>& list = v.is_object() ? nested : columns;
        if (std::find(list.begin(), list.end(), k) == list.end()) list.push_back(k);
      }
    ReportTable t{{name}, {}};
    t.header.insert(t.header.end(), columns.begin(), columns.end());
    for (const auto& [row, members] : value.items()) {
      std::vector<std::string> cells{row};
      for (const std::string& c : columns) cells.push_back(members.contains(c) ? Number(members[c]) : "");
      t.rows.push_back(std::move(cells));
    }
    if (!columns.empty()) s.Table(std::move(t));
    for (const std::string& n : nested) {
      std::vector<std::string> keys;
      for (const auto& [row, members] : value.items())
        if (members.contains(n) && members[n].is_object())
          for (const auto& [k, v] : members[n].items())
            if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
      ReportTable nt{{name + ": " + n}, {}};
      nt.header.insert(nt.header.end(), keys.begin(), keys.end());
      for (const auto& [row, members] : value.items()) {
        std::vector<std::string> cells{row};
        for (const std::string& k : keys)
          cells.push_back(members.contains(n) && members[n].contains(k) ? Number(members[n][k]) : "");
        nt.rows.push_back(std::move(cells));
      }
      s.Table(std::move(nt));
    }
  }

  void Stages() {
    ReportSection s{"Stages", {}};
    if (!stages_ok_) {
      Problem(s, stages_problem_);
      doc_.sections.push_back(std::move(s));
      return;
    }
    ReportTable t{{"stage", "take", "exit", "time (s)", "message"}, {}};
    double total = 0;
    std::string commands;
    for (const StageRow& r : stages_) {
      t.rows.push_back({r.stage, r.take, std::to_string(r.exit_code), Fixed(r.seconds, 2), r.message});
      total += r.seconds;
      commands += (r.command.empty() ? "(not run) " + r.stage + " " + r.take : r.command) + "\n";
    }
    t.rows.push_back({"total", "", "", Fixed(total, 2), ""});
    s.Table(std::move(t));
    s.Text("Each stage's command line, in order:");
    s.Code(commands);
    doc_.sections.push_back(std::move(s));
  }

  fs::path out_, page_;
  ReportDocument doc_;
  std::vector<StageRow> stages_;
  bool stages_ok_ = false;
  std::string stages_problem_, session_;
  int problems_ = 0;
};

}  // namespace

ReportFiles WriteReport(const fs::path& results, const fs::path& html_path) {
  if (!fs::is_directory(results)) throw Error(results.string(), "", "not a folder of pipeline results");
  ReportFiles files;
  files.html = html_path.empty() ? results / "report.html" : html_path;
  files.markdown = files.html.parent_path() / "report.md";
  const fs::path page_folder = files.html.parent_path().empty() ? fs::path(".") : files.html.parent_path();
  fs::create_directories(page_folder / kReportFigureFolder);
  Builder builder(results, page_folder);
  const ReportDocument document = builder.Build();
  files.num_figures = document.NumFigures();
  files.num_problems = builder.problems();
  WriteFileAtomically(files.html, RenderHtml(document, page_folder));
  WriteFileAtomically(files.markdown, RenderMarkdown(document));
  return files;
}

}  // namespace mocap::apps
