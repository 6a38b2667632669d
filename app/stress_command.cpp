// radar4d stress SWEEP --checkpoint CKPT --out DIR: every point of a sweep (sim/scene/sweep_file.hpp)
// run as `radar4d run` runs a scene (app/scenario_run.hpp) into DIR/points/<NN>/, then the
// report: DIR/report.json, report.md and report.html with the table (per point the person Dice,
// IoU, precision and recall of the masks the model wrote, at the checkpoint's person threshold
// when it has one; the argmax Dice, the paper's rule; the Dice of the EA view's resolution
// oracle on the same frames (infer/metrics/resolution_oracle.hpp) and the median count of radar
// points on people), per axis a PNG plot of the two Dices, IoU and recall against the swept
// value (the mean over the other axes' values in a grid), and the strips of the worst points
// (lowest person Dice) as DIR/worst-<k>.png. On a cluster each job-array task runs one point
// (--point K) and a last job writes the report from the points' files (--report).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.hpp"
#include "app/live_run.hpp"
#include "app/run_options.hpp"
#include "app/scenario_run.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "render/layouts.hpp"
#include "render/metric_plot.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/scene/sweep_file.hpp"
#include "sim/simulator.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

constexpr int kWorstShown = 2;

struct StressOptions {
  std::string sweep;
  std::string checkpoint;
  std::string out = "out/stress";
  std::optional<int> frames;
  bool live = false;
  std::optional<std::size_t> point;  // 1-based: run only this point (a job-array task)
  bool report_only = false;          // run nothing: report the points already run
  infer::RunOptions run;
};

// A point run with --live: its achieved rate and the 95th percentile of its perception latency.
struct LivePointFigures {
  double achieved_hz = 0;
  double end_to_end_p95_ms = 0;
};

struct PointResult {
  std::vector<std::string> shown;  // per axis
  std::size_t frames = 0;
  infer::ClassMetrics person;  // of the masks the run wrote: its decision's, else the argmax ones
  infer::ClassMetrics argmax;  // the paper's rule
  std::optional<double> person_threshold;  // the checkpoint's, when the masks used one
  std::optional<double> oracle_dice;  // the resolution oracle's (absent from runs before it)
  std::optional<int> person_points;   // the median per scored frame (absent from runs before it)
  fs::path folder;
  std::optional<LivePointFigures> live;
};

// How the masks were decided, for the report's first line: the checkpoint's person threshold
// (every point ran the same checkpoint), else argmax.
std::string rule_text(const std::vector<PointResult>& results) {
  if (results.empty() || !results.front().person_threshold) return " (argmax)";
  char text[64];
  std::snprintf(text, sizeof text, " (person probability above the checkpoint's threshold %.2f)", *results.front().person_threshold);
  return text;
}

std::string point_name(std::size_t index, std::size_t count) {
  const int digits = count > 100 ? 3 : 2;
  char name[32];
  std::snprintf(name, sizeof name, "%0*zu", digits, index);
  return name;
}

std::string read_text_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "missing or unreadable");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string fixed4(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", value);
  return text;
}

// Plain names for files: letters, digits, '_', '-', '.'; others become '_'.
std::string file_stem(const std::string& label) {
  std::string stem;
  for (char c : label) stem += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  return stem.empty() ? "axis" : stem;
}

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// Per axis value, the mean of a metric over the points with that value.
std::vector<double> axis_means(const sim::Sweep& sweep, const std::vector<PointResult>& results, std::size_t axis,
                               double (*metric)(const PointResult&)) {
  std::vector<double> sum(sweep.axes[axis].shown.size(), 0.0), count(sweep.axes[axis].shown.size(), 0.0);
  for (std::size_t p = 0; p < results.size(); ++p) {
    const std::size_t v = sweep.points[p].value_index[axis];
    const double value = metric(results[p]);
    if (value != value) continue;  // NaN: not known for this point
    sum[v] += value;
    count[v] += 1;
  }
  for (std::size_t v = 0; v < sum.size(); ++v) sum[v] = count[v] > 0 ? sum[v] / count[v] : std::numeric_limits<double>::quiet_NaN();
  return sum;
}

struct Report {
  std::string markdown;
  std::string html;
  nlohmann::json json;
};

Report make_report(const sim::Sweep& sweep, const std::vector<PointResult>& results, const fs::path& checkpoint,
                   const std::vector<std::string>& plots, const std::vector<std::size_t>& worst, const fs::path& out) {
  Report r;
  std::ostringstream md, html;
  md << "# Stress report: " << sweep.file.filename().string() << "\n\n"
     << "Base scene `" << sweep.base.string() << "`, checkpoint `" << checkpoint.string() << "`, " << results.size()
     << " points. Person metrics over each point's predicted frames (tmva4d.md), of the masks the model wrote"
     << rule_text(results) << "; argmax dice: the paper's rule.\n\n|";
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Stress report: " << html_escape(sweep.file.filename().string())
       << "</title>\n<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
          "td,th{border:1px solid #999;padding:4px 10px;text-align:right}img{max-width:100%}</style></head><body>\n"
       << "<h1>Stress report: " << html_escape(sweep.file.filename().string()) << "</h1>\n<p>Base scene <code>"
       << html_escape(sweep.base.string()) << "</code>, checkpoint <code>" << html_escape(checkpoint.string()) << "</code>, "
       << results.size() << " points. Person metrics of the masks the model wrote" << html_escape(rule_text(results))
       << "; argmax dice: the paper's rule.</p>\n<table>\n<tr>";
  std::string rule = "|";
  for (const sim::SweepAxis& axis : sweep.axes) {
    md << " " << axis.label << " |";
    rule += " --- |";
    html << "<th>" << html_escape(axis.label) << "</th>";
  }
  const bool live = !results.empty() && results.front().live;
  md << " frames | dice | iou | precision | recall | argmax dice | oracle dice | person points |"
     << (live ? " achieved Hz | p95 latency ms |" : "") << "\n"
     << rule << " --- | --- | --- | --- | --- | --- | --- | --- |" << (live ? " --- | --- |" : "") << "\n";
  html << "<th>frames</th><th>dice</th><th>iou</th><th>precision</th><th>recall</th><th>argmax dice</th><th>oracle dice</th>"
          "<th>person points</th>"
       << (live ? "<th>achieved Hz</th><th>p95 latency ms</th>" : "") << "</tr>\n";
  r.json["sweep"] = sweep.file.string();
  r.json["base"] = sweep.base.string();
  r.json["checkpoint"] = checkpoint.string();
  r.json["points"] = nlohmann::json::array();
  for (const PointResult& p : results) {
    md << "|";
    html << "<tr>";
    nlohmann::json entry;
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      md << " " << p.shown[a] << " |";
      html << "<td>" << html_escape(p.shown[a]) << "</td>";
      entry["values"][sweep.axes[a].label] = p.shown[a];
    }
    const std::string oracle = p.oracle_dice ? fixed4(*p.oracle_dice) : std::string("n/a");
    const std::string points = p.person_points ? std::to_string(*p.person_points) : std::string("n/a");
    md << " " << p.frames << " | " << fixed4(p.person.dice) << " | " << fixed4(p.person.iou) << " | "
       << fixed4(p.person.precision) << " | " << fixed4(p.person.recall) << " | " << fixed4(p.argmax.dice) << " | " << oracle
       << " | " << points << " |";
    html << "<td>" << p.frames << "</td><td>" << fixed4(p.person.dice) << "</td><td>" << fixed4(p.person.iou) << "</td><td>"
         << fixed4(p.person.precision) << "</td><td>" << fixed4(p.person.recall) << "</td><td>" << fixed4(p.argmax.dice)
         << "</td><td>" << oracle << "</td><td>" << points << "</td>";
    if (p.live) {
      char figures[64];
      std::snprintf(figures, sizeof figures, "%.2f | %.1f", p.live->achieved_hz, p.live->end_to_end_p95_ms);
      md << " " << figures << " |";
      std::snprintf(figures, sizeof figures, "<td>%.2f</td><td>%.1f</td>", p.live->achieved_hz, p.live->end_to_end_p95_ms);
      html << figures;
      entry["live"] = {{"achieved_hz", p.live->achieved_hz}, {"end_to_end_p95_ms", p.live->end_to_end_p95_ms}};
    }
    md << "\n";
    html << "</tr>\n";
    entry["frames"] = p.frames;
    entry["person"] = infer::to_json(p.person);
    entry["argmax_person"] = infer::to_json(p.argmax);
    if (p.person_threshold) entry["person_threshold"] = *p.person_threshold;
    if (p.oracle_dice) entry["oracle_dice"] = *p.oracle_dice;
    if (p.person_points) entry["person_points_median"] = *p.person_points;
    entry["folder"] = fs::relative(p.folder, out).string();
    r.json["points"].push_back(entry);
  }
  html << "</table>\n";
  for (std::size_t a = 0; a < plots.size(); ++a) {
    md << "\n![Dice, IoU and recall against " << sweep.axes[a].label << "](" << plots[a] << ")\n";
    html << "<h2>Against " << html_escape(sweep.axes[a].label) << "</h2>\n<img src=\"" << plots[a] << "\" alt=\"plot\">\n";
  }
  md << "\n## Worst cases (lowest person Dice)\n";
  html << "<h2>Worst cases (lowest person Dice)</h2>\n";
  for (std::size_t k = 0; k < worst.size(); ++k) {
    const PointResult& p = results[worst[k]];
    const std::string where = sim::point_values(sweep, worst[k]);
    const std::string image = "worst-" + std::to_string(k + 1) + ".png";
    md << "\n" << k + 1 << ". " << where << ": Dice " << fixed4(p.person.dice) << " (`" << fs::relative(p.folder, out).string()
       << "`)\n\n   ![" << where << "](" << image << ")\n";
    html << "<h3>" << k + 1 << ". " << html_escape(where) << ": Dice " << fixed4(p.person.dice) << "</h3>\n<img src=\"" << image
         << "\" alt=\"strip\">\n";
  }
  html << "</body></html>\n";
  r.markdown = md.str();
  r.html = html.str();
  return r;
}

int run_stress(const StressOptions& options) {
  const sim::Sweep sweep = sim::load_sweep(options.sweep);  // every point checked as a scene
  const std::optional<int> frames = options.frames ? options.frames : sweep.frames;
  const fs::path checkpoint = options.checkpoint;
  check_scenario_checkpoint(checkpoint, frames);
  // Each point's world is built once before anything runs: meshes and their clips are checked
  // there (an action a mesh lacks), so a bad point fails the sweep before it writes anything.
  // A job-array task checks its own point only; --report runs nothing.
  for (std::size_t p = 0; p < sweep.points.size() && !options.report_only; ++p) {
    if (options.point && p + 1 != *options.point) continue;
    const sim::Scene scene = sim::load_scene_from_text(sweep.points[p].scene_yaml, sim::point_label(sweep, p),
                                                       sweep.base.parent_path());
    const sim::Simulator check(scene);
  }
  const fs::path out = options.out;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec) && !fs::is_regular_file(out / "report.json", ec) &&
      !fs::is_directory(out / "points", ec)) {
    throw UsageError("--out " + out.string() + " is not empty and not an earlier radar4d stress output");
  }
  if (options.point && options.report_only) throw UsageError("--point and --report: give one (the tasks run points, then one job reports)");
  if (options.point && (*options.point < 1 || *options.point > sweep.points.size())) {
    throw UsageError("--point " + std::to_string(*options.point) + ": the sweep has points 1-" +
                     std::to_string(sweep.points.size()));
  }
  // A whole run starts from no points; one point (a job-array task) replaces only its own.
  if (!options.point && !options.report_only) fs::remove_all(out / "points", ec);
  fs::create_directories(out / "points", ec);
  if (ec) throw UsageError("cannot create output folder " + out.string() + ": " + ec.message());

  if (!options.report_only) {
    for (std::size_t p = 0; p < sweep.points.size(); ++p) {
      if (options.point && p + 1 != *options.point) continue;
      const sim::SweepPoint& point = sweep.points[p];
      spdlog::info("stress: point {}/{}: {}", p + 1, sweep.points.size(), sim::point_values(sweep, p));
      ScenarioRequest request;
      request.scene = sim::point_label(sweep, p);
      request.scene_text = point.scene_yaml;
      request.scene_base_dir = sweep.base.parent_path();
      request.out = out / "points" / point_name(p, sweep.points.size());
      request.frames = frames;
      request.checkpoint = checkpoint;
      request.run = options.run;
      if (options.live) {
        (void)run_live_scenario({request, std::nullopt});
      } else {
        (void)run_scenario(request);
      }
    }
    if (options.point) {
      std::printf("point %zu of %zu done: %s\n", *options.point, sweep.points.size(),
                  (out / "points" / point_name(*options.point - 1, sweep.points.size())).string().c_str());
      return 0;
    }
  }

  // The report from each point's own files, whether this run made them or job-array tasks did.
  std::vector<PointResult> results;
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    const sim::SweepPoint& point = sweep.points[p];
    PointResult result;
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) result.shown.push_back(sweep.axes[a].shown[point.value_index[a]]);
    result.folder = out / "points" / point_name(p, sweep.points.size());
    const fs::path metrics_file = result.folder / "metrics.json";
    if (!fs::is_regular_file(metrics_file, ec) || !fs::is_regular_file(result.folder / "strip.png", ec)) {
      throw UsageError("--report: point " + std::to_string(p + 1) + " (" + sim::point_values(sweep, p) +
                       ") has not run: no " + metrics_file.string() + "; run it with --point " + std::to_string(p + 1));
    }
    try {
      const nlohmann::json metrics = nlohmann::json::parse(read_text_file(metrics_file));
      const auto class_metrics = [](const nlohmann::json& person) {
        return infer::ClassMetrics{person.at("precision").get<double>(), person.at("recall").get<double>(),
                                   person.at("iou").get<double>(), person.at("dice").get<double>()};
      };
      result.frames = metrics.at("frames").get<std::size_t>();
      result.argmax = class_metrics(metrics.at("person"));
      result.person = result.argmax;
      if (metrics.contains("decision")) {
        result.person = class_metrics(metrics.at("decision").at("person"));
        result.person_threshold = metrics.at("decision").at("person_threshold").get<double>();
      }
      if (metrics.contains("resolution_oracle")) {
        result.oracle_dice = metrics.at("resolution_oracle").at("person").at("dice").get<double>();
      }
      if (metrics.contains("person_points_per_frame")) {
        result.person_points = metrics.at("person_points_per_frame").at("median").get<int>();
      }
      if (fs::is_regular_file(result.folder / "live.json", ec)) {
        const nlohmann::json live = nlohmann::json::parse(read_text_file(result.folder / "live.json"));
        result.live = LivePointFigures{live.at("achieved_hz").get<double>(),
                                       live.at("stages_ms").at("perception").at("p95_ms").get<double>()};
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(metrics_file.string(), 0, std::string("not a radar4d run's metrics: ") + e.what());
    }
    results.push_back(std::move(result));
  }

  std::vector<std::string> plots;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    const sim::SweepAxis& axis = sweep.axes[a];
    const std::vector<render::PlotSeries> series = {
        {"Dice", axis_means(sweep, results, a, [](const PointResult& p) { return p.person.dice; }), cv::Scalar(40, 150, 40)},
        {"IoU", axis_means(sweep, results, a, [](const PointResult& p) { return p.person.iou; }), cv::Scalar(180, 90, 20)},
        {"recall", axis_means(sweep, results, a, [](const PointResult& p) { return p.person.recall; }), cv::Scalar(30, 30, 200)},
        {"oracle Dice",
         axis_means(sweep, results, a,
                    [](const PointResult& p) { return p.oracle_dice.value_or(std::numeric_limits<double>::quiet_NaN()); }),
         cv::Scalar(140, 140, 140)},
    };
    const std::string file = file_stem(axis.label) + ".png";
    render::write_strip_png(out / file, render::metric_plot("person metrics against " + axis.label +
                                                                 (sweep.axes.size() > 1 ? " (mean over the other axes)" : ""),
                                                             axis.label, axis.plotted, axis.shown, series));
    plots.push_back(file);
  }
  std::vector<std::size_t> order(results.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return results[a].person.dice < results[b].person.dice; });
  order.resize(std::min<std::size_t>(order.size(), kWorstShown));
  for (std::size_t k = 0; k < order.size(); ++k) {
    fs::copy_file(results[order[k]].folder / "strip.png", out / ("worst-" + std::to_string(k + 1) + ".png"),
                  fs::copy_options::overwrite_existing);
  }
  const Report report = make_report(sweep, results, checkpoint, plots, order, out);
  write_file_atomically(out / "report.md", report.markdown);
  write_file_atomically(out / "report.html", report.html);
  write_file_atomically(out / "report.json", report.json.dump(2) + "\n");

  std::printf("%s", report.markdown.substr(0, report.markdown.find("\n![")).c_str());
  std::printf("\nwrote %s, report.html and report.json\n", (out / "report.md").string().c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

Command add_stress_command(CLI::App& app) {
  auto options = std::make_shared<StressOptions>();
  CLI::App* cmd = app.add_subcommand("stress", "Run a sweep of scenes and report the person metrics per sweep point");
  cmd->add_option("sweep", options->sweep, "Sweep file (YAML, version 1; scenes/stress/)")->required();
  cmd->add_option("--checkpoint", options->checkpoint, "Native checkpoint")->required();
  cmd->add_option("--out", options->out, "Output folder: report.md, report.html, report.json, plots, points/")
      ->capture_default_str();
  cmd->add_option("--frames", options->frames, "Frames per point (default: the sweep's, else the base scene's)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--live", options->live,
                 "Run each point as radar4d run --live does; the report adds its achieved rate and p95 latency");
  cmd->add_option("--point", options->point,
                  "Run only point K (1-based, e.g. $SLURM_ARRAY_TASK_ID) into OUT/points/; finish with --report");
  cmd->add_flag("--report", options->report_only, "Run nothing: write the report from the points in OUT/points/");
  add_run_options(*cmd, options->run);
  return [options]() { return run_stress(*options); };
}

}  // namespace radar4d::app
