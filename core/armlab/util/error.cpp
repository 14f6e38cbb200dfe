#include "armlab/util/error.hpp"

namespace armlab {

namespace {
// Cuts `text` to at most `limit` bytes without splitting a UTF-8 sequence (continuation bytes are 10xxxxxx).
std::size_t utf8Boundary(std::string_view text, std::size_t limit) {
  if (text.size() <= limit) return text.size();
  std::size_t cut = limit;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return cut;
}
}  // namespace

std::string quoteInput(std::string_view text, std::size_t limit) {
  const std::size_t cut = utf8Boundary(text, limit);
  std::string out = "\"";
  for (std::size_t i = 0; i < cut; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7F) ? '?' : static_cast<char>(c);
  }
  out += '"';
  if (cut < text.size()) out += "… (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string boundedMessage(std::string_view message, std::size_t limit) {
  const std::size_t cut = utf8Boundary(message, limit);
  std::string out(message.substr(0, cut));
  if (cut < message.size()) out += "… (message cut at " + std::to_string(limit) + " bytes)";
  return out;
}

}  // namespace armlab
