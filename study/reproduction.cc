#include "avoidlab/study/reproduction.h"

#include <fmt/format.h>

#include <algorithm>

#include "avoidlab/study/manifest.h"
#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/study/study_directory.h"
#include "avoidlab/study/study_report.h"

namespace avoidlab {

Status CheckReproduction(const ReproductionRequest& request) {
  const Config& base = request.base;
  for (int table : request.tables) {
    if (table < 2 || table > 4) {
      return Status::Error(
          fmt::format("--tables: {} is not one of 2, 3, 4", table));
    }
  }
  for (const PaperStudy& st : kPaperStudies) {
    const Config config = PaperStudyConfig(base, st);
    if (Status s = PreflightMemory(
            config, {StudyThreadCount(config, base.monte_carlo.threads)});
        !s.ok()) {
      return s;
    }
  }
  return Status::Ok();
}

Status RunReproduction(const ReproductionRequest& request,
                       ReproductionOutcome& outcome, bool* bad_input) {
  outcome = ReproductionOutcome{};
  if (bad_input) *bad_input = true;
  if (Status s = CheckReproduction(request); !s.ok()) return s;
  if (bad_input) *bad_input = false;
  const Config& base = request.base;
  StudyDirectory dir =
      request.memory ? StudyDirectory(request.memory, OutputKind::kReproduce)
                     : StudyDirectory(request.out_dir, OutputKind::kReproduce);
  Manifest manifest(base, request.invocation);
  // First, so an interrupted or killed reproduction is recognised.
  if (Status s = dir.WriteManifest(manifest, "running", 1); !s.ok()) return s;
  // Pointers into it are kept per table: room for every study up front.
  outcome.studies.reserve(kPaperStudies.size());
  nlohmann::json& combined = outcome.summary;
  combined["runs_per_study"] = base.monte_carlo.runs;
  combined["seed"] = base.monte_carlo.seed;
  for (int table : {2, 3, 4}) {
    if (std::find(request.tables.begin(), request.tables.end(), table) ==
        request.tables.end()) {
      continue;
    }
    std::vector<const PaperStudy*> studies;
    for (const PaperStudy& st : kPaperStudies) {
      if (st.table == table) studies.push_back(&st);
    }
    std::vector<const StudyOutcome*> finished;
    for (const PaperStudy* st : studies) {
      ReproducedStudy& done = outcome.studies.emplace_back();
      done.study = st;
      const std::string id(st->id);
      StudyRequest study{
          PaperStudyConfig(base, *st),
          id,
          request.memory ? std::filesystem::path(id) : dir.Study(id).path(),
          request.quiet,
          request.invocation,
          request.resume,
          request.stop_requested};
      study.memory = request.memory;
      bool refused = false;
      if (Status s = RunStudy(study, done.outcome, &refused); !s.ok()) {
        if (bad_input) *bad_input = refused;
        return s;
      }
      if (done.outcome.interrupted) {
        outcome.interrupted = true;
        outcome.interrupted_study = id;
        outcome.wall_seconds = manifest.elapsed_seconds();
        return dir.WriteManifest(manifest, "interrupted", outcome.threads);
      }
      outcome.threads = done.outcome.threads;
      finished.push_back(&done.outcome);
      nlohmann::json entry = SummaryToJson(done.outcome.summary);
      entry["table"] = table;
      entry["published_percent"] = st->published;
      entry["published_columns"] =
          st->published_columns == 1
              ? nlohmann::json::array({"obstacle 1"})
              : nlohmann::json::array({"obstacle 1", "obstacle 2", "both"});
      entry["wall_seconds"] = done.outcome.wall_seconds;
      combined["studies"][id] = entry;
    }
    const std::string text = PaperTableReport(table, studies, finished) + "\n";
    if (request.on_table) request.on_table(text);
    outcome.tables_text += text;
  }
  outcome.wall_seconds = manifest.elapsed_seconds();
  const std::string closing = fmt::format(
      "Total wall time {:.1f} s on {}. Published numbers: Padhi & "
      "Gupta 2012, Tables 2-4 (1000 runs each). Choices the paper leaves "
      "open: experiments/paper/ASSUMPTIONS.md.\n",
      outcome.wall_seconds, ThreadsText(outcome.threads));
  if (request.on_table) request.on_table(closing);
  outcome.tables_text += closing;
  combined["wall_seconds"] = outcome.wall_seconds;
  Status s = dir.Stage("tables.txt", outcome.tables_text);
  if (s.ok()) s = dir.Stage("summary.json", combined.dump(2) + "\n");
  if (s.ok()) s = dir.StageManifest(manifest, "complete", outcome.threads);
  if (s.ok()) s = dir.Commit();
  return s;
}

}  // namespace avoidlab
