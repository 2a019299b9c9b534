// The comparison page's script: reads the runs and methods (the JSON in
// #report-data, written by evolution/report/compare_model.cpp) and draws
// each method's mean best-so-far with its band (uPlot bands), against the
// generation and against cumulative environment steps, and the tables.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("report-data").textContent);
  const palette = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"];
  const el = (tag, attrs, text) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const fmt = (x) => x === null || x === undefined ? "–" : Number(x).toPrecision(4);
  const alpha = (hex) => hex + "33";

  // One plot of every method's mean best-so-far and its band against xs;
  // bandOf(method) gives {mean, low, high}, one value per x (or shorter).
  function bands(box, title, xLabel, xs, bandOf, incrs) {
    if (xs.length === 0) return box.appendChild(el("p", { class: "gap" }, "No run has a generation with a fitness yet."));
    const pad = (v) => xs.map((_, i) => i < v.length ? v[i] : null);
    const series = [{ label: xLabel }], values = [xs], fills = [];
    data.methods.forEach((m, k) => {
      const c = palette[k % palette.length], b = bandOf(m);
      series.push({ label: m.method + " (" + m.runs.length + " runs)", stroke: c, width: 2.5, spanGaps: true,
        points: { show: true, size: 5 } });
      series.push({ label: "highest", stroke: alpha(c), width: 1, spanGaps: true, points: { show: false } });
      series.push({ label: "lowest", stroke: alpha(c), width: 1, spanGaps: true, points: { show: false } });
      values.push(pad(b.mean), pad(b.high), pad(b.low));
      fills.push({ series: [series.length - 2, series.length - 1], fill: alpha(c) });
    });
    box.dataset.plot = title;
    new uPlot({
      title: title, width: Math.max(320, box.clientWidth || 900), height: 320,
      scales: { x: { time: false } }, series: series, bands: fills,
      axes: [incrs ? { label: xLabel, incrs: incrs } : { label: xLabel }, { label: "fitness" }],
      hooks: { draw: [(u) => {
        let marks = 0;
        u.data.forEach((col, k) => { if (k > 0 && u.series[k].show) for (const v of col) if (v !== null && isFinite(v)) marks++; });
        box.dataset.marks = String(marks);
      }] },
    }, values, box);
  }

  function curves() {
    const length = Math.max(0, ...data.methods.map((m) => m.mean.length));
    bands(document.getElementById("plot-compare"), "best so far against generation", "generation",
      Array.from({ length: length }, (_, g) => g), (m) => m, [1, 2, 5, 10, 20, 50]);
    const anyFitness = data.methods.some((m) => m.by_steps.mean.some((v) => v !== null));
    bands(document.getElementById("plot-compare-steps"), "best so far against environment steps",
      "cumulative environment steps", anyFitness ? data.steps : [], (m) => m.by_steps);
  }

  function table(id, head, rows) {
    const t = document.getElementById(id);
    const tr = t.appendChild(el("tr"));
    for (const h of head) tr.appendChild(el("th", {}, h));
    for (const r of rows) {
      const row = t.appendChild(el("tr"));
      for (const cell of r) row.appendChild(el("td", {}, String(cell)));
    }
  }

  document.getElementById("summary").textContent = data.runs.length + " runs, " + data.methods.length + " methods";
  for (const g of data.gaps) document.getElementById("gaps").appendChild(el("li", {}, g));
  curves();
  table("method-table", ["method", "runs", "final best: mean", "sd"], data.methods.map((m) =>
    [m.method, m.runs.length, fmt(m.final_mean), fmt(m.final_sd)]));
  table("run-table", ["run", "method", "seed", "generations", "final best", "environment steps", "state"],
    data.runs.map((r) => [r.run, r.method, r.seed, r.best_so_far.length, fmt(r.final_best), r.environment_steps, r.state]));
  document.body.dataset.ready = "true";
})();
