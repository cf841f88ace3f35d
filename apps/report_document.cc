#include "apps/report_document.h"

#include <sstream>
#include <utility>

#include "core/io/file_util.h"

namespace mocap::apps {

namespace {

std::string HtmlEscaped(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string MarkdownCell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

// Registered before any image loads; reports once the page (and every image) has loaded.
constexpr char kStatusScript[] = R"(<script>
(function () {
  var errors = [];
  window.addEventListener('error', function (e) { errors.push('error: ' + (e.message || e.type)); }, true);
  var consoleError = console.error;
  console.error = function () {
    errors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    return consoleError.apply(console, arguments);
  };
  window.addEventListener('load', function () {
    var images = document.images, broken = [];
    for (var i = 0; i < images.length; ++i)
      if (!images[i].complete || images[i].naturalWidth === 0) broken.push(images[i].alt);
    var status = document.getElementById('report-status');
    if (broken.length === 0 && errors.length === 0) {
      status.textContent = 'ok: all ' + images.length + ' figures rendered, no errors';
    } else {
      status.textContent = 'FAILED: ' + (images.length - broken.length) + ' of ' + images.length +
          ' figures rendered' + (broken.length ? '; not rendered: ' + broken.join(', ') : '') +
          (errors.length ? '; errors: ' + errors.join('; ') : '');
    }
  });
})();
</script>
)";

constexpr char kStyle[] = R"(<style>
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
figure { margin: 1em 0; }
img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; }
pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; font-size: 0.85em; }
#report-status { background: #eef; }
</style>
)";

}  // namespace

void ReportSection::Text(std::string text) {
  blocks.push_back({ReportBlock::Kind::kText, std::move(text), {}, {}, {}});
}
void ReportSection::Code(std::string text) {
  blocks.push_back({ReportBlock::Kind::kCode, std::move(text), {}, {}, {}});
}
void ReportSection::Table(ReportTable table) {
  blocks.push_back({ReportBlock::Kind::kTable, "", std::move(table), {}, {}});
}
void ReportSection::Figure(std::string path, std::string caption) {
  blocks.push_back({ReportBlock::Kind::kFigure, "", {}, {std::move(path), std::move(caption)}, {}});
}

void ReportSection::Links(std::vector<ReportLink> links) {
  blocks.push_back({ReportBlock::Kind::kLinks, "", {}, {}, std::move(links)});
}

int ReportDocument::NumFigures() const {
  int n = 0;
  for (const ReportSection& s : sections)
    for (const ReportBlock& b : s.blocks) n += b.kind == ReportBlock::Kind::kFigure;
  return n;
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += two ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string RenderHtml(const ReportDocument& document, const std::filesystem::path& page_folder) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << HtmlEscaped(document.title) << "</title>\n"
       << kStyle << kStatusScript << "</head>\n<body>\n<h1>" << HtmlEscaped(document.title) << "</h1>\n";
  for (const std::string& note : document.notes) html << "<p>" << HtmlEscaped(note) << "</p>\n";
  html << "<pre id=\"report-status\" data-figures=\"" << document.NumFigures() << "\">not checked</pre>\n";
  html << "<nav><ul>\n";
  for (std::size_t k = 0; k < document.sections.size(); ++k)
    html << "<li><a href=\"#s" << k << "\">" << HtmlEscaped(document.sections[k].title) << "</a></li>\n";
  html << "</ul></nav>\n";
  for (std::size_t k = 0; k < document.sections.size(); ++k) {
    const ReportSection& section = document.sections[k];
    html << "<h2 id=\"s" << k << "\">" << HtmlEscaped(section.title) << "</h2>\n";
    for (const ReportBlock& b : section.blocks) {
      switch (b.kind) {
        case ReportBlock::Kind::kText:
          html << "<p>" << HtmlEscaped(b.text) << "</p>\n";
          break;
        case ReportBlock::Kind::kCode:
          html << "<pre>" << HtmlEscaped(b.text) << "</pre>\n";
          break;
        case ReportBlock::Kind::kTable:
          html << "<table>\n<tr>";
          for (const std::string& h : b.table.header) html << "<th>" << HtmlEscaped(h) << "</th>";
          html << "</tr>\n";
          for (const std::vector<std::string>& row : b.table.rows) {
            html << "<tr>";
            for (const std::string& cell : row) html << "<td>" << HtmlEscaped(cell) << "</td>";
            html << "</tr>\n";
          }
          html << "</table>\n";
          break;
        case ReportBlock::Kind::kFigure:
          html << "<figure><img alt=\"" << HtmlEscaped(b.figure.path) << "\" src=\"data:image/png;base64,"
               << Base64(ReadFileToString(page_folder / b.figure.path)) << "\"><figcaption>"
               << HtmlEscaped(b.figure.caption) << "</figcaption></figure>\n";
          break;
        case ReportBlock::Kind::kLinks:
          html << "<ul>\n";
          for (const ReportLink& l : b.links)
            html << "<li><a href=\"" << HtmlEscaped(l.href) << "\">" << HtmlEscaped(l.text) << "</a></li>\n";
          html << "</ul>\n";
          break;
      }
    }
  }
  html << "</body>\n</html>\n";
  return html.str();
}

std::string RenderMarkdown(const ReportDocument& document) {
  std::ostringstream md;
  md << "# " << document.title << "\n\n";
  for (const std::string& note : document.notes) md << note << "\n\n";
  for (const ReportSection& section : document.sections) {
    md << "## " << section.title << "\n\n";
    for (const ReportBlock& b : section.blocks) {
      switch (b.kind) {
        case ReportBlock::Kind::kText:
          md << b.text << "\n\n";
          break;
        case ReportBlock::Kind::kCode:
          md << "```\n" << b.text << (b.text.ends_with('\n') ? "" : "\n") << "```\n\n";
          break;
        case ReportBlock::Kind::kTable:
          md << "|";
          for (const std::string& h : b.table.header) md << " " << MarkdownCell(h) << " |";
          md << "\n|";
          for (std::size_t k = 0; k < b.table.header.size(); ++k) md << "---|";
          md << "\n";
          for (const std::vector<std::string>& row : b.table.rows) {
            md << "|";
            for (const std::string& cell : row) md << " " << MarkdownCell(cell) << " |";
            md << "\n";
          }
          md << "\n";
          break;
        case ReportBlock::Kind::kFigure:
          md << "![" << MarkdownCell(b.figure.caption) << "](" << b.figure.path << ")\n\n*"
             << b.figure.caption << "*\n\n";
          break;
        case ReportBlock::Kind::kLinks:
          for (const ReportLink& l : b.links) md << "- [" << MarkdownCell(l.text) << "](" << l.href << ")\n";
          md << "\n";
          break;
      }
    }
  }
  return md.str();
}

}  // namespace mocap::apps
