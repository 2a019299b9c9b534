// The report page's script: reads the run's data (the JSON in
// #report-data, written by evolution/report/report_json.cpp) and builds the
// overview, the plots (uPlot, inlined before this file), the individual
// sections and their videos. Every plot records how many points it drew in
// data-marks, and every gap in the data is said in words where it would be.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("report-data").textContent);
  const ov = data.overview;
  const palette = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                   "#bcbd22", "#7f7f7f"];
  const el = (tag, attrs, text) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const fmt = (x, digits) => x === null || x === undefined ? "–" : Number(x).toPrecision(digits || 4);
  const gapText = (parent, text) => parent.appendChild(el("p", { class: "gap" }, text));

  // A uPlot chart in `box`; counts the finite points it draws.
  function plot(box, title, xLabel, yLabel, xs, series, extra) {
    const width = Math.max(280, box.clientWidth || 800);
    const opts = Object.assign({
      title: title, width: width, height: extra && extra.height || 260,
      scales: { x: { time: false } },
      // Generations and rounds are counted: ticks on whole numbers only.
      axes: [/^(generation|round)$/.test(xLabel) ? { label: xLabel, incrs: [1, 2, 5, 10, 20, 50, 100] } : { label: xLabel },
             { label: yLabel }],
      series: [{ label: xLabel }].concat(series.map(s => s.opts)),
      hooks: { draw: [u => {
        let marks = 0;
        u.series.forEach((s, k) => {
          if (k === 0 || !s.show) return;
          for (const v of u.data[k]) if (v !== null && v !== undefined && isFinite(v)) marks++;
        });
        box.dataset.marks = String(marks);
      }] },
    }, extra && extra.opts || {});
    box.dataset.plot = title;
    return new uPlot(opts, [xs].concat(series.map(s => s.values)), box);
  }
  const line = (label, stroke, values, more) => ({ values: values, opts: Object.assign({ label: label, stroke: stroke,
    width: 2, spanGaps: true, points: { show: true, size: 5 } }, more || {}) });
  const dots = (label, colour, values) => ({ values: values, opts: { label: label, stroke: colour, fill: colour,
    paths: () => null, points: { show: true, size: 8, stroke: colour, fill: colour } } });

  // Plots below the fold are drawn when they come near the screen.
  const pending = new Map();
  const observer = new IntersectionObserver(entries => {
    for (const e of entries) {
      if (!e.isIntersecting || !pending.has(e.target)) continue;
      const draw = pending.get(e.target);
      pending.delete(e.target);
      observer.unobserve(e.target);
      draw();
    }
  }, { rootMargin: "300px" });
  function later(box, draw) { pending.set(box, draw); observer.observe(box); }

  function overview() {
    const state = document.getElementById("state");
    state.textContent = ov.state === "running" ? "running: a snapshot" : ov.state;
    state.className = "state " + ov.state;
    document.getElementById("run-path").textContent = ov.run;
    const rows = [
      ["task", ov.task], ["strategy", ov.strategy], ["operator", ov.operator],
      ["feedback", ov.feedback + (ov.rating ? " (" + ov.rating + ")" : "")],
      ["configured", "N=" + ov.generations + " generations, K=" + ov.individuals + " per generation, I=" +
        ov.islands + " islands, " + ov.steps_per_training + " steps per training"],
      ["generations reached", String(data.generations.length)],
      ["trainings", ov.trainings + " started" + (ov.evaluation_trainings > 0 ? " (" + ov.evaluation_trainings +
        " of them further seeds and re-evaluations)" : "") + "; " + ov.trained + " individuals trained, " + ov.failed +
        " failed, " + ov.invalid + " invalid programs"],
      ["environment steps", String(ov.environment_steps)],
      ["training wall time", fmt(ov.wall_seconds, 3) + " s (summed over trainings)"],
    ];
    if (ov.best !== null) {
      rows.push(["best individual", "#" + ov.best + ", fitness " + fmt(ov.best_fitness, 6) +
        (ov.best_raw_fitness !== null && ov.best_raw_fitness !== ov.best_fitness ?
          " (automatic fitness " + fmt(ov.best_raw_fitness, 6) + ")" : "")]);
    } else rows.push(["best individual", "none yet: no individual has a fitness"]);
    const fin = data.final_evaluation;
    if (fin) {
      const text = fin.individuals.map(r => "#" + r.id + ": " + (r.mean === null ? "no fresh seed trained" :
        fmt(r.mean, 4) + " [" + Math.round(fin.level * 100) + "% " + fmt(r.lo, 4) + " to " + fmt(r.hi, 4) + "] over " + r.fitness.length +
        " fresh seeds") + ", in-run " + fmt(r.in_run_fitness, 4)).join("; ");
      rows.push(["final re-evaluation", (fin.complete ? "" : "not complete yet: ") + text +
        (fin.complete && fin.best !== null ? " (the best individual is named by it)" : "")]);
    }
    if (ov.llm_calls > 0) {
      rows.push(["LLM", ov.llm_calls + " calls (" + ov.llm_failed + " failed), " + ov.llm_tokens + " tokens, cost " +
        ov.llm_cost.toFixed(4)]);
    }
    if (ov.llm_proposals > 0) {
      const pct = n => (100 * n / ov.llm_proposals).toFixed(0) + "%";
      rows.push(["programs that checked", ov.first_try + " of " + ov.llm_proposals + " on the first reply (" +
        pct(ov.first_try) + "), " + ov.after_repair + " after repair (" + pct(ov.after_repair) + ")"]);
    }
    const table = document.getElementById("overview-table");
    for (const [k, v] of rows) {
      const tr = table.appendChild(el("tr"));
      tr.appendChild(el("th", {}, k));
      const td = tr.appendChild(el("td", {}, v));
      if (k === "best individual" && ov.best !== null) {
        td.textContent = "";
        td.appendChild(el("a", { href: "#individual-" + ov.best }, v));
      }
    }
    const gaps = document.getElementById("run-gaps");
    for (const g of data.gaps) gaps.appendChild(el("li", {}, g));
  }

  function fitnessPlots() {
    const gens = data.generations;
    if (!gens.some(g => g.overall.best !== null)) {
      for (const id of ["plot-fitness-generation", "plot-fitness-steps"]) {
        gapText(document.getElementById(id), "No generation has an individual with a fitness yet.");
      }
      return;
    }
    const islands = [...new Set(gens.flatMap(g => Object.keys(g.islands)))].sort((a, b) => a - b);
    const build = () => {
      const s = [line("best so far", "#111", gens.map(g => g.overall.best_so_far), { width: 3 }),
                 line("mean", "#111", gens.map(g => g.overall.mean), { dash: [6, 4] })];
      const many = islands.length > 4;  // then the islands start hidden, a click on the legend shows one
      islands.forEach((isl, k) => {
        const c = palette[k % palette.length];
        const row = g => g.islands[isl] || {};
        s.push(line("island " + isl + " best so far", c, gens.map(g => row(g).best_so_far ?? null), { show: !many }));
        s.push(line("island " + isl + " mean", c, gens.map(g => row(g).mean ?? null), { dash: [6, 4], show: false }));
      });
      return s;
    };
    plot(document.getElementById("plot-fitness-generation"), "fitness against generation", "generation", "fitness",
      gens.map(g => g.generation), build());
    plot(document.getElementById("plot-fitness-steps"), "fitness against environment steps",
      "cumulative environment steps", "fitness", gens.map(g => g.overall.cumulative_steps), build());
  }

  const family = op => op.startsWith("llm:") ? op : op.split(":")[0];

  function distribution() {
    const box = document.getElementById("plot-distribution");
    const inds = data.individuals;
    const fits = inds.filter(i => i.fitness !== null).map(i => i.fitness);
    if (inds.length === 0) return gapText(box, "The run has no individuals yet.");
    const lo = fits.length ? Math.min(...fits) : 0, hi = fits.length ? Math.max(...fits) : 1;
    const floor = lo - 0.08 * Math.max(hi - lo, 1e-6);
    const perGen = ov.individuals || 1;
    const points = inds.map(i => ({
      x: i.generation + ((i.slot + 0.5) / perGen - 0.5) * 0.6,
      y: i.fitness !== null ? i.fitness : floor,
      group: i.fitness !== null ? family(i.operator) : "invalid or failed (no fitness)",
    })).sort((a, b) => a.x - b.x);
    const groups = [...new Set(points.map(p => p.group))].sort();
    const series = groups.map((g, k) => dots(g, g.startsWith("invalid") ? "#d00000" : palette[k % palette.length],
      points.map(p => p.group === g ? p.y : null)));
    plot(box, "fitness of every individual", "generation", "fitness", points.map(p => p.x), series);
    if (fits.length < inds.length) {
      box.appendChild(el("p", { class: "note" }, (inds.length - fits.length) +
        " individual(s) without a fitness, drawn in red at " + fmt(floor, 3) + "."));
    }
  }

  function ratings() {
    const body = document.getElementById("ratings-body");
    if (ov.feedback === "auto") return gapText(body, "Automatic feedback: fitness comes from the environment, " +
      "so there are no ratings.");
    if (data.ratings.length === 0) return gapText(body, "No ratings yet: no feedback round has been closed, " +
      "so no individual is rated.");
    const rounds = data.ratings.map(r => r.round);
    const last = data.ratings[data.ratings.length - 1];
    const ids = Object.keys(last.rating).sort((a, b) => last.rating[b] - last.rating[a]);
    const shown = ids.slice(0, 10);
    const box = body.appendChild(el("div", { class: "plot", id: "plot-ratings" }));
    const series = shown.map((id, k) => line("#" + id, palette[k % palette.length],
      data.ratings.map(r => r.rating[id] ?? null)));
    // Bradley-Terry: the three highest get their interval as a band.
    const bands = [];
    if (Object.keys(last.interval).length) {
      shown.slice(0, 3).forEach((id, k) => {
        const c = palette[k % palette.length], bound = j => data.ratings.map(r => r.interval[id] ? r.interval[id][j] : null);
        series.push(line("#" + id + " upper", c + "55", bound(1), { width: 1, points: { show: false } }));
        series.push(line("#" + id + " lower", c + "55", bound(0), { width: 1, points: { show: false } }));
        bands.push({ series: [series.length - 1, series.length], fill: c + "22" });  // uPlot counts the x series too
      });
    }
    plot(box, ov.rating + " rating after each round (the ten highest" + (bands.length ? "; intervals of the top three" : "") +
      ")", "round", "rating", rounds, series, { opts: bands.length ? { bands: bands } : {} });
    const table = body.appendChild(el("table"));
    const head = table.appendChild(el("tr"));
    for (const h of ["individual", "rating", last.interval && Object.keys(last.interval).length ? "interval" : ""]) {
      head.appendChild(el("th", {}, h));
    }
    for (const id of ids) {
      const tr = table.appendChild(el("tr"));
      tr.appendChild(el("td")).appendChild(el("a", { href: "#individual-" + id }, "#" + id));
      tr.appendChild(el("td", {}, fmt(last.rating[id], 5)));
      const iv = last.interval[id];
      tr.appendChild(el("td", {}, iv ? "[" + fmt(iv[0], 5) + ", " + fmt(iv[1], 5) + "]" : ""));
    }
  }

  function compileRates() {
    const body = document.getElementById("compile-body");
    const gens = data.generations.filter(g => g.llm_proposals > 0);
    if (gens.length === 0) return gapText(body, "No LLM proposals in this run (the " + ov.operator +
      " operator), so no compile rates.");
    const box = body.appendChild(el("div", { class: "plot", id: "plot-compile" }));
    plot(box, "programs that checked, per generation", "generation", "share of proposals",
      gens.map(g => g.generation), [
        line("first reply", palette[0], gens.map(g => g.first_try / g.llm_proposals)),
        line("after repair", palette[2], gens.map(g => g.after_repair / g.llm_proposals))]);
  }

  function highlight(text) {
    const pre = el("pre", { class: "program" });
    const re = /(#[^\n]*)|(\b\d+(?:\.\d*)?(?:[eE][-+]?\d+)?\b)|\b(and|component|elif|else|false|for|if|let|not|or|return|reward|then|total|true)\b/g;
    let at = 0;
    for (let m; (m = re.exec(text)) !== null;) {
      pre.appendChild(document.createTextNode(text.slice(at, m.index)));
      pre.appendChild(el("span", { class: m[1] ? "tok-com" : m[2] ? "tok-num" : "tok-kw" }, m[0]));
      at = m.index + m[0].length;
    }
    pre.appendChild(document.createTextNode(text.slice(at)));
    return pre;
  }

  function diffBlock(text) {
    const pre = el("pre", { class: "diff" });
    for (const l of text.split("\n")) {
      const cls = l.startsWith("@@") ? "diff-hunk" : l.startsWith("+") ? "diff-add" : l.startsWith("-") ? "diff-del" : "";
      pre.appendChild(cls ? el("span", { class: cls }, l) : document.createTextNode(l + "\n"));
    }
    return pre;
  }

  function videos(sec, ind) {
    if (ind.videos.length === 0) return;
    sec.appendChild(el("h4", {}, "evaluation videos"));
    const row = sec.appendChild(el("div", { class: "videos" }));
    for (const v of ind.videos) {
      const fig = row.appendChild(el("figure"));
      if (!v.exists) {
        fig.appendChild(el("p", { class: "video-error" }, "missing: " + v.path + " was not on disk when the report was written"));
        continue;
      }
      const video = fig.appendChild(el("video", { controls: "", preload: "metadata", muted: "",
        src: data.media_prefix + v.path.split("/").map(encodeURIComponent).join("/") + (data.media_suffix || "") }));
      video.dataset.state = "loading";
      video.addEventListener("loadeddata", () => { video.dataset.state = "loaded"; });
      video.addEventListener("error", () => {
        video.dataset.state = "error";
        fig.appendChild(el("p", { class: "video-error" }, "this video failed to load (" + v.path + ")"));
      });
      fig.appendChild(el("figcaption", {}, v.path));
    }
  }

  function seriesPlots(sec, ind) {
    const row = sec.appendChild(el("div", { class: "plots-row" }));
    if (ind.stats.steps.length > 0) {
      const box = row.appendChild(el("div", { class: "plot" }));
      later(box, () => plot(box, "components: mean episode sum at each checkpoint", "steps", "episode sum",
        ind.stats.steps, ind.stats.series.map((s, k) => line(s.name, palette[k % palette.length], s.values)),
        { height: 200 }));
    } else if (ind.status !== "invalid") gapText(row, "No component statistics were recorded.");
    if (ind.curve.steps.length > 0) {
      // Returns on the left axis, fitness on the right; the trainer's other
      // columns (episodes, speed, length) start hidden.
      const box = row.appendChild(el("div", { class: "plot" }));
      const fit = ind.curve.series.some(s => s.name === "fitness");
      const series = ind.curve.series.map((s, k) => line(s.name, palette[k % palette.length], s.values,
        { scale: s.name === "fitness" ? "fit" : "y", show: /return|fitness/.test(s.name) }));
      const axes = [{ label: "steps" }, { label: "return" }].concat(fit ? [{ label: "fitness", scale: "fit", side: 1 }] : []);
      later(box, () => plot(box, "training curve", "steps", "return", ind.curve.steps, series,
        { height: 200, opts: fit ? { axes: axes } : {} }));
    } else if (ind.status !== "invalid") gapText(row, "No training curve.");
  }

  function individual(ind) {
    const sec = el("div", { class: "individual" + (ind.id === ov.best ? " best" : ""), id: "individual-" + ind.id });
    sec.appendChild(el("h3", {}, "#" + ind.id + " · generation " + ind.generation + " · island " + ind.island + " · " +
      ind.operator + " · " + ind.status + " · fitness " + fmt(ind.fitness, 5)));
    const facts = sec.appendChild(el("p", { class: "note" }));
    if (ind.parents.length) {
      facts.appendChild(document.createTextNode("parents: "));
      for (const p of ind.parents) facts.appendChild(el("a", { class: "parent", href: "#individual-" + p }, "#" + p + " "));
    }
    facts.appendChild(document.createTextNode((ind.note ? " " + ind.note : "") + (ind.selected === null ? "" :
      ind.selected ? " · joined its island" : " · not selected") + (ind.steps ? " · " + ind.steps + " steps" : "") +
      (ind.seed_fitness.length > 1 ? " · fitness on its " + ind.seed_fitness.length + " seeds: " +
        ind.seed_fitness.map(v => fmt(v, 4)).join(", ") : "")));
    if (ind.gaps.length) {
      const ul = sec.appendChild(el("ul", { class: "gaps" }));
      for (const g of ind.gaps) ul.appendChild(el("li", {}, g));
    }
    if (ind.error) sec.appendChild(el("pre", { class: "feedback gap" }, "error: " + ind.error));
    sec.appendChild(el("h4", {}, "program"));
    sec.appendChild(ind.program ? highlight(ind.program) : el("p", { class: "gap" }, "no program text"));
    if (ind.status === "invalid" && ind.diagnostics) sec.appendChild(el("pre", { class: "feedback" }, ind.diagnostics));
    for (const d of ind.diffs) {
      sec.appendChild(el("h4", {}, "diff against #" + d.parent));
      sec.appendChild(diffBlock(d.text));
    }
    if (ind.feedback) {
      sec.appendChild(el("h4", {}, "feedback"));
      sec.appendChild(el("pre", { class: "feedback" }, ind.feedback));
    }
    seriesPlots(sec, ind);
    videos(sec, ind);
    if (ind.judgements.length) {
      sec.appendChild(el("h4", {}, "judgements"));
      sec.appendChild(el("p", {}, ind.judgements.map(j => "round " + j.round + ": " + j.result + " against #" +
        j.opponent + (j.evaluator ? " (" + j.evaluator + ")" : "")).join("; ")));
    }
    return sec;
  }

  overview();
  fitnessPlots();
  distribution();
  ratings();
  compileRates();
  if (data.lineage_error) document.getElementById("lineage").dataset.gap = data.lineage_error;
  const list = document.getElementById("individual-list");
  if (data.individuals.length === 0) gapText(list, "The run has no individuals yet.");
  for (const ind of data.individuals) list.appendChild(individual(ind));
  document.body.dataset.ready = "true";
})();
