// Batch jobs in the browser: the list and submit form of /jobs and the result page of
// /jobs/{id}. Everything goes through the lab's REST API (the one `attlab submit` uses);
// the plots are plain SVG drawn here, with no library.
"use strict";
const AttlabJobs = (() => {
  const TERMINAL = ["done", "failed", "cancelled", "diverged"];
  const SVGNS = "http://www.w3.org/2000/svg";
  const COLORS = ["#2463b8", "#d9480f", "#2b8a3e", "#862e9c", "#c92a2a", "#0b7285", "#5c940d", "#e67700"];

  function el(tag, attrs, text) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function svgEl(tag, attrs, text) {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function fmt(v) {
    if (v === null || v === undefined) return "—";
    if (typeof v !== "number") return String(v);
    const a = Math.abs(v);
    return (a !== 0 && (a < 1e-3 || a >= 1e5)) ? v.toExponential(3) : String(+v.toPrecision(4));
  }
  function detailText(j) {
    if (!j || j.detail === undefined) return JSON.stringify(j);
    if (typeof j.detail === "string") return j.detail;
    return j.detail.map(d => `${d.path}: ${d.message}`).join("\n");
  }
  function setBar(bar, status, progress) {
    const pct = Math.round(100 * (progress || 0));
    bar.className = "bar " + status;
    bar.setAttribute("aria-valuenow", String(pct));
    bar.dataset.status = status;
    bar.querySelector(".fill").style.width = pct + "%";
  }

  // ------------------------------------------------------------------ the form's values

  function parseValue(text) {  // as `attlab submit --set`: JSON where it parses, else the text
    const s = text.trim();
    try { return JSON.parse(s); } catch (e) { return s; }
  }
  function parseOverrides(text) {
    const out = {};
    const errors = [];
    text.split("\n").forEach((line, i) => {
      if (!line.trim()) return;
      const at = line.indexOf("=");
      if (at <= 0) { errors.push(`overrides: line ${i + 1}: expected path=value`); return; }
      out[line.slice(0, at).trim()] = parseValue(line.slice(at + 1));
    });
    return [out, errors];
  }
  function parseList(text) {
    const s = text.trim();
    if (!s) return [];
    if (s.startsWith("[")) { try { return JSON.parse(s); } catch (e) { /* fall through */ } }
    return s.split(",").map(v => v.trim()).filter(v => v).map(parseValue);
  }

  function requestBody() {
    const errors = [];
    const [overrides, oerr] = parseOverrides(document.getElementById("f-overrides").value);
    errors.push(...oerr);
    const body = {
      scenario: document.getElementById("f-scenario").value,
      variant: document.getElementById("f-variant").value || null,
      members: parseInt(document.getElementById("f-members").value, 10),
      seed: document.getElementById("f-seed").value === "" ? null : parseInt(document.getElementById("f-seed").value, 10),
      overrides: overrides,
      sweep: {},
    };
    if (!Number.isFinite(body.members)) errors.push("members: expected a whole number");
    const path = document.getElementById("f-sweep-path").value.trim();
    const values = parseList(document.getElementById("f-sweep-values").value);
    if (path && !values.length) errors.push(`sweep.${path}: expected a list of values`);
    if (!path && values.length) errors.push("sweep: name the path the values are for");
    if (path && values.length) body.sweep[path] = values;
    return [body, errors];
  }

  // ------------------------------------------------------------------ /jobs

  function listPage(scenarios) {
    const byId = Object.fromEntries(scenarios.map(s => [s.id, s]));
    const sel = document.getElementById("f-scenario");
    const vsel = document.getElementById("f-variant");
    function variants() {
      vsel.replaceChildren(el("option", {value: ""}, "(base)"));
      for (const v of (byId[sel.value] || {variants: []}).variants) vsel.appendChild(el("option", {value: v}, v));
    }
    sel.addEventListener("change", variants);
    variants();

    const form = document.getElementById("job-form");
    const errBox = document.getElementById("form-errors");
    form.addEventListener("submit", async ev => {
      ev.preventDefault();
      errBox.textContent = "";
      const [body, errors] = requestBody();
      if (errors.length) { errBox.textContent = errors.join("\n"); return; }
      const btn = document.getElementById("f-submit");
      btn.disabled = true;
      try {
        const r = await fetch("/api/jobs", {method: "POST", headers: {"content-type": "application/json"},
                                            body: JSON.stringify(body)});
        const j = await r.json();
        if (!r.ok) { errBox.textContent = detailText(j); return; }
        const box = document.getElementById("submitted");
        box.replaceChildren("submitted ", el("a", {href: "/jobs/" + encodeURIComponent(j.id), id: "submitted-link"}, j.id));
        box.dataset.id = j.id;
        refresh();
      } catch (e) {
        errBox.textContent = "cannot reach the lab: " + e;
      } finally {
        btn.disabled = false;
      }
    });

    const tbody = document.querySelector("#jobs tbody");
    const rows = {};
    function row(job) {
      let tr = rows[job.id];
      if (!tr) {
        tr = el("tr", {class: "job"});
        tr.dataset.id = job.id;
        const link = el("td");
        link.appendChild(el("a", {href: "/jobs/" + encodeURIComponent(job.id)}, job.id));
        const bar = el("span", {class: "bar", role: "progressbar", "aria-valuemin": "0", "aria-valuemax": "100"});
        bar.appendChild(el("span", {class: "fill"}));
        const prog = el("td");
        prog.append(bar, " ", el("span", {class: "status"}));
        tr.append(link, el("td", {}, job.scenario), el("td", {}, `${job.members} × ${job.sweep_points}`), prog,
                  el("td", {}, new Date(job.created * 1000).toLocaleString()));
        rows[job.id] = tr;
      }
      tr.dataset.status = job.status;
      setBar(tr.querySelector(".bar"), job.status, job.progress);
      tr.querySelector(".status").textContent = job.status + (job.status === "running" ? ` ${Math.round(100 * job.progress)} %` : "")
        + (job.error ? `: ${job.error}` : "");
      return tr;
    }
    let timer = null;
    async function refresh() {
      clearTimeout(timer);
      let active = false;
      try {
        const r = await fetch("/api/jobs?limit=200");
        const jobs = await r.json();
        if (!r.ok) throw new Error(detailText(jobs));
        tbody.replaceChildren(...jobs.map(row));
        active = jobs.some(j => !TERMINAL.includes(j.status));
        document.getElementById("jobs-error").textContent = "";
      } catch (e) {
        document.getElementById("jobs-error").textContent = "cannot list the jobs: " + e;
      }
      timer = setTimeout(refresh, active ? 400 : 2000);
    }
    refresh();
  }

  // ------------------------------------------------------------------ plots

  function scale(lo, hi, a, b) {
    if (!(hi > lo)) { const m = Number.isFinite(lo) ? lo : 0; const d = Math.abs(m) * 0.05 || 0.5; lo = m - d; hi = m + d; }
    return v => a + (v - lo) / (hi - lo) * (b - a);
  }
  function extent(arrays) {
    let lo = Infinity, hi = -Infinity;
    for (const a of arrays) for (const v of a) if (v !== null && Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
    return [lo, hi];
  }
  function frame(W, H, M, xlo, xhi, ylo, yhi, xlabel) {
    const svg = svgEl("svg", {width: W, height: H, viewBox: `0 0 ${W} ${H}`});
    svg.appendChild(svgEl("rect", {x: M.l, y: M.t, width: W - M.l - M.r, height: H - M.t - M.b, fill: "#fbfcfd", stroke: "#ccd"}));
    svg.appendChild(svgEl("text", {x: M.l, y: H - 4}, fmt(xlo)));
    svg.appendChild(svgEl("text", {x: W - M.r, y: H - 4, "text-anchor": "end"}, fmt(xhi)));
    if (xlabel) svg.appendChild(svgEl("text", {x: (W + M.l - M.r) / 2, y: H - 4, "text-anchor": "middle"}, xlabel));
    svg.appendChild(svgEl("text", {x: M.l - 3, y: H - M.b, "text-anchor": "end"}, fmt(ylo)));
    svg.appendChild(svgEl("text", {x: M.l - 3, y: M.t + 8, "text-anchor": "end"}, fmt(yhi)));
    return svg;
  }
  function figure(cls, name, caption) {
    const f = el("figure", {class: cls});
    f.dataset.name = name;
    f.appendChild(el("figcaption", {}, caption));
    return f;
  }

  function histogram(h) {
    const f = figure("histogram", h.name, h.name);
    const W = 320, H = 170, M = {l: 40, r: 8, t: 8, b: 18};
    if (!h.counts.length) {
      f.appendChild(el("p", {class: "empty"}, `no finite value (${h.non_finite} members)`));
      return f;
    }
    const lo = h.edges[0], hi = h.edges[h.edges.length - 1];
    const top = Math.max(...h.counts);
    const svg = frame(W, H, M, lo, hi, 0, top);
    const x = scale(lo, hi, M.l, W - M.r), y = scale(0, top, H - M.b, M.t);
    h.counts.forEach((c, i) => {
      const x0 = x(h.edges[i]), x1 = h.edges.length > 1 ? x(h.edges[i + 1]) : W - M.r;
      const r = svgEl("rect", {class: "bin", x: Math.min(x0, x1), y: y(c), width: Math.max(1, Math.abs(x1 - x0) - 1),
                               height: (H - M.b) - y(c), fill: "#2463b8"});
      r.dataset.count = String(c);
      r.appendChild(svgEl("title", {}, `${fmt(h.edges[i])} … ${fmt(h.edges[i + 1])}: ${c}`));
      svg.appendChild(r);
    });
    if (h.p50 !== null) svg.appendChild(svgEl("line", {class: "p50", x1: x(h.p50), x2: x(h.p50), y1: M.t, y2: H - M.b, stroke: "#d9480f"}));
    f.appendChild(svg);
    f.appendChild(el("div", {class: "stats"}, `p5 ${fmt(h.p5)} · p50 ${fmt(h.p50)} · p95 ${fmt(h.p95)}`
      + (h.non_finite ? ` · ${h.non_finite} not finite` : "")));
    return f;
  }

  function runs(xs, ys) {  // [[x, y], ...] pieces without nulls
    const out = [];
    let cur = [];
    xs.forEach((xv, i) => {
      const yv = ys[i];
      if (yv === null || !Number.isFinite(yv)) { if (cur.length) out.push(cur); cur = []; }
      else cur.push([xv, yv]);
    });
    if (cur.length) out.push(cur);
    return out;
  }

  function envelope(name, t, comps) {
    const f = figure("envelope", name, name);
    const W = 420, H = 190, M = {l: 48, r: 8, t: 8, b: 18};
    const [ylo, yhi] = extent(comps.flatMap(c => [c.p5, c.p95, c.p50]));
    if (!Number.isFinite(ylo) || !t.length) {
      f.appendChild(el("p", {class: "empty"}, "no finite value"));
      return f;
    }
    const svg = frame(W, H, M, t[0], t[t.length - 1], ylo, yhi, "t (s)");
    const x = scale(t[0], t[t.length - 1], M.l, W - M.r), y = scale(ylo, yhi, H - M.b, M.t);
    comps.forEach((c, k) => {
      const color = COLORS[k % COLORS.length];
      // the p5..p95 band, piece by piece where both are finite
      const both = t.map((_, i) => (c.p5[i] !== null && c.p95[i] !== null) ? 0 : null);
      for (const piece of runs(t.map((_, i) => i), both)) {
        const idx = piece.map(p => p[0]);
        const d = idx.map((i, j) => `${j ? "L" : "M"}${x(t[i]).toFixed(1)},${y(c.p95[i]).toFixed(1)}`).join("")
          + idx.slice().reverse().map(i => `L${x(t[i]).toFixed(1)},${y(c.p5[i]).toFixed(1)}`).join("") + "Z";
        svg.appendChild(svgEl("path", {class: "band", d: d, fill: color, "fill-opacity": "0.18", stroke: "none"}));
      }
      for (const piece of runs(t, c.p50)) {
        const d = piece.map((p, j) => `${j ? "L" : "M"}${x(p[0]).toFixed(1)},${y(p[1]).toFixed(1)}`).join("");
        const path = svgEl("path", {class: "median", d: d, fill: "none", stroke: color, "stroke-width": "1.5"});
        path.dataset.points = String(piece.length);
        svg.appendChild(path);
      }
    });
    f.appendChild(svg);
    if (comps.length > 1 || comps[0].component) {
      const legend = el("div", {class: "legend"});
      comps.forEach((c, k) => {
        const s = el("span", {style: `color:${COLORS[k % COLORS.length]};margin-right:8px`}, `■ ${name}[${c.component.replaceAll("_", ",")}]`);
        legend.appendChild(s);
      });
      f.appendChild(legend);
    }
    return f;
  }

  function sweepCurve(sweep, metric, m) {
    const f = figure("sweep", metric, `${metric} vs ${sweep.paths.join(", ")}`);
    const W = 420, H = 210, M = {l: 52, r: 12, t: 10, b: 20};
    const n = sweep.labels.length;
    const xs = sweep.x || sweep.labels.map((_, i) => i);
    const [ylo, yhi] = extent([m.p5, m.p95, m.mean]);
    if (!Number.isFinite(ylo)) {
      f.appendChild(el("p", {class: "empty"}, "no finite value at any point"));
      return f;
    }
    const [xlo, xhi] = extent([xs]);
    const svg = frame(W, H, M, sweep.x ? xlo : 0, sweep.x ? xhi : n - 1, ylo, yhi, sweep.x ? sweep.paths[0] : "sweep point");
    const pad = (W - M.l - M.r) * 0.04;
    const x = scale(xlo, xhi, M.l + pad, W - M.r - pad), y = scale(ylo, yhi, H - M.b, M.t);
    const order = xs.map((v, i) => i).sort((a, b) => xs[a] - xs[b]);
    const line = runs(order.map(i => xs[i]), order.map(i => m.mean[i]));
    for (const piece of line) {
      svg.appendChild(svgEl("path", {class: "curve", fill: "none", stroke: "#2463b8", "stroke-width": "1.5",
        d: piece.map((p, j) => `${j ? "L" : "M"}${x(p[0]).toFixed(1)},${y(p[1]).toFixed(1)}`).join("")}));
    }
    for (let i = 0; i < n; i++) {
      if (m.p5[i] !== null && m.p95[i] !== null)
        svg.appendChild(svgEl("line", {class: "range", x1: x(xs[i]), x2: x(xs[i]), y1: y(m.p5[i]), y2: y(m.p95[i]), stroke: "#8aa"}));
      if (m.mean[i] === null) continue;
      const c = svgEl("circle", {class: "point", cx: x(xs[i]), cy: y(m.mean[i]), r: 3.5, fill: "#d9480f"});
      c.dataset.x = String(xs[i]);
      c.dataset.y = String(m.mean[i]);
      c.appendChild(svgEl("title", {}, `${sweep.labels[i]}: mean ${fmt(m.mean[i])} (p5 ${fmt(m.p5[i])}, p95 ${fmt(m.p95[i])})`));
      svg.appendChild(c);
    }
    f.appendChild(svg);
    return f;
  }

  function claimsTable(claims) {
    const tbody = document.querySelector("#claims tbody");
    tbody.replaceChildren(...claims.map(c => {
      const tr = el("tr", {class: "claim"});
      tr.dataset.id = c.id;
      tr.dataset.status = c.status;
      const measured = c.measured_text || fmt(c.measured);
      const idCell = el("td", {}, c.id);
      idCell.title = c.quote;
      tr.append(idCell, el("td", {}, c.kind), el("td", {}, c.metric), el("td", {}, c.test),
                el("td", {class: "measured"}, c.status === "not-run" ? "—" : measured),
                el("td", {class: "status status-" + c.status}, c.status), el("td", {}, c.note || ""));
      return tr;
    }));
  }

  function draw(d) {
    const hist = document.getElementById("histograms");
    hist.replaceChildren(...d.histograms.map(histogram));
    if (!d.histograms.length) hist.appendChild(el("p", {}, "the scenario defines no metric"));
    const bySignal = new Map();
    for (const e of d.envelopes) { if (!bySignal.has(e.signal)) bySignal.set(e.signal, []); bySignal.get(e.signal).push(e); }
    document.getElementById("envelopes").replaceChildren(...[...bySignal].map(([name, comps]) => envelope(name, d.t, comps)));
    const omitted = Object.entries(d.components_omitted || {});
    document.getElementById("omitted").textContent = omitted.length
      ? "Not drawn: " + omitted.map(([s, n]) => `${n} components of ${s}`).join(", ") + " (the NPZ download has them all)." : "";
    if (d.sweep) {
      document.getElementById("sweep-section").hidden = false;
      document.getElementById("sweep-note").textContent = `${d.sweep.labels.length} points; the mean over each point's members, with its p5–p95 range.`;
      document.getElementById("sweeps").replaceChildren(...Object.entries(d.sweep.metrics).map(([k, m]) => sweepCurve(d.sweep, k, m)));
    }
    if (d.claims.length) {
      document.getElementById("claims-section").hidden = false;
      document.getElementById("claims-note").textContent = d.claims_note || "";
      claimsTable(d.claims);
    }
    document.getElementById("results").dataset.drawn = "1";
  }

  // ------------------------------------------------------------------ /jobs/{id}

  function jobPage(id) {
    const base = "/api/jobs/" + encodeURIComponent(id);
    const bar = document.getElementById("job-bar"), status = document.getElementById("job-status");
    const errBox = document.getElementById("job-error");
    document.getElementById("cancel").addEventListener("click", async () => {
      const r = await fetch(base, {method: "DELETE"});
      if (!r.ok) errBox.textContent = detailText(await r.json());
    });
    async function poll() {
      let job;
      try {
        const r = await fetch(base);
        job = await r.json();
        if (!r.ok) throw new Error(detailText(job));
      } catch (e) {
        errBox.textContent = "cannot follow the job: " + e;
        setTimeout(poll, 2000);
        return;
      }
      setBar(bar, job.status, job.progress);
      status.textContent = `${job.status} · ${Math.round(100 * job.progress)} %`;
      status.dataset.status = job.status;
      document.getElementById("job-meta").textContent = `${job.members} members × ${job.sweep_points} sweep points, ${job.chunks} chunks`;
      if (!TERMINAL.includes(job.status)) { setTimeout(poll, 400); return; }
      document.getElementById("cancel").hidden = true;
      if (job.error) errBox.textContent = job.error;
      if (job.status !== "done" && job.status !== "diverged") return;
      const r = await fetch(base + "/digest");
      const d = await r.json();
      if (!r.ok) { errBox.textContent = "cannot summarise the result: " + detailText(d); return; }
      document.getElementById("results").hidden = false;
      draw(d);
    }
    poll();
  }

  return {listPage, jobPage, parseList, parseOverrides};
})();
