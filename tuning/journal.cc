#include "avoidlab/tuning/journal.h"

#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace avoidlab {

nlohmann::json EvaluationRecord::ToJson() const {
  nlohmann::json j;
  j["type"] = "evaluation";
  j["phase"] = phase;
  if (!label.empty()) j["label"] = label;
  if (phase == "search") {
    j["index"] = index;
    j["start"] = start;
    j["unit"] = unit;
  }
  j["physical"] = physical;
  j["objective"] = objective;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [name, loss] : terms) t[name] = loss;
  j["terms"] = t;
  j["details"] = details;
  j["timing"] = {{"wall_seconds", wall_seconds}};
  if (std::isfinite(cpu_us_per_track_step)) {
    j["timing"]["cpu_us_per_track_step"] = cpu_us_per_track_step;
  }
  return j;
}

Status EvaluationRecord::FromJson(const nlohmann::json& j,
                                  EvaluationRecord& r) {
  try {
    r = EvaluationRecord{};
    r.phase = j.at("phase").get<std::string>();
    r.label = j.value("label", std::string());
    if (r.phase == "search") {
      r.index = j.at("index").get<long long>();
      r.start = j.at("start").get<int>();
      r.unit = j.at("unit").get<std::vector<double>>();
    }
    r.physical = j.at("physical").get<std::vector<double>>();
    r.objective = j.at("objective").get<double>();
    for (const auto& [name, loss] : j.at("terms").items()) {
      r.terms.emplace_back(name, loss.get<double>());
    }
    r.details = j.at("details");
    const nlohmann::json& timing = j.at("timing");
    r.wall_seconds = timing.at("wall_seconds").get<double>();
    if (timing.contains("cpu_us_per_track_step")) {
      r.cpu_us_per_track_step = timing["cpu_us_per_track_step"].get<double>();
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(
        fmt::format("malformed evaluation record: {}", e.what()));
  }
  return Status::Ok();
}

Journal::~Journal() {
  if (file_) std::fclose(file_);  // also releases the lock
}

Status Journal::Lock() {
  if (flock(fileno(file_), LOCK_EX | LOCK_NB) != 0) {
    return Status::Error(fmt::format(
        "{}: in use by another avoidlab tune (the journal is locked)",
        path_.string()));
  }
  return Status::Ok();
}

Status Journal::Create(const std::filesystem::path& path,
                       const nlohmann::json& header) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "wbx");  // fails if it exists
  if (!file_) {
    return Status::Error(fmt::format("{}: cannot create: {}", path.string(),
                                     std::strerror(errno)));
  }
  if (Status s = Lock(); !s.ok()) return s;
  return WriteLine(header);
}

Status Journal::Create(OutputFiles* files, std::string name,
                       const nlohmann::json& header) {
  memory_ = files;
  memory_name_ = std::move(name);
  memory_->Put(memory_name_, "");
  return WriteLine(header);
}

Status Journal::Open(const std::filesystem::path& path, nlohmann::json& header,
                     std::vector<EvaluationRecord>& records) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "r+b");
  if (!file_) {
    return Status::Error(fmt::format("{}: cannot open the journal: {}",
                                     path.string(), std::strerror(errno)));
  }
  if (Status s = Lock(); !s.ok()) return s;
  std::string text;
  char buffer[1 << 16];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), file_)) > 0;) {
    text.append(buffer, n);
  }
  // Whole lines end with '\n'; anything after the last one is torn.
  const std::size_t last = text.rfind('\n');
  const std::size_t whole = last == std::string::npos ? 0 : last + 1;
  records.clear();
  std::size_t line_start = 0;
  int line_number = 0;
  while (line_start < whole) {
    const std::size_t end = text.find('\n', line_start);
    const std::string line = text.substr(line_start, end - line_start);
    line_start = end + 1;
    ++line_number;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      return Status::Error(fmt::format("{}:{}: not JSON: {}", path.string(),
                                       line_number, e.what()));
    }
    if (!j.is_object()) {
      return Status::Error(fmt::format("{}:{}: not a journal record",
                                       path.string(), line_number));
    }
    if (line_number == 1) {
      if (j.value("type", "") != "header") {
        return Status::Error(fmt::format(
            "{}:1: not a tuning journal (no header line)", path.string()));
      }
      header = j;
      continue;
    }
    EvaluationRecord r;
    if (Status s = EvaluationRecord::FromJson(j, r); !s.ok()) {
      return Status::Error(
          fmt::format("{}:{}: {}", path.string(), line_number, s.reason()));
    }
    records.push_back(std::move(r));
  }
  if (line_number == 0) {
    return Status::Error(fmt::format("{}: empty journal", path.string()));
  }
  whole_bytes_ = static_cast<long>(whole);
  return Status::Ok();
}

Status Journal::PrepareAppend() {
  if (!file_ || whole_bytes_ < 0) return Status::Error("journal: not open");
  if (std::fflush(file_) != 0 || ftruncate(fileno(file_), whole_bytes_) != 0 ||
      std::fseek(file_, 0, SEEK_END) != 0) {
    return Status::Error(fmt::format("{}: cannot cut the torn last line: {}",
                                     path_.string(), std::strerror(errno)));
  }
  return Status::Ok();
}

Status Journal::Append(const EvaluationRecord& record) {
  return WriteLine(record.ToJson());
}

Status Journal::WriteLine(const nlohmann::json& line) {
  const std::string text = line.dump() + "\n";
  if (memory_) {
    memory_->Append(memory_name_, text);
    return Status::Ok();
  }
  if (!file_) return Status::Error("journal: not open");
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() ||
      std::fflush(file_) != 0 || fsync(fileno(file_)) != 0) {
    return Status::Error(fmt::format("{}: write failed: {}", path_.string(),
                                     std::strerror(errno)));
  }
  return Status::Ok();
}

}  // namespace avoidlab
