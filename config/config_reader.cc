#include "avoidlab/config/config_io.h"

// The reading half of config/config_io.h: a TOML document, a file under
// the input limits, or one --set assignment, onto a Config through its
// field declarations.

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <optional>
#include <set>
#include <system_error>
#include <utility>

#include "avoidlab/config/toml_text.h"
#include "avoidlab/config/toml_type_name.h"

namespace avoidlab {
namespace {

// Reads the described fields from a TOML table; records every known key so
// the rest of the table can be checked for unknown keys afterwards.
class TomlReadVisitor final : public FieldVisitor {
 public:
  // `with_lines`: messages are "SOURCE:LINE: ..." (a file) rather than
  // "SOURCE: ..." (a one-line --set).
  TomlReadVisitor(const toml::table& root, std::string_view source,
                  bool with_lines)
      : current_(&root), source_(source), with_lines_(with_lines) {}

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    known_.insert(JoinKey(path_, name));
    const toml::node* node = current_ ? current_->get(name) : nullptr;
    if (node && !node->is_table()) {
      Fail(*node, fmt::format("{}: expected a table, got {}",
                              JoinKey(path_, name), TomlTypeName(*node)));
      return;
    }
    const toml::table* saved = current_;
    current_ = node ? node->as_table() : nullptr;
    path_.emplace_back(name);
    fields(*this);
    path_.pop_back();
    current_ = saved;
  }

  void Real(const RealField& field, double& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    double x;
    if (auto i = node->as_integer()) {
      x = static_cast<double>(i->get());
    } else if (auto f = node->as_floating_point()) {
      x = f->get();
    } else {
      Fail(*node, fmt::format("{}: expected a number, got {}; allowed "
                              "range {}",
                              Key(field.name), TomlTypeName(*node),
                              field.range.ToString()));
      return;
    }
    if (std::isnan(x)) {
      Fail(*node, fmt::format("{}: value is NaN; allowed range {}",
                              Key(field.name), field.range.ToString()));
    } else if (!field.range.Contains(x)) {
      Fail(*node,
           fmt::format("{}: value {} is out of range; allowed range {}",
                       Key(field.name), FormatReal(x), field.range.ToString()));
    } else {
      value = x;
    }
  }

  void Integer(const IntegerField& field, long long& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto i = node->as_integer();
    if (!i) {
      Fail(*node, fmt::format("{}: expected an integer, got {}; allowed range "
                              "[{}, {}]",
                              Key(field.name), TomlTypeName(*node), field.lo,
                              field.hi));
      return;
    }
    const long long x = i->get();
    if (x < field.lo || x > field.hi) {
      Fail(*node, fmt::format("{}: value {} is out of range; allowed range "
                              "[{}, {}]",
                              Key(field.name), x, field.lo, field.hi));
      return;
    }
    value = x;
  }

  void Boolean(const BooleanField& field, bool& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto b = node->as_boolean();
    if (!b) {
      Fail(*node, fmt::format("{}: expected true or false, got {}",
                              Key(field.name), TomlTypeName(*node)));
      return;
    }
    value = b->get();
  }

  void Choice(const ChoiceField& field, int& index) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto s = node->as_string();
    if (!s) {
      Fail(*node, fmt::format("{}: expected a string, got {}; allowed: {}",
                              Key(field.name), TomlTypeName(*node),
                              JoinChoices(field.choices)));
      return;
    }
    for (std::size_t i = 0; i < field.choices.size(); ++i) {
      if (field.choices[i] == s->get()) {
        index = static_cast<int>(i);
        return;
      }
    }
    Fail(*node,
         fmt::format("{}: \"{}\" is not allowed; allowed: {}", Key(field.name),
                     s->get(), JoinChoices(field.choices)));
  }

  void Text(const TextField& field, std::string& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto s = node->as_string();
    if (!s) {
      Fail(*node, fmt::format("{}: expected a string, got {}", Key(field.name),
                              TomlTypeName(*node)));
      return;
    }
    value = s->get();
  }

  void TextList(const TextListField& field,
                std::vector<std::string>& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto array = node->as_array();
    if (!array) {
      Fail(*node, fmt::format("{}: expected an array of strings, got {}",
                              Key(field.name), TomlTypeName(*node)));
      return;
    }
    std::vector<std::string> items;
    for (const toml::node& item : *array) {
      auto s = item.as_string();
      if (!s) {
        Fail(item, fmt::format("{}: expected an array of strings, got an "
                               "element that is {}",
                               Key(field.name), TomlTypeName(item)));
        return;
      }
      items.push_back(s->get());
    }
    value = std::move(items);
  }

  void IntegerList(const IntegerListField& field,
                   std::vector<long long>& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto array = node->as_array();
    auto refuse = [&](const toml::node& where, const std::string& got) {
      Fail(where,
           fmt::format("{}: expected an array of integers in [{}, {}], got {}",
                       Key(field.name), field.lo, field.hi, got));
    };
    if (!array) {
      refuse(*node, std::string(TomlTypeName(*node)));
      return;
    }
    std::vector<long long> items;
    for (const toml::node& item : *array) {
      auto i = item.as_integer();
      if (!i) {
        refuse(item, "an element that is " + std::string(TomlTypeName(item)));
        return;
      }
      if (i->get() < field.lo || i->get() > field.hi) {
        refuse(item, fmt::format("the element {}", i->get()));
        return;
      }
      items.push_back(i->get());
    }
    value = std::move(items);
  }

  void RealList(const RealListField& field,
                std::vector<double>& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto array = node->as_array();
    auto refuse = [&](const toml::node& where, const std::string& got) {
      Fail(where, fmt::format("{}: expected an array of numbers in {}, got {}",
                              Key(field.name), field.range.ToString(), got));
    };
    if (!array) {
      refuse(*node, std::string(TomlTypeName(*node)));
      return;
    }
    std::vector<double> items;
    for (const toml::node& item : *array) {
      double x;
      if (auto i = item.as_integer()) {
        x = static_cast<double>(i->get());
      } else if (auto f = item.as_floating_point()) {
        x = f->get();
      } else {
        refuse(item, "an element that is " + std::string(TomlTypeName(item)));
        return;
      }
      if (std::isnan(x) || !field.range.Contains(x)) {
        refuse(item, "the element " + FormatReal(x));
        return;
      }
      items.push_back(x);
    }
    value = std::move(items);
  }

  // [<section>.bounds] <key.path> = { lo = .., hi = .., scale = ".." }: the
  // nested tables down to a record of lo / hi / scale name the key path.
  void BoundsTable(const BoundsTableField& field,
                   BoundsOverrides& value) override {
    const toml::node* node = Find(field.name);
    opaque_.insert(Key(field.name));
    if (!node) return;
    if (!node->is_table()) {
      Fail(*node, fmt::format("{}: expected a table of key paths, got {}",
                              Key(field.name), TomlTypeName(*node)));
      return;
    }
    BoundsOverrides merged = value;
    ReadBounds(*node->as_table(), Key(field.name), "", merged);
    if (error_.ok()) value = std::move(merged);
  }

  // <name> = { "key.path" = value, ... }, or the same as a [table]: the
  // settings in the order written. toml++ keeps a table's keys sorted, so
  // they are put back in the order of their source positions.
  void SettingsTable(const SettingsTableField& field,
                     Settings& value) override {
    const toml::node* node = Find(field.name);
    opaque_.insert(Key(field.name));
    if (!node) return;
    const toml::table* table = node->as_table();
    if (!table) {
      Fail(*node, fmt::format("{}: expected a table of \"key.path\" = value, "
                              "got {}",
                              Key(field.name), TomlTypeName(*node)));
      return;
    }
    std::vector<std::pair<const toml::key*, const toml::node*>> entries;
    for (auto&& [k, item] : *table) entries.emplace_back(&k, &item);
    std::stable_sort(
        entries.begin(), entries.end(), [](const auto& a, const auto& b) {
          const auto& pa = a.first->source().begin;
          const auto& pb = b.first->source().begin;
          return std::pair(pa.line, pa.column) < std::pair(pb.line, pb.column);
        });
    Settings settings;
    for (const auto& [k, item] : entries) {
      const std::optional<std::string> text = TomlScalarText(*item);
      if (!text) {
        Fail(*item,
             fmt::format("{}.{}: expected a string, number or boolean, "
                         "got {} (quote a dotted key: \"a.b\" = value; "
                         "put arrays and tables in an overlay)",
                         Key(field.name), k->str(), TomlTypeName(*item)));
        return;
      }
      settings.push_back({std::string(k->str()), *text});
    }
    value = std::move(settings);
  }

  // [[<name>]] tables (or an array of inline tables): the list written
  // replaces the list, each element read onto a default one.
  void TableList(const TableListField& field, TableListAccess& list) override {
    const toml::node* node = Find(field.name);
    lists_.insert(Key(field.name));
    if (!node) return;
    const toml::array* array = node->as_array();
    if (!array) {
      Fail(*node,
           fmt::format("{}: expected an array of tables ([[{}]]), got {}",
                       Key(field.name), Key(field.name), TomlTypeName(*node)));
      return;
    }
    list.Resize(0);
    list.Resize(array->size());
    const toml::table* saved = current_;
    for (std::size_t i = 0; i < array->size() && error_.ok(); ++i) {
      const toml::node& item = *array->get(i);
      const std::string element = ListElementName(field.name, i);
      if (!item.is_table()) {
        Fail(item, fmt::format("{}: expected a table, got {}",
                               JoinKey(path_, element), TomlTypeName(item)));
        break;
      }
      current_ = item.as_table();
      path_.push_back(element);
      list.DescribeElement(i, *this);
      path_.pop_back();
    }
    current_ = saved;
  }

  // After the walk: the first key of the document that no field claims.
  void CheckUnknownKeys(const toml::table& table, const std::string& prefix) {
    for (auto&& [k, node] : table) {
      if (!error_.ok()) return;
      const std::string key = prefix + std::string(k.str());
      if (!known_.contains(key)) {
        Fail(node, fmt::format("unknown key '{}'", key));
        return;
      }
      if (opaque_.contains(key)) continue;
      if (auto sub = node.as_table()) CheckUnknownKeys(*sub, key + ".");
      const toml::array* array = node.as_array();
      if (!array || !lists_.contains(key)) continue;
      for (std::size_t i = 0; i < array->size(); ++i) {
        if (auto element = array->get(i)->as_table()) {
          CheckUnknownKeys(*element, ListElementName(key, i) + ".");
        }
      }
    }
  }

  const Status& error() const { return error_; }

 private:
  const toml::node* Find(std::string_view name) {
    known_.insert(Key(name));
    if (!error_.ok() || !current_) return nullptr;
    return current_->get(name);
  }
  std::string Key(std::string_view name) const { return JoinKey(path_, name); }
  void Fail(const toml::node& node, std::string message) {
    if (!error_.ok()) return;
    const auto line = node.source().begin.line;
    error_ =
        Status::Error(with_lines_ && line > 0
                          ? fmt::format("{}:{}: {}", source_, line, message)
                          : fmt::format("{}: {}", source_, message));
  }

  void ReadBounds(const toml::table& table, const std::string& field_key,
                  const std::string& prefix, BoundsOverrides& out) {
    static constexpr std::array<std::string_view, 3> kRecordKeys = {"lo", "hi",
                                                                    "scale"};
    const bool record =
        table.contains("lo") || table.contains("hi") || table.contains("scale");
    if (!record) {
      if (table.empty() && !prefix.empty()) {
        Fail(table, fmt::format("{}.{}: empty table; expected lo, hi or scale",
                                field_key, prefix));
      }
      for (auto&& [k, node] : table) {
        if (!error_.ok()) return;
        const std::string key = prefix.empty()
                                    ? std::string(k.str())
                                    : prefix + "." + std::string(k.str());
        if (!node.is_table()) {
          Fail(node, fmt::format("{}.{}: expected lo, hi or scale (or the "
                                 "table of a longer key path), got {}",
                                 field_key, key, TomlTypeName(node)));
          return;
        }
        ReadBounds(*node.as_table(), field_key, key, out);
      }
      return;
    }
    BoundsOverride& entry = out[prefix];
    for (auto&& [k, node] : table) {
      if (!error_.ok()) return;
      const std::string at =
          fmt::format("{}.{}.{}", field_key, prefix, k.str());
      if (std::find(kRecordKeys.begin(), kRecordKeys.end(), k.str()) ==
          kRecordKeys.end()) {
        Fail(node,
             fmt::format("unknown key '{}' (expected lo, hi, scale)", at));
        return;
      }
      if (k.str() == "scale") {
        auto s = node.as_string();
        const std::string text = s ? s->get() : std::string();
        if (text == "linear") {
          entry.scale = SearchScale::kLinear;
        } else if (text == "log") {
          entry.scale = SearchScale::kLog;
        } else {
          Fail(node, fmt::format("{}: expected \"linear\" or \"log\"", at));
        }
        continue;
      }
      double x;
      if (auto i = node.as_integer()) {
        x = static_cast<double>(i->get());
      } else if (auto f = node.as_floating_point()) {
        x = f->get();
      } else {
        Fail(node, fmt::format("{}: expected a number, got {}", at,
                               TomlTypeName(node)));
        return;
      }
      if (std::isnan(x)) {
        Fail(node, fmt::format("{}: value is NaN", at));
        return;
      }
      (k.str() == "lo" ? entry.lo : entry.hi) = x;
    }
  }

  const toml::table* current_;
  std::string source_;
  bool with_lines_;
  std::vector<std::string> path_;
  std::set<std::string> known_;
  std::set<std::string> opaque_;  // keys whose sub-tables are data
  std::set<std::string> lists_;   // keys of lists of tables
  Status error_;
};

Status ApplyTable(const toml::table& table, std::string_view source,
                  bool with_lines, Config& config) {
  Config candidate = config;
  TomlReadVisitor reader(table, source, with_lines);
  candidate.DescribeFields(reader);
  reader.CheckUnknownKeys(table, "");
  if (!reader.error().ok()) return reader.error();
  config = candidate;
  return Status::Ok();
}

// Index of the last byte of the string that opens at text[i] (a basic or
// literal string, single- or multi-line); counts the newlines inside. An
// unterminated single-line string ends before its newline (the parser
// reports it), an unterminated multi-line one at the end of the text.
std::size_t SkipString(std::string_view text, std::size_t i,
                       std::size_t& line) {
  const char quote = text[i];
  const bool basic = quote == '"';
  const bool multi =
      i + 2 < text.size() && text[i + 1] == quote && text[i + 2] == quote;
  std::size_t j = i + (multi ? 3 : 1);
  while (j < text.size()) {
    const char c = text[j];
    if (c == '\n') {
      if (!multi) return j - 1;
      ++line;
    } else if (basic && c == '\\' && j + 1 < text.size()) {
      if (text[j + 1] == '\n') {  // a line-ending backslash
        if (!multi) return j;
        ++line;
      }
      ++j;  // the escaped byte
    } else if (c == quote) {
      if (!multi) return j;
      std::size_t run = 1;
      while (j + run < text.size() && text[j + run] == quote) ++run;
      // Up to two quotes before the closing three belong to the content.
      if (run >= 3) return j + std::min<std::size_t>(run, 5) - 1;
      j += run - 1;
    }
    ++j;
  }
  return text.size() - 1;
}

struct LimitViolation {
  std::size_t line;
  std::string message;
};

// The scan behind CheckTomlLimits. It follows only what decides where keys
// are: strings and comments are skipped; a key is read at the start of a
// top-level line, after a table header's '[' and after '{' or ',' in an
// inline table, and ends at '='. Any '[' or '{' counts toward the nesting,
// valid TOML or not, so whatever the parser builds is within the limits.
std::optional<LimitViolation> ScanTomlLimits(std::string_view text) {
  std::size_t line = 1;
  // '[' an array, '{' an inline table, 'h' the bracket of a table header.
  std::vector<char> open;
  bool in_key = true;
  int parts = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    switch (c) {
      case '\n':
        ++line;
        while (!open.empty() && open.back() == 'h') open.pop_back();
        if (open.empty()) {
          in_key = true;
          parts = 1;
        }
        break;
      case '#':
        while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
        break;
      case '"':
      case '\'':
        i = SkipString(text, i, line);
        break;
      case '[':
      case '{': {
        const bool header =
            c == '[' && in_key && (open.empty() || open.back() == 'h');
        open.push_back(header ? 'h' : c);
        if (open.size() > static_cast<std::size_t>(kMaxTomlNesting)) {
          return LimitViolation{
              line, fmt::format("arrays and inline tables nested more than "
                                "{} deep (the limit is {})",
                                kMaxTomlNesting, kMaxTomlNesting)};
        }
        in_key = c == '{' || header;
        parts = 1;
        break;
      }
      case ']':
      case '}':
        if (!open.empty()) open.pop_back();
        in_key = false;
        break;
      case ',':
        if (!open.empty() && open.back() == '{') {
          in_key = true;
          parts = 1;
        }
        break;
      case '.':
        if (in_key && ++parts > kMaxTomlKeyParts) {
          return LimitViolation{
              line, fmt::format("a dotted key or table header with more "
                                "than {} parts (the limit is {})",
                                kMaxTomlKeyParts, kMaxTomlKeyParts)};
        }
        break;
      case '=':
        in_key = false;
        break;
      default:
        break;
    }
  }
  return std::nullopt;
}

// "a directory", "a FIFO", ...: what a path that is not a regular file is.
std::string_view FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

std::string ErrnoText(int error) {
  return std::error_code(error, std::generic_category()).message();
}

Status NotRegular(const std::string& path, mode_t mode) {
  return Status::Error(
      fmt::format("{}: not a regular file ({})", path, FileKind(mode)));
}

Status TooLarge(const std::string& path, std::string_view size) {
  return Status::Error(
      fmt::format("{}: {} bytes; a config file may have at most {} bytes "
                  "(4 MiB)",
                  path, size, kMaxConfigFileBytes));
}
static_assert(kMaxConfigFileBytes == 4 * 1024 * 1024, "the message says 4 MiB");

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

// "--set KEY=VALUE", cut when it is too long to repeat in every message.
std::string SettingSource(std::string_view assignment) {
  constexpr std::size_t kMax = 160;
  constexpr std::size_t kCut = 120;
  if (assignment.size() <= kMax) return fmt::format("--set {}", assignment);
  std::size_t cut = kCut;
  while (cut > 0 &&
         (static_cast<unsigned char>(assignment[cut]) & 0xC0) == 0x80) {
    --cut;
  }
  return fmt::format("--set {}... ({} bytes)", assignment.substr(0, cut),
                     assignment.size());
}

}  // namespace

Status CheckTomlLimits(std::string_view text, std::string_view source) {
  if (const auto v = ScanTomlLimits(text)) {
    return Status::Error(fmt::format("{}:{}: {}", source, v->line, v->message));
  }
  return Status::Ok();
}

Status ApplyTomlText(std::string_view text, std::string_view source,
                     Config& config) {
  if (Status s = CheckTomlLimits(text, source); !s.ok()) return s;
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return Status::Error(fmt::format("{}:{}: TOML syntax error: {}", source,
                                     e.source().begin.line, e.description()));
  }
  return ApplyTable(table, source, /*with_lines=*/true, config);
}

Status ReadConfigFile(const std::string& path, std::string& text) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    return Status::Error(fmt::format("{}: cannot open config file ({})", path,
                                     ErrnoText(errno)));
  }
  if (!S_ISREG(info.st_mode)) return NotRegular(path, info.st_mode);
  if (static_cast<unsigned long long>(info.st_size) > kMaxConfigFileBytes) {
    return TooLarge(path, std::to_string(info.st_size));
  }
  // O_NONBLOCK: should the path have become a FIFO since the stat, opening
  // it does not wait for a writer, and the fstat below refuses it.
  FileDescriptor fd(
      ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK));
  if (fd.get() < 0) {
    return Status::Error(fmt::format("{}: cannot open config file ({})", path,
                                     ErrnoText(errno)));
  }
  if (::fstat(fd.get(), &info) != 0) {
    return Status::Error(fmt::format("{}: cannot read config file ({})", path,
                                     ErrnoText(errno)));
  }
  if (!S_ISREG(info.st_mode)) return NotRegular(path, info.st_mode);
  // At most one byte past the limit: a file that grew is still refused.
  std::string buffer;
  constexpr std::size_t kChunk = 64 * 1024;
  while (buffer.size() <= kMaxConfigFileBytes) {
    const std::size_t old_size = buffer.size();
    const std::size_t want =
        std::min(kChunk, kMaxConfigFileBytes + 1 - old_size);
    buffer.resize(old_size + want);
    const ssize_t got = ::read(fd.get(), buffer.data() + old_size, want);
    if (got < 0) {
      buffer.resize(old_size);
      if (errno == EINTR) continue;
      return Status::Error(fmt::format("{}: cannot read config file ({})", path,
                                       ErrnoText(errno)));
    }
    buffer.resize(old_size + static_cast<std::size_t>(got));
    if (got == 0) break;
  }
  if (buffer.size() > kMaxConfigFileBytes) {
    return TooLarge(path, fmt::format("more than {}", kMaxConfigFileBytes));
  }
  text = std::move(buffer);
  return Status::Ok();
}

Status CheckConfigFile(const std::string& path) {
  std::string text;
  if (Status s = ReadConfigFile(path, text); !s.ok()) return s;
  return CheckTomlLimits(text, path);
}

Status ApplyTomlFile(const std::string& path, Config& config) {
  std::string text;
  if (Status s = ReadConfigFile(path, text); !s.ok()) return s;
  return ApplyTomlText(text, path, config);
}

namespace {

// Why `text` is a number no config value can hold ("1e400", "-1e999",
// 99999999999999999999), or empty: TOML refuses it, and without this it
// would be read as the bare word "1e400".
std::string NumberBeyondRange(const std::string& text) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  long long integer = 0;
  if (const auto [ptr, ec] = std::from_chars(begin, end, integer);
      ptr == end && ec == std::errc::result_out_of_range) {
    return "beyond the range of a 64-bit integer (|x| <= 9.2e18)";
  }
  double real = 0.0;
  if (const auto [ptr, ec] = std::from_chars(begin, end, real);
      ptr == end && ec == std::errc::result_out_of_range) {
    return "beyond the range of a 64-bit float (|x| <= 1.8e308)";
  }
  return "";
}

}  // namespace

Status ApplySetting(std::string_view assignment, Config& config) {
  const auto eq = assignment.find('=');
  const std::string source = SettingSource(assignment);
  if (eq == std::string_view::npos || eq == 0) {
    return Status::Error(fmt::format("{}: expected key.path=value", source));
  }
  const std::string key(assignment.substr(0, eq));
  const std::string value(assignment.substr(eq + 1));
  for (char c : key) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
          c == '.')) {
      return Status::Error(fmt::format(
          "{}: invalid key{}", source,
          key.size() <= 160 ? fmt::format(" '{}'", key) : std::string()));
    }
  }
  if (std::count(key.begin(), key.end(), '.') >= kMaxTomlKeyParts) {
    return Status::Error(
        fmt::format("{}: a key with more than {} parts (the limit is {})",
                    source, kMaxTomlKeyParts, kMaxTomlKeyParts));
  }
  const std::string text = key + " = " + value;
  if (const auto v = ScanTomlLimits(text)) {
    return Status::Error(fmt::format("{}: {}", source, v->message));
  }
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error&) {
    if (const std::string why = NumberBeyondRange(value); !why.empty()) {
      std::string allowed;
      for (const ConfigKey& k : ListConfigKeys(config)) {
        if (k.key == key) allowed = "; allowed range " + k.allowed;
      }
      return Status::Error(
          fmt::format("{}: {}: {} is {}{}", source, key, value, why, allowed));
    }
    // A bare word is taken as a string: --set guidance.law=ngg.
    try {
      table = toml::parse(key + " = " + TomlString(value), source);
    } catch (const toml::parse_error& e) {
      return Status::Error(
          fmt::format("{}: cannot parse value: {}", source, e.description()));
    }
  }
  return ApplyTable(table, source, /*with_lines=*/false, config);
}

}  // namespace avoidlab
