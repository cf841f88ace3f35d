// apps/report.h — the pipeline's report (mocap report --results OUT): OUT/report.html and OUT/report.md from
// the files the stages wrote into OUT (apps/pipeline_command.cc lists them), with the figures as PNG files in
// OUT/report/ (apps/report_document.h: the Markdown links them, the HTML embeds them).
//
// Figures are drawn in C++ with PLplot (apps/plot.h), Debian's plotting library the stages already use, rather
// than with a JavaScript charting library: the same figures then serve the console commands (compare's
// cost.png, calibrate's camera_layout.png), and the page needs no script bundle to show them.
//
// Sections: the rig and its reprojection errors (calibration/), marker coverage per take
// (takes/<take>/reconstruct), joint angles per motion take (takes/<take>/ik/motion.bvh, the subject's axes
// from subject/subject.json), cost matrices with their DTW paths (compare/, takes/<take>/selfsim/), the
// links into the viewer's page (viewer.html#take=NAME, #compare=NAME; or the `mocap view` command when the
// pipeline wrote no page), the validation tables (validation.json; "no truth: not validated" without it) and the stages with their times
// and command lines (report.json). A part that is missing says so in its section, naming the stage that
// failed when report.json has it; a file that cannot be read (broken JSON, a bad CSV) is named with the
// reader's message, and the rest of the report goes on.
#pragma once

#include <filesystem>
#include <string>

#include "apps/report_document.h"

namespace mocap::apps {

inline constexpr char kReportFigureFolder[] = "report";
// The viewer's page of the whole results folder (mocap view OUT --export OUT/viewer.html), which the report
// links per take (viewer.html#take=NAME) and per comparison (viewer.html#compare=NAME).
inline constexpr char kResultsViewerPage[] = "viewer.html";

struct ReportFiles {
  std::filesystem::path html, markdown;
  int num_figures = 0;
  int num_problems = 0;  // Parts that are missing or could not be read.
};

// Reads OUT, draws or copies the figures into kReportFigureFolder beside html_path (default OUT/report.html),
// and writes html_path and report.md beside it, atomically. Throws mocap::Error when OUT is not a folder or a
// file cannot be written; a missing or unreadable input is said in the report, not thrown.
ReportFiles WriteReport(const std::filesystem::path& results, const std::filesystem::path& html_path = {});

}  // namespace mocap::apps
