// The bad-input corpus (issue 17): every class of hostile input to armlab-cli (and the workbench's options), each
// case asserting the exit code, that the message names the key or option, that the message stays short, and that
// no file in the working folder was created or changed.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exitCode;
  std::string output;  // stdout and stderr
};

Outcome runShell(const std::string& command) {
  // The group takes stderr to the pipe while a case may send its own stdout elsewhere (> /dev/full).
  FILE* pipe = popen(("(cd " + command + ") 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

/// Every regular file below `folder` with its content: compared before and after a command.
std::map<std::string, std::string> snapshot(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = fs::relative(entry.path(), folder).string();
    if (entry.is_directory()) {
      files[name + "/"] = "";
      continue;
    }
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    files[name] = text.str();
  }
  return files;
}

struct BadInputCase {
  const char* name;
  std::map<std::string, std::string> files;  // created in the case's folder before the command
  std::string command;                       // run in that folder; "CLI" is replaced by the armlab-cli path
  int exitCode;
  std::vector<std::string> messageNames;     // each must appear in the output
};

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, FailsWithItsExitCodeAShortMessageNamingTheCauseAndNoOutputChanged) {
  const BadInputCase& c = GetParam();
  if (c.command.find("GUI") != std::string::npos && std::string(ARMLAB_GUI_PATH).empty())
    GTEST_SKIP() << "the workbench is not built (ARMLAB_BUILD_GUI=OFF)";
  const fs::path folder = fs::temp_directory_path() / ("armlab_bad_input_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(folder);
  fs::create_directories(folder / "a_folder");
  // An output that exists before: a failed command must leave it exactly as it was.
  std::ofstream(folder / "existing.csv") << "old content\n";
  std::ofstream(folder / "existing.png") << "old image\n";
  for (const auto& [name, text] : c.files) {
    fs::create_directories((folder / name).parent_path());
    std::ofstream(folder / name) << text;
  }
  const auto before = snapshot(folder);

  std::string command = replaceAll(c.command, "CLI", ARMLAB_CLI_PATH);
  command = replaceAll(command, "GUI", ARMLAB_GUI_PATH);
  const Outcome outcome = runShell(folder.string() + " && " + command);

  EXPECT_EQ(outcome.exitCode, c.exitCode) << c.command << "\n" << outcome.output;
  for (const std::string& name : c.messageNames)
    EXPECT_NE(outcome.output.find(name), std::string::npos) << "message does not name " << name << ":\n" << outcome.output;
  EXPECT_LT(outcome.output.size(), 1200u) << "message too long: " << outcome.output.substr(0, 300);
  EXPECT_EQ(snapshot(folder), before) << "a file was created or changed by: " << c.command;
  fs::remove_all(folder);
}

const std::string kBigName(5'000'000, 'x');

INSTANTIATE_TEST_SUITE_P(
    Corpus, BadInput,
    ::testing::Values(
        // JSON errors mapped to their key: overflow, duplicate keys, syntax.
        BadInputCase{"number_overflow", {{"s.json", R"({"simulation": {"duration": 1e999}})"}},
                     "CLI run s.json --csv out.csv", 2, {"simulation.duration", "overflow"}},
        BadInputCase{"duplicate_key", {{"s.json", R"({"seed": 1, "robot": {"gravity": true, "gravity": false}})"}},
                     "CLI run s.json --csv out.csv", 2, {"duplicate key", "robot.gravity"}},
        BadInputCase{"syntax_in_array", {{"s.json", R"({"controllers": [{"kind": "ctc"}, {"kind": ]})"}},
                     "CLI run s.json", 2, {"malformed JSON", "controllers[1].kind"}},
        // Steps and durations that pass "> 0" but cannot run.
        BadInputCase{"denormal_step", {{"s.json", R"({"simulation": {"step": 5e-324}})"}}, "CLI run s.json", 2,
                     {"simulation.step"}},
        BadInputCase{"step_longer_than_duration", {{"s.json", R"({"simulation": {"step": 0.5, "duration": 0.1}})"}},
                     "CLI run s.json", 2, {"simulation.step", "simulation.duration"}},
        BadInputCase{"record_every_fraction", {{"s.json", R"({"simulation": {"record_every": 2.5}})"}},
                     "CLI run s.json", 2, {"simulation.record_every"}},
        // State estimators (issue 15): a bad setting, and an observer that would be unstable at the control period.
        BadInputCase{"estimator_negative_noise", {{"s.json", R"({"estimator": {"kind": "kalman", "measurement_std": -1}})"}},
                     "CLI run s.json --csv out.csv", 2, {"estimator.measurement_std"}},
        BadInputCase{"estimator_unstable_observer",
                     {{"s.json", R"({"estimator": {"kind": "high_gain", "epsilon": 0.0001}})"}},
                     "CLI run s.json --csv out.csv", 2, {"estimator.epsilon", "unstable"}},
        // Inputs without bounds.
        BadInputCase{"recording_too_large", {{"s.json", R"({"simulation": {"duration": 1000000}})"}},
                     "CLI run s.json --csv out.csv", 2, {"simulation.record_every"}},
        BadInputCase{"scenario_is_a_folder", {}, "CLI run a_folder", 2, {"a_folder", "is a folder"}},
        BadInputCase{"scenario_is_dev_zero", {}, "CLI run /dev/zero", 2, {"/dev/zero", "MiB"}},
        BadInputCase{"huge_controller_name", {}, "CLI compare --preset default --controllers " + kBigName.substr(0, 100000), 2,
                     {"unknown controller", "bytes"}},
        BadInputCase{"huge_key_in_scenario", {{"s.json", "{\"" + kBigName + "\": 1}"}}, "CLI run s.json", 2,
                     {"unknown key", "bytes"}},
        // Options checked for type, range and finiteness before any work.
        BadInputCase{"empty_csv_path", {}, "CLI run --preset default --csv ''", 2, {"--csv"}},
        BadInputCase{"controllers_only_commas", {}, "CLI compare --preset default --controllers , --csv out.csv", 2,
                     {"--controllers"}},
        BadInputCase{"controllers_empty_entry", {}, "CLI compare --preset default --controllers ctc,,pid", 2,
                     {"--controllers"}},
        BadInputCase{"ik_negative_gain", {}, "CLI ik --model planar_2link --trajectory point --point 1,1 --method dls --gain -5 --csv out.csv",
                     2, {"--gain"}},
        BadInputCase{"ik_iterations_nan", {}, "CLI ik --model planar_2link --target 1,1,0 --max-iterations nan", 2,
                     {"--max-iterations"}},
        // IK scenario files (issue 15): strict keys, ranges named by key path, the scenario reader's file checks.
        BadInputCase{"ik_scenario_unknown_key", {{"ik.json", R"({"model": "scara", "damping": {"lamda": 0.1}})"}},
                     "CLI ik --scenario ik.json --csv out.csv", 2, {"damping.lamda"}},
        BadInputCase{"ik_scenario_footprint_too_wide",
                     {{"ik.json", R"({"model": "planar_2link", "method": "fuzzy_pd_t2", "fuzzy": {"footprint": 0.3}})"}},
                     "CLI ik --scenario ik.json", 2, {"fuzzy.footprint"}},
        BadInputCase{"ik_scenario_is_dev_zero", {}, "CLI ik --scenario /dev/zero", 2, {"/dev/zero", "MiB"}},
        // Issue 14 item 4: the new constants, refused by key path or flag.
        BadInputCase{"ik_scenario_smc_beta_zero",
                     {{"ik.json", R"({"model": "scara", "trajectory": {"kind": "scara_3_49"}, "smc": {"beta": 0}})"}},
                     "CLI ik --scenario ik.json", 2, {"smc.beta"}},
        BadInputCase{"ik_full_steps_with_lm", {}, "CLI ik --model planar_2link --target 1,1,0 --solver lm --full-steps", 2,
                     {"--full-steps", "lm"}},
        BadInputCase{"rbf_nodes_not_whole",
                     {{"s.json", R"({"controller": {"kind": "rbf_ctc", "parameters": {"nodes": 7.5}}})"}},
                     "CLI run s.json", 2, {"nodes", "whole number"}},
        BadInputCase{"rbf_centres_not_increasing",
                     {{"s.json", R"({"controller": {"kind": "rbf_ctc", "parameters": {"centres": [0, 1, 0.5]}}})"}},
                     "CLI run s.json", 2, {"parameters.centres", "strictly increasing"}},
        BadInputCase{"rbf_centres_and_nodes",
                     {{"s.json", R"({"controller": {"kind": "hji_nn", "parameters": {"centres": [-1, 0, 1], "nodes": 5}}})"}},
                     "CLI run s.json", 2, {"'nodes' or 'centres'"}},
        BadInputCase{"centres_on_a_controller_without_them",
                     {{"s.json", R"({"controller": {"kind": "ctc", "parameters": {"centres": [-1, 0, 1]}}})"}},
                     "CLI run s.json", 2, {"unknown parameter", "centres"}},
        BadInputCase{"lmi_huge_gains", {}, "CLI lmi analyze --kp 1e300 --kv 1e300", 2, {"--kp"}},
        BadInputCase{"lmi_dof_huge", {}, "CLI lmi synthesize --dof 1e10", 2, {"--dof"}},
        BadInputCase{"lmi_unknown_mode_one_line", {}, "CLI lmi nosuch", 2, {"nosuch", "--help"}},
        // replicate checks its options, and that --out can be a folder, before any experiment runs.
        BadInputCase{"replicate_without_out", {}, "CLI replicate --quick", 2, {"--out"}},
        BadInputCase{"replicate_draws_zero", {}, "CLI replicate --out rep --draws 0", 2, {"--draws"}},
        BadInputCase{"replicate_unknown_option", {}, "CLI replicate --out rep --fast", 2, {"--fast"}},
        BadInputCase{"replicate_out_is_a_file", {{"taken", "x"}}, "CLI replicate --quick --out taken", 4, {"taken"}},
        // tune (issue 15): the spec is checked, against the controller's parameter metadata, before any run.
        BadInputCase{"tune_range_outside_metadata",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": -5, "max": 100}]})"}},
                     "CLI tune t.json --save-scenario out.json --csv out.csv", 2, {"parameters[0] (kp)", "metadata range"}},
        BadInputCase{"tune_negative_weight",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}], "cost": {"rms_torque_weight": -0.1}})"}},
                     "CLI tune t.json --save-scenario out.json --csv out.csv", 2, {"cost.rms_torque_weight", ">= 0"}},
        BadInputCase{"tune_weight_overflow",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}], "cost": {"chattering_weight": 1e999}})"}},
                     "CLI tune t.json --save-scenario out.json --csv out.csv", 2, {"overflow"}},
        BadInputCase{"tune_unknown_parameter",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": "ctc", "parameters": [{"name": "ki"}]})"}},
                     "CLI tune t.json --save-scenario out.json --csv out.csv", 2, {"ki", "kp1"}},
        BadInputCase{"tune_unknown_algorithm",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}], "optimiser": {"algorithm": "GD_STOGO"}})"}},
                     "CLI tune t.json --save-scenario out.json --csv out.csv", 2, {"optimiser.algorithm", "GD_STOGO"}},
        BadInputCase{"tune_evaluations_negative",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}], "optimiser": {"evaluations": -3}})"}},
                     "CLI tune t.json --save-scenario out.json --csv out.csv", 2, {"optimiser.evaluations"}},
        BadInputCase{"tune_quantile_out_of_range",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}], "robust": {"factors": [], "design": {"samples": 2}, "statistic": "quantile", "quantile": -0.5}})"}},
                     "CLI tune t.json --save-scenario out.json --csv out.csv", 2, {"robust.quantile"}},
        BadInputCase{"tune_threads_nan", {{"t.json", "{}"}}, "CLI tune t.json --save-scenario out.json --csv out.csv --threads nan", 2,
                     {"--threads"}},
        BadInputCase{"tune_without_csv", {{"t.json", "{}"}}, "CLI tune t.json --save-scenario out.json", 2, {"--csv"}},
        BadInputCase{"tune_output_folder_missing",
                     {{"t.json", R"({"base": {"preset": "default"}, "controller": 0, "parameters": [{"name": "kp", "min": 1, "max": 100}]})"}},
                     "CLI tune t.json --save-scenario no/such/out.json --csv out.csv", 4, {"no/such"}},
        BadInputCase{"render_width_huge", {}, "CLI render default --at 1 --png existing.png --width 1e10", 2,
                     {"--width"}},
        BadInputCase{"render_width_nan", {}, "CLI render default --at 1 --png existing.png --width nan", 2,
                     {"--width"}},
        // muparser 2.3.3 folds constant && / || through an int cast: refused, naming the expression.
        BadInputCase{"expression_logical_and",
                     {{"s.json", R"({"trajectory": {"kind": "expression", "expressions": ["0.5&&1", "0"]}})"}},
                     "CLI run s.json", 2, {"&&", "0.5&&1"}},
        BadInputCase{"expression_logical_or_ub",
                     {{"s.json", R"j({"perturbations": {"disturbance": {"kind": "expression", "expressions": ["1||acos(2)", "0"]}}})j"}},
                     "CLI run s.json", 2, {"||"}},
        // Outputs that cannot be written: exit 4, the old file untouched, no temporary left behind.
        BadInputCase{"render_png_is_a_folder", {}, "CLI render default --at 0.1 --png a_folder", 4, {"a_folder", "folder"}},
        BadInputCase{"json_to_full_device", {}, "CLI run --preset default --json > /dev/full", 4, {"standard output"}},
        BadInputCase{"table_to_full_device", {}, "CLI presets > /dev/full", 4, {"standard output"}},
        BadInputCase{"csv_over_file_size_limit", {}, "ulimit -f 8 && CLI run --preset default --csv existing.csv", 4,
                     {"existing.csv"}},
        BadInputCase{"render_over_file_size_limit", {}, "ulimit -f 1 && CLI render default --at 0.1 --png existing.png",
                     4, {"existing.png"}},
        BadInputCase{"second_csv_unwritable_writes_none", {{"out-pid.csv/keep", "x"}},
                     "CLI compare --preset default --controllers ctc,pid --csv out.csv", 4, {"out-pid.csv"}},
        BadInputCase{"output_folder_missing", {}, "CLI run --preset default --save-scenario no/such/s.json", 4,
                     {"no/such"}},
        // The workbench's options, checked before a window opens.
        BadInputCase{"gui_bench_negative", {}, "QT_QPA_PLATFORM=offscreen timeout 20 GUI --bench -1", 2, {"--bench"}},
        BadInputCase{"gui_bench_nan", {}, "QT_QPA_PLATFORM=offscreen timeout 20 GUI --bench nan", 2, {"--bench"}},
        BadInputCase{"gui_unknown_ik_experiment", {}, "QT_QPA_PLATFORM=offscreen timeout 20 GUI --ik nosuch", 2,
                     {"--ik", "nosuch"}}),
    [](const ::testing::TestParamInfo<BadInputCase>& info) { return std::string(info.param.name); });

}  // namespace
