// mocap templates learn CLIPS... --out T: a motion template (similarity/motion_template.h) learned from
// example clips of one class (BVH, ASF/AMC, IK outputs), as T/template.json (similarity/motion_template_file.h)
// and T/report.json.
//
// mocap templates search T DB --out DIR: every match of the template in every clip of a motion database
// (core/io/motion_database.h), as DIR/hits.csv with the header file,first_frame,last_frame,cost (file relative
// to the database, frames of that file, inclusive; cost: the matching function per template frame, in
// [0, 1]), best first, and DIR/report.json. Every non-overlapping match is listed with its cost, so that a
// threshold can be chosen afterwards (--max-cost keeps those at or below it).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "apps/hits_csv.h"
#include "apps/relational_input.h"
#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/json_util.h"
#include "core/io/motion_database.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "similarity/motion_template_file.h"

namespace mocap::apps {
namespace {
namespace fs = std::filesystem;

struct LearnArgs {
  std::vector<std::string> clips;
  std::string skeleton, skeletons, name, out;
  MotionTemplateOptions options;
};

std::string SkeletonFor(const std::string& clip, const std::string& given, const std::string& extra) {
  if (!given.empty() || LowerCaseExtension(clip) != ".amc") return given;
  return AmcSkeletonNear(clip, extra).string();
}

int RunLearn(const LearnArgs& args) {
  const Stopwatch start;
  std::vector<Eigen::MatrixXd> examples(args.clips.size());
  double rate_hz = 0;
  for (std::size_t k = 0; k < args.clips.size(); ++k) {
    const RelationalFeatures f =
        ReadRelationalFeatures(args.clips[k], SkeletonFor(args.clips[k], args.skeleton, args.skeletons));
    examples[k] = TemplateFeatureMatrix(f);
    rate_hz = f.frame_rate_hz;
  }
  NamedMotionTemplate t;
  t.name = args.name.empty() ? fs::path(args.out).filename().string() : args.name;
  t.examples = args.clips;
  t.motion_template = LearnMotionTemplate(examples, rate_hz, args.options);
  fs::create_directories(args.out);
  WriteJsonFile((fs::path(args.out) / "template.json").string(), MotionTemplateToJson(t));
  const MotionTemplate& m = t.motion_template;
  const nlohmann::json report = {{"name", t.name},
                                 {"examples", args.clips.size()},
                                 {"frames", m.NumFrames()},
                                 {"frame_rate_hz", m.frame_rate_hz},
                                 {"iterations", args.options.iterations},
                                 {"mask_spread", args.options.mask_spread},
                                 {"masked_fraction", m.MaskedFraction()},
                                 {"timings_s", {{"total", start.ElapsedS()}}}};
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << "template '" << t.name << "' from " << args.clips.size() << " examples: " << m.NumFrames()
            << " frames at " << m.frame_rate_hz << " Hz, " << 100 * m.MaskedFraction() << "% masked\n";
  return kExitSuccess;
}

struct SearchArgs {
  std::string templ, database, skeletons, out;
  double max_cost = 1;
  int threads = 0;
};

int RunSearch(const SearchArgs& args) {
  const Stopwatch start;
  const fs::path template_path = fs::path(args.templ) / "template.json";
  const NamedMotionTemplate t =
      MotionTemplateFromJson(ReadJsonFile(template_path.string()), template_path.string());
  const std::vector<MotionDatabaseEntry> entries = ListMotionDatabase(args.database, args.skeletons);
  const int n = static_cast<int>(entries.size());
  std::vector<std::vector<Hit>> per_clip(n);
  std::vector<std::string> errors(n);
  std::vector<double> search_s(n, 0);
  ParallelFor(
      0, n,
      [&](int i) {
        const MotionDatabaseEntry& e = entries[i];
        try {
          RequireSkeleton(e);
          const RelationalFeatures f = ReadRelationalFeatures(e.path.string(), e.skeleton.string());
          if (f.frame_rate_hz != t.motion_template.frame_rate_hz)
            throw Error(e.path.string(), "", "features at another rate than the template's");
          const Stopwatch s;
          const std::vector<TemplateMatch> matches =
              SearchTemplate(t.motion_template, TemplateFeatureMatrix(f));
          search_s[i] = s.ElapsedS();
          for (const TemplateMatch& m : matches)
            if (m.cost <= args.max_cost)
              per_clip[i].push_back(
                  {e.relative, f.SourceFrame(m.first_frame), f.SourceFrame(m.last_frame), m.cost});
        } catch (const std::exception& ex) {
          errors[i] = ex.what();
        }
      },
      args.threads);
  std::vector<Hit> rows;
  nlohmann::json skipped = nlohmann::json::array();
  int searched = 0;
  std::vector<double> times;
  for (int i = 0; i < n; ++i) {
    if (!errors[i].empty()) {
      skipped.push_back({{"file", entries[i].relative}, {"reason", errors[i]}});
      std::cerr << "mocap templates search: skipped " << errors[i] << "\n";
      continue;
    }
    ++searched;
    times.push_back(search_s[i]);
    rows.insert(rows.end(), per_clip[i].begin(), per_clip[i].end());
  }
  if (searched == 0)
    throw Error(args.database, "",
                "no motion could be searched (" + std::to_string(n) + " motion files found)");
  fs::create_directories(args.out);
  WriteHitsCsv(fs::path(args.out) / "hits.csv", rows);
  std::sort(times.begin(), times.end());
  const nlohmann::json report = {
      {"template", args.templ},
      {"name", t.name},
      {"database", args.database},
      {"clips_searched", searched},
      {"skipped", skipped},
      {"hits", rows.size()},
      {"max_cost", args.max_cost},
      {"timings_s", {{"median_clip_search", times[times.size() / 2]}, {"total", start.ElapsedS()}}}};
  WriteJsonFile((fs::path(args.out) / "report.json").string(), report);
  std::cout << rows.size() << " matches of '" << t.name << "' in " << searched << " clips (" << skipped.size()
            << " skipped) in " << start.ElapsedS() << " s\n";
  return kExitSuccess;
}

}  // namespace

Command TemplatesCommand() {
  return {
      "templates", "Motion templates: learn one from example clips, search a motion database with it",
      [](CLI::App& app) {
        app.require_subcommand(1);
        auto learn = std::make_shared<LearnArgs>();
        CLI::App* l =
            app.add_subcommand("learn", "Learn a template from clips of one class: T/template.json");
        l->add_option("CLIPS", learn->clips, "Example clips (.bvh, .amc, angles.csv)")->required();
        l->add_option("--skeleton", learn->skeleton, "ASF skeleton of every .amc (default: found by name)");
        l->add_option("--skeletons", learn->skeletons, "Extra folder of ASF skeletons");
        l->add_option("--name", learn->name, "The template's name (default: the output folder's)");
        l->add_option("--iterations", learn->options.iterations, "Alignment rounds")->capture_default_str();
        l->add_option("--mask-spread", learn->options.mask_spread,
                      "Mask entries whose examples spread more than this")
            ->capture_default_str();
        l->add_option("--out", learn->out, "Template folder")->required();
        auto search = std::make_shared<SearchArgs>();
        CLI::App* s = app.add_subcommand("search", "Every match of a template in a database: hits.csv");
        s->add_option("T", search->templ, "Template folder (mocap templates learn)")->required();
        s->add_option("DB", search->database, "Database folder (BVH, ASF/AMC, IK outputs)")->required();
        s->add_option("--skeletons", search->skeletons, "Extra folder of ASF skeletons for the AMC files");
        s->add_option("--max-cost", search->max_cost, "Keep matches at or below this cost")
            ->capture_default_str();
        s->add_option("--threads", search->threads, "Threads (default: all cores)");
        s->add_option("--out", search->out, "Output folder")->required();
        return [learn, search, l]() { return l->parsed() ? RunLearn(*learn) : RunSearch(*search); };
      }};
}

}  // namespace mocap::apps
