#!/usr/bin/python3
"""Tuning with Optuna's TPE sampler through the bindings against
`avoidlab tune`'s own study: the same parameter space, objective, number
of evaluations and training runs, both validated on the same held-out runs.
Prints the held-out objective of each (mean of the per-run losses, with a
95 % interval) and the paired difference.

  /usr/bin/python3 examples/python/optuna_vs_nlopt.py [STUDY.toml]
      [--overlay O.toml ...] [--evaluations N] [--runs R]
      [--validation-runs V] [--tuned DIR] [--optuna-seed K]
      [--save-optuna F.json | --optuna-best F.json]

Default study: experiments/studies/table2_spherical_ekf.toml with its own
budget (200 evaluations x 1000 training runs, 1000 held-out runs) and its
search (raced TPE); --overlay applies overlays to `avoidlab tune`'s side
only, e.g. experiments/studies/search_sbplx.toml for NLopt's SBPLX; a
--runs other than the last racing stage turns racing off on that side;
--tuned takes that side from a finished `avoidlab tune --out DIR` of the
same study instead of tuning again. --save-optuna writes Optuna's best
parameters and held-out per-run losses, --optuna-best reads the
parameters back instead of searching again (then no wall time is shown).
"""
import argparse
import json
import math
import pathlib
import time

import numpy as np
import optuna

import avoidlab

ROOT = pathlib.Path(__file__).resolve().parents[2]


def interval(losses):
    """mean and its 95 % normal interval."""
    m = float(np.mean(losses))
    h = 1.96 * float(np.std(losses, ddof=1)) / math.sqrt(len(losses))
    return m, m - h, m + h


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("study", nargs="?",
                   default=ROOT / "experiments/studies/table2_spherical_ekf.toml")
    p.add_argument("--evaluations", type=int)
    p.add_argument("--runs", type=int)
    p.add_argument("--validation-runs", type=int)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--overlay", action="append", default=[])
    p.add_argument("--tuned", type=pathlib.Path)
    p.add_argument("--optuna-seed", type=int, default=1)
    p.add_argument("--save-optuna", type=pathlib.Path)
    p.add_argument("--optuna-best", type=pathlib.Path)
    args = p.parse_args()
    config = avoidlab.Config.load(args.study)
    for key, value in (("tuning.max_evaluations", args.evaluations),
                       ("monte_carlo.runs", args.runs),
                       ("tuning.validation_runs", args.validation_runs)):
        if value is not None:
            config.set(key, value)
    # Optuna flies every trial on every training run: no racing on its side.
    config.set("tuning.stages", [])
    n = config.get("tuning.max_evaluations")
    runs, seed = config.get("monte_carlo.runs"), config.get("monte_carlo.seed")
    v_runs = config.get("tuning.validation_runs")
    v_seed = config.get("tuning.validation_seed")
    space = avoidlab.tuning_space(config)

    tune_config = avoidlab.Config.load(args.study, args.overlay)
    for key in ("tuning.max_evaluations", "monte_carlo.runs",
                "tuning.validation_runs"):
        tune_config.set(key, config.get(key))
    stages = tune_config.get("tuning.stages")
    if stages and stages[-1] != runs:
        # Racing's last stage is the training run count: with another
        # --runs, avoidlab's side flies every candidate on every run.
        print(f"--runs {runs}: racing's stages {stages} end at "
              f"{stages[-1]} runs; avoidlab tune races no candidate")
        tune_config.set("tuning.stages", [])
    if args.tuned:
        with open(args.tuned / "journal.jsonl") as f:
            journal = [json.loads(line) for line in f]
        nlopt_config = avoidlab.Config.load(
            args.study, [*args.overlay, args.tuned / "tuned.toml"])
        nlopt_seconds = math.nan
    else:
        start = time.time()
        nlopt = avoidlab.tune(tune_config, threads=args.threads)
        nlopt_seconds = time.time() - start
        nlopt_config, journal = nlopt.tuned_config(), nlopt.journal

    def trial_objective(trial):
        c = config.copy()
        for key, lo, hi, scale, integer in space:
            if integer:
                c.set(key, trial.suggest_int(key, int(lo), int(hi),
                                             log=scale == "log"))
            else:
                c.set(key, trial.suggest_float(key, lo, hi,
                                               log=scale == "log"))
        return float(avoidlab.objective(c, runs, seed, args.threads,
                                        search=True).mean())

    if args.optuna_best:
        saved = json.loads(args.optuna_best.read_text())
        best_params, best_value = saved["best_params"], saved["best_value"]
        optuna_seconds = math.nan
    else:
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        study = optuna.create_study(
            sampler=optuna.samplers.TPESampler(seed=args.optuna_seed))
        # Both start from the config's values, as NLopt's local search does.
        study.enqueue_trial({key: config.get(key) for key, *_ in space})
        start = time.time()
        study.optimize(trial_objective, n_trials=n)
        optuna_seconds = time.time() - start
        best_params, best_value = study.best_params, study.best_value
    optuna_config = config.copy().update(best_params)

    held_out = {name: avoidlab.objective(c, v_runs, v_seed, args.threads)
                for name, c in (("untuned", config), ("nlopt", nlopt_config),
                                ("optuna", optuna_config))}
    if args.save_optuna:
        args.save_optuna.write_text(json.dumps(
            {"seed": args.optuna_seed, "best_params": best_params,
             "best_value": best_value, "seconds": optuna_seconds,
             "held_out_losses": held_out["optuna"].tolist()}) + "\n")
    search = [e for e in journal if e.get("phase") == "search"]
    # The bindings' per-run losses average to the tuner's own validation.
    tuned = [e for e in journal if e.get("phase") == "validation"
             and e.get("label") == "tuned"][0]["objective"]
    assert abs(held_out["nlopt"].mean() - tuned) < 1e-9, (
        held_out["nlopt"].mean(), tuned)
    print(f"{n} evaluations x {runs} training runs (seed {seed}); held out: "
          f"{v_runs} runs (seed {v_seed}); objective {config.get('tuning.objective')}")
    print("| tuner | best training objective | held-out objective [95 % CI] | wall s |")
    print("|---|---|---|---|")
    print("| untuned | - | {:.3f} [{:.3f}, {:.3f}] | - |".format(
        *interval(held_out["untuned"])))
    stages = tune_config.get("tuning.stages")
    print("| avoidlab tune {}{} | {:.3f} | {:.3f} [{:.3f}, {:.3f}] | {:.0f} |".format(
        tune_config.get("tuning.algorithm"),
        f", raced {list(stages)}" if stages else "",
        min(e["objective"] for e in search), *interval(held_out["nlopt"]),
        nlopt_seconds))  # nan: taken from --tuned
    print("| Optuna TPE | {:.3f} | {:.3f} [{:.3f}, {:.3f}] | {:.0f} |".format(
        best_value, *interval(held_out["optuna"]), optuna_seconds))
    d = held_out["optuna"] - held_out["nlopt"]
    m, lo, hi = interval(d)
    better = ("Optuna" if hi < 0 else "avoidlab tune" if lo > 0
              else "neither (the interval holds 0)")
    t = (m / (float(np.std(d, ddof=1)) / math.sqrt(len(d)))
         if np.any(d != d[0]) else 0.0)
    print(f"paired held-out difference Optuna - avoidlab tune: {m:+.3f} "
          f"[{lo:+.3f}, {hi:+.3f}], two-sided p = "
          f"{math.erfc(abs(t) / math.sqrt(2)):.2g}; better: {better}")


if __name__ == "__main__":
    main()
