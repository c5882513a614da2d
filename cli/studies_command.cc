// `avoidlab studies`: the study database from the command line: the
// studies listed and filtered, one shown, two compared (only the settings
// that differ, their bands side by side, paired tests on common runs),
// earlier study folders imported.

#include <fmt/format.h>

#include <iostream>

#include "avoidlab/cli/commands.h"
#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/database/study_diff.h"
#include "avoidlab/database/study_import.h"

namespace avoidlab {
namespace {

std::string DatabasePath(const StudiesFlags& flags) {
  return flags.db.empty() ? DefaultStudyDatabase("results/study") : flags.db;
}

std::string Wall(double seconds) {
  if (seconds <= 0.0) return "";
  if (seconds < 120.0) return fmt::format("{:.1f} s", seconds);
  if (seconds < 7200.0) return fmt::format("{:.1f} min", seconds / 60.0);
  return fmt::format("{:.1f} h", seconds / 3600.0);
}

std::string Git(const StudyRow& row) {
  return row.git.substr(0, 10) + (row.git_dirty ? "+" : "");
}

std::string BandText(const Proportion& p) {
  return fmt::format("{:5.1f} [{:5.1f}, {:5.1f}]", p.percent, p.lo, p.hi);
}

std::string PartName(const std::string& part) {
  return part.empty() ? "(the study)" : part;
}

void PrintBands(const std::vector<PartBands>& parts) {
  std::cout << fmt::format("  {:<24} {:>6} {:>6}", "part", "runs", "failed");
  for (int b = 1; b <= kBandCount; ++b) {
    std::cout << fmt::format("  S-{} %", b);
  }
  std::cout << "\n";
  for (const PartBands& p : parts) {
    std::cout << fmt::format("  {:<24} {:>6} {:>6}", PartName(p.part), p.runs,
                             p.failed);
    for (const Proportion& band : p.bands) {
      std::cout << fmt::format("  {:5.1f}", band.percent);
    }
    std::cout << "\n";
  }
}

int List(StudyDatabase& database, const StudiesFlags& flags) {
  StudyFilter filter{flags.command, flags.status, flags.grep, flags.last, {}};
  for (const std::string& where : flags.where) {
    const std::size_t eq = where.find('=');
    if (eq == std::string::npos || eq == 0) {
      return BadInput(Status::Error(fmt::format(
          "--where {}: expected key.path=value (guidance.law=ngg)", where)));
    }
    filter.where.emplace_back(where.substr(0, eq), where.substr(eq + 1));
  }
  std::vector<StudyRow> rows;
  if (Status s = database.List(filter, rows); !s.ok()) return Failure(s);
  if (rows.empty()) {
    std::cout << database.path() << ": no studies"
              << (filter.command.empty() && filter.status.empty() &&
                          filter.text.empty() && filter.where.empty()
                      ? ""
                      : " match")
              << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "{:>4}  {:<9} {:<11} {:<20} {:>6} {:>6} {:>9}  "
      "{:<11} {}\n",
      "id", "command", "status", "started (UTC)", "runs", "seed", "wall", "git",
      "folder");
  for (const StudyRow& r : rows) {
    std::cout << fmt::format(
        "{:>4}  {:<9} {:<11} {:<20} {:>6} {:>6} {:>9}  {:<11} {}\n", r.id,
        r.command, r.status, r.started_utc, r.runs, r.seed,
        Wall(r.wall_seconds), Git(r), r.directory);
  }
  return kExitOk;
}

void PrintSettings(const std::vector<SettingDifference>& differences,
                   const std::string& a, const std::string& b) {
  std::size_t width = 3;
  for (const SettingDifference& d : differences) {
    width = std::max(width, d.key.size());
  }
  std::cout << fmt::format("  {:<{}}  {:<24} {}\n", "key", width, a, b);
  for (const SettingDifference& d : differences) {
    std::cout << fmt::format("  {:<{}}  {:<24} {}\n", d.key, width, d.a, d.b);
  }
}

int Show(StudyDatabase& database, long long id, bool full_config) {
  StudyRow r;
  if (Status s = database.Get(id, r); !s.ok()) return BadInput(s);
  const nlohmann::json build = r.manifest.value("build", nlohmann::json());
  std::cout << fmt::format(
      "study {}: {}{}, {}\n  folder   {}\n  started  {}{}{}\n", r.id, r.command,
      r.label == r.command ? "" : " " + r.label, r.status, r.directory,
      r.started_utc,
      r.finished_utc.empty() ? "" : ", finished " + r.finished_utc,
      r.wall_seconds > 0 ? " (" + Wall(r.wall_seconds) + ")" : "");
  std::cout << fmt::format(
      "  build    avoidlab {}, git {}{}, {}; host {}, {} threads\n", r.version,
      r.git, r.git_dirty ? " (uncommitted changes)" : "",
      build.value("build_type", "?"), r.host, r.threads);
  std::cout << fmt::format("  runs     {} (seed {}); config hash {}\n", r.runs,
                           r.seed, r.config_hash);
  std::string command;
  for (const nlohmann::json& arg :
       r.manifest.value("invocation", nlohmann::json::array())) {
    command += (command.empty() ? "" : " ") + arg.get<std::string>();
  }
  std::cout << "  command  " << command << "\n";
  if (!r.note.empty()) std::cout << "  note     " << r.note << "\n";
  const nlohmann::json config = r.manifest.value("config", nlohmann::json());
  if (full_config) {
    std::cout << "\n" << r.manifest.value("config_toml", "") << "\n";
  } else {
    const std::vector<SettingDifference> differences =
        DifferingSettings(ConfigToJson(Config{}), config);
    std::cout << "\nSettings that differ from the default (--config prints "
                 "them all):\n";
    if (differences.empty()) std::cout << "  none\n";
    if (!differences.empty()) PrintSettings(differences, "default", "study");
  }
  std::vector<PartBands> bands;
  if (Status s = ReadStudyBands(database, id, bands); !s.ok()) {
    return Failure(s);
  }
  if (!bands.empty()) {
    std::cout << "\nBands (every obstacle at once; failed runs count as "
                 "outside; `studies diff` gives their intervals):\n";
    PrintBands(bands);
  }
  std::vector<StoredTable> tables;
  if (Status s = database.Tables(id, tables); !s.ok()) return Failure(s);
  std::cout << "\nTables:";
  if (tables.empty()) std::cout << " none";
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const StoredTable& t = tables[i];
    std::cout << fmt::format("{} {}{} ({} rows)", i == 0 ? "" : ",", t.name,
                             t.part.empty() ? "" : "@" + t.part, t.rows);
  }
  std::vector<EvaluationRecord> evaluations;
  if (Status s = database.Evaluations(id, "", evaluations); !s.ok()) {
    return Failure(s);
  }
  if (!evaluations.empty()) {
    std::cout << fmt::format("\nTuning evaluations: {}", evaluations.size());
  }
  std::vector<std::pair<std::string, std::string>> files;
  if (Status s = database.Files(id, files); !s.ok()) return Failure(s);
  std::cout << "\nFiles:";
  if (files.empty()) std::cout << " none";
  for (const auto& [name, text] : files) std::cout << " " << name;
  std::cout << "\n";
  return kExitOk;
}

int Diff(StudyDatabase& database, long long a, long long b) {
  StudyRow ra, rb;
  if (Status s = database.Get(a, ra); !s.ok()) return BadInput(s);
  if (Status s = database.Get(b, rb); !s.ok()) return BadInput(s);
  std::cout << fmt::format(
      "A = study {} ({} {}, {})\nB = study {} ({} {}, "
      "{})\n",
      ra.id, ra.command, ra.directory, ra.status, rb.id, rb.command,
      rb.directory, rb.status);
  if (ra.git != rb.git || ra.git_dirty != rb.git_dirty) {
    std::cout << fmt::format("builds differ: A git {}, B git {}\n", Git(ra),
                             Git(rb));
  }
  const std::vector<SettingDifference> differences =
      DifferingSettings(ra.manifest.value("config", nlohmann::json()),
                        rb.manifest.value("config", nlohmann::json()));
  std::cout << "\nSettings that differ";
  if (differences.empty()) {
    std::cout << ": none (the same config, hash " << ra.config_hash << ")\n";
  } else {
    std::cout << fmt::format(" ({} of them):\n", differences.size());
    PrintSettings(differences, "A", "B");
  }
  std::vector<PartBands> bands_a, bands_b;
  if (Status s = ReadStudyBands(database, a, bands_a); !s.ok()) {
    return Failure(s);
  }
  if (Status s = ReadStudyBands(database, b, bands_b); !s.ok()) {
    return Failure(s);
  }
  if (bands_a.empty() && bands_b.empty()) {
    std::cout << "\nNo runs tables in either study: no bands to compare.\n";
    return kExitOk;
  }
  const std::string why = CommonRunsReason(ra, rb);
  std::cout << "\nBands side by side (every obstacle at once; failed runs "
               "count as outside)";
  std::cout << (why.empty() ? "; B - A paired on the common runs (same seed "
                              "and scenario: run i is the same encounter in "
                              "both), Newcombe 95 % interval, exact McNemar "
                              "p:\n"
                            : ":\n");
  std::vector<bool> matched_a(bands_a.size()), matched_b(bands_b.size());
  for (const auto& [i, j] : MatchParts(bands_a, bands_b)) {
    matched_a[i] = matched_b[j] = true;
    const PartBands& x = bands_a[i];
    const PartBands& y = bands_b[j];
    const PairedBands paired = why.empty() ? PairBands(x, y) : PairedBands{};
    std::cout << fmt::format(
        "\n  A {} ({} runs, {} failed)  vs  B {} ({} runs, {} failed){}\n",
        PartName(x.part), x.runs, x.failed, PartName(y.part), y.runs, y.failed,
        why.empty() ? fmt::format(", {} runs in common", paired.common) : "");
    std::cout << fmt::format("    {:<5} {:<22} {:<22}", "band", "A % [95 %]",
                             "B % [95 %]");
    if (paired.common > 0) {
      std::cout << fmt::format(" {:<24} {}", "B - A points [95 %]",
                               "McNemar p");
    }
    std::cout << "\n";
    for (int k = 0; k < kBandCount; ++k) {
      std::cout << fmt::format("    S-{:<3} {:<22} {:<22}", k + 1,
                               BandText(x.bands[k]), BandText(y.bands[k]));
      if (paired.common > 0) {
        const PairedDifference& d = paired.difference[k];
        std::cout << fmt::format(
            " {:<24} {:.3g}",
            fmt::format("{:+5.1f} [{:+5.1f}, {:+5.1f}]", 100.0 * d.difference,
                        100.0 * d.lo, 100.0 * d.hi),
            paired.p_value[k]);
      }
      std::cout << "\n";
    }
  }
  auto unmatched = [](const std::vector<PartBands>& parts,
                      const std::vector<bool>& matched, const char* who) {
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (matched[i]) continue;
      std::cout << fmt::format("\n  only in {}: {} ({} runs, {} failed):", who,
                               PartName(parts[i].part), parts[i].runs,
                               parts[i].failed);
      for (int k = 0; k < kBandCount; ++k) {
        std::cout << fmt::format(" S-{} {:.1f} %", k + 1,
                                 parts[i].bands[k].percent);
      }
      std::cout << "\n";
    }
  };
  unmatched(bands_a, matched_a, "A");
  unmatched(bands_b, matched_b, "B");
  if (!why.empty()) {
    std::cout << "\nNo paired tests: " << why
              << " (the bands are independent samples).\n";
  }
  return kExitOk;
}

int PrintTable(StudyDatabase& database, long long id, const std::string& name,
               const std::string& part) {
  StudyRow row;
  if (Status s = database.Get(id, row); !s.ok()) return BadInput(s);
  std::optional<Table> table;
  if (Status s = database.ReadTable(id, name, part, table); !s.ok()) {
    return Failure(s);
  }
  if (!table) {
    std::vector<StoredTable> tables;
    if (Status s = database.Tables(id, tables); !s.ok()) return Failure(s);
    std::string have;
    for (const StoredTable& t : tables) {
      have += fmt::format("{}{}{}", have.empty() ? "" : ", ", t.name,
                          t.part.empty() ? "" : " --part " + t.part);
    }
    return BadInput(Status::Error(fmt::format(
        "{}: study {} has no table {}{}; it has: {}", database.path(), id, name,
        part.empty() ? "" : " in part " + part, have.empty() ? "none" : have)));
  }
  std::cout << TableCsv(*table);
  return kExitOk;
}

int Import(StudyDatabase& database, const std::vector<std::string>& dirs) {
  int failures = 0;
  for (const std::string& dir : dirs) {
    long long id = 0;
    bool existed = false;
    if (Status s = ImportStudyFolder(database, dir, id, existed); !s.ok()) {
      std::cerr << ProgramName() << ": error: " << s.reason() << "\n";
      ++failures;
      continue;
    }
    std::cout << fmt::format(
        "{}: {} study {}\n", dir,
        existed ? "already in the database as" : "imported as", id);
  }
  return failures == 0 ? kExitOk : kExitBadInput;
}

}  // namespace

int StudiesCommand(const StudiesFlags& flags) {
  const bool write = flags.action == "import";
  std::unique_ptr<StudyDatabase> database;
  if (Status s = StudyDatabase::Open(DatabasePath(flags), write, database);
      !s.ok()) {
    return BadInput(s);
  }
  if (flags.action == "show")
    return Show(*database, flags.ids[0], flags.config);
  if (flags.action == "diff") {
    return Diff(*database, flags.ids[0], flags.ids[1]);
  }
  if (flags.action == "import") return Import(*database, flags.dirs);
  if (flags.action == "table") {
    return PrintTable(*database, flags.ids[0], flags.table, flags.part);
  }
  return List(*database, flags);
}

}  // namespace avoidlab
