#include "armlab/sweep/sweep_runner.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "armlab/util/matio_library.hpp"
#include <nlohmann/json.hpp>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "armlab/metrics/metrics.hpp"
#include "armlab/sweep/statistics.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"

namespace armlab::sweep {

namespace fs = std::filesystem;
using OrderedJson = nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kFixedColumnsBeforeFactors = 3;  // draw, controller, label
constexpr int kStatusColumns = 3;              // status, diverged_time, diverged_joint

constexpr int kOk = 0, kDiverged = 1, kFailed = 2;  // status codes (the MAT file's status column)
const char* const kStatusNames[] = {"ok", "diverged", "failed"};

/// Shortest text that reads back to the same double ("%.17g"), so a row re-read is bit-exact.
void appendNumber(std::string& out, double x) {
  char buffer[40];
  const int length = std::snprintf(buffer, sizeof buffer, "%.17g", x);
  out.append(buffer, static_cast<std::size_t>(length));
}

void appendCsvText(std::string& out, const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) {
    out += text;
    return;
  }
  out += '"';
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::vector<std::string> baseLabels(const SweepSpec& spec) {
  std::vector<std::string> labels;
  for (int c = 0; c < spec.controllerCount(); ++c) {
    const ControllerSpec& controller = spec.base.controllers[static_cast<std::size_t>(c)];
    labels.push_back(controller.label.empty() ? buildSimulation(spec.base, c).controller->displayName()
                                              : controller.label);
  }
  return labels;
}

/// Time and joint of a stop from the simulator's message ("diverged at t = 1.234 s: joint 2 velocity …");
/// joint 0 when the message names no joint (a controller state, an integrator failure).
void parseStop(const std::string& message, double& time, int& joint) {
  time = kNaN;
  joint = 0;
  const auto at = message.find("at t = ");
  if (at != std::string::npos) time = std::strtod(message.c_str() + at + 7, nullptr);
  const auto j = message.find("joint ");
  if (j != std::string::npos) joint = std::atoi(message.c_str() + j + 6);
}

std::string shardStem(const std::string& folder, std::uint64_t shard, std::uint64_t shards) {
  return (fs::path(folder) / "shards" / ("shard-" + std::to_string(shard) + "-of-" + std::to_string(shards))).string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "sweep: cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Finished draws at the start of a partial shard file: whole lines only, whole draws only (every controller's
/// row), each line starting with the expected draw number. Returns the byte length of that prefix.
std::uint64_t finishedPrefix(const std::string& path, std::uint64_t firstDraw, int controllers,
                             std::uint64_t& finishedDraws) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t offset = 0, goodOffset = 0, lines = 0;
  finishedDraws = 0;
  for (std::string line; std::getline(in, line);) {
    if (in.eof()) break;  // no '\n': a line cut by the kill
    const std::uint64_t expected = firstDraw + lines / static_cast<std::uint64_t>(controllers);
    const std::string first = line.substr(0, line.find(','));
    if (first != std::to_string(expected)) break;
    offset += line.size() + 1;
    ++lines;
    if (lines % static_cast<std::uint64_t>(controllers) == 0) {
      goodOffset = offset;
      finishedDraws = lines / static_cast<std::uint64_t>(controllers);
    }
  }
  return goodOffset;
}

OrderedJson jsonNumber(double x) { return std::isfinite(x) ? OrderedJson(x) : OrderedJson(nullptr); }

std::string matlabName(const std::string& text) {
  std::string name;
  for (char c : text) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  while (name.find("__") != std::string::npos) name.replace(name.find("__"), 2, "_");
  while (!name.empty() && name.back() == '_') name.pop_back();
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "x_" + name;
  return name.substr(0, 63);
}

/// A char matrix of ASCII text, one string per row, padded with blanks (MATLAB's char(...)); non-ASCII bytes
/// become '?' so that the declared length is the data's (scipy rejects a mismatch, stack-notes).
void writeCharMatrix(mat_t* file, const std::string& name, const std::vector<std::string>& rows) {
  std::size_t width = 1;
  for (const auto& r : rows) width = std::max(width, r.size());
  std::vector<char> data(rows.size() * width, ' ');
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < rows[i].size(); ++k)
      data[i + k * rows.size()] = static_cast<unsigned char>(rows[i][k]) < 128 ? rows[i][k] : '?';  // column-major
  std::size_t dims[2] = {rows.size(), width};
  matvar_t* variable = matioLibrary().varCreate(name.c_str(), MAT_C_CHAR, MAT_T_UINT8, 2, dims, data.data(), MAT_F_DONT_COPY_DATA);
  const bool ok = variable && matioLibrary().varWrite(file, variable, MAT_COMPRESSION_NONE) == 0;
  if (variable) matioLibrary().varFree(variable);
  if (!ok) throw std::runtime_error("cannot write MAT variable " + name);
}

void writeDoubleColumn(mat_t* file, const std::string& name, std::vector<double>& values) {
  std::size_t dims[2] = {values.size(), 1};
  matvar_t* variable =
      matioLibrary().varCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, values.data(), MAT_F_DONT_COPY_DATA);
  const bool ok = variable && matioLibrary().varWrite(file, variable, MAT_COMPRESSION_NONE) == 0;
  if (variable) matioLibrary().varFree(variable);
  if (!ok) throw std::runtime_error("cannot write MAT variable " + name);
}

/// Numeric columns of rows.csv, each in its own binary file, so the MAT file and the summary read one column at
/// a time (8 bytes a row) rather than every row.
class ColumnStore {
 public:
  ColumnStore(const fs::path& folder, std::size_t columns) : folder_(folder) {
    fs::create_directories(folder_);
    for (std::size_t c = 0; c < columns; ++c)
      streams_.emplace_back(folder_ / ("column-" + std::to_string(c) + ".bin"), std::ios::binary | std::ios::trunc);
  }
  ~ColumnStore() {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
  }
  void append(std::size_t column, double value) {
    streams_[column].write(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void close() {
    for (auto& s : streams_) {
      s.close();
      if (!s) throw std::runtime_error("sweep: cannot write the column files in " + folder_.string());
    }
  }
  std::vector<double> load(std::size_t column, std::size_t rows) const {
    std::vector<double> values(rows);
    std::ifstream in(folder_ / ("column-" + std::to_string(column) + ".bin"), std::ios::binary);
    in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(rows * sizeof(double)));
    if (!in) throw std::runtime_error("sweep: cannot read the column files in " + folder_.string());
    return values;
  }

 private:
  fs::path folder_;
  std::vector<std::ofstream> streams_;
};

void writeSummary(const SweepSpec& spec, const std::string& folder, const std::vector<std::string>& names,
                  const std::vector<std::string>& labels, const ColumnStore& store, std::size_t rows) {
  const auto controllers = static_cast<std::size_t>(spec.controllerCount());
  const std::size_t draws = rows / controllers;
  const std::size_t factorCount = spec.factors.size();
  const std::size_t statusColumn = kFixedColumnsBeforeFactors + factorCount;  // in `names`
  const std::size_t firstMetric = statusColumn + kStatusColumns;
  // Store columns: every name except "label" (index 2).
  auto storeIndex = [](std::size_t nameIndex) { return nameIndex < 2 ? nameIndex : nameIndex - 1; };
  const std::vector<double> status = store.load(storeIndex(statusColumn), rows);
  const std::uint64_t seed = bootstrapSeed(spec);

  OrderedJson summary;
  summary["sweep"] = spec.name;
  summary["description"] = spec.description;
  summary["draws"] = draws;
  summary["bootstrap"] = {{"resamples", kBootstrapResamples},
                          {"seed", seed},
                          {"interval", "percentile, 95 %, of the mean"}};
  summary["quantiles"] = "linear interpolation between order statistics (type 7)";
  summary["wilcoxon"] =
      "signed-rank, normal approximation, zero differences dropped, tie-corrected variance, no continuity "
      "correction, two-sided";
  OrderedJson controllerList = OrderedJson::array();
  std::vector<std::size_t> okCount(controllers, 0);
  for (std::size_t c = 0; c < controllers; ++c) {
    std::size_t diverged = 0, failed = 0;
    for (std::size_t d = 0; d < draws; ++d) {
      const double s = status[d * controllers + c];
      okCount[c] += s == kOk;
      diverged += s == kDiverged;
      failed += s == kFailed;
    }
    controllerList.push_back({{"label", labels[c]},
                              {"kind", spec.base.controllers[c].kind},
                              {"ok", okCount[c]},
                              {"diverged", diverged},
                              {"failed", failed},
                              {"divergence_rate", static_cast<double>(diverged) / static_cast<double>(draws)},
                              {"metrics", OrderedJson::object()}});
  }
  OrderedJson pairList = OrderedJson::array();
  for (std::size_t a = 0; a < controllers; ++a)
    for (std::size_t b = a + 1; b < controllers; ++b)
      pairList.push_back({{"a", labels[a]}, {"b", labels[b]}, {"difference", "a - b"}, {"metrics", OrderedJson::object()}});

  std::string summaryCsv = "controller,metric,n,mean,mean_ci_low,mean_ci_high,median,q05,q25,q75,q95,min,max\n";
  std::string pairsCsv = "a,b,metric,n,mean_difference,ci_low,ci_high,median_difference,w_plus,w_minus,z,p_value\n";
  for (std::size_t m = firstMetric; m < names.size(); ++m) {
    const std::vector<double> column = store.load(storeIndex(m), rows);
    std::vector<std::vector<double>> byController(controllers);
    for (std::size_t r = 0; r < rows; ++r)
      if (status[r] == kOk) byController[r % controllers].push_back(column[r]);
    for (std::size_t c = 0; c < controllers; ++c) {
      const SampleSummary s = summarize(byController[c], kBootstrapResamples, seed + m * 131 + c);
      controllerList[c]["metrics"][names[m]] = {{"n", s.count},
                                                {"mean", jsonNumber(s.mean)},
                                                {"mean_ci95", {jsonNumber(s.meanInterval.low), jsonNumber(s.meanInterval.high)}},
                                                {"median", jsonNumber(s.median)},
                                                {"q05", jsonNumber(s.q05)},
                                                {"q25", jsonNumber(s.q25)},
                                                {"q75", jsonNumber(s.q75)},
                                                {"q95", jsonNumber(s.q95)},
                                                {"min", jsonNumber(s.minimum)},
                                                {"max", jsonNumber(s.maximum)}};
      appendCsvText(summaryCsv, labels[c]);
      summaryCsv += "," + names[m] + "," + std::to_string(s.count);
      for (double x : {s.mean, s.meanInterval.low, s.meanInterval.high, s.median, s.q05, s.q25, s.q75, s.q95,
                       s.minimum, s.maximum}) {
        summaryCsv += ',';
        appendNumber(summaryCsv, x);
      }
      summaryCsv += '\n';
    }
    std::size_t pair = 0;
    for (std::size_t a = 0; a < controllers; ++a)
      for (std::size_t b = a + 1; b < controllers; ++b, ++pair) {
        // Paired: the same draw for both; draws where either did not finish, or the metric is undefined
        // (convergence never reached), are left out.
        std::vector<double> differences;
        for (std::size_t d = 0; d < draws; ++d) {
          const std::size_t ra = d * controllers + a, rb = d * controllers + b;
          if (status[ra] == kOk && status[rb] == kOk && std::isfinite(column[ra]) && std::isfinite(column[rb]))
            differences.push_back(column[ra] - column[rb]);
        }
        const SampleSummary s = summarize(differences, kBootstrapResamples, seed + m * 131 + 64 + pair);
        const WilcoxonResult w = wilcoxonSignedRank(differences);
        pairList[pair]["metrics"][names[m]] = {
            {"n", s.count},
            {"mean_difference", jsonNumber(s.mean)},
            {"mean_difference_ci95", {jsonNumber(s.meanInterval.low), jsonNumber(s.meanInterval.high)}},
            {"median_difference", jsonNumber(s.median)},
            {"wilcoxon_w_plus", w.rankSumPositive},
            {"wilcoxon_w_minus", w.rankSumNegative},
            {"wilcoxon_z", w.z},
            {"wilcoxon_p", w.pValue}};
        appendCsvText(pairsCsv, labels[a]);
        pairsCsv += ',';
        appendCsvText(pairsCsv, labels[b]);
        pairsCsv += "," + names[m] + "," + std::to_string(s.count);
        for (double x : {s.mean, s.meanInterval.low, s.meanInterval.high, s.median, w.rankSumPositive,
                         w.rankSumNegative, w.z, w.pValue}) {
          pairsCsv += ',';
          appendNumber(pairsCsv, x);
        }
        pairsCsv += '\n';
      }
  }
  summary["controllers"] = controllerList;
  summary["pairs"] = pairList;
  const std::string summaryText = summary.dump(2) + "\n";
  writeFileAtomically((fs::path(folder) / "summary.json").string(), [&](std::ostream& out) { out << summaryText; });
  writeFileAtomically((fs::path(folder) / "summary.csv").string(), [&](std::ostream& out) { out << summaryCsv; });
  writeFileAtomically((fs::path(folder) / "pairs.csv").string(), [&](std::ostream& out) { out << pairsCsv; });
}

}  // namespace

std::vector<std::string> splitCsvRecord(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else fields.back() += c;
    } else if (c == '"') quoted = true;
    else if (c == ',') fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

std::uint64_t bootstrapSeed(const SweepSpec& spec) { return spec.seed ^ 0xB0075742A9ull; }

std::uint64_t shardBegin(std::uint64_t draws, std::uint64_t shard, std::uint64_t shards) {
  // ⌊N·K/M⌋ without overflow: N = q·M + r gives q·K + ⌊r·K/M⌋, with r·K < M² (M ≤ 1e6 shards).
  return draws / shards * shard + draws % shards * shard / shards;
}

std::vector<std::string> columnNames(const SweepSpec& spec) {
  std::vector<std::string> names = {"draw", "controller", "label"};
  for (const auto& f : spec.factors) names.push_back(f.path);
  names.insert(names.end(), {"status", "diverged_time", "diverged_joint"});
  for (int j = 1; j <= spec.joints; ++j)
    for (const auto& d : metricDescriptors()) names.push_back(std::string(d.key) + "_" + std::to_string(j));
  return names;
}

std::string drawRows(const SweepSpec& spec, std::uint64_t draw) {
  const std::vector<double> values = drawValues(spec, draw);
  Scenario scenario;
  std::string rejected;
  try {
    scenario = scenarioWithValues(spec, values);
  } catch (const InputError& error) {
    rejected = error.what();
  }
  const std::size_t metricCount = static_cast<std::size_t>(spec.joints) * metricDescriptors().size();
  std::string text;
  for (int c = 0; c < spec.controllerCount(); ++c) {
    RunResult run;
    int status = kFailed;
    double stopTime = kNaN;
    int stopJoint = 0;
    if (rejected.empty()) {
      try {
        run = runScenario(scenario, c);
        status = run.status == SimulationStatus::Finished ? kOk
                 : run.status == SimulationStatus::Diverged ? kDiverged
                                                             : kFailed;
        if (status != kOk) parseStop(run.message, stopTime, stopJoint);
      } catch (const InputError&) {
        status = kFailed;
      }
    }
    if (run.label.empty()) run.label = baseLabels(spec)[static_cast<std::size_t>(c)];
    text += std::to_string(draw);
    text += ',';
    text += std::to_string(c);
    text += ',';
    appendCsvText(text, run.label);
    for (double v : values) {
      text += ',';
      appendNumber(text, v);
    }
    text += ',';
    text += kStatusNames[status];
    text += ',';
    appendNumber(text, stopTime);
    text += ',';
    text += std::to_string(stopJoint);
    if (status == kOk && run.metrics.joints.size() * metricDescriptors().size() == metricCount) {
      for (const auto& joint : run.metrics.joints)
        for (const auto& d : metricDescriptors()) {
          text += ',';
          appendNumber(text, joint.*(d.member));
        }
    } else {
      for (std::size_t k = 0; k < metricCount; ++k) text += ",nan";
    }
    text += '\n';
  }
  return text;
}

void prepareFolder(const SweepSpec& spec, const std::string& folder) {
  fs::create_directories(fs::path(folder) / "shards");
  const fs::path specPath = fs::path(folder) / "sweep.json";
  if (fs::exists(specPath)) {
    require(readFile(specPath.string()) == spec.canonicalJson,
            "sweep: " + folder + " holds a different sweep (its sweep.json differs from this spec); choose another --out");
    return;
  }
  writeFileAtomically(specPath.string(), [&](std::ostream& out) { out << spec.canonicalJson; });
}

SweepSpec loadFolderSpec(const std::string& folder) {
  const fs::path specPath = fs::path(folder) / "sweep.json";
  require(fs::exists(specPath), "sweep: " + folder + " holds no sweep (no sweep.json)");
  return parseSweepSpec(readFile(specPath.string()), folder);
}

ShardResult runShard(const SweepSpec& spec, const std::string& folder, const ShardOptions& options) {
  require(options.shards >= 1 && options.shard < options.shards,
          "sweep: shard " + std::to_string(options.shard) + "/" + std::to_string(options.shards) +
              " is out of range (K must be in [0, M))");
  ShardResult result;
  const std::uint64_t draws = spec.drawCount();
  result.firstDraw = shardBegin(draws, options.shard, options.shards);
  result.endDraw = shardBegin(draws, options.shard + 1, options.shards);
  const std::uint64_t total = result.endDraw - result.firstDraw;
  const std::string stem = shardStem(folder, options.shard, options.shards);
  const std::string donePath = stem + ".csv", partialPath = stem + ".partial";
  if (fs::exists(donePath)) {
    require(options.resume, "sweep: " + donePath + " is already finished (pass --resume to keep it, or choose another --out)");
    result.resumedDraws = result.doneDraws = total;
    result.complete = true;
    return result;
  }
  if (fs::exists(partialPath)) {
    require(options.resume, "sweep: " + partialPath + " holds rows of an interrupted run: pass --resume to continue it");
    const std::uint64_t keep = finishedPrefix(partialPath, result.firstDraw, spec.controllerCount(), result.resumedDraws);
    fs::resize_file(partialPath, keep);  // drops a row cut by a kill, and any incomplete draw
  }
  std::FILE* out = std::fopen(partialPath.c_str(), "ab");
  if (!out) throw std::runtime_error("sweep: cannot write " + partialPath);
  std::uint64_t next = result.firstDraw + result.resumedDraws;
  result.doneDraws = result.resumedDraws;
  bool writeFailed = false;
  const int threads = options.threads > 0 ? options.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    const auto tokens = static_cast<std::size_t>(4 * arena.max_concurrency());
    // Draws enter in order, run in parallel, and are written in order: the file's bytes do not depend on the
    // thread count, and at most `tokens` draws' rows are in memory.
    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, std::uint64_t>(tbb::filter_mode::serial_in_order,
                                              [&](tbb::flow_control& control) -> std::uint64_t {
                                                if (next >= result.endDraw || writeFailed ||
                                                    (options.stop && options.stop->load())) {
                                                  control.stop();
                                                  return 0;
                                                }
                                                return next++;
                                              }) &
            tbb::make_filter<std::uint64_t, std::string>(tbb::filter_mode::parallel,
                                                         [&](std::uint64_t draw) { return drawRows(spec, draw); }) &
            tbb::make_filter<std::string, void>(tbb::filter_mode::serial_in_order, [&](const std::string& rows) {
              // Flushed per draw: a killed process leaves whole draws plus at most one cut line in the file.
              if (std::fwrite(rows.data(), 1, rows.size(), out) != rows.size() || std::fflush(out) != 0) {
                writeFailed = true;
                return;
              }
              ++result.doneDraws;
              if (options.progress) options.progress(result.doneDraws, total);
            }));
  });
  if (std::fclose(out) != 0) writeFailed = true;
  if (writeFailed) throw std::runtime_error("sweep: cannot write " + partialPath + " (disk full?)");
  result.complete = result.doneDraws == total;
  if (result.complete) fs::rename(partialPath, donePath);
  return result;
}

std::uint64_t shardCountInFolder(const std::string& folder) {
  const fs::path shards = fs::path(folder) / "shards";
  if (!fs::exists(shards)) return 0;
  std::uint64_t count = 0;
  for (const auto& entry : fs::directory_iterator(shards)) {
    const std::string name = entry.path().filename().string();
    const auto of = name.find("-of-");
    if (name.rfind("shard-", 0) != 0 || of == std::string::npos) continue;
    const std::uint64_t m = std::strtoull(name.c_str() + of + 4, nullptr, 10);
    require(count == 0 || count == m, "sweep: " + shards.string() + " holds shards of different splits (" +
                                          std::to_string(count) + " and " + std::to_string(m) + ")");
    count = m;
  }
  return count;
}

void finishSweep(const SweepSpec& spec, const std::string& folder, std::uint64_t shards) {
  require(shards >= 1, "sweep: " + folder + " holds no shards to merge");
  std::string missing;
  for (std::uint64_t k = 0; k < shards; ++k)
    if (!fs::exists(shardStem(folder, k, shards) + ".csv"))
      missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  require(missing.empty(), "sweep: shards not finished in " + folder + ": " + missing + " (of " +
                               std::to_string(shards) + ")");
  const std::vector<std::string> names = columnNames(spec);
  std::string header;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) header += ',';
    appendCsvText(header, names[i]);
  }
  header += '\n';
  const std::string rowsPath = (fs::path(folder) / "rows.csv").string();
  writeFileAtomically(rowsPath, [&](std::ostream& out) {
    out << header;
    for (std::uint64_t k = 0; k < shards; ++k) {
      std::ifstream in(shardStem(folder, k, shards) + ".csv", std::ios::binary);
      out << in.rdbuf();
    }
  });

  // One pass over rows.csv: check it is every (draw, controller) in order, and split its numeric columns.
  const auto controllers = static_cast<std::uint64_t>(spec.controllerCount());
  const std::uint64_t expectedRows = spec.drawCount() * controllers;
  ColumnStore store(fs::path(folder) / ".columns", names.size() - 1);
  std::vector<std::string> labels(controllers);
  const std::size_t statusColumn = kFixedColumnsBeforeFactors + spec.factors.size();
  std::uint64_t rows = 0;
  {
    std::ifstream in(rowsPath, std::ios::binary);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const std::vector<std::string> fields = splitCsvRecord(line);
      require(fields.size() == names.size() && fields[0] == std::to_string(rows / controllers) &&
                  fields[1] == std::to_string(rows % controllers),
              "sweep: " + rowsPath + ": row " + std::to_string(rows + 1) + " is not draw " +
                  std::to_string(rows / controllers) + ", controller " + std::to_string(rows % controllers));
      labels[rows % controllers] = fields[2];
      for (std::size_t i = 0, column = 0; i < fields.size(); ++i) {
        if (i == 2) continue;
        double value = 0;
        if (i == statusColumn) {
          value = fields[i] == "ok" ? kOk : fields[i] == "diverged" ? kDiverged : kFailed;
        } else {
          value = std::strtod(fields[i].c_str(), nullptr);
        }
        store.append(column++, value);
      }
      ++rows;
    }
  }
  store.close();
  require(rows == expectedRows, "sweep: " + rowsPath + " has " + std::to_string(rows) + " rows, expected " +
                                    std::to_string(expectedRows));

  const std::string matPath = (fs::path(folder) / "rows.mat").string();
  const std::string matTemporary = matPath + ".tmp";
  // A fixed header text: matio's default holds the creation time, and the file must not depend on when it was written.
  mat_t* mat = matioLibrary().createVer(matTemporary.c_str(), "MATLAB 5.0 MAT-file, written by ArmLab armlab-cli sweep", MAT_FT_MAT5);
  if (!mat) throw std::runtime_error("cannot write " + matPath);
  try {
    std::vector<std::string> variableNames;
    for (std::size_t i = 0, column = 0; i < names.size(); ++i) {
      if (i == 2) continue;
      const bool isFactor = i >= kFixedColumnsBeforeFactors && i < statusColumn;
      std::string variable = matlabName(isFactor ? "factor_" + names[i] : names[i]);
      // Two long paths can share their first 63 characters: the column number keeps the names apart.
      if (std::find(variableNames.begin(), variableNames.end(), variable) != variableNames.end())
        variable = variable.substr(0, 55) + "_col" + std::to_string(i);
      std::vector<double> values = store.load(column++, rows);
      writeDoubleColumn(mat, variable, values);
      variableNames.push_back(variable);
    }
    writeCharMatrix(mat, "labels", labels);
    writeCharMatrix(mat, "status_names", {"ok", "diverged", "failed"});
    writeCharMatrix(mat, "columns", variableNames);
    writeCharMatrix(mat, "factor_paths", [&] {
      std::vector<std::string> paths;
      for (const auto& f : spec.factors) paths.push_back(f.path);
      if (paths.empty()) paths.push_back("");
      return paths;
    }());
  } catch (...) {
    matioLibrary().close(mat);
    fs::remove(matTemporary);
    throw;
  }
  if (matioLibrary().close(mat) != 0) throw std::runtime_error("cannot write " + matPath);
  fs::rename(matTemporary, matPath);

  writeSummary(spec, folder, names, labels, store, rows);
}

}  // namespace armlab::sweep
