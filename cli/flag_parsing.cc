#include "avoidlab/cli/flag_parsing.h"

#include <fmt/format.h>

#include <charconv>
#include <system_error>

namespace avoidlab {
namespace {

constexpr std::size_t kQuotedMax = 120;  // longer texts are cut in messages
constexpr std::size_t kQuotedCut = 100;

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// "-?(0|[1-9][0-9]*)": the decimal integers, each with one spelling.
bool IsDecimalInteger(std::string_view text) {
  const std::string_view digits =
      !text.empty() && text.front() == '-' ? text.substr(1) : text;
  if (digits.empty()) return false;
  for (char c : digits) {
    if (!IsDigit(c)) return false;
  }
  return digits.size() == 1 || digits.front() != '0';
}

}  // namespace

std::string QuoteFlagText(std::string_view text) {
  if (text.size() <= kQuotedMax) return fmt::format("'{}'", text);
  std::size_t cut = kQuotedCut;
  // Do not split a UTF-8 sequence: back up over continuation bytes.
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) {
    --cut;
  }
  return fmt::format("'{}...' ({} bytes)", text.substr(0, cut), text.size());
}

Status ParseIntegerFlag(std::string_view flag, std::string_view text,
                        long long lo, long long hi, std::string_view key,
                        long long& value) {
  const std::string range = fmt::format("[{}, {}]", lo, hi);
  const std::string for_key =
      key.empty() ? std::string() : fmt::format(" ({})", key);
  if (text.empty()) {
    return Status::Error(
        fmt::format("{} '': empty value; expected a decimal integer in {}{}",
                    flag, range, for_key));
  }
  const std::string quoted = QuoteFlagText(text);
  if (!IsDecimalInteger(text)) {
    return Status::Error(
        fmt::format("{} {}: not a decimal integer (digits 0-9, optionally "
                    "after '-', no leading zeros); expected a decimal "
                    "integer in {}{}",
                    flag, quoted, range, for_key));
  }
  long long x = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x);
  const bool in_range = ec == std::errc() && ptr == end && x >= lo && x <= hi;
  if (!in_range) {
    // The text, not a converted or clamped number, is the value reported
    // (a text too long to repeat is only in the quote).
    const std::string shown =
        text.size() <= kQuotedMax ? fmt::format("value {}", text) : "value";
    return Status::Error(fmt::format(
        "{} {}: {}{} is out of range; allowed range {}", flag, quoted,
        key.empty() ? "" : fmt::format("{}: ", key), shown, range));
  }
  value = x;
  return Status::Ok();
}

Status RequireNonEmptyFlag(std::string_view flag, std::string_view text,
                           std::string_view expected) {
  if (!text.empty()) return Status::Ok();
  return Status::Error(
      fmt::format("{} '': empty value; expected {}", flag, expected));
}

}  // namespace avoidlab
