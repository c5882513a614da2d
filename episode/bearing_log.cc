#include "avoidlab/episode/bearing_log.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "avoidlab/common/fields.h"

namespace avoidlab {

const TableSchema& BearingLogSchema() {
  using enum CellType;
  static const TableSchema schema = [] {
    const std::string no_sighting = "a step without a sighting";
    const std::array<TableColumn, kBearingLogColumns.size()> columns = {{
        {"t", kReal, "s", "time of the step", false},
        {"object", kText, "", "obstacle1..obstacleN or destination", false,
         no_sighting},
        {"azimuth", kReal, "rad", "the bearing's azimuth", false, no_sighting},
        {"elevation", kReal, "rad", "the bearing's elevation", false,
         no_sighting},
        {"sigma", kReal, "rad", "the bearing's noise sigma (eq 16-17)", true,
         no_sighting + "; unknown"},
        {"range_guess", kReal, "m", "the object's range guess", false,
         no_sighting},
        {"uav_x", kReal, "m", "the UAV's position, x", false},
        {"uav_y", kReal, "m", "the UAV's position, y", false},
        {"uav_z", kReal, "m", "the UAV's position, z", false},
        {"uav_vx", kReal, "m/s", "the UAV's velocity, x", false},
        {"uav_vy", kReal, "m/s", "the UAV's velocity, y", false},
        {"uav_vz", kReal, "m/s", "the UAV's velocity, z", false},
        {"uav_ax", kReal, "m/s^2", "the acceleration applied over the step, x",
         false},
        {"uav_ay", kReal, "m/s^2", "the acceleration applied over the step, y",
         false},
        {"uav_az", kReal, "m/s^2", "the acceleration applied over the step, z",
         false},
        {"truth_x", kReal, "m", "the object's true position, x", false,
         no_sighting},
        {"truth_y", kReal, "m", "the object's true position, y", false,
         no_sighting},
        {"truth_z", kReal, "m", "the object's true position, z", false,
         no_sighting},
    }};
    TableSchema s{"bearing_log", "bearing log (run --record-log FILE)",
                  "one row per sighting of a recorded flight (docs/replay.md)",
                  std::vector<TableColumn>(columns.begin(), columns.end())};
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (s.columns[c].name != kBearingLogColumns[c]) {
        throw std::logic_error("BearingLogSchema: column " + s.columns[c].name +
                               " is not " + std::string(kBearingLogColumns[c]));
      }
    }
    return s;
  }();
  return schema;
}
namespace {

// Column positions in kBearingLogColumns.
enum Column : int {
  kT,
  kObject,
  kAzimuth,
  kElevation,
  kSigma,
  kRangeGuess,
  kUavX,
  kUavVx = kUavX + 3,
  kUavAx = kUavVx + 3,
  kTruthX = kUavAx + 3,
  kColumnCount = kTruthX + 3,
};
static_assert(kColumnCount == kBearingLogColumns.size());

constexpr int kRequired[] = {kT,         kObject,   kAzimuth,  kElevation,
                             kUavX,      kUavX + 1, kUavX + 2, kUavVx,
                             kUavVx + 1, kUavVx + 2};
// A step's time may be off the grid by this fraction of sim.dt (printing
// and parsing k * dt round trips exactly; other writers may round).
constexpr double kGridTolerance = 1e-6;

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  while (true) {
    const std::size_t comma = line.find(',');
    cells.push_back(Trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return cells;
}

// The whole text as a double ("nan" and "inf" included); false otherwise.
bool ParseDouble(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && !text.empty();
}

class LogParser {
 public:
  LogParser(const std::string& name, const BearingLogOptions& options,
            BearingLog& log)
      : name_(name), options_(options), log_(log) {
    const auto objects = static_cast<std::size_t>(options.obstacles + 1);
    log_ = BearingLog{};
    log_.obstacles = options.obstacles;
    log_.range_guesses.assign(objects, std::nan(""));
    log_.truth.assign(objects, std::nullopt);
    truth_line_.assign(objects, 0);
    seen_line_.assign(objects, 0);
    index_.fill(-1);
  }

  bool has_header() const { return header_cells_ > 0; }

  Status Header(std::string_view line, long long n) {
    const std::vector<std::string_view> names = SplitCells(line);
    for (std::size_t c = 0; c < names.size(); ++c) {
      int column = -1;
      for (std::size_t i = 0; i < kBearingLogColumns.size(); ++i) {
        if (kBearingLogColumns[i] == names[c]) column = static_cast<int>(i);
      }
      if (column < 0) {
        return Error(n, fmt::format("unknown column '{}' (docs/replay.md "
                                    "lists the columns)",
                                    names[c]));
      }
      if (index_[static_cast<std::size_t>(column)] >= 0) {
        return Error(n, fmt::format("column '{}' appears twice", names[c]));
      }
      index_[static_cast<std::size_t>(column)] = static_cast<int>(c);
    }
    for (int column : kRequired) {
      if (!Has(column)) {
        return Error(n, fmt::format("missing required column '{}'",
                                    kBearingLogColumns[column]));
      }
    }
    for (Column first : {kUavAx, kTruthX}) {
      const int given = Has(first) + Has(first + 1) + Has(first + 2);
      if (given != 0 && given != 3) {
        return Error(n, fmt::format("give all of {}, {}, {} or none",
                                    kBearingLogColumns[first],
                                    kBearingLogColumns[first + 1],
                                    kBearingLogColumns[first + 2]));
      }
    }
    log_.has_acceleration = Has(kUavAx);
    header_cells_ = static_cast<int>(names.size());
    return Status::Ok();
  }

  Status Row(std::string_view line, long long n) {
    cells_ = SplitCells(line);
    if (static_cast<int>(cells_.size()) != header_cells_) {
      return Error(n, fmt::format("{} cells; the header has {}", cells_.size(),
                                  header_cells_));
    }
    double t = 0.0;
    if (Status s = Number(n, kT, t); !s.ok()) return s;
    if (!std::isfinite(t) || t < 0.0) {
      return Error(n, fmt::format("t = {} is not a finite time >= 0", t));
    }
    const double steps = t / options_.dt;
    const long long k = std::llround(steps);
    if (std::abs(steps - static_cast<double>(k)) > kGridTolerance) {
      return Error(n, fmt::format("t = {} s is off the time grid of sim.dt = "
                                  "{} s",
                                  t, options_.dt));
    }
    if (k > options_.max_step) {
      return Error(n, fmt::format("t = {} s is beyond the {} steps a run may "
                                  "have",
                                  t, options_.max_step));
    }
    UavState uav;
    if (Status s = Vector(n, kUavX, uav.position); !s.ok()) return s;
    if (Status s = Vector(n, kUavVx, uav.velocity); !s.ok()) return s;
    if (!uav.position.allFinite() || !uav.velocity.allFinite()) {
      return Error(n, "the UAV state is not finite");
    }
    std::optional<Eigen::Vector3d> acceleration;
    if (log_.has_acceleration) {
      acceleration.emplace();
      if (Status s = Vector(n, kUavAx, *acceleration); !s.ok()) return s;
      if (!acceleration->allFinite()) {
        return Error(n, "the UAV acceleration is not finite");
      }
    }
    if (Status s = EnterStep(n, k, t, uav, acceleration); !s.ok()) return s;
    return ObjectRow(n, t);
  }

  Status Finish() {
    if (!has_header()) {
      return Status::Error(fmt::format("{}: no header line", name_));
    }
    if (log_.steps.empty()) {
      return Status::Error(fmt::format("{}: no data rows", name_));
    }
    return Status::Ok();
  }

 private:
  Status Error(long long line, const std::string& what) const {
    return Status::Error(fmt::format("{}:{}: {}", name_, line, what));
  }
  bool Has(int column) const {
    return index_[static_cast<std::size_t>(column)] >= 0;
  }
  std::string_view Cell(int column) const {
    return Has(column) ? cells_[static_cast<std::size_t>(
                             index_[static_cast<std::size_t>(column)])]
                       : std::string_view();
  }
  std::string_view ColumnName(int column) const {
    return kBearingLogColumns[static_cast<std::size_t>(column)];
  }
  Status Number(long long n, int column, double& value) const {
    const std::string_view cell = Cell(column);
    if (cell.empty()) {
      return Error(n, fmt::format("{} is empty", ColumnName(column)));
    }
    if (!ParseDouble(cell, value)) {
      return Error(
          n, fmt::format("{}: '{}' is not a number", ColumnName(column), cell));
    }
    return Status::Ok();
  }
  Status Vector(long long n, int first, Eigen::Vector3d& v) const {
    for (int i = 0; i < 3; ++i) {
      if (Status s = Number(n, first + i, v(i)); !s.ok()) return s;
    }
    return Status::Ok();
  }

  // The row's step: a new one after the last, or the last one again with
  // the same UAV state.
  Status EnterStep(long long n, long long k, double t, const UavState& uav,
                   const std::optional<Eigen::Vector3d>& acceleration) {
    if (!log_.steps.empty()) {
      const LoggedStep& last = log_.steps.back();
      if (k < last.k) {
        return Error(n, fmt::format("time goes backwards: t = {} s after "
                                    "t = {} s (line {})",
                                    t, last_t_, last_line_));
      }
      if (k == last.k) {
        if (uav.position != last.uav.position ||
            uav.velocity != last.uav.velocity ||
            acceleration != last.acceleration) {
          return Error(n, fmt::format("the UAV state differs from line {} of "
                                      "the same step (t = {} s)",
                                      last.line, t));
        }
        last_t_ = t;
        last_line_ = n;
        return Status::Ok();
      }
    }
    LoggedStep step;
    step.k = k;
    step.line = n;
    step.uav = uav;
    step.acceleration = acceleration;
    step.sightings.assign(static_cast<std::size_t>(log_.object_count()),
                          std::nullopt);
    log_.steps.push_back(std::move(step));
    std::fill(seen_line_.begin(), seen_line_.end(), 0);
    last_t_ = t;
    last_line_ = n;
    return Status::Ok();
  }

  // The object id of the row (-1: a UAV-only row).
  Status ObjectIndex(long long n, int& object) const {
    const std::string_view id = Cell(kObject);
    object = -1;
    if (id.empty()) return Status::Ok();
    for (int j = 0; j < log_.object_count(); ++j) {
      if (id == BearingLogObjectId(j, log_.obstacles)) object = j;
    }
    if (object < 0) {
      return Error(n, fmt::format("unknown object '{}'; expected {}{} "
                                  "(scenario.obstacles = {})",
                                  id,
                                  log_.obstacles == 1
                                      ? "obstacle1"
                                      : fmt::format("obstacle1..obstacle{}",
                                                    log_.obstacles),
                                  " or destination", log_.obstacles));
    }
    return Status::Ok();
  }

  // What the row says of its object (nothing: a UAV-only row).
  Status ObjectRow(long long n, double t) {
    int object = -1;
    if (Status s = ObjectIndex(n, object); !s.ok()) return s;
    if (object < 0) {
      for (int c :
           std::initializer_list<int>{kAzimuth, kElevation, kSigma, kRangeGuess,
                                      kTruthX, kTruthX + 1, kTruthX + 2}) {
        if (!Cell(c).empty()) {
          return Error(n, fmt::format("a row without an object has a value "
                                      "in column {}",
                                      ColumnName(c)));
        }
      }
      return Status::Ok();
    }
    const auto j = static_cast<std::size_t>(object);
    const std::string id = BearingLogObjectId(object, log_.obstacles);
    if (seen_line_[j] != 0) {
      return Error(n, fmt::format("{} appears twice at t = {} s (lines {} and "
                                  "{})",
                                  id, t, seen_line_[j], n));
    }
    seen_line_[j] = n;
    if (Status s = Truth(n, j, id); !s.ok()) return s;
    double range_guess = std::nan("");
    if (!Cell(kRangeGuess).empty()) {
      if (Status s = Number(n, kRangeGuess, range_guess); !s.ok()) return s;
      if (!std::isfinite(range_guess) || range_guess <= 0.0) {
        return Error(n, fmt::format("range_guess = {} is not a positive "
                                    "finite range",
                                    range_guess));
      }
    }
    Bearing bearing;
    if (Status s = Number(n, kAzimuth, bearing.azimuth); !s.ok()) return s;
    if (Status s = Number(n, kElevation, bearing.elevation); !s.ok()) return s;
    double sigma = std::nan("");
    if (!Cell(kSigma).empty()) {
      if (Status s = Number(n, kSigma, sigma); !s.ok()) return s;
      if (sigma < 0.0) {
        return Error(n, fmt::format("sigma = {} is negative", sigma));
      }
    }
    // A dropped frame, not a broken log: skipped and counted.
    SkippedRows& skipped = log_.skipped;
    if (!std::isfinite(bearing.azimuth) || !std::isfinite(bearing.elevation)) {
      if (skipped.bearing_not_finite++ == 0) skipped.first_bearing_line = n;
      return Status::Ok();
    }
    if (!Cell(kSigma).empty() && !std::isfinite(sigma)) {
      if (skipped.sigma_not_finite++ == 0) skipped.first_sigma_line = n;
      return Status::Ok();
    }
    // The first sighting the replay uses brings the range guess (eq 18).
    if (std::isnan(log_.range_guesses[j])) {
      if (std::isnan(range_guess)) range_guess = options_.default_range_guess;
      if (std::isnan(range_guess)) {
        return Error(n, fmt::format("the first sighting of {} has no "
                                    "range_guess, and no default range guess "
                                    "was given",
                                    id));
      }
      log_.range_guesses[j] = range_guess;
    }
    log_.steps.back().sightings[j] = avoidlab::Sighting{bearing, sigma};
    return Status::Ok();
  }

  // The object's true position: the same on every row that gives it.
  Status Truth(long long n, std::size_t j, const std::string& id) {
    if (!Has(kTruthX)) return Status::Ok();
    const int given = !Cell(kTruthX).empty() + !Cell(kTruthX + 1).empty() +
                      !Cell(kTruthX + 2).empty();
    if (given == 0) return Status::Ok();
    if (given != 3) {
      return Error(n, "give all of truth_x, truth_y, truth_z or none");
    }
    Eigen::Vector3d truth;
    if (Status s = Vector(n, kTruthX, truth); !s.ok()) return s;
    if (!truth.allFinite()) {
      return Error(n, fmt::format("the true position of {} is not finite", id));
    }
    if (log_.truth[j] && *log_.truth[j] != truth) {
      return Error(n, fmt::format("the true position of {} differs from line "
                                  "{} (objects are stationary)",
                                  id, truth_line_[j]));
    }
    if (!log_.truth[j]) {
      log_.truth[j] = truth;
      truth_line_[j] = n;
    }
    return Status::Ok();
  }

  const std::string& name_;
  const BearingLogOptions& options_;
  BearingLog& log_;
  std::array<int, kColumnCount> index_{};  // cell of each column, -1 absent
  int header_cells_ = 0;
  std::vector<std::string_view> cells_;
  std::vector<long long> truth_line_;  // where each object's truth was given
  std::vector<long long> seen_line_;   // each object's row in this step
  double last_t_ = 0.0;
  long long last_line_ = 0;
};

}  // namespace

std::string BearingLogObjectId(int object, int obstacles) {
  return object == obstacles ? std::string("destination")
                             : fmt::format("obstacle{}", object + 1);
}

std::string BearingLogHeaderLine(int obstacles, double dt) {
  return fmt::format(
      "{} (docs/replay.md): scenario.obstacles = {}, sim.dt = {}",
      kBearingLogHeaderPrefix, obstacles, FormatReal(dt));
}

Status ParseBearingLogHeader(std::string_view text, const std::string& name,
                             BearingLogHeader& header) {
  header = BearingLogHeader{};
  const std::string_view line = Trim(text.substr(0, text.find('\n')));
  if (!line.starts_with(kBearingLogHeaderPrefix)) return Status::Ok();
  // "KEY = VALUE" after the key's first occurrence, up to a comma.
  auto value_of = [&](std::string_view key) -> std::optional<std::string_view> {
    const std::size_t at = line.find(key);
    if (at == std::string_view::npos) return std::nullopt;
    std::string_view rest = Trim(line.substr(at + key.size()));
    if (!rest.starts_with('=')) return std::string_view();
    rest = Trim(rest.substr(1));
    return Trim(rest.substr(0, rest.find(',')));
  };
  auto bad = [&](std::string_view key, std::string_view value) {
    return Status::Error(fmt::format(
        "{}:1: the avoidlab log header's {} = '{}' is not {}", name, key, value,
        key == "sim.dt" ? "a positive number" : "a whole number >= 0"));
  };
  if (const auto v = value_of("scenario.obstacles")) {
    int obstacles = 0;
    const auto [ptr, ec] =
        std::from_chars(v->data(), v->data() + v->size(), obstacles);
    if (v->empty() || ec != std::errc() || ptr != v->data() + v->size() ||
        obstacles < 0) {
      return bad("scenario.obstacles", *v);
    }
    header.obstacles = obstacles;
  }
  if (const auto v = value_of("sim.dt")) {
    double dt = 0.0;
    if (!ParseDouble(*v, dt) || !(dt > 0.0) || !std::isfinite(dt)) {
      return bad("sim.dt", *v);
    }
    header.dt = dt;
  }
  return Status::Ok();
}

Status ParseBearingLog(std::string_view text, const std::string& name,
                       const BearingLogOptions& options, BearingLog& log) {
  LogParser parser(name, options, log);
  long long n = 0;
  while (!text.empty()) {
    const std::size_t newline = text.find('\n');
    const std::string_view line = text.substr(0, newline);
    text.remove_prefix(newline == std::string_view::npos ? text.size()
                                                         : newline + 1);
    ++n;
    const std::string_view content = Trim(line);
    if (content.empty() || content.front() == '#') continue;
    Status s = parser.has_header() ? parser.Row(content, n)
                                   : parser.Header(content, n);
    if (!s.ok()) return s;
  }
  return parser.Finish();
}

Status ReadBearingLogText(const std::filesystem::path& path,
                          std::string& text) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return Status::Error(fmt::format("{}: no such file", path.string()));
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::Error(fmt::format("{}: not a regular file", path.string()));
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!in) {
    return Status::Error(fmt::format("{}: cannot be read", path.string()));
  }
  text = buffer.str();
  return Status::Ok();
}

Status ReadBearingLog(const std::filesystem::path& path,
                      const BearingLogOptions& options, BearingLog& log) {
  std::string text;
  if (Status s = ReadBearingLogText(path, text); !s.ok()) return s;
  return ParseBearingLog(text, path.string(), options, log);
}

}  // namespace avoidlab
