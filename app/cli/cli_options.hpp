#pragma once
// Checked parsing of command-line values, shared by every subcommand: each value is checked for type, range and
// finiteness before any work starts, and an error names the option and quotes (at most 80 characters of) the value.
#include <string>
#include <vector>

namespace armlab::cli {

/// A finite number in [minimum, maximum]; "1e999", "nan", "3x" and "" are refused naming `option`.
double parseNumber(const std::string& text, const std::string& option, double minimum = -1e300,
                   double maximum = 1e300);
/// A whole number in [minimum, maximum] (no cast of 1e10 or NaN to int).
long long parseInteger(const std::string& text, const std::string& option, long long minimum, long long maximum);
/// Comma-separated finite numbers, at least one, none empty.
std::vector<double> parseNumberList(const std::string& text, const std::string& option);
/// Comma-separated names, at least one, none empty ("," and "ctc,," are refused).
std::vector<std::string> parseNameList(const std::string& text, const std::string& option);
/// A file path: refused when empty (`--csv ''` is an error, not "no CSV").
std::string parsePath(const std::string& text, const std::string& option);

/// Parse and check a command's arguments without running it (the fuzz targets in fuzz/ call these): throws
/// InputError exactly where the command would.
void checkIkArguments(const std::vector<std::string>& args);
void checkLmiArguments(const std::vector<std::string>& args);

}  // namespace armlab::cli
