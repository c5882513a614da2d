// The page of `avoidlab report` (docs/report.md): reads the study's numbers
// from the JSON element #avoidlab-data and draws every section that has
// data with Chart.js. Nothing is fetched: the page works offline.
// window.avoidlabReport holds the data and every chart drawn (the browser
// test reads them); body[data-ready] is set once the page is built.
(function () {
  "use strict";

  const data = JSON.parse(document.getElementById("avoidlab-data").textContent);
  const root = document.getElementById("report");
  const charts = [];
  window.avoidlabReport = { data: data, charts: charts, ready: false };

  Chart.defaults.animation = false;
  Chart.defaults.font.family = "system-ui, sans-serif";
  Chart.defaults.plugins.legend.labels.boxWidth = 14;

  const palette = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                   "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"];
  const colour = (i, alpha) => {
    const hex = palette[i % palette.length];
    if (alpha === undefined) return hex;
    const n = parseInt(hex.slice(1), 16);
    return `rgba(${n >> 16}, ${(n >> 8) & 255}, ${n & 255}, ${alpha})`;
  };
  const bandLabels = ["S-1", "S-2", "S-3", "S-4", "S-5"];

  // --- building blocks -----------------------------------------------------
  function el(tag, attributes, children) {
    const node = document.createElement(tag);
    for (const [key, value] of Object.entries(attributes || {})) {
      if (value !== undefined && value !== null) node.setAttribute(key, value);
    }
    for (const child of [].concat(children || [])) {
      node.append(child instanceof Node ? child : document.createTextNode(String(child)));
    }
    return node;
  }

  function section(id, title, lede) {
    const s = el("section", { id: id }, [el("h2", {}, title)]);
    if (lede) s.append(el("p", { class: "lede" }, lede));
    root.append(s);
    return s;
  }

  const isNumber = (v) => typeof v === "number" && Number.isFinite(v);
  function fixed(v, digits) {
    if (isNumber(v)) return v.toFixed(digits === undefined ? 1 : digits);
    return v === null || v === undefined ? "" : String(v);
  }

  // An HTML table; a numeric cell keeps its exact value in data-value.
  function htmlTable(headers, rows, caption, className) {
    const t = el("table", { class: className }, []);
    if (caption) t.append(el("caption", {}, caption));
    t.append(el("thead", {}, [el("tr", {}, headers.map((h) => el("th", {}, h)))]));
    const body = el("tbody");
    for (const row of rows) {
      body.append(el("tr", {}, row.map((cell) => {
        if (cell && typeof cell === "object" && "text" in cell) {
          return el("td", { "data-value": cell.value, class: "num" }, cell.text);
        }
        return el("td", {}, cell === null || cell === undefined ? "" : String(cell));
      })));
    }
    t.append(body);
    return el("div", { class: "table-wrap" }, [t]);
  }
  const num = (value, digits) => ({ text: fixed(value, digits), value: isNumber(value) ? String(value) : "" });

  function addChart(parent, id, title, config, note) {
    const canvas = el("canvas", { id: "chart-" + id, role: "img", "aria-label": title });
    const figure = el("figure", { class: "chart" }, [el("div", { class: "chart-box" }, [canvas]),
      el("figcaption", {}, note ? [el("b", {}, title), " ", note] : [el("b", {}, title)])]);
    parent.append(figure);
    config.options = Object.assign({ responsive: true, maintainAspectRatio: false }, config.options || {});
    config.options.plugins = Object.assign({ title: { display: false } }, config.options.plugins || {});
    const chart = new Chart(canvas, config);
    charts.push({ id: id, title: title, chart: chart });
    return chart;
  }

  const tables = (name) => data.tables.filter((t) => t.name === name);
  const column = (table, name) => table.data[name] || [];
  const unique = (values) => [...new Set(values)];
  const partName = (part) => (part === "" ? "the study" : part);

  // --- sections ------------------------------------------------------------
  function overview() {
    const s = data.study;
    const build = s.build || {};
    const rows = [
      ["command", s.command], ["folder", s.directory], ["status", s.status],
      ["started (UTC)", s.started_utc], ["finished (UTC)", s.finished_utc],
      ["wall time", isNumber(s.wall_seconds) ? s.wall_seconds.toFixed(1) + " s" : ""],
      ["seed", s.seed], ["runs", s.runs], ["threads", s.threads],
      ["avoidlab", `${build.version || "?"}, git ${build.git || "?"}, ${build.build_type || "?"}`],
      ["host", build.host || ""], ["command line", (s.invocation || []).join(" ")],
    ];
    if (s.id) rows.unshift(["study id", s.id]);
    if (s.note) rows.push(["note", s.note]);
    const sec = section("overview", "Study", `Made ${data.generated_utc} by avoidlab report.`);
    sec.append(htmlTable(["", ""], rows.filter((r) => r[1] !== "" && r[1] !== null && r[1] !== undefined),
                         undefined, "wrap"));
  }

  // Error bars: a scatter dataset's points with lo and hi get a vertical
  // bar from lo to hi, capped.
  const errorBars = {
    id: "errorBars",
    afterDatasetsDraw(chart) {
      const ctx = chart.ctx;
      const y = chart.scales.y;
      chart.data.datasets.forEach((ds, i) => {
        const meta = chart.getDatasetMeta(i);
        if (meta.hidden) return;
        meta.data.forEach((point, k) => {
          const d = ds.data[k];
          if (!d || !isNumber(d.lo) || !isNumber(d.hi)) return;
          const top = y.getPixelForValue(d.hi), bottom = y.getPixelForValue(d.lo);
          ctx.save();
          ctx.strokeStyle = ds.borderColor;
          ctx.lineWidth = 2;
          ctx.beginPath();
          ctx.moveTo(point.x, top); ctx.lineTo(point.x, bottom);
          ctx.moveTo(point.x - 6, top); ctx.lineTo(point.x + 6, top);
          ctx.moveTo(point.x - 6, bottom); ctx.lineTo(point.x + 6, bottom);
          ctx.stroke();
          ctx.restore();
        });
      });
    },
  };

  // One estimate per band and group, with its 95 % interval as an error
  // bar; the groups side by side within each band.
  function intervalChart(parent, id, title, groups, yAxis) {
    const width = 0.7 / Math.max(groups.length, 1);
    const datasets = groups.map((g, i) => ({
      label: g.label,
      data: g.value.map((v, k) => ({ x: k + 1 + (i - (groups.length - 1) / 2) * width, y: v, lo: g.lo[k], hi: g.hi[k] }))
        .filter((p) => isNumber(p.y)),
      pointStyle: "rectRot", pointRadius: 6, backgroundColor: colour(i), borderColor: colour(i), clip: false,
    }));
    const values = groups.flatMap((g) => g.lo.concat(g.hi)).filter(isNumber);
    const y = Object.assign({ suggestedMin: Math.min(0, ...values), suggestedMax: Math.max(0, ...values) }, yAxis);
    return addChart(parent, id, title, {
      type: "scatter", data: { datasets: datasets }, plugins: [errorBars],
      options: {
        scales: {
          x: { type: "linear", min: 0.5, max: 5.5, grid: { display: false },
               afterBuildTicks: (axis) => { axis.ticks = [1, 2, 3, 4, 5].map((v) => ({ value: v })); },
               ticks: { callback: (v) => "S-" + v } },
          y: y,
        },
        plugins: { tooltip: { callbacks: { label: (c) => `${c.dataset.label}: ${fixed(c.raw.y)} [${fixed(c.raw.lo)}, ${fixed(c.raw.hi)}]` } } },
      },
    });
  }

  function bands() {
    const declared = tables("bands");
    if (declared.length === 0 && data.bands.length === 0) return;
    const sec = section("bands", "Success bands",
      "Share of runs inside each band S-k (paper Table 1), with 95 % Wilson intervals; a failed run is outside every band.");
    if (declared.length > 0) {
      const t = declared[0];
      const scopes = unique(column(t, "scope"));
      for (const scope of scopes) {
        const variants = unique(column(t, "variant"));
        const groups = variants.map((v) => {
          const g = { label: v, lo: [], hi: [], value: [] };
          for (let r = 0; r < t.rows; ++r) {
            if (column(t, "scope")[r] !== scope || column(t, "variant")[r] !== v) continue;
            const b = column(t, "band")[r] - 1;
            g.value[b] = column(t, "percent")[r];
            g.lo[b] = column(t, "lo")[r];
            g.hi[b] = column(t, "hi")[r];
          }
          return g;
        });
        intervalChart(sec, "bands-" + scope, `Success bands, ${scope}`, groups,
                      { min: 0, max: 100, title: { display: true, text: "runs inside the band [%]" } });
      }
      const rows = [];
      for (let r = 0; r < t.rows; ++r) {
        rows.push([column(t, "variant")[r], column(t, "scope")[r], "S-" + column(t, "band")[r],
                   `${column(t, "successes")[r]} / ${column(t, "trials")[r]}`,
                   num(column(t, "percent")[r]), num(column(t, "lo")[r]), num(column(t, "hi")[r])]);
      }
      sec.append(htmlTable(["variant", "scope", "band", "runs inside", "%", "95 % lo", "95 % hi"], rows, "bands.csv"));
    } else {
      const groups = data.bands.map((b) => ({ label: partName(b.part), lo: b.lo, hi: b.hi, value: b.percent }));
      intervalChart(sec, "bands-all", "Success bands, every obstacle at once", groups,
                    { min: 0, max: 100, title: { display: true, text: "runs inside the band [%]" } });
      const rows = [];
      for (const b of data.bands) {
        rows.push([partName(b.part), b.runs, b.failed].concat(b.percent.map((p, k) =>
          ({ text: `${fixed(p)} [${fixed(b.lo[k])}, ${fixed(b.hi[k])}]`, value: String(p) }))));
      }
      sec.append(htmlTable(["runs of", "runs", "failed"].concat(bandLabels), rows, "from runs.csv"));
    }
  }

  function paired() {
    const declared = tables("paired");
    if (declared.length === 0) return;
    const t = declared[0];
    const sec = section("paired", "Paired differences",
      "Each variant minus the baseline on the same runs (common random numbers), in points, with Newcombe's 95 % interval; p is the exact McNemar test, p_holm Holm's adjustment over the comparisons.");
    for (const scope of unique(column(t, "scope"))) {
      const groups = unique(column(t, "variant")).map((v) => {
        const g = { label: v, lo: [], hi: [], value: [] };
        for (let r = 0; r < t.rows; ++r) {
          if (column(t, "scope")[r] !== scope || column(t, "variant")[r] !== v) continue;
          const b = column(t, "band")[r] - 1;
          g.value[b] = column(t, "difference_percent")[r];
          g.lo[b] = column(t, "lo")[r];
          g.hi[b] = column(t, "hi")[r];
        }
        return g;
      });
      intervalChart(sec, "paired-" + scope, `Paired differences, ${scope}`, groups,
                    { title: { display: true, text: "variant - baseline [points]" } });
    }
    const rows = [];
    for (let r = 0; r < t.rows; ++r) {
      rows.push([column(t, "variant")[r], column(t, "scope")[r], "S-" + column(t, "band")[r],
                 column(t, "only_baseline")[r], column(t, "only_variant")[r],
                 num(column(t, "difference_percent")[r]), num(column(t, "lo")[r]), num(column(t, "hi")[r]),
                 num(column(t, "p")[r], 3), num(column(t, "p_holm")[r], 3)]);
    }
    sec.append(htmlTable(["variant", "scope", "band", "only baseline", "only variant", "difference", "95 % lo",
                          "95 % hi", "p", "p_holm"], rows, "paired.csv"));
  }

  function estimation() {
    const series = tables("series_tgo");
    const summary = tables("estimation");
    if (series.length === 0 && summary.length === 0) return;
    const sec = section("estimation", "Estimation against the bound",
      "Per time-to-go bin over the runs: the RMS position error over the square root of the Cramér-Rao bound's trace (1 = efficient), and the share of steps whose NEES lies inside its 95 % chi-square interval (95 % for a consistent filter).");
    for (const t of series) {
      const objects = unique(column(t, "object"));
      const variants = unique(column(t, "variant"));
      for (const object of objects) {
        const ratio = [], coverage = [];
        variants.forEach((v, i) => {
          const pr = [], pc = [];
          for (let r = 0; r < t.rows; ++r) {
            if (column(t, "object")[r] !== object || column(t, "variant")[r] !== v) continue;
            const tgo = column(t, "tgo")[r];
            const rmse = column(t, "rmse_m")[r];
            const crlb = column(t, "crlb_root_trace_m")[r];
            if (isNumber(rmse) && isNumber(crlb) && crlb > 0) pr.push({ x: tgo, y: rmse / crlb });
            const cov = column(t, "nees_coverage")[r];
            if (isNumber(cov)) pc.push({ x: tgo, y: 100 * cov });
          }
          const style = { borderColor: colour(i), backgroundColor: colour(i), pointRadius: 2, borderWidth: 2 };
          ratio.push(Object.assign({ label: v || partName(t.part), data: pr }, style));
          coverage.push(Object.assign({ label: v || partName(t.part), data: pc }, style));
        });
        const xAxis = { type: "linear", reverse: true, title: { display: true, text: "time to go [s]" } };
        addChart(sec, `ratio-${t.part}-${object}`, `Error / sqrt(CRLB), ${object}`, {
          type: "line", data: { datasets: ratio },
          options: { scales: { x: xAxis, y: { type: "logarithmic", title: { display: true, text: "RMSE / sqrt(trace CRLB)" } } } },
        });
        coverage.push({ label: "95 % (consistent)", data: [{ x: Math.max(...column(t, "tgo")), y: 95 }, { x: 0, y: 95 }],
                        borderColor: "#555", borderDash: [6, 4], pointRadius: 0, borderWidth: 1 });
        addChart(sec, `coverage-${t.part}-${object}`, `NEES coverage, ${object}`, {
          type: "line", data: { datasets: coverage },
          options: { scales: { x: xAxis, y: { min: 0, max: 100, title: { display: true, text: "steps inside the 95 % NEES interval [%]" } } } },
        });
      }
    }
    for (const t of summary) {
      const names = t.columns.map((c) => c.name);
      const rows = [];
      for (let r = 0; r < t.rows; ++r) {
        rows.push(names.map((n, k) => (t.columns[k].text ? t.data[n][r] : num(t.data[n][r], 3))));
      }
      sec.append(htmlTable(names, rows, "estimation.csv"));
    }
  }

  function trajectories() {
    const traces = tables("trace");
    if (traces.length === 0) return;
    const sec = section("trajectories", "Trajectories",
      "The UAV's path, each object's true position and its track's estimate over the flight.");
    for (const t of traces) {
      const objects = unique(t.columns.map((c) => c.name).filter((n) => n.endsWith("_true_x") || n.endsWith("_est_x"))
        .map((n) => n.replace(/_(true|est)_x$/, "")));
      for (const [axis, label] of [["y", "top view (x, y)"], ["z", "side view (x, z)"]]) {
        const path = (xs, ys) => xs.map((x, i) => ({ x: x, y: ys[i] })).filter((p) => isNumber(p.x) && isNumber(p.y));
        const sets = [{ label: "UAV", data: path(column(t, "x"), column(t, axis)), showLine: true, pointRadius: 0,
                        borderColor: "#000", backgroundColor: "#000", borderWidth: 2 }];
        objects.forEach((o, i) => {
          const truth = path(column(t, o + "_true_x"), column(t, o + "_true_" + axis));
          if (truth.length > 0) {
            // A stationary object's path is one point: marked at its start.
            sets.push({ label: o + " true", data: truth, showLine: true, pointRadius: 0, borderWidth: 3,
                        borderColor: colour(i + 1), backgroundColor: colour(i + 1), order: 0 });
            sets.push({ label: o + " true, at the start", data: truth.slice(0, 1), pointRadius: 9,
                        pointStyle: "crossRot", borderWidth: 3, borderColor: "#000", backgroundColor: "#000",
                        order: -1 });
          }
          const estimate = path(column(t, o + "_est_x"), column(t, o + "_est_" + axis));
          if (estimate.length > 0) {
            sets.push({ label: o + " estimate", data: estimate, showLine: true, pointRadius: 0, borderWidth: 1,
                        borderColor: colour(i + 1, 0.6), backgroundColor: colour(i + 1, 0.6), order: 2 });
          }
        });
        addChart(sec, `trajectory-${t.part}-${axis}`, `${partName(t.part)}: ${label}`, {
          type: "scatter", data: { datasets: sets },
          options: { scales: { x: { title: { display: true, text: "x [m]" } },
                               y: { title: { display: true, text: axis + " [m]" } } } },
        });
      }
    }
  }

  // The evaluations not dominated in (objective, cost): lower is better in both.
  function paretoFront(points) {
    const sorted = points.slice().sort((a, b) => a.x - b.x || a.y - b.y);
    const front = [];
    let best = Infinity;
    for (const p of sorted) {
      if (p.y < best) {
        front.push(p);
        best = p.y;
      }
    }
    return front;
  }

  function tuning() {
    if (data.tuning.length === 0) return;
    const sec = section("tuning", "Tuning",
      "Every evaluation of the journal: the search's history with the best so far, the Pareto front of objective against estimator cost, and a parallel-coordinates view of the points searched (each axis scaled to its search bounds, logarithmic where the search is).");
    data.tuning.forEach((study) => {
      const name = study.part === "" ? "" : study.part + ": ";
      const searched = study.evaluations.filter((e) => e.phase === "baseline" || e.phase === "search");
      const history = searched.filter((e) => isNumber(e.objective)).map((e, i) => ({ x: i + 1, y: e.objective }));
      let best = Infinity;
      const running = history.map((p) => ({ x: p.x, y: (best = Math.min(best, p.y)) }));
      addChart(sec, `history-${study.part}`, `${name}search history`, {
        type: "scatter",
        data: { datasets: [
          { label: "objective", data: history, backgroundColor: colour(0, 0.6), pointRadius: 3 },
          { label: "best so far", data: running, showLine: true, stepped: true, pointRadius: 0,
            borderColor: colour(1), backgroundColor: colour(1), borderWidth: 2 }] },
        options: { scales: { x: { title: { display: true, text: "evaluation (baseline first)" } },
                             y: { title: { display: true, text: "objective (lower is better)" } } } },
      }, study.objective ? "objective = " + study.objective : "");

      const costly = searched.filter((e) => isNumber(e.objective) && isNumber(e.cpu_us_per_track_step))
        .map((e) => ({ x: e.objective, y: e.cpu_us_per_track_step }));
      if (costly.length > 0) {
        addChart(sec, `pareto-${study.part}`, `${name}Pareto front`, {
          type: "scatter",
          data: { datasets: [
            { label: "evaluations", data: costly, backgroundColor: colour(0, 0.4), pointRadius: 3 },
            { label: "Pareto front", data: paretoFront(costly), showLine: true, pointRadius: 5,
              borderColor: colour(1), backgroundColor: colour(1) }] },
          options: { scales: { x: { title: { display: true, text: "objective" } },
                               y: { title: { display: true, text: "estimator cost [us per track-step]" } } } },
        }, "cost measured on this machine, so not reproducible");
      }

      const parameters = study.parameters || [];
      if (parameters.length > 0 && searched.length > 0) {
        const axes = parameters.map((p) => p.key.split(".").pop()).concat(["objective"]);
        const objectives = searched.map((e) => e.objective).filter(isNumber);
        const lo = Math.min(...objectives), hi = Math.max(...objectives);
        const scaled = (p, x) => {
          if (!isNumber(x)) return null;
          if (p.scale === "log" && p.lo > 0 && x > 0) return (Math.log(x) - Math.log(p.lo)) / (Math.log(p.hi) - Math.log(p.lo));
          return (x - p.lo) / (p.hi - p.lo);
        };
        const order = searched.filter((e) => isNumber(e.objective)).sort((a, b) => b.objective - a.objective).slice(-300);
        const lines = order.map((e, i) => {
          const shade = order.length > 1 ? i / (order.length - 1) : 1;
          return {
            label: `#${e.index} objective ${e.objective.toPrecision(4)}`,
            data: parameters.map((p, k) => scaled(p, e.physical[k])).concat([hi > lo ? (e.objective - lo) / (hi - lo) : 0.5]),
            borderColor: `rgba(31, 119, 180, ${0.15 + 0.85 * shade})`, borderWidth: i === order.length - 1 ? 3 : 1,
            pointRadius: 0, fill: false,
          };
        });
        addChart(sec, `parallel-${study.part}`, `${name}parallel coordinates`, {
          type: "line", data: { labels: axes, datasets: lines },
          options: { plugins: { legend: { display: false }, tooltip: { enabled: false } },
                     scales: { y: { min: -0.05, max: 1.05, title: { display: true, text: "position within the search bounds" } } } },
        }, "darker lines are better; the thickest is the best");
        const best = order.slice(-10).reverse();
        sec.append(htmlTable(["#", "phase", "objective"].concat(parameters.map((p) => p.key)),
          best.map((e) => [e.index, e.phase, num(e.objective, 4)].concat(e.physical.map((x) => num(x, 4)))),
          `${name}the best evaluations`));
      }
    });
  }

  function configuration() {
    const sec = section("configuration", "Configuration",
      "The settings that differ from avoidlab's built-in default (the paper's setup), then the whole resolved config.");
    if (data.config_differences.length === 0) {
      sec.append(el("p", {}, "None: the built-in default."));
    } else {
      sec.append(htmlTable(["key", "default", "this study"], data.config_differences));
    }
    sec.append(el("details", {}, [el("summary", {}, "The whole config (TOML; feeds back with --config)"),
                                  el("pre", {}, data.config_toml)]));
  }

  function files() {
    const names = Object.keys(data.files);
    if (names.length === 0) return;
    const sec = section("files", "Reports");
    for (const name of names) {
      sec.append(el("details", {}, [el("summary", {}, name), el("pre", {}, data.files[name])]));
    }
  }

  try {
    root.replaceChildren(el("h1", {}, data.title));
    const nav = el("nav");
    root.append(nav);
    overview();
    bands();
    paired();
    estimation();
    trajectories();
    tuning();
    configuration();
    files();
    for (const s of root.querySelectorAll("section")) {
      nav.append(el("a", { href: "#" + s.id }, s.querySelector("h2").textContent));
    }
    window.avoidlabReport.ready = true;
    document.body.dataset.ready = "true";
  } catch (error) {
    root.append(el("p", { class: "error" }, "The report could not be drawn: " + error));
    console.error(error);
    throw error;
  }
})();
