#!/usr/bin/python3
"""Table 2 (one obstacle, DGG and NGG) in ten lines, plotted from the
DataFrame:  /usr/bin/python3 examples/python/table2.py [RUNS] [OUT.png]"""
import sys

import avoidlab

runs, out = (int(sys.argv[1]) if len(sys.argv) > 1 else 1000), (sys.argv[2] if len(sys.argv) > 2 else "table2.png")
bands = {law: avoidlab.monte_carlo(avoidlab.Config().set("guidance.law", law), runs=runs, seed=1, threads=2).bands
         for law in ("dgg", "ngg")}
for law, b in bands.items():
    print(law, " ".join(f"{r.band} {r.percent:.1f} [{r.wilson95_lo:.1f}, {r.wilson95_hi:.1f}]" for r in b[b.object == "all"].itertuples()))
import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt  # noqa: E401,E702
ax = plt.figure(figsize=(6, 3.5)).gca()
for i, (law, b) in enumerate(bands.items()):
    a = b[b.object == "all"]; ax.bar([k + 0.4 * i for k in range(5)], a.percent, 0.4, label=law.upper(), yerr=[a.percent - a.wilson95_lo, a.wilson95_hi - a.percent])  # noqa: E702
ax.set_xticks([k + 0.2 for k in range(5)], list(a.band)); ax.set_ylabel("% of runs"); ax.legend(); plt.savefig(out, dpi=120); print("wrote", out)  # noqa: E702
