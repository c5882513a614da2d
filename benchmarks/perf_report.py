#!/usr/bin/env python3
"""The performance report: Google Benchmark JSON of avoidlab_benchmarks ->
a Markdown section and a cost-against-accuracy plot.

  benchmarks/perf_report.py --run build/release/benchmarks/avoidlab_benchmarks \
      --avoidlab build/release/cli/avoidlab --out results/perf
  benchmarks/perf_report.py --json bench.json --out results/perf

Writes DIR/performance.md (the machine, the command, the propagators with
their ns per interval and covariance error, the estimator steps, the
episodes, Monte Carlo throughput and, with --avoidlab, the 1- and 2-thread
`avoidlab mc` speed-up) and DIR/cost_accuracy.png (every propagator setting:
time per interval against its worst covariance error, log-log).
--update-doc docs/performance.md replaces the text between that file's
`<!-- perf-report:start -->` and `<!-- perf-report:end -->` markers with
the Markdown, so its section is this script's output (--update-readme is
the old name of --update-doc, kept as an alias).
"""

import argparse
import json
import os
import pathlib
import platform
import re
import subprocess
import sys
import tempfile
import time

START = "<!-- perf-report:start -->"
END = "<!-- perf-report:end -->"
UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def fail(message):
    print(f"perf_report: {message}", file=sys.stderr)
    sys.exit(2)


def run_benchmarks(binary, out_json):
    if not os.access(binary, os.X_OK):
        fail(f"{binary}: not an executable (build it: scripts/build.sh release)")
    cmd = [binary, "--benchmark_format=json", f"--benchmark_out={out_json}",
           "--benchmark_out_format=json"]
    print("perf_report: running " + " ".join(cmd), file=sys.stderr)
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, check=False)
    if done.returncode != 0:
        fail(f"{binary} exited with {done.returncode}")


def load(path):
    try:
        data = json.loads(pathlib.Path(path).read_text())
    except (OSError, ValueError) as e:
        fail(f"{path}: not a Google Benchmark JSON file ({e})")
    if "benchmarks" not in data:
        fail(f"{path}: no 'benchmarks' array")
    return data


def base_name(row):
    """The benchmark's name without the budget suffixes."""
    name = row.get("run_name", row["name"])
    return re.sub(r"/(min_time:[^/]+|repeats:\d+|iterations:\d+|real_time)", "", name)


def figures(data):
    """name -> (ns, counters): the median of repeated rows, else the row."""
    rows = {}
    for row in data["benchmarks"]:
        if row.get("error_occurred"):
            continue
        aggregate = row.get("aggregate_name")
        if row.get("run_type") == "aggregate" and aggregate != "median":
            continue
        name = base_name(row)
        if name in rows and aggregate != "median":
            continue
        ns = row["real_time"] * UNIT_NS.get(row.get("time_unit", "ns"), 1.0)
        rows[name] = (ns, row)
    return rows


def propagator_table(rows):
    settings = {}
    for name, (ns, row) in rows.items():
        m = re.match(r"BM_Propagator/(.+)/(prerun|close)$", name)
        if m:
            entry = settings.setdefault(m.group(1), {})
            entry[m.group(2)] = ns
            entry["error"] = row.get("P_rel_err")
    return settings


def thread_speedup(avoidlab, runs):
    seconds, tables = {}, {}
    with tempfile.TemporaryDirectory(prefix="perf_report_") as tmp:
        for threads in (1, 2):
            d = pathlib.Path(tmp) / f"threads{threads}"
            cmd = [avoidlab, "mc", "--runs", str(runs), "--seed", "1", "--threads",
                   str(threads), "--out", str(d), "--quiet"]
            start = time.perf_counter()
            done = subprocess.run(cmd, stdout=subprocess.DEVNULL, check=False)
            seconds[threads] = time.perf_counter() - start
            if done.returncode != 0:
                fail(f"{' '.join(cmd)} exited with {done.returncode}")
            tables[threads] = (d / "runs.csv").read_bytes()
    return seconds[1], seconds[2], tables[1] == tables[2]


def machine():
    model = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def markdown(data, rows, command, speedup, runs):
    lines = []
    ctx = data.get("context", {})
    lines.append(f"Measured on {machine()}, {ctx.get('date', '')}; load average "
                 f"{', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))} "
                 f"(a shared machine: about ±10 %). Re-measure with `{command}`.")
    lines.append("")
    lines.append("| propagator setting | ns per 0.02 s interval (pre-run / close pass) | P error (worst) |")
    lines.append("|---|---|---|")
    for name, e in propagator_table(rows).items():
        err = f"{e['error']:.2g}" if e.get("error") is not None else "–"
        lines.append(f"| {name} | {e.get('prerun', float('nan')):.0f} / "
                     f"{e.get('close', float('nan')):.0f} | {err} |")
    lines.append("")
    lines.append("| estimator predict + update (median of 5) | ns |")
    lines.append("|---|---|")
    for name, (ns, _) in rows.items():
        m = re.match(r"BM_(\w+Step)/(.+)$", name)
        if m and "Propagator" not in name:
            lines.append(f"| {m.group(1)} / {m.group(2)} | {ns:.0f} |")
    lines.append("")
    other = []
    for name, (ns, row) in rows.items():
        if name.startswith("BM_Episode/"):
            other.append(f"- One closed-loop episode, {name.split('/', 1)[1]}: {ns / 1e6:.1f} ms.")
        elif name.startswith("BM_ParticleFloor_"):
            label = name[len("BM_ParticleFloor_"):].split("/")[0].replace("_", " ")
            what = ("a resampling's three normals" if "normals" in label
                    else "one update's terms")
            other.append(f"- Particle filter floor, {label}: {ns / 1000:.2f} ns "
                         f"per particle ({what}; 1000 particles).")
        elif name.startswith("BM_GuidanceStep"):
            other.append(f"- Guidance step: {ns:.0f} ns.")
        elif name.startswith("BM_MonteCarloThroughput") and "runs_per_s" in row:
            other.append(f"- Monte Carlo (16 runs of the default study, 1 thread): "
                         f"{row['runs_per_s']:.1f} runs/s.")
    if speedup:
        one, two, same = speedup
        other.append(f"- `avoidlab mc --runs {runs}` on the same runs: {runs / one:.1f} "
                     f"runs/s on 1 thread, {runs / two:.1f} on 2, speed-up "
                     f"{one / two:.2f}; runs.csv {'byte-identical' if same else 'DIFFERS'}.")
    lines.extend(other)
    return "\n".join(lines) + "\n"


def plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("perf_report: matplotlib missing, no plot", file=sys.stderr)
        return False
    table = propagator_table(rows)
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, e in table.items():
        if e.get("error") is None or "close" not in e:
            continue
        family = name.split("/")[0]
        marker = {"rk4": "o", "cvode": "s", "discrete": "^"}.get(family, "x")
        ax.scatter(e["error"], e["close"], marker=marker)
        ax.annotate(name, (e["error"], e["close"]), fontsize=6,
                    xytext=(3, 2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("worst covariance error against the tight CVODE reference")
    ax.set_ylabel("ns per 0.02 s interval (close pass)")
    ax.set_title("Propagators: cost against accuracy")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    return True


def update_doc(doc, text):
    content = pathlib.Path(doc).read_text()
    if START not in content or END not in content:
        fail(f"{doc}: no {START} ... {END} markers")
    head, rest = content.split(START, 1)
    _, tail = rest.split(END, 1)
    pathlib.Path(doc).write_text(head + START + "\n" + text + END + tail)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--json", help="a Google Benchmark JSON file")
    source.add_argument("--run", metavar="BINARY", help="run avoidlab_benchmarks first")
    parser.add_argument("--avoidlab", help="avoidlab binary: measure the 1- and 2-thread mc speed-up")
    parser.add_argument("--runs", type=int, default=400, help="runs of that mc (default 400)")
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--update-doc", "--update-readme", dest="update_doc", metavar="FILE",
                        help="replace the marked section of FILE (docs/performance.md); "
                        "--update-readme is the old name")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.run:
        json_path = out / "benchmarks.json"
        run_benchmarks(args.run, json_path)
        command = f"benchmarks/perf_report.py --run {args.run}"
    else:
        json_path = args.json
        command = f"benchmarks/perf_report.py --json {args.json}"
    if args.avoidlab:
        command += f" --avoidlab {args.avoidlab}"
    command += " --out DIR"
    data = load(json_path)
    rows = figures(data)
    if not rows:
        fail(f"{json_path}: no benchmark rows")
    speedup = thread_speedup(args.avoidlab, args.runs) if args.avoidlab else None
    text = markdown(data, rows, command, speedup, args.runs)
    (out / "performance.md").write_text(text)
    made = plot(rows, out / "cost_accuracy.png")
    if args.update_doc:
        update_doc(args.update_doc, text)
    print(f"perf_report: wrote {out / 'performance.md'}"
          + (f" and {out / 'cost_accuracy.png'}" if made else ""), file=sys.stderr)


if __name__ == "__main__":
    main()
