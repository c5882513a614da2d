#!/usr/bin/python3
"""Tuning with Optuna's TPE sampler through the bindings against
`avoidlab tune`'s NLopt study: the same parameter space, objective, number
of evaluations and training runs, both validated on the same held-out runs.
Prints the held-out objective of each (mean of the per-run losses, with a
95 % interval) and the paired difference.

  /usr/bin/python3 examples/python/optuna_vs_nlopt.py [STUDY.toml]
      [--evaluations N] [--runs R] [--validation-runs V]

Default study: experiments/studies/table2_spherical_ekf.toml with its own
budget (200 evaluations x 1000 training runs, 1000 held-out runs).
"""
import argparse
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
    args = p.parse_args()
    config = avoidlab.Config.load(args.study)
    for key, value in (("tuning.max_evaluations", args.evaluations),
                       ("monte_carlo.runs", args.runs),
                       ("tuning.validation_runs", args.validation_runs)):
        if value is not None:
            config.set(key, value)
    n = config.get("tuning.max_evaluations")
    runs, seed = config.get("monte_carlo.runs"), config.get("monte_carlo.seed")
    v_runs = config.get("tuning.validation_runs")
    v_seed = config.get("tuning.validation_seed")
    space = avoidlab.tuning_space(config)

    start = time.time()
    nlopt = avoidlab.tune(config, threads=args.threads)
    nlopt_seconds = time.time() - start
    nlopt_config = nlopt.tuned_config()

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

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=1))
    # Both start from the config's values, as NLopt's local search does.
    study.enqueue_trial({key: config.get(key) for key, *_ in space})
    start = time.time()
    study.optimize(trial_objective, n_trials=n)
    optuna_seconds = time.time() - start
    optuna_config = config.copy().update(study.best_params)

    held_out = {name: avoidlab.objective(c, v_runs, v_seed, args.threads)
                for name, c in (("untuned", config), ("nlopt", nlopt_config),
                                ("optuna", optuna_config))}
    search = [e for e in nlopt.journal if e.get("phase") == "search"]
    # The bindings' per-run losses average to the tuner's own validation.
    tuned = [e for e in nlopt.journal if e.get("phase") == "validation"
             and e.get("label") == "tuned"][0]["objective"]
    assert abs(held_out["nlopt"].mean() - tuned) < 1e-9, (
        held_out["nlopt"].mean(), tuned)
    print(f"{n} evaluations x {runs} training runs (seed {seed}); held out: "
          f"{v_runs} runs (seed {v_seed}); objective {config.get('tuning.objective')}")
    print("| tuner | best training objective | held-out objective [95 % CI] | wall s |")
    print("|---|---|---|---|")
    print("| untuned | - | {:.3f} [{:.3f}, {:.3f}] | - |".format(
        *interval(held_out["untuned"])))
    print("| NLopt {} | {:.3f} | {:.3f} [{:.3f}, {:.3f}] | {:.0f} |".format(
        config.get("tuning.algorithm"),
        min(e["objective"] for e in search), *interval(held_out["nlopt"]),
        nlopt_seconds))
    print("| Optuna TPE | {:.3f} | {:.3f} [{:.3f}, {:.3f}] | {:.0f} |".format(
        study.best_value, *interval(held_out["optuna"]), optuna_seconds))
    d = held_out["optuna"] - held_out["nlopt"]
    m, lo, hi = interval(d)
    better = "Optuna" if hi < 0 else "NLopt" if lo > 0 else "neither (the interval holds 0)"
    print(f"paired held-out difference Optuna - NLopt: {m:+.3f} "
          f"[{lo:+.3f}, {hi:+.3f}]; better: {better}")


if __name__ == "__main__":
    main()
