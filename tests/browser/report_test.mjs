// `avoidlab report` in a real headless browser (ctest browser.report):
// Debian's chromium, driven by playwright-core, opens the pages of a
// comparison, a tuning study (by its database id) and one episode, with
// every request that is not the file itself refused (the page must work
// offline). A page fails on any console error or page error; each chart
// must have drawn its points (a canvas with ink on it); every table the
// page holds must equal its CSV cell for cell; the band chart's points
// must be bands.csv's percentages; each study's own sections must be
// there.
//   node tests/browser/report_test.mjs AVOIDLAB
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const avoidlab = path.resolve(process.argv[2] || "build/release/cli/avoidlab");
const browserPath = process.env.CHROMIUM || "/usr/bin/chromium";
const work = fs.mkdtempSync(path.join(os.tmpdir(), "avoidlab-browser-"));
let passed = 0;
let failed = 0;
function check(what, ok, detail) {
  if (ok) {
    passed += 1;
    console.log(`ok   ${what}`);
  } else {
    failed += 1;
    console.log(`FAIL ${what}${detail ? ": " + detail : ""}`);
  }
}
const run = (...args) => execFileSync(avoidlab, args, { cwd: work, encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });

// The studies.
fs.writeFileSync(path.join(work, "cmp.toml"), [
  "[monte_carlo]", "runs = 10", "seed = 5", "", "[compare]", 'baseline = "a"',
  "[[compare.variant]]", 'name = "a"', "", "[[compare.variant]]", 'name = "b"',
  'set = { "estimator.obstacles" = "cartesian_ekf" }', ""].join("\n"));
run("compare", "--config", "cmp.toml", "--quiet", "--out", "results/cmp");
run("tune", "--runs", "6", "--seed", "3", "--set", "estimator.propagator=rk4",
    "--set", "tuning.max_evaluations=10", "--set", "tuning.validation_runs=6",
    "--quiet", "--out", "results/tune");
run("run", "--run-index", "1", "--quiet", "--out", "results/run");
const tuneId = run("studies").split("\n").find((l) => / tune /.test(l)).trim().split(/\s+/)[0];
const pages = [
  { name: "compare", study: "results/cmp", dir: "results/cmp",
    sections: ["overview", "bands", "paired", "estimation", "configuration", "files"] },
  { name: "tune (by id)", study: tuneId, dir: "results/tune",
    sections: ["overview", "bands", "tuning", "configuration", "files"],
    charts: ["history-", "pareto-", "parallel-"] },
  { name: "run", study: "results/run", dir: "results/run",
    sections: ["overview", "bands", "trajectories", "configuration"] },
];
for (const p of pages) {
  p.html = path.join(work, p.name.split(" ")[0] + ".html");
  console.log(run("report", p.study, "--html", p.html).trim());
}

// A CSV as rows of cell texts (quoted cells may hold commas and quotes).
function parseCsv(text) {
  const rows = [];
  let row = [], cell = "", quoted = false;
  for (let i = 0; i < text.length; ++i) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { cell += '"'; ++i; }
      else if (c === '"') quoted = false;
      else cell += c;
    } else if (c === '"') quoted = true;
    else if (c === ",") { row.push(cell); cell = ""; }
    else if (c === "\n") { row.push(cell); rows.push(row); row = []; cell = ""; }
    else cell += c;
  }
  return rows;
}

// A cell of the page against its CSV text: empty is null (a number) or
// "" (a text); a number is the CSV's number exactly; nan and inf as written.
function sameCell(value, text, isText) {
  if (isText) return value === text;
  if (text === "") return value === null;
  if (typeof value === "string") return value === text;
  return value === Number(text);
}

let chromium;
try {
  ({ chromium } = await import("playwright-core"));
} catch (e) {
  console.log(`FAIL playwright-core is not installed in tests/browser (${e.message}); scripts/install-deps.sh installs it (npm ci)`);
  process.exit(1);
}
if (!fs.existsSync(browserPath)) {
  console.log(`FAIL no browser at ${browserPath}; scripts/install-deps.sh installs Debian's chromium (or set CHROMIUM)`);
  process.exit(1);
}
const browser = await chromium.launch({ executablePath: browserPath, args: ["--no-sandbox"] });
try {
  for (const p of pages) {
    const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
    const errors = [];
    const foreign = [];
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.route("**/*", (route) => {
      if (route.request().url() === "file://" + p.html) return route.continue();
      foreign.push(route.request().url());
      return route.abort();
    });
    await page.goto("file://" + p.html);
    await page.waitForFunction(() => window.avoidlabReport && window.avoidlabReport.ready, null,
                               { timeout: 30000 }).catch(() => {});
    const size = fs.statSync(p.html).size;
    const state = await page.evaluate(() => {
      const r = window.avoidlabReport;
      return {
        ready: Boolean(r && r.ready),
        sections: [...document.querySelectorAll("main > section")].map((s) => s.id),
        charts: (r ? r.charts : []).map((c) => {
          const canvas = c.chart.canvas;
          const pixels = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
          let ink = 0;
          for (let i = 3; i < pixels.length; i += 4) ink += pixels[i] > 0;
          return { id: c.id, width: canvas.width, height: canvas.height, ink: ink,
                   points: c.chart.data.datasets.reduce((n, d) => n + d.data.length, 0),
                   values: c.chart.data.datasets.map((d) => ({ label: d.label, data: d.data })) };
        }),
        data: r ? r.data : null,
      };
    });
    check(`${p.name}: the page was built (${(size / 1024).toFixed(0)} KiB, ${state.charts.length} charts)`, state.ready);
    check(`${p.name}: no console or page errors`, errors.length === 0, errors.join(" | "));
    check(`${p.name}: nothing fetched (offline)`, foreign.length === 0, foreign.join(", "));
    for (const s of p.sections) check(`${p.name}: section ${s}`, state.sections.includes(s), state.sections.join(","));
    for (const prefix of p.charts || []) {
      check(`${p.name}: a ${prefix} chart`, state.charts.some((c) => c.id.startsWith(prefix)));
    }
    const blank = state.charts.filter((c) => c.points === 0 || c.ink < 2000 || c.width < 100);
    check(`${p.name}: every chart drew its points`, state.charts.length > 0 && blank.length === 0,
          blank.map((c) => `${c.id} (${c.points} points, ${c.ink} inked pixels)`).join(", "));

    // The page's numbers against the CSVs.
    let cells = 0;
    const mismatches = [];
    for (const t of (state.data ? state.data.tables : [])) {
      const file = path.join(work, p.dir, t.part, t.file);
      const rows = parseCsv(fs.readFileSync(file, "utf8"));
      const header = rows[0];
      const names = t.columns.map((c) => c.name);
      if (header.join(",") !== names.join(",")) {
        mismatches.push(`${file}: header`);
        continue;
      }
      if (rows.length - 1 !== t.rows) mismatches.push(`${file}: ${rows.length - 1} rows, page ${t.rows}`);
      t.columns.forEach((c, k) => {
        for (let r = 1; r < rows.length; ++r) {
          cells += 1;
          if (!sameCell(t.data[c.name][r - 1], rows[r][k], c.text)) {
            if (mismatches.length < 5) mismatches.push(`${file}:${r + 1} ${c.name}: page ${t.data[c.name][r - 1]}, CSV ${rows[r][k]}`);
          }
        }
      });
    }
    check(`${p.name}: ${cells} cells of ${state.data ? state.data.tables.length : 0} tables equal their CSVs`,
          cells > 0 && mismatches.length === 0, mismatches.join("; "));

    if (p.name === "compare") {
      const bands = parseCsv(fs.readFileSync(path.join(work, p.dir, "bands.csv"), "utf8"));
      const chart = state.charts.find((c) => c.id === "bands-all");
      let compared = 0, wrong = 0;
      for (const row of bands.slice(1)) {
        const [variant, scope, band, , , percent] = row;
        if (scope !== "all") continue;
        const set = chart.values.find((d) => d.label === variant);
        const point = set && set.data.find((d) => Math.round(d.x) === Number(band));
        compared += 1;
        if (!point || point.y !== Number(percent)) wrong += 1;
      }
      // a, b and the perfect-information reference, S-1..S-5 each.
      check(`compare: the band chart's ${compared} points are bands.csv's percentages`, compared === 15 && wrong === 0,
            `${wrong} differ`);
    }
    await page.close();
  }
} finally {
  await browser.close();
}

// Bad input: the HTML target's folder is missing; an unknown id.
for (const [what, args, needle] of [
  ["a --html in a missing folder", ["report", "results/cmp", "--html", path.join(work, "no", "x.html")], "no directory"],
  ["an unknown study id", ["report", "999", "--html", path.join(work, "x.html")], "no study 999"],
  ["a STUDY that is neither", ["report", "nowhere", "--html", path.join(work, "x.html")], "neither a study folder"],
]) {
  let status = 0, stderr = "";
  try { run(...args); } catch (e) { status = e.status; stderr = String(e.stderr); }
  check(`${what}: exit 2 naming it, nothing written`,
        status === 2 && stderr.includes(needle) && !fs.existsSync(path.join(work, "x.html")), `exit ${status}: ${stderr}`);
}

fs.rmSync(work, { recursive: true, force: true });
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
