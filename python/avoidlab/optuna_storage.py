"""A tuning journal as an Optuna study, so that Optuna's own tools (its
visualisation functions, its dashboard, its RDB storage) read avoidlab's
tuning studies (docs/python.md, Tuning studies in Optuna).

    study = avoidlab.optuna_storage.journal_to_optuna(
        "results/tune/journal.jsonl", storage="sqlite:///optuna.db")
    optuna.visualization.matplotlib.plot_optimization_history(study)

Each evaluation on the training runs (the baseline and the search) is a
finished trial: its parameters (float or integer distributions over the
journal's search bounds, log where the search is), its objective as the
value, and its phase, label, index, loss terms, runs and wall time as user
attributes. A non-finite objective is a failed trial. The validations are
on other runs, so they are the study's user attributes, not trials.
Needs python3-optuna (Debian 12: 3.1).
"""

from __future__ import annotations

import json
import math
import os
from typing import TYPE_CHECKING, Any, Optional, Union

from .database import StoredStudy

if TYPE_CHECKING:
    import optuna

PathLike = Union[str, "os.PathLike[str]"]

#: The phases whose evaluations are trials (the same training runs).
TRIAL_PHASES = ("baseline", "search")


def _read_journal(path: PathLike) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    header: Optional[dict[str, Any]] = None
    records = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            try:
                j = json.loads(line)
            except json.JSONDecodeError as e:
                raise ValueError(f"{os.fspath(path)}:{number}: not JSON ({e.msg})") from None
            if j.get("type") == "evaluation":
                records.append(j)
            elif number == 1:
                header = j
    if header is None or "parameters" not in header:
        raise ValueError(f"{os.fspath(path)}:1: not a tuning journal's header")
    return header, records


def journal_to_optuna(journal: Union[PathLike, StoredStudy],
                      storage: Optional[str] = None,
                      study_name: Optional[str] = None,
                      part: str = "") -> "optuna.Study":
    """An Optuna study made from a tuning journal.

    journal: a journal.jsonl, or a tuning study of the study database
        (``part`` names a journal below it, "tuning/ekf" of a tuned
        comparison).
    storage: an Optuna storage URL ("sqlite:///optuna.db"); None keeps it
        in memory.
    study_name: default "avoidlab-<label>" (the folder's name, or the
        journal file's stem).
    """
    import optuna
    from optuna.distributions import FloatDistribution, IntDistribution

    if isinstance(journal, StoredStudy):
        header = journal.journal_header(part)
        if header is None:
            raise ValueError(f"study {journal.id} has no tuning journal"
                             f"{' in part ' + part if part else ''}")
        records = journal.evaluation_records(part)
        name = study_name or f"avoidlab-{journal.label}"
    else:
        header, records = _read_journal(journal)
        name = study_name or f"avoidlab-{os.path.basename(os.path.dirname(os.path.abspath(journal)))}"
    parameters = header["parameters"]
    trials = [r for r in records if r.get("phase") in TRIAL_PHASES]

    # The journal's bounds, widened to every value flown (a start point
    # may lie outside the searched bounds).
    distributions: dict[str, Any] = {}
    for i, p in enumerate(parameters):
        values = [r["physical"][i] for r in trials if i < len(r.get("physical", []))]
        lo = min([p["lo"], *values])
        hi = max([p["hi"], *values])
        log = p.get("scale") == "log"
        if p.get("integer"):
            distributions[p["key"]] = IntDistribution(int(math.floor(lo)), int(math.ceil(hi)), log=log)
        else:
            distributions[p["key"]] = FloatDistribution(float(lo), float(hi), log=log)

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(storage=storage, study_name=name,
                                direction="minimize")
    study.set_user_attr("objective", header.get("objective", ""))
    study.set_user_attr("training", header.get("training", {}))
    study.set_user_attr("validation", header.get("validation", {}))
    for r in records:
        if r.get("phase") == "validation":
            study.set_user_attr(f"validation_{r.get('label', '')}",
                                {"objective": r.get("objective"),
                                 "terms": r.get("terms", {})})
    for r in trials:
        params = {}
        for i, p in enumerate(parameters):
            value = r["physical"][i]
            params[p["key"]] = int(round(value)) if p.get("integer") else float(value)
        objective = r.get("objective")
        finite = isinstance(objective, (int, float)) and math.isfinite(objective)
        value = float(objective) if finite and objective is not None else None
        timing = r.get("timing", {})
        study.add_trial(optuna.trial.create_trial(
            params=params, distributions=distributions,
            value=value,
            state=(optuna.trial.TrialState.COMPLETE if finite
                   else optuna.trial.TrialState.FAIL),
            user_attrs={"phase": r.get("phase", ""),
                        "label": r.get("label", ""),
                        "index": r.get("index", 0),
                        "terms": r.get("terms", {}),
                        "runs": r.get("details", {}).get("runs"),
                        "wall_seconds": timing.get("wall_seconds")}))
    return study
