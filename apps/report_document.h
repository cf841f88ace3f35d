// apps/report_document.h — the pipeline report as plain data (sections of paragraphs, tables and figures) and
// its two renderings: a self-contained HTML page and Markdown.
//
// Figures are PNG files in a folder beside the page (OUT/report/), named by a path relative to the page's
// folder (report/cost_walk_fast__walk_slow_quat.png). The Markdown links them by that path; the HTML embeds
// their bytes as base64 data URIs, so that the page opens from disk with no network and nothing beside it.
// The page carries a small inline script that, on load, checks that every <img> decoded (naturalWidth > 0)
// and records window errors and console.error calls; it writes the outcome into <pre id="report-status">:
// "ok: all N figures rendered, no errors" or "FAILED: ..." with what failed (tools/report_test.sh reads it in
// headless Chromium).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace mocap::apps {

struct ReportTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // Each as long as the header.
};

struct ReportFigure {
  std::string path;     // Relative to the page's folder, '/'-separated.
  std::string caption;  // Plain text.
};

struct ReportLink {
  std::string text;  // Plain text.
  std::string href;  // Relative to the page's folder (or a fragment), '/'-separated, URL-encoded.
};

struct ReportBlock {
  enum class Kind { kText, kCode, kTable, kFigure, kLinks };
  Kind kind = Kind::kText;
  std::string text;  // kText (plain text, one paragraph), kCode (verbatim lines).
  ReportTable table;
  ReportFigure figure;
  std::vector<ReportLink> links;  // kLinks: a list of links.
};

struct ReportSection {
  std::string title;
  std::vector<ReportBlock> blocks;
  void Text(std::string text);
  void Code(std::string text);
  void Table(ReportTable table);
  void Figure(std::string path, std::string caption);
  void Links(std::vector<ReportLink> links);
};

struct ReportDocument {
  std::string title;
  std::vector<std::string> notes;  // Paragraphs under the title.
  std::vector<ReportSection> sections;
  int NumFigures() const;
};

// RFC 4648 base64 with padding.
std::string Base64(std::string_view bytes);

// The HTML page; figures are read from page_folder / figure.path. Throws mocap::Error naming a figure that
// cannot be read.
std::string RenderHtml(const ReportDocument& document, const std::filesystem::path& page_folder);

// GitHub-flavoured Markdown; '|' in table cells is escaped.
std::string RenderMarkdown(const ReportDocument& document);

}  // namespace mocap::apps
