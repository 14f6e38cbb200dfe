// armlab-cli replicate --quick end to end (issue 14): every claim has a computed verdict and a figure, every
// figure file exists and is non-empty, claims.json parses, two runs give byte-identical CSV, and docs/results.md
// states the same verdicts as claims.json.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using armlab::testing::CliResult;
using armlab::testing::runCli;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::set<std::string> kVerdicts = {"holds", "holds in part", "does not hold", "cannot be decided"};

class Replicate : public ::testing::Test {
 protected:
  // One quick replication with figures and a second without, shared by every test (each run takes seconds).
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("armlab_replicate_test_" + std::to_string(::getpid()));
    fs::create_directories(root_);
    first_ = runCli("replicate --quick --out " + (root_ / "a").string());
    second_ = runCli("replicate --quick --no-figures --out " + (root_ / "b").string());
    std::ifstream in(root_ / "a" / "claims.json");
    std::stringstream text;
    text << in.rdbuf();
    claims_ = nlohmann::json::parse(text.str(), nullptr, false);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_;
  static CliResult first_, second_;
  static nlohmann::json claims_;
};
fs::path Replicate::root_;
CliResult Replicate::first_, Replicate::second_;
nlohmann::json Replicate::claims_;

TEST_F(Replicate, RunsAndClaimsJsonParses) {
  ASSERT_EQ(first_.exitCode, 0) << first_.output;
  ASSERT_EQ(second_.exitCode, 0) << second_.output;
  ASSERT_FALSE(claims_.is_discarded()) << "claims.json does not parse";
  ASSERT_TRUE(claims_.contains("claims"));
  EXPECT_GE(claims_["claims"].size(), 10u);
}

TEST_F(Replicate, EveryClaimHasAVerdictAndAFigureThatExists) {
  ASSERT_TRUE(claims_.contains("claims")) << first_.output;
  for (const auto& claim : claims_["claims"]) {
    const std::string id = claim.value("id", "?");
    ASSERT_TRUE(claim.contains("verdict")) << id;
    EXPECT_EQ(kVerdicts.count(claim["verdict"].get<std::string>()), 1u) << id << ": " << claim["verdict"];
    EXPECT_FALSE(claim["checks"].empty()) << id << ": a verdict without any measured comparison";
    for (const auto& variant : claim["sensitivity"])
      EXPECT_EQ(kVerdicts.count(variant["verdict"].get<std::string>()), 1u) << id << ": " << variant["label"];
    ASSERT_EQ(claim["figure_files"].size(), 3u) << id;
    for (const auto& file : claim["figure_files"]) {
      const fs::path path = root_ / "a" / file.get<std::string>();
      ASSERT_TRUE(fs::exists(path)) << id << ": " << path;
      EXPECT_GT(fs::file_size(path), 0u) << path;
    }
  }
}

TEST_F(Replicate, EveryFigureTheReportShowsExistsAndIsNotEmpty) {
  const std::string report = readFile(root_ / "a" / "report.html");
  const std::regex image("<img src=\"([^\"]+)\"");
  int images = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), image); it != std::sregex_iterator(); ++it, ++images) {
    const fs::path png = root_ / "a" / (*it)[1].str();
    for (const char* format : {".png", ".svg", ".pdf"}) {
      const fs::path path = fs::path(png).replace_extension(format);
      ASSERT_TRUE(fs::exists(path)) << path;
      EXPECT_GT(fs::file_size(path), 0u) << path;
    }
  }
  EXPECT_GT(images, 10);
  ASSERT_TRUE(fs::exists(root_ / "a" / "report.pdf"));
  EXPECT_EQ(readFile(root_ / "a" / "report.pdf").rfind("%PDF", 0), 0u);
}

// The thesis-layout figures name every run whole: their legend is one strip that wraps (Qt Charts' own legend elided
// long labels, "HJI (Table 4.1, printe…"). Each figure_*.svg holds every controller label of its experiment's CSV,
// and each IK figure has one panel per joint, titled with the joint and its unit.
TEST_F(Replicate, StackedFiguresNameEveryRunWholeAndIkFiguresHaveAPanelPerJoint) {
  const auto escaped = [](std::string text) {
    std::string out;
    for (char c : text) out += c == '&' ? std::string("&amp;") : c == '<' ? std::string("&lt;") : c == '>' ? std::string("&gt;") : std::string(1, c);
    return out;
  };
  int figures = 0;
  for (const auto& entry : fs::directory_iterator(root_ / "a" / "figures")) {
    if (!entry.is_directory()) continue;
    const fs::path csv = root_ / "a" / "data" / (entry.path().filename().string() + ".csv");
    std::set<std::string> labels;
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    const bool dynamics = line.rfind("controller,joint", 0) == 0;
    while (dynamics && std::getline(in, line)) {
      // The label is the first field, quoted when it holds a comma.
      labels.insert(line[0] == '"' ? line.substr(1, line.find('"', 1) - 1) : line.substr(0, line.find(',')));
    }
    for (const auto& file : fs::directory_iterator(entry.path())) {
      const std::string name = file.path().filename().string();
      if (!dynamics || name.rfind("figure_", 0) != 0 || file.path().extension() != ".svg") continue;
      ++figures;
      // The SVG's text nodes in order, joined: a label is split where a glyph comes from a fallback font (φ).
      const std::string svg = readFile(file.path());
      std::string text;
      for (std::size_t open = svg.find('>'); open != std::string::npos; open = svg.find('>', open + 1)) {
        const std::size_t close = svg.find('<', open);
        if (close == std::string::npos) break;
        std::string node = svg.substr(open + 1, close - open - 1);
        if (node.find_first_not_of(" \n\t") != std::string::npos && node.find('\n') == std::string::npos) text += node;
      }
      for (const std::string& label : labels) EXPECT_NE(text.find(escaped(label)), std::string::npos) << name << " lacks " << label;
      EXPECT_NE(text.find("desired"), std::string::npos) << name;
    }
  }
  EXPECT_GE(figures, 12);
  const std::string rates = readFile(root_ / "a" / "figures" / "scara_singular_pass_smc" / "ik_rates.svg");
  for (const char* panel : {">theta1 rate [rad/s]<", ">theta2 rate [rad/s]<", ">d3 rate [m/s]<", ">theta4 rate [rad/s]<"})
    EXPECT_NE(rates.find(panel), std::string::npos) << panel;
  const std::string errors = readFile(root_ / "a" / "figures" / "two_link_fuzzy_vs_dls" / "ik_error.svg");
  for (const char* panel : {">e x [m]<", ">e y [m]<", ">fuzzy_pd<", ">dls<"}) EXPECT_NE(errors.find(panel), std::string::npos) << panel;
}

TEST_F(Replicate, TwoRunsGiveByteIdenticalCsv) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(root_ / "a" / "data")) {
    if (entry.path().extension() != ".csv") continue;
    const fs::path other = root_ / "b" / "data" / entry.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(readFile(entry.path()) == readFile(other)) << entry.path().filename() << " differs between two runs";
    ++compared;
  }
  EXPECT_GE(compared, 8 + 6 + 3);  // dynamics, IK, sweeps
  // claims.json too, but for the figure files that --no-figures does not list.
  nlohmann::json second = nlohmann::json::parse(readFile(root_ / "b" / "claims.json"), nullptr, false);
  ASSERT_FALSE(second.is_discarded());
  nlohmann::json first = claims_;
  for (nlohmann::json* document : {&first, &second})
    for (auto& claim : (*document)["claims"]) claim.erase("figure_files");
  EXPECT_EQ(first.dump(), second.dump());
}

// docs/results.md carries a verdict table, "| `id` | section | verdict |", that must state what claims.json computes.
TEST_F(Replicate, ResultsMdAgreesWithClaimsJson) {
  ASSERT_TRUE(claims_.contains("claims"));
  const std::string results = readFile(ARMLAB_RESULTS_MD_PATH);
  std::map<std::string, std::string> stated;
  const std::regex row("\\| `(c[0-9a-z_]+)` \\|[^|\\n]*\\| \\*\\*([a-z ]+)\\*\\* \\|");
  for (auto it = std::sregex_iterator(results.begin(), results.end(), row); it != std::sregex_iterator(); ++it)
    stated[(*it)[1].str()] = (*it)[2].str();
  for (const auto& claim : claims_["claims"]) {
    const std::string id = claim["id"];
    ASSERT_EQ(stated.count(id), 1u) << "docs/results.md has no verdict row for " << id;
    EXPECT_EQ(stated[id], claim["verdict"].get<std::string>()) << id << ": docs/results.md and claims.json disagree";
  }
  EXPECT_EQ(stated.size(), claims_["claims"].size()) << "docs/results.md names a claim that claims.json does not have";
}

}  // namespace
