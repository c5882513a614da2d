#include "avoidlab/comparison/compare_study.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "avoidlab/record/success_bands.h"
#include "avoidlab/stats/paired_statistics.h"
#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/study/progress_line.h"

namespace avoidlab {

std::vector<bool> BandIndicators(const std::vector<EpisodeResult>& results,
                                 int band, int obstacle) {
  std::vector<bool> hits;
  hits.reserve(results.size());
  for (const EpisodeResult& r : results) {
    hits.push_back(BandSuccess(r, band, obstacle));
  }
  return hits;
}

double WidestIntervalOfInterest(const std::vector<VariantOutcome>& variants,
                                int baseline, int reference) {
  double widest = 0.0;
  const auto& base = variants[static_cast<std::size_t>(baseline)].results;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    if (static_cast<int>(v) == reference) continue;
    const auto& results = variants[v].results;
    for (int band = 1; band <= kBandCount; ++band) {
      const std::vector<bool> hits = BandIndicators(results, band, -1);
      const long long k = std::count(hits.begin(), hits.end(), true);
      const Proportion p =
          WilsonProportion(k, static_cast<long long>(hits.size()));
      widest = std::max(widest, p.hi - p.lo);
      if (static_cast<int>(v) == baseline) continue;
      const PairedDifference d = NewcombePairedDifference(
          CountPairs(BandIndicators(base, band, -1), hits));
      widest = std::max(widest, 100.0 * (d.hi - d.lo));
    }
  }
  return widest;
}

Status PreflightComparison(const ComparePlan& plan, int threads) {
  const int n = static_cast<int>(plan.variants.size());
  if (n == 0) return Status::Ok();
  if (Status s = PreflightMemory(plan.variants[0].config,
                                 {ResolveThreadCount(threads), n});
      !s.ok()) {
    return Status::Error(fmt::format("{}: [[compare.variant]] x {}: {}",
                                     plan.source, n, s.reason()));
  }
  return Status::Ok();
}

CompareOutcome RunComparison(const ComparePlan& plan,
                             const CompareRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CompareOutcome out;
  out.threads = ResolveThreadCount(options.threads);
  for (const CompareVariant& v : plan.variants) {
    if (const std::string why = OneWorkerReason(v.config); !why.empty()) {
      out.one_worker.push_back(v.name + ": " + why);
    }
  }
  const SequentialOptions& seq = plan.sequential;
  const long long total =
      seq.enabled ? seq.max_runs : plan.base.monte_carlo.runs;
  // Built in place: moving a local outcome trips a false
  // -Wmaybe-uninitialized of GCC 12 at -O3.
  for (const CompareVariant& v : plan.variants) {
    VariantOutcome& o = out.variants.emplace_back();
    o.name = v.name;
    o.aggregate.emplace(v.config.scenario.obstacles + 1, v.config);
  }
  long long done = 0;
  while (done < total) {
    const long long batch =
        std::min(total - done, seq.enabled ? seq.batch : total);
    ++out.batches;
    for (std::size_t i = 0; i < plan.variants.size(); ++i) {
      VariantOutcome& o = out.variants[i];
      Config config = plan.variants[i].config;
      config.metrics.enabled = true;
      config.monte_carlo.runs = batch;
      const std::string label =
          seq.enabled
              ? fmt::format("{} (runs {}-{})", o.name, done, done + batch - 1)
              : o.name;
      ProgressLine progress(label, options.quiet);
      MonteCarloCallbacks callbacks;
      callbacks.on_run_in_order = [&o](EpisodeResult& r) {
        if (r.series) o.aggregate->Add(*r.series);
        r.series.reset();
      };
      callbacks.on_progress = [&](long long n, long long of) {
        progress.Update(n, of);
      };
      callbacks.stop_requested = options.stop_requested;
      const auto v0 = std::chrono::steady_clock::now();
      std::vector<EpisodeResult> results =
          RunMonteCarlo(config, out.threads, callbacks, done);
      o.wall_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - v0)
              .count();
      if (static_cast<long long>(results.size()) < batch) {
        out.interrupted = true;
        return out;
      }
      for (EpisodeResult& r : results) o.results.push_back(std::move(r));
    }
    done += batch;
    if (!seq.enabled) {
      out.stopping_rule =
          fmt::format("fixed run count: {} runs per variant", done);
      break;
    }
    out.widest_interval = WidestIntervalOfInterest(
        out.variants, plan.baseline_index, plan.reference_index);
    if (out.widest_interval < seq.width) {
      out.stopping_rule = fmt::format(
          "sequential: every interval of interest (Wilson intervals of "
          "S-1..S-5 for all obstacles, paired differences against the "
          "baseline) narrower than {} points after {} runs per variant "
          "({} batches of up to {})",
          seq.width, done, out.batches, seq.batch);
      break;
    }
    if (done >= total) {
      out.stopping_rule = fmt::format(
          "sequential: run budget of {} runs per variant spent; the widest "
          "interval of interest is still {:.1f} points (target {})",
          total, out.widest_interval, seq.width);
    }
  }
  out.runs = done;
  if (!seq.enabled) {
    out.widest_interval = WidestIntervalOfInterest(
        out.variants, plan.baseline_index, plan.reference_index);
  }
  for (VariantOutcome& o : out.variants) o.summary = Summarize(o.results);
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  return out;
}

}  // namespace avoidlab
