// The limits on what reaches the TOML parser (file kind and size, dotted-key
// parts, nesting), malformed bytes, and the exact round trip of reals
// through DumpConfigToml.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "avoidlab/config/config_io.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

std::string Repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// "a.a.a" with `parts` parts.
std::string DottedKey(int parts) {
  // Appended, not "a" + Repeat(...): GCC 12 at -O3 warns falsely
  // (-Wrestrict) on that operator+.
  std::string key = "a";
  key += Repeat(".a", parts - 1);
  return key;
}

std::string NestedArrays(int depth) {
  return Repeat("[", depth) + "1" + Repeat("]", depth);
}

std::string NestedTables(int depth) {
  return Repeat("{ a = ", depth) + "1" + Repeat(" }", depth);
}

Status Limits(const std::string& text) {
  return CheckTomlLimits(text, "t.toml");
}

void ExpectRefused(const std::string& text, const std::string& needle) {
  const Status s = Limits(text);
  ASSERT_FALSE(s.ok()) << "accepted: " << text.substr(0, 200);
  EXPECT_NE(s.reason().find(needle), std::string::npos) << s.reason();
}

const std::string kTooManyParts =
    "t.toml:1: a dotted key or table header with more than 32 parts (the "
    "limit is 32)";
const std::string kTooDeep =
    "t.toml:1: arrays and inline tables nested more than 32 deep (the limit "
    "is 32)";

TEST(TomlLimits, DottedKeysAndHeadersUpToTheLimit) {
  EXPECT_TRUE(Limits(DottedKey(32) + " = 1\n").ok());
  EXPECT_TRUE(Limits("[" + DottedKey(32) + "]\n").ok());
  EXPECT_TRUE(Limits("[[" + DottedKey(32) + "]]\n").ok());
  EXPECT_TRUE(Limits("x = { " + DottedKey(32) + " = 1 }\n").ok());
  EXPECT_TRUE(Limits(" " + DottedKey(16) + " . " + DottedKey(16) + "=1").ok());

  ExpectRefused(DottedKey(33) + " = 1\n", kTooManyParts);
  ExpectRefused("[" + DottedKey(33) + "]\n", kTooManyParts);
  ExpectRefused("[[" + DottedKey(33) + "]]\n", kTooManyParts);
  ExpectRefused("x = { " + DottedKey(33) + " = 1 }\n", kTooManyParts);
  ExpectRefused("x = { b = 1, " + DottedKey(33) + " = 1 }\n", kTooManyParts);
  ExpectRefused("x = [{ b = [1, 2], " + DottedKey(33) + " = 1 }]\n",
                kTooManyParts);
  ExpectRefused(DottedKey(16) + " . " + DottedKey(17) + "=1", kTooManyParts);
  ExpectRefused("\"q\"." + DottedKey(32) + " = 1\n", kTooManyParts);
  ExpectRefused("\xEF\xBB\xBF[" + DottedKey(33) + "]\n", kTooManyParts);
  ExpectRefused(DottedKey(50000) + " = 1\n", kTooManyParts);
}

TEST(TomlLimits, NestingUpToTheLimit) {
  EXPECT_TRUE(Limits("x = " + NestedArrays(32) + "\n").ok());
  EXPECT_TRUE(Limits("x = " + NestedTables(32) + "\n").ok());
  EXPECT_TRUE(
      Limits("x = " + Repeat("[1, ", 31) + "[]" + Repeat("]", 31)).ok());

  ExpectRefused("x = " + NestedArrays(33) + "\n", kTooDeep);
  ExpectRefused("x = " + NestedTables(33) + "\n", kTooDeep);
  ExpectRefused("x = " + Repeat("[{ a = ", 17) + "1" + Repeat("}]", 17),
                kTooDeep);
  ExpectRefused("x = " + NestedArrays(50000) + "\n", kTooDeep);
  ExpectRefused("x = " + NestedTables(50000) + "\n", kTooDeep);
  // Unclosed, over several lines (an array may span lines).
  ExpectRefused("x = " + Repeat("[\n", 33), "nested more than 32 deep");
}

TEST(TomlLimits, StringsAndCommentsAreNotCounted) {
  const std::string dots = Repeat(".a", 100);
  const std::string brackets = Repeat("[{", 100);
  for (const std::string& text : {
           "x = \"" + dots + brackets + "\"\n",
           "x = '" + dots + brackets + "'\n",
           "x = \"\"\"\n" + dots + "\n" + brackets + "\n\"\"\"\n",
           "x = '''\n" + dots + "\n" + brackets + "\n'''\n",
           "x = \"\"\"a \\\"\"\" " + brackets + " \"\"\"\n",
           "x = \"a\\\" " + brackets + "\"\n",
           "x = \"\"\"" + brackets + "\"\"\"\"\"\n", "\"" + dots + "\" = 1\n",
           "'" + dots + "' = 1\n", "# " + dots + brackets + "\n",
           "x = 1 # " + dots + brackets + "\n",
           std::string("x = [1.5, 2.5, 3.25, 1979-05-27T07:32:00.999]\n"),
           "x = " + Repeat("1.5.", 100) + "\n",  // a value, not a key
       }) {
    EXPECT_TRUE(Limits(text).ok()) << text << Limits(text).reason();
  }
}

TEST(TomlLimits, LinesAreCountedThroughStringsAndComments) {
  const std::string bad = DottedKey(33) + " = 1\n";
  struct Case {
    std::string before;
    const char* line;
  };
  for (const Case& c : {
           Case{"", "t.toml:1:"},
           Case{"# comment\n\n", "t.toml:3:"},
           Case{"x = \"\"\"\none\ntwo\n\"\"\"\n", "t.toml:5:"},
           Case{"x = '''\none\n'''\n", "t.toml:4:"},
           Case{"x = \"\"\"a \\\n  b\"\"\"\n", "t.toml:3:"},
           Case{"x = [\n1,\n2,\n]\n", "t.toml:5:"},
           // An unterminated one-line string ends with its line.
           Case{"x = \"open\n", "t.toml:2:"},
           Case{"x = 'open\n", "t.toml:2:"},
           // A header ends with its line even when its ']' is missing.
           Case{"[open\n", "t.toml:2:"},
       }) {
    const Status s = Limits(c.before + bad);
    ASSERT_FALSE(s.ok()) << c.before;
    EXPECT_EQ(s.reason().rfind(c.line, 0), 0u)
        << c.before << " -> " << s.reason();
  }
}

TEST(TomlLimits, ShippedStyleConfigsPass) {
  const std::string text =
      "[tuning]\nparameters = [\"estimator.a1\", \"estimator.q_range\"]\n"
      "[tuning.bounds]\nestimator.cvode.rtol = { lo = 1e-10, hi = 1e-6, "
      "scale = \"log\" }\n"
      "[[compare.variant]]\nname = \"a\"\nsets = [\"guidance.law=ngg\"]\n";
  EXPECT_TRUE(Limits(text).ok()) << Limits(text).reason();
}

// The limits apply before toml++ sees the text: these overflowed its stack.
TEST(TomlLimits, ApplyTomlTextRefusesInsteadOfCrashing) {
  for (const std::string& text : {
           DottedKey(50000) + " = 1\n",
           "[" + DottedKey(50000) + "]\n",
           "x = " + NestedArrays(50000) + "\n",
           "x = " + NestedTables(50000) + "\n",
           "x = { " + DottedKey(50000) + " = 1 }\n",
       }) {
    Config c;
    const Status s = ApplyTomlText(text, "deep.toml", c);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.reason().rfind("deep.toml:1: ", 0), 0u) << s.reason();
    EXPECT_NE(s.reason().find("the limit is 32"), std::string::npos);
  }
}

TEST(TomlLimits, ApplySettingLimitsTheKeyAndTheValue) {
  Config c;
  const Status ok = ApplySetting(DottedKey(32) + "=1", c);
  EXPECT_EQ(ok.reason().find("limit"), std::string::npos) << ok.reason();

  const Status key = ApplySetting(DottedKey(50000) + "=1", c);
  ASSERT_FALSE(key.ok());
  EXPECT_NE(key.reason().find("a key with more than 32 parts (the limit is "
                              "32)"),
            std::string::npos)
      << key.reason().substr(0, 300);
  EXPECT_LT(key.reason().size(), 400u);  // the key is not repeated whole
  EXPECT_NE(key.reason().find("(100001 bytes)"), std::string::npos);

  const Status value = ApplySetting("x=" + NestedArrays(50000), c);
  ASSERT_FALSE(value.ok());
  EXPECT_NE(value.reason().find("nested more than 32 deep"), std::string::npos);
  const Status inner = ApplySetting("x={" + DottedKey(40) + "=1}", c);
  ASSERT_FALSE(inner.ok());
  EXPECT_NE(inner.reason().find("more than 32 parts"), std::string::npos);
  // A one-line --set names no line.
  const Status range = ApplySetting("camera.delta=1.5", c);
  EXPECT_EQ(range.reason(),
            "--set camera.delta=1.5: camera.delta: value 1.5 is out of range; "
            "allowed range (0, 1)");
}

// A literal with its NUL bytes, without the terminating one.
template <std::size_t N>
std::string Bytes(const char (&literal)[N]) {
  return std::string(literal, N - 1);
}

TEST(TomlBytes, NulAndInvalidUtf8AreSyntaxErrorsWithALine) {
  for (const std::string& text : {
           Bytes("x = 1\ny = \"a\0b\"\n"), Bytes("[sim]\n\0\n"),
           Bytes("[sim]\ndt = 0.02\0\n"), Bytes("[sim]\ny = \"\xff\xfe\"\n"),
           Bytes("[sim]\n# \xc3\x28\n"), Bytes("[sim]\n\xc3\x28 = 2\n"),
           Bytes("\xed\xa0\x80 = 1\n"),  // an encoded surrogate
       }) {
    Config c;
    const Status s = ApplyTomlText(text, "bytes.toml", c);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.reason().rfind("bytes.toml:", 0), 0u) << s.reason();
    EXPECT_NE(s.reason().find("TOML syntax error"), std::string::npos)
        << s.reason();
  }
}

class ConfigFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("avoidlab_config_io_limits_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  Status Read(const std::string& path) {
    std::string text;
    return ReadConfigFile(path, text);
  }
  fs::path dir_;
};

TEST_F(ConfigFileTest, RefusesWhatIsNotARegularFile) {
  const std::string dir = dir_.string();
  EXPECT_EQ(Read(dir).reason(), dir + ": not a regular file (a directory)");
  const std::string fifo = (dir_ / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(Read(fifo).reason(), fifo + ": not a regular file (a FIFO)");
  EXPECT_EQ(Read("/dev/zero").reason(),
            "/dev/zero: not a regular file (a character device)");
  EXPECT_EQ(Read("/dev/urandom").reason(),
            "/dev/urandom: not a regular file (a character device)");
  const std::string missing = (dir_ / "missing.toml").string();
  EXPECT_EQ(Read(missing).reason(),
            missing + ": cannot open config file (No such file or directory)");
  Config c;
  const Status s = ApplyTomlFile(dir, c);
  EXPECT_EQ(s.reason(), dir + ": not a regular file (a directory)");
  EXPECT_FALSE(CheckConfigFile(fifo).ok());
}

TEST_F(ConfigFileTest, SizeLimit) {
  // A comment line of exactly the limit is read; one byte more is not.
  const std::string at_limit =
      Write("at.toml", "#" + std::string(kMaxConfigFileBytes - 2, 'x') + "\n");
  std::string text;
  ASSERT_TRUE(ReadConfigFile(at_limit, text).ok());
  EXPECT_EQ(text.size(), kMaxConfigFileBytes);
  Config c;
  EXPECT_TRUE(ApplyTomlFile(at_limit, c).ok());

  const std::string over = Write(
      "over.toml", "#" + std::string(kMaxConfigFileBytes - 1, 'x') + "\n");
  EXPECT_EQ(Read(over).reason(),
            over +
                ": 4194305 bytes; a config file may have at most 4194304 "
                "bytes (4 MiB)");
}

TEST_F(ConfigFileTest, DeepFileIsRefusedWithItsLine) {
  const std::string path =
      Write("deep.toml", "[sim]\ndt = 0.02\n" + DottedKey(50000) + " = 1\n");
  Config c;
  EXPECT_EQ(ApplyTomlFile(path, c).reason(),
            path +
                ":3: a dotted key or table header with more than 32 parts "
                "(the limit is 32)");
  EXPECT_EQ(CheckConfigFile(path).reason(), ApplyTomlFile(path, c).reason());
}

// ---- Round trip of every real field through DumpConfigToml ----

class RealAccess final : public FieldVisitor {
 public:
  RealAccess(std::string key, double* set, double* get)
      : key_(std::move(key)), set_(set), get_(get) {}
  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    const std::size_t size = path_.size();
    path_ += std::string(name) + ".";
    fields(*this);
    path_.resize(size);
  }
  void Real(const RealField& field, double& value) override {
    if (path_ + std::string(field.name) != key_) return;
    found_ = true;
    if (set_) value = *set_;
    if (get_) *get_ = value;
  }
  void Integer(const IntegerField&, long long&) override {}
  void Boolean(const BooleanField&, bool&) override {}
  void Choice(const ChoiceField&, int&) override {}
  void Text(const TextField&, std::string&) override {}
  void TextList(const TextListField&, std::vector<std::string>&) override {}
  void IntegerList(const IntegerListField&, std::vector<long long>&) override {}
  void RealList(const RealListField&, std::vector<double>&) override {}
  void BoundsTable(const BoundsTableField&, BoundsOverrides&) override {}
  void SettingsTable(const SettingsTableField&, Settings&) override {}
  // A field of a list of tables ("object[].speed"): its first element's.
  void TableList(const TableListField& field, TableListAccess& list) override {
    if (list.Size() == 0) return;
    const std::size_t size = path_.size();
    path_ += std::string(field.name) + "[].";
    list.DescribeElement(0, *this);
    path_.resize(size);
  }
  bool found() const { return found_; }

 private:
  std::string key_;
  std::string path_;
  double* set_;
  double* get_;
  bool found_ = false;
};

double GetReal(Config& c, const std::string& key) {
  double value = std::numeric_limits<double>::quiet_NaN();
  RealAccess access(key, nullptr, &value);
  c.DescribeFields(access);
  EXPECT_TRUE(access.found()) << key;
  return value;
}

void SetReal(Config& c, const std::string& key, double value) {
  RealAccess access(key, &value, nullptr);
  c.DescribeFields(access);
  EXPECT_TRUE(access.found()) << key;
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Values that stress the text form, then the edges of the field's range.
std::vector<double> Candidates(const RealRange& range) {
  std::vector<double> xs = {
      5e-324,  // the smallest subnormal
      -5e-324,
      2.2250738585072009e-308,  // the largest subnormal
      DBL_MIN,
      1e-300,
      1e-7,
      0.1,
      1.0 / 3.0,
      0.3,
      2.5e-5,
      123456789.123456789,
      9007199254740993.0,
      1e16,
      1.2345678901234567e20,
      1e308,
      DBL_MAX,
      -DBL_MAX,
      -0.0,
      0.0,
      -0.1,
      -1e308,
      std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(),
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (double edge : {range.lo, range.hi}) {
    if (!std::isfinite(edge)) continue;
    xs.push_back(edge);
    xs.push_back(std::nextafter(edge, inf));
    xs.push_back(std::nextafter(edge, -inf));
  }
  if (std::isfinite(range.lo) && std::isfinite(range.hi)) {
    xs.push_back(range.lo + (range.hi - range.lo) / 3.0);
  }
  std::vector<double> inside;
  for (double x : xs) {
    if (range.Contains(x)) inside.push_back(x);
  }
  return inside;
}

TEST(ConfigRoundTrip, EveryRealFieldReadsBackBitIdentical) {
  int fields = 0;
  int checked = 0;
  for (const ConfigKey& k : ListConfigKeys(Config{})) {
    if (k.type != "real") continue;
    ++fields;
    const std::vector<double> values = Candidates(k.range);
    EXPECT_FALSE(values.empty()) << k.key;
    for (double x : values) {
      Config c;
      SetReal(c, k.key, x);
      const std::string dumped = DumpConfigToml(c);
      Config back;
      const Status s = ApplyTomlText(dumped, "dump.toml", back);
      ASSERT_TRUE(s.ok()) << k.key << " = " << FormatReal(x) << ": "
                          << s.reason();
      const double y = GetReal(back, k.key);
      EXPECT_EQ(Bits(y), Bits(x))
          << k.key << ": wrote " << FormatReal(x) << " (signbit "
          << std::signbit(x) << "), read back " << FormatReal(y) << " (signbit "
          << std::signbit(y) << ")";
      EXPECT_EQ(DumpConfigToml(back), dumped) << k.key;
      ++checked;
    }
  }
  EXPECT_GT(fields, 30);
  EXPECT_GT(checked, 10 * fields);
}

TEST(ConfigRoundTrip, BoundsOverridesReadBackBitIdentical) {
  Config c;
  c.tuning.bounds["estimator.a1"] = {-0.0, 5e-324, SearchScale::kLinear};
  c.tuning.bounds["estimator.q_range"] = {0.1, DBL_MAX, SearchScale::kLog};
  const std::string dumped = DumpConfigToml(c);
  Config back;
  ASSERT_TRUE(ApplyTomlText(dumped, "dump.toml", back).ok());
  ASSERT_EQ(back.tuning.bounds.size(), 2u);
  const BoundsOverride& a1 = back.tuning.bounds.at("estimator.a1");
  ASSERT_TRUE(a1.lo && a1.hi);
  EXPECT_EQ(Bits(*a1.lo), Bits(-0.0));
  EXPECT_EQ(Bits(*a1.hi), Bits(5e-324));
  const BoundsOverride& q = back.tuning.bounds.at("estimator.q_range");
  EXPECT_EQ(Bits(*q.lo), Bits(0.1));
  EXPECT_EQ(Bits(*q.hi), Bits(DBL_MAX));
}

}  // namespace
}  // namespace avoidlab
