#include "cli_options.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "armlab/util/error.hpp"

namespace armlab::cli {

namespace {
std::string rangeText(double minimum, double maximum) {
  std::ostringstream out;
  out << "[" << minimum << ", " << maximum << "]";
  return out.str();
}

std::vector<std::string> splitComma(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.emplace_back();  // "a," has an empty last entry
  return parts;
}
}  // namespace

double parseNumber(const std::string& text, const std::string& option, double minimum, double maximum) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  require(!text.empty() && error != std::errc::invalid_argument && end == last,
          "option " + option + ": " + quoteInput(text) + " is not a number");
  require(error != std::errc::result_out_of_range && std::isfinite(value),
          "option " + option + ": " + quoteInput(text) + " is not a finite number");
  require(value >= minimum && value <= maximum,
          "option " + option + ": " + quoteInput(text) + " is outside the allowed range " + rangeText(minimum, maximum));
  return value;
}

long long parseInteger(const std::string& text, const std::string& option, long long minimum, long long maximum) {
  const double value = parseNumber(text, option, static_cast<double>(minimum), static_cast<double>(maximum));
  require(value == std::floor(value), "option " + option + ": " + quoteInput(text) + " is not a whole number");
  return static_cast<long long>(value);
}

std::vector<double> parseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> values;
  for (const std::string& part : splitComma(text)) values.push_back(parseNumber(part, option));
  require(!values.empty(), "option " + option + " needs comma-separated numbers");
  return values;
}

std::vector<std::string> parseNameList(const std::string& text, const std::string& option) {
  const std::vector<std::string> names = splitComma(text);
  require(!names.empty(), "option " + option + " needs at least one name");
  for (const std::string& name : names)
    require(!name.empty(), "option " + option + ": " + quoteInput(text) + " has an empty entry");
  return names;
}

std::string parsePath(const std::string& text, const std::string& option) {
  require(!text.empty(), "option " + option + " needs a file name (got an empty one)");
  return text;
}

}  // namespace armlab::cli
