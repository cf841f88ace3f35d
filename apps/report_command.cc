// mocap report --results OUT [--out FILE.html]: the pipeline's report (apps/report.h).
#include <iostream>
#include <memory>
#include <string>

#include "apps/command.h"
#include "apps/report.h"

namespace mocap::apps {

Command ReportCommand() {
  return {"report", "Report of a pipeline's results: OUT/report.html (self-contained) and OUT/report.md",
          [](CLI::App& app) {
            auto results = std::make_shared<std::string>();
            auto html = std::make_shared<std::string>();
            app.add_option("--results", *results, "The pipeline's output folder (mocap pipeline --out)")
                ->required();
            app.add_option("--out", *html,
                           "The HTML page (default: OUT/report.html); report.md goes beside it");
            return [results, html]() {
              const ReportFiles files = WriteReport(*results, *html);
              std::cout << "wrote " << files.html.string() << " and " << files.markdown.string() << ": "
                        << files.num_figures << " figures, " << files.num_problems
                        << " missing or unreadable parts\n";
              return kExitSuccess;
            };
          }};
}

}  // namespace mocap::apps
