// Pivotal's report renderer. The data of the run is embedded as JSON in #pivotal-data
// (reports/web/DATA.md); uPlot draws every time series, three.js every spatial view.
//
// Layout of this file: formatting helpers; the view registry and the test hook
// (window.pivotalReport); the shared time (plots' cursors and the replay); time plots;
// three.js views (top views, 3D replay); the first screen (verdict, what failed, where);
// one renderer per page kind (plan, margins, simulate, identify, validate, run).
//
// Every section and every view is drawn inside guard(): an exception shows a short note
// in that section and the rest of the page still draws. Absent data keys are never an
// error: the plot or row is left out.
(function () {
  "use strict";
  const doc = JSON.parse(document.getElementById("pivotal-data").textContent);
  const main = document.getElementById("main");
  // Identify pages ship without three.js: nothing may touch THREE unless this holds.
  const HAS_THREE = typeof THREE !== "undefined";
  const MAX_SAMPLES = 6000;   // per series: the page stays fast
  const SYNC_KEY = "pivotal"; // every plot's cursor is synced under this key

  // ---------------------------------------------------------------- DOM and formatting
  const el = (tag, attrs, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null || v === false) continue;
      if (k === "class") e.className = v; else if (k === "html") e.innerHTML = v;
      else if (k.startsWith("on")) e.addEventListener(k.slice(2), v); else e.setAttribute(k, v);
    }
    for (const k of kids) {
      if (k === null || k === undefined || k === false) continue;
      e.append(k instanceof Node ? k : document.createTextNode(String(k)));
    }
    return e;
  };
  const isNum = v => typeof v === "number" && Number.isFinite(v);
  const trimZeros = s => s.includes(".") && !s.includes("e") ? s.replace(/0+$/, "").replace(/\.$/, "") : s;
  const SUP = { "-": "⁻", "+": "", 0: "⁰", 1: "¹", 2: "²", 3: "³", 4: "⁴", 5: "⁵", 6: "⁶", 7: "⁷", 8: "⁸", 9: "⁹" };
  // A number for people: `sig` significant digits, no trailing zeros, no exponent between
  // 1e-4 and 1e6 (outside: 1.23×10⁻⁵), rounding noise below 1e-12 reads 0.
  function num(v, sig = 4) {
    if (v === null || v === undefined) return "—";
    if (typeof v !== "number") return String(v);
    if (Number.isNaN(v)) return "—";
    if (!Number.isFinite(v)) return v > 0 ? "∞" : "−∞";
    const a = Math.abs(v);
    if (a < 1e-12) return "0";
    if (Number.isInteger(v) && a < 1e15) return String(v);
    if (a >= 1e6 || a < 1e-4) {
      const [m, e] = v.toExponential(sig - 1).split("e");
      return `${trimZeros(m)}×10${[...e].map(c => SUP[c]).join("")}`;
    }
    if (a >= Math.pow(10, sig)) return String(Math.round(v));
    return trimZeros(v.toPrecision(sig));
  }
  // Below these (in the unit shown) a value reads "< 0.001 mm": noise, not a figure.
  const TINY = { mm: 1e-3, N: 1e-3, "N m": 1e-3, s: 1e-3, kg: 1e-4, deg: 1e-3 };
  // A physical quantity for people: metres under 0.1 m are shown in mm.
  // exact: a threshold (a check's limit) is printed as it is, however small.
  function qty(v, unit, sig = 3, exact = false) {
    if (!isNum(v)) return v === null || v === undefined || Number.isNaN(v) ? "—" : String(v);
    let u = unit || "", x = v;
    if (u === "m" && Math.abs(v) < 0.1) { x = v * 1000; u = "mm"; }
    const tiny = TINY[u] ?? 1e-6;
    const s = !exact && x !== 0 && Math.abs(x) < tiny * (1 - 1e-9) ? `< ${num(tiny)}` : num(x, sig);
    return u ? `${s} ${u}` : s;
  }
  const tstr = t => isNum(t) ? `${num(Math.round(t * 1000) / 1000, 7)} s` : "—";
  const pair = (a, unit, sig) => Array.isArray(a) ? a.map(v => qty(v, unit, sig)).join(" / ") : "—";
  const xy = (a, unit) => Array.isArray(a) ? `(${a.map(v => qty(v, unit)).join(", ")})` : "—";
  const get = (o, ...path) => path.reduce((x, k) => (x === null || x === undefined ? undefined : x[k]), o);
  const slug = s => String(s).toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-|-$/g, "").slice(0, 64) || "x";

  // Raw JSON keys must not leak into prose: snake_case words in the C++ side's notes
  // become words (symbols such as p_s, f_n, M_R stay; dotted scenario keys stay).
  const KEY_WORDS = {
    printed_eq3_max_residual_Nm: "the largest residual of eq. (3) as printed",
    printed_eq3_residual_Nm: "the residual of eq. (3) as printed",
    min_margin_N: "the least margin", min_margin_m: "the least margin",
    min_duration_s: "the minimum duration", min_measured_force_N: "the least measured force",
    hand_slip_on_face_m: "the hands' slip on their faces", block_s: "the block length",
  };
  const UNIT_SUFFIX = { m: "m", N: "N", Nm: "N m", s: "s", deg: "deg", rad: "rad", kg: "kg", kgm: "kg m" };
  function humanKey(w) {
    if (/^[A-Za-z]_[A-Za-z0-9]{1,3}$/.test(w)) return w;
    if (KEY_WORDS[w]) return KEY_WORDS[w];
    const parts = w.split("_");
    const unit = parts.length > 2 && UNIT_SUFFIX[parts[parts.length - 1]] ? UNIT_SUFFIX[parts.pop()] : "";
    return parts.join(" ") + (unit ? ` (${unit})` : "");
  }
  const prose = text => typeof text !== "string" ? (text ?? "") :
    text.replace(/-?\d+\.\d{4,}/g, m => num(Number(m), 6)).replace(/(^|[^.\w])([A-Za-z][A-Za-z0-9]*(?:_[A-Za-z0-9]+)+)\b/g, (all, pre, w) => pre + humanKey(w));

  // ---------------------------------------------------------------- registry, test hook
  const plots = [];        // {id, u, t, keys, tags, group, ctx, element}
  const tocEntries = [];   // {id, title, level}
  const report = window.pivotalReport = {
    done: false, errors: [], views: [], webgl: false, replay: null,
    setTime: t => Time.set(Number(t), null),
    cursorTimes: () => Object.fromEntries(plots.map(p => [p.id, plotCursorTime(p)])),
  };
  const usedIds = new Set();
  function uid(base) {
    let id = slug(base), k = 2;
    while (usedIds.has(id) || document.getElementById(id)) id = `${slug(base)}-${k++}`;
    usedIds.add(id);
    return id;
  }
  function registerView(id, kind, title, element) {
    const v = { id, kind, title, drawn: false, why: null, element };
    report.views.push(v);
    return v;
  }
  const errText = e => (e && e.message) ? e.message : String(e);
  const failNote = why => el("p", { class: "viewerr" }, `This view could not be drawn: ${why}`);
  // Runs fn; an exception becomes a note in `where` and an entry of report.errors.
  function guard(where, label, fn) {
    try { return fn(); } catch (e) {
      report.errors.push(`${label}: ${errText(e)}`);
      console.warn(`pivotal report: ${label}:`, e);
      if (where) where.append(failNote(errText(e)));
      return undefined;
    }
  }

  // A section of the page (listed in the table of contents); body drawn by fn, guarded.
  function section(ctx, title, fn, opts = {}) {
    const id = uid((ctx.stage ? ctx.stage + "-" : "") + (opts.id || title));
    const s = el("section", { id, class: opts.class }, el("h2", {}, title));
    (opts.host || ctx.host).append(s);
    tocEntries.push({ id, title, stage: ctx.stage, level: 2 });
    if (fn) guard(s, `section "${title}"`, () => fn(s));
    return s;
  }

  function table(headers, rows, rowClass) {
    const t = el("table", {}, el("tr", {}, ...headers.map(h => el("th", {}, h))));
    rows.forEach((r, i) => {
      const tr = el("tr", rowClass ? { class: rowClass(i) } : {});
      r.forEach(c => tr.append(c instanceof Node ? el("td", {}, c) :
        el("td", typeof c === "number" ? { class: "num" } : {}, typeof c === "number" ? num(c) : (c ?? "—"))));
      t.append(tr);
    });
    return el("div", { class: "tablewrap" }, t);
  }
  const passCell = ok => el("span", { class: ok ? "pass" : "failtxt" }, ok ? "pass" : "FAIL");

  // ---------------------------------------------------------------- shared time
  // One time for the page: the slider of the replay, every plot's cursor and the
  // replay's frame. Hovering a plot moves it (uPlot's sync moves the other plots).
  const Time = {
    t: null,
    listeners: [],      // (t) => void: the replay, its slider
    hoverPlot: null,    // the uPlot under the mouse, if any
    set(t, from) {
      if (!isNum(t)) return;
      this.t = t;
      for (const l of this.listeners) guard(null, "time listener", () => l(t, from));
      if (from !== "plot") for (const p of plots) placeCursor(p, t);
    },
  };
  // Index of the sample of the sorted array xs nearest to t.
  function nearest(xs, t) {
    let lo = 0, hi = xs.length - 1;
    if (hi < 0) return -1;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (xs[m] <= t) lo = m; else hi = m; }
    return Math.abs(xs[hi] - t) < Math.abs(xs[lo] - t) ? hi : lo;
  }
  function placeCursor(p, t) {
    const u = p.u, xs = u ? u.data[0] : null;
    if (!xs || !xs.length) return;
    const n = xs.length, dt = n > 1 ? (xs[n - 1] - xs[0]) / (n - 1) : 0;
    // Outside the plot's own time span the cursor is hidden, not parked at an end.
    if (t < xs[0] - dt || t > xs[n - 1] + dt) { u.setCursor({ left: -10, top: -10 }, true, false); return; }
    const left = u.valToPos(xs[nearest(xs, t)], "x");
    u.setCursor({ left, top: Math.max(1, u.cursor.top || 10) }, true, false);
  }
  function plotCursorTime(p) {
    const u = p.u;
    if (!u || !(u.cursor.left >= 0) || u.cursor.idx === null || u.cursor.idx === undefined) return null;
    return u.data[0][u.cursor.idx] ?? null;
  }

  // ---------------------------------------------------------------- time plots
  // Bands of data.marks: phases, the plan's steps, foot steps (kind → shade, label row).
  const BAND = {
    phase: { row: 0, fill: ["rgba(120,130,150,0.10)", "rgba(120,130,150,0.03)"], ink: "#5b6475" },
    step: { row: 1, fill: ["rgba(47,95,179,0.10)", "rgba(47,95,179,0.04)"], ink: "#2f5fb3" },
    foot_step: { row: 2, fill: ["rgba(217,130,43,0.16)", "rgba(217,130,43,0.16)"], ink: "#a35c12" },
  };
  function drawBands(u, marks) {
    const c = u.ctx, b = u.bbox, pr = devicePixelRatio || 1, seen = {};
    c.save();
    c.beginPath(); c.rect(b.left, b.top, b.width, b.height); c.clip();
    c.font = `${10 * pr}px system-ui, sans-serif`; c.textBaseline = "top";
    for (const m of marks) {
      const st = BAND[m.kind] || BAND.phase;
      const k = seen[m.kind] = (seen[m.kind] ?? -1) + 1;
      if (!isNum(m.t_start_s) || !isNum(m.t_end_s)) continue;
      const x0 = u.valToPos(m.t_start_s, "x", true), x1 = u.valToPos(m.t_end_s, "x", true);
      if (x1 < b.left || x0 > b.left + b.width) continue;
      c.fillStyle = st.fill[k % 2];
      c.fillRect(x0, b.top, Math.max(1, x1 - x0), b.height);
      // The label, else its first two words ("step 3"), else its number, if it fits.
      const full = String(m.label ?? ""), words = full.split(/\s+/);
      const x = Math.max(x0, b.left) + 3 * pr, room = Math.min(x1, b.left + b.width) - x - 2 * pr;
      const label = [full, words.slice(0, 2).join(" "), words.find(w => /^\d+$/.test(w)) || ""]
        .find(l => l && c.measureText(l).width <= room);
      if (label) { c.fillStyle = st.ink; c.fillText(label, x, b.top + (2 + 12 * st.row) * pr); }
    }
    c.restore();
  }
  // Old data without marks: dashed vertical lines at the given times.
  function drawLines(u, lines) {
    const c = u.ctx, b = u.bbox;
    c.save(); c.strokeStyle = "#b9c0cc"; c.setLineDash([4, 4]); c.lineWidth = 1;
    for (const t of lines) {
      if (!isNum(t)) continue;
      const x = u.valToPos(t, "x", true);
      c.beginPath(); c.moveTo(x, b.top); c.lineTo(x, b.top + b.height); c.stroke();
    }
    c.restore();
  }
  // At most MAX_SAMPLES rows: every k-th, the last kept.
  function thin(t, cols) {
    if (t.length <= MAX_SAMPLES) return [t, cols];
    const k = Math.ceil(t.length / MAX_SAMPLES), idx = [];
    for (let i = 0; i < t.length; i += k) idx.push(i);
    if (idx[idx.length - 1] !== t.length - 1) idx.push(t.length - 1);
    return [idx.map(i => t[i]), cols.map(c => idx.map(i => c[i]))];
  }
  // Values of (ts, vs) at the times t, linearly interpolated (null outside).
  function resample(ts, vs, t) {
    if (!Array.isArray(ts) || !Array.isArray(vs)) return undefined;
    return t.map(x => {
      const i = nearest(ts, x);
      if (i < 0 || x < ts[0] || x > ts[ts.length - 1]) return null;
      const j = ts[i] <= x ? Math.min(i + 1, ts.length - 1) : Math.max(i - 1, 0);
      if (j === i || vs[i] === null || vs[j] === null) return vs[i];
      return vs[i] + (vs[j] - vs[i]) * (x - ts[i]) / (ts[j] - ts[i]);
    });
  }
  const constant = (t, v) => t.map(() => v);

  // Axis tick labels with just the decimals the tick spacing needs.
  function tickLabels(u, splits) {
    const inc = splits.length > 1 ? Math.abs(splits[1] - splits[0]) : 1;
    let dec = inc > 0 ? Math.max(0, -Math.floor(Math.log10(inc) + 1e-9)) : 0;
    if (Math.abs(inc * 10 ** dec - Math.round(inc * 10 ** dec)) > 1e-6) dec++;
    dec = Math.min(dec, 12);
    return splits.map(v => v === null ? "" : Math.abs(v) < inc * 1e-6 ? "0" : v.toFixed(dec));
  }
  // Lengths in m that stay under 5 cm are drawn in mm (the label says so).
  function autoMillimetres(spec, series) {
    if (spec.k || !/\(m\)$/.test(spec.y || "")) return spec;
    let big = 0;
    for (const s of series) for (const v of s.values) if (isNum(v) && Math.abs(v) > big) big = Math.abs(v);
    if (!(big > 0 && big < 0.05)) return spec;
    return Object.assign({}, spec, { k: 1000, y: spec.y.replace(/\(m\)$/, "(mm)") });
  }
  const mmLabel = (label, spec) => spec.k === 1000 ? String(label).replace(/\(m\)$/, "(mm)") : label;

  // The limit of the check whose "signal" is one of keys, scaled to the plot's unit.
  function limitSeries(ctx, keys, t) {
    const c = (get(ctx, "S", "checks") || []).find(c => keys.includes(c.signal) && isNum(c.limit));
    if (!c) return [];
    return [{ label: `limit (${c.relation === ">=" ? "at least" : "at most"} ${qty(c.limit, c.unit, 3, true)})`,
      values: constant(t, c.limit), color: "#c62828", dash: [6, 4], width: 1.2 }];
  }

  // A time plot. spec: {title, y: "quantity (unit)", t, series: [{label, values, color,
  // dash, points, key}], keys, tags, k (multiplier applied to the values), band: [hi, lo]
  // (indices into series, filled between), lines (legacy dashed times)}.
  // A plot none of whose series exist is left out (returns null).
  function timePlot(ctx, parent, spec) {
    const t = spec.t;
    const series = (spec.series || []).filter(s => Array.isArray(s.values) && s.values.some(v => v !== null));
    if (!Array.isArray(t) || !t.length || !series.length) return null;
    spec = autoMillimetres(spec, series);
    const id = uid((ctx.stage ? ctx.stage + "-" : "") + "plot-" + (spec.id || spec.title));
    const box = el("div", { class: "plot", id });
    parent.append(box);
    const view = registerView(id, "plot", spec.title, box);
    const p = { id, u: null, keys: [...(spec.keys || []), ...series.map(s => s.key).filter(Boolean)],
      tags: spec.tags || [], group: spec.group || ctx.group, ctx, element: box, title: spec.title };
    const k = spec.k || 1;
    const [tt, cols] = thin(t, series.map(s => s.values.slice(0, t.length).map(v => isNum(v) ? v * k : null)));
    const marks = Array.isArray(ctx.marks) && ctx.marks.length ? ctx.marks : null;
    const lines = [...(marks ? [] : ctx.lines || []), ...(spec.lines || [])];
    try {
      p.u = new uPlot({
        title: spec.title,
        width: Math.max(320, box.clientWidth || 900),
        height: spec.height || 260,
        scales: { x: { time: false } },
        axes: [{ label: "time (s)", values: tickLabels }, { label: spec.y, size: 64, labelSize: 22, values: tickLabels }],
        series: [{ label: "t (s)", value: (u, v) => v === null ? "—" : num(v, 5) },
          ...series.map(s => s.points
            ? { label: mmLabel(s.label, spec), stroke: s.color, fill: s.color, paths: () => null, points: { show: true, size: 6, fill: s.color }, value: (u, v) => v === null ? "—" : num(v) }
            : { label: mmLabel(s.label, spec), stroke: s.color, width: s.width || 1.6, dash: s.dash, points: { show: false }, value: (u, v) => v === null ? "—" : num(v) })],
        bands: spec.band ? [{ series: spec.band.map(i => i + 1), fill: "rgba(47,95,179,0.12)" }] : undefined,
        cursor: { y: false, sync: { key: SYNC_KEY, scales: ["x", null] }, drag: { x: true, y: false, setScale: true } },
        hooks: {
          drawClear: [u => marks && drawBands(u, marks)],
          draw: [u => lines.length && drawLines(u, lines)],
          setCursor: [u => {
            // Only the plot under the mouse drives the replay (the others follow by sync).
            if (Time.hoverPlot !== u || !(u.cursor.left >= 0)) return;
            Time.set(u.posToVal(u.cursor.left, "x"), "plot");
          }],
        },
      }, [tt, ...cols], box);
    } catch (e) {
      view.why = errText(e);
      report.errors.push(`plot "${spec.title}": ${view.why}`);
      box.append(failNote(view.why));
      return null;
    }
    view.drawn = true;
    plots.push(p);
    wirePlot(p, box, spec);
    return p;
  }

  // Zoom, resize, hover and the export toolbar of a plot.
  function wirePlot(p, box, spec) {
    const u = p.u;
    // Shift-drag zooms the values (y) instead of time; capture phase: before uPlot's handler.
    box.addEventListener("mousedown", e => { u.cursor.drag.x = !e.shiftKey; u.cursor.drag.y = e.shiftKey; }, true);
    // Double-click: uPlot resets x (and every plot's, by sync); y follows its auto range.
    u.over.addEventListener("dblclick", () => u.setData(u.data, true));
    u.over.addEventListener("mouseenter", () => { Time.hoverPlot = u; });
    u.over.addEventListener("mouseleave", () => {
      Time.hoverPlot = null;
      // uPlot hides every synced cursor on leave; put them back at the page's time.
      setTimeout(() => { if (!Time.hoverPlot && Time.t !== null) for (const q of plots) placeCursor(q, Time.t); }, 0);
    });
    if (typeof ResizeObserver !== "undefined") {
      new ResizeObserver(() => {
        const w = Math.max(320, box.clientWidth);
        if (box.clientWidth > 0 && Math.abs(w - u.width) > 4) u.setSize({ width: w, height: u.height });
      }).observe(box);
    }
    const name = slug(p.id);
    const btn = (label, f) => el("button", { type: "button", onclick: () => guard(null, `export ${label}`, f) }, label);
    box.append(el("div", { class: "plotbar" },
      btn("PNG", () => plotCanvas(u, spec.title).toBlob(b => download(b, `${name}.png`))),
      btn("SVG", () => download(new Blob([plotSvg(u, spec.title)], { type: "image/svg+xml" }), `${name}.svg`)),
      btn("CSV", () => download(new Blob([plotCsv(u, spec.y)], { type: "text/csv" }), `${name}.csv`)),
      el("span", { class: "hint" }, "drag: zoom time · shift-drag: zoom values · double-click: reset · hover: move the page's time")));
  }
  function download(blob, filename) {
    const url = URL.createObjectURL(blob);
    const a = el("a", { href: url, download: filename, style: "display:none" });
    document.body.append(a); a.click(); a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 2000);
  }
  // The plot as one canvas: title, uPlot's canvas (axes and series), a legend of labels.
  function plotCanvas(u, title) {
    const src = u.ctx.canvas, pr = src.width / u.width || 1;
    const names = u.series.slice(1).map(s => ({ label: s.label, color: typeof s.stroke === "function" ? s.stroke(u, 1) : s.stroke }));
    const head = 26 * pr, foot = (8 + 18 * Math.ceil(names.length / 3)) * pr;
    const c = document.createElement("canvas");
    c.width = src.width; c.height = src.height + head + foot;
    const g = c.getContext("2d");
    g.fillStyle = "#fff"; g.fillRect(0, 0, c.width, c.height);
    g.fillStyle = "#1d2330"; g.font = `600 ${13 * pr}px system-ui, sans-serif`; g.textBaseline = "middle";
    g.fillText(title || "", 10 * pr, head / 2);
    g.drawImage(src, 0, head);
    g.font = `${12 * pr}px system-ui, sans-serif`;
    names.forEach((s, i) => {
      const x = (10 + (i % 3) * (u.width / 3)) * pr, y = head + src.height + (14 + 18 * Math.floor(i / 3)) * pr;
      g.fillStyle = s.color || "#555"; g.fillRect(x, y - 2 * pr, 14 * pr, 4 * pr);
      g.fillStyle = "#1d2330"; g.fillText(s.label, x + 20 * pr, y);
    });
    return c;
  }
  function plotSvg(u, title) {
    const c = plotCanvas(u, title), pr = c.width / (u.width || c.width);
    const w = Math.round(c.width / pr), h = Math.round(c.height / pr);
    const esc = s => String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;");
    return `<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="${w}" height="${h}" viewBox="0 0 ${w} ${h}">` +
      `<title>${esc(title || "")}</title><image width="${w}" height="${h}" xlink:href="${c.toDataURL("image/png")}"/></svg>\n`;
  }
  function plotCsv(u, yLabel) {
    const q = s => /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
    const head = ["time (s)", ...u.series.slice(1).map(s => `${s.label}${yLabel ? "" : ""}`)].map(q).join(",");
    const rows = u.data[0].map((t, i) => u.data.map(col => col[i] === null || col[i] === undefined ? "" : String(col[i])).join(","));
    return `# ${yLabel || ""}\n${head}\n${rows.join("\n")}\n`;
  }

  // ---------------------------------------------------------------- three.js views
  function probeWebGL() {
    try {
      const c = document.createElement("canvas");
      const g = c.getContext("webgl2") || c.getContext("webgl");
      if (!g) return false;
      const lose = g.getExtension("WEBGL_lose_context");
      if (lose) lose.loseContext();
      return true;
    } catch (e) { return false; }
  }
  // Why the 3D views cannot draw here, or null when they can.
  function noThreeWhy() {
    if (!HAS_THREE) return "three.js is not included in this report.";
    if (!report.webgl) return "WebGL is not available in this browser (disabled, or no GPU/software renderer), so the 3D and top views cannot be drawn; the plots do not need it.";
    return null;
  }
  // A box for a three.js view, registered; fn(box, view) builds and renders it once.
  function threeView(ctx, parent, kind, title, fn) {
    const id = uid((ctx.stage ? ctx.stage + "-" : "") + kind + "-" + title);
    const box = el("div", { class: kind === "replay" ? "three replay3d" : "three", id });
    parent.append(box);
    const view = registerView(id, kind, title, box);
    const why = noThreeWhy();
    if (why) { view.why = why; box.classList.add("nogl"); box.append(el("p", { class: "viewerr" }, why)); return view; }
    try { fn(box, view); view.drawn = true; } catch (e) {
      view.why = errText(e);
      report.errors.push(`${kind} "${title}": ${view.why}`);
      box.classList.add("nogl");
      box.append(failNote(view.why));
    }
    return view;
  }
  function makeRenderer(box) {
    const r = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    r.setPixelRatio(window.devicePixelRatio || 1);
    r.setSize(box.clientWidth || 600, box.clientHeight || 460);
    r.setClearColor(0xfcfcfd);
    box.append(r.domElement);
    return r;
  }
  // 1, 2 or 5 times a power of ten, near x.
  function niceStep(x) {
    const p = Math.pow(10, Math.floor(Math.log10(x))), m = x / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  const lengthText = v => Math.abs(v) < 0.1 ? `${num(v * 1000, 3)} mm` : `${num(v, 3)} m`;

  // Top view (orthographic, looking down -z: x to the right, y up the page) with a grid
  // whose spacing follows the zoom, labelled ticks, drag to pan, wheel to zoom about the
  // cursor. spec: {title, outlines: [{xy, color}], points: [{xy, color, size, line}], extent}.
  function topView(ctx, parent, spec) {
    return threeView(ctx, parent, "topview", spec.title, box => {
      const renderer = makeRenderer(box);
      const scene = new THREE.Scene();
      const [x0, x1, y0, y1] = spec.extent;
      const st = { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, half: 0 };
      const size = () => [box.clientWidth || 600, box.clientHeight || 460];
      { const [w, h] = size(); st.half = Math.max(x1 - x0, (y1 - y0) * w / h) / 2 * 1.15 || 0.5; }
      const cam = new THREE.OrthographicCamera(-1, 1, 1, -1, -10, 10);
      cam.up.set(0, 1, 0);
      scene.add(new THREE.AxesHelper(0.1));
      for (const o of spec.outlines) {
        const g = new THREE.BufferGeometry().setFromPoints(o.xy.map(p => new THREE.Vector3(p[0], p[1], 0)));
        scene.add(new THREE.LineLoop(g, new THREE.LineBasicMaterial({ color: o.color })));
      }
      for (const p of spec.points) {
        const g = new THREE.BufferGeometry().setFromPoints(p.xy.filter(Boolean).map(q => new THREE.Vector3(q[0], q[1], 0.01)));
        scene.add(p.line ? new THREE.Line(g, new THREE.LineBasicMaterial({ color: p.color }))
          : new THREE.Points(g, new THREE.PointsMaterial({ color: p.color, size: p.size || 6, sizeAttenuation: false })));
      }
      const gridMat = [new THREE.LineBasicMaterial({ color: 0xe3e7ee }), new THREE.LineBasicMaterial({ color: 0xc5ccd8 })];
      let grid = null;
      const ticks = el("div", { class: "ticks" }), scale = el("div", { class: "scalelabel" });
      box.append(ticks, scale);
      const draw = () => {
        const [w, h] = size(), hy = st.half * h / w;
        cam.left = st.cx - st.half; cam.right = st.cx + st.half; cam.top = st.cy + hy; cam.bottom = st.cy - hy;
        cam.position.set(0, 0, 5); cam.lookAt(0, 0, 0); cam.updateProjectionMatrix();
        // The grid: lines every `step` over the visible area, every 5th darker.
        const step = niceStep(2 * st.half / 10);
        if (grid) { scene.remove(grid[0]); scene.remove(grid[1]); grid.forEach(g => g.geometry.dispose()); }
        const pts = [[], []], xs = [], ys = [];
        for (let i = Math.floor(cam.left / step); i * step <= cam.right; i++) {
          pts[i % 5 === 0 ? 1 : 0].push(new THREE.Vector3(i * step, cam.bottom, -0.01), new THREE.Vector3(i * step, cam.top, -0.01));
          xs.push(i * step);
        }
        for (let j = Math.floor(cam.bottom / step); j * step <= cam.top; j++) {
          pts[j % 5 === 0 ? 1 : 0].push(new THREE.Vector3(cam.left, j * step, -0.01), new THREE.Vector3(cam.right, j * step, -0.01));
          ys.push(j * step);
        }
        grid = pts.map((p, k) => new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(p), gridMat[k]));
        grid.forEach(g => scene.add(g));
        renderer.render(scene, cam);
        // Tick labels (HTML over the canvas) on every second grid line.
        const sx = v => (v - cam.left) / (2 * st.half) * w, sy = v => (cam.top - v) / (2 * hy) * h;
        const lab = v => num(Math.round(v / step) * step, 4);
        ticks.replaceChildren(
          ...xs.filter(v => Math.round(v / step) % 2 === 0).map(v => el("span", { class: "tx", style: `left:${sx(v)}px` }, lab(v))),
          ...ys.filter(v => Math.round(v / step) % 2 === 0).map(v => el("span", { class: "ty", style: `top:${sy(v)}px` }, lab(v))));
        scale.textContent = `grid ${lengthText(step)} · x → (m), y ↑ (m) · drag: pan · wheel: zoom`;
      };
      // Pan by dragging; zoom with the wheel about the point under the cursor.
      const cv = renderer.domElement;
      let drag = null;
      cv.addEventListener("pointerdown", e => { drag = { x: e.clientX, y: e.clientY, cx: st.cx, cy: st.cy }; cv.setPointerCapture(e.pointerId); });
      cv.addEventListener("pointermove", e => {
        if (!drag) return;
        const [w] = size(), k = 2 * st.half / w;
        st.cx = drag.cx - (e.clientX - drag.x) * k; st.cy = drag.cy + (e.clientY - drag.y) * k; draw();
      });
      cv.addEventListener("pointerup", () => { drag = null; });
      cv.addEventListener("wheel", e => {
        e.preventDefault();
        const [w, h] = size(), r = cv.getBoundingClientRect(), px = e.clientX - r.left, py = e.clientY - r.top;
        const k = 2 * st.half / w, wx = st.cx + (px - w / 2) * k, wy = st.cy - (py - h / 2) * k;
        st.half *= e.deltaY > 0 ? 1.15 : 1 / 1.15;
        const k2 = 2 * st.half / w;
        st.cx = wx - (px - w / 2) * k2; st.cy = wy + (py - h / 2) * k2; draw();
      }, { passive: false });
      cv.addEventListener("dblclick", () => { st.cx = (x0 + x1) / 2; st.cy = (y0 + y1) / 2; const [w, h] = size(); st.half = Math.max(x1 - x0, (y1 - y0) * w / h) / 2 * 1.15 || 0.5; draw(); });
      if (typeof ResizeObserver !== "undefined")
        new ResizeObserver(() => { const [w, h] = size(); renderer.setSize(w, h); draw(); }).observe(box);
      draw();
    });
  }

  // ---------------------------------------------------------------- 3D replay
  // Controls (slider over replay.t, play/pause in real time, speed) always; the three.js
  // scene when WebGL and three.js are there. The slider drives the page's time.
  function replaySection(ctx, s) {
    const R = ctx.data.replay, T = R.t || [];
    if (!T.length) { s.append(el("p", { class: "note" }, "The replay has no samples.")); return; }
    const label = el("span", { class: "tnow" }, tstr(T[0]));
    const slider = el("input", { type: "range", min: 0, max: T.length - 1, step: 1, value: 0, class: "slider", "aria-label": "replay time" });
    const play = el("button", { type: "button", class: "play" }, "▶ play");
    const speed = el("select", { "aria-label": "playback speed" }, ...[0.25, 0.5, 1, 2, 4].map(v => el("option", { value: v, selected: v === 1 ? "" : null }, `${v}×`)));
    s.append(el("div", { class: "replaybar" }, play, slider, label, el("label", {}, "speed ", speed)));
    let k = 0, playing = false, last = 0;
    let show = () => {};  // the scene's frame update, when there is a scene
    Time.listeners.push((t, from) => {
      k = Math.max(0, nearest(T, t));
      if (from !== "slider") slider.value = k;
      label.textContent = tstr(T[k]);
      show(k);
    });
    slider.addEventListener("input", () => Time.set(T[Number(slider.value)], "slider"));
    const tick = now => {
      if (!playing) return;
      let t = (Time.t ?? T[0]) + (now - last) / 1000 * Number(speed.value);
      last = now;
      if (t >= T[T.length - 1]) { t = T[T.length - 1]; playing = false; play.textContent = "▶ play"; }
      Time.set(t, "play");
      if (playing) requestAnimationFrame(tick);
    };
    play.addEventListener("click", () => {
      playing = !playing;
      play.textContent = playing ? "❚❚ pause" : "▶ play";
      if (playing) {
        if ((Time.t ?? T[0]) >= T[T.length - 1]) Time.set(T[0], "play");
        last = performance.now(); requestAnimationFrame(tick);
      }
    });
    report.replay = { time: () => T[k], slider };
    const notes = el("p", { class: "legend" });
    threeView(ctx, s, "replay", "3D replay", box => { show = buildReplay(box, R, notes); show(k); });
    s.append(notes);
  }

  const quat = (qw, qx, qy, qz) => new THREE.Quaternion(qx, qy, qz, qw).normalize();
  // A visual of a link: box / cylinder (URDF: along z) / sphere; a mesh → a placeholder box.
  function visualMesh(v, mat, meshMat) {
    let g, m = mat;
    if (v.shape === "box" && Array.isArray(v.size)) g = new THREE.BoxGeometry(...v.size);
    else if (v.shape === "cylinder") g = new THREE.CylinderGeometry(v.radius, v.radius, v.length, 20).rotateX(Math.PI / 2);
    else if (v.shape === "sphere") g = new THREE.SphereGeometry(v.radius, 16, 12);
    else { g = new THREE.BoxGeometry(0.03, 0.03, 0.03); m = meshMat; }
    const mesh = new THREE.Mesh(g, m);
    const o = v.origin || [0, 0, 0, 1, 0, 0, 0];
    mesh.position.set(o[0], o[1], o[2]);
    mesh.quaternion.copy(quat(o[3], o[4], o[5], o[6]));
    return mesh;
  }
  // The robot as an Object3D tree: per link a frame (origin in the parent) and under it
  // a group turned about the joint's axis by q[joint]; returns the root and the joints.
  function buildRobot(robot, qcols) {
    const mat = new THREE.MeshLambertMaterial({ color: 0xb8c0cc });
    const meshMat = new THREE.MeshLambertMaterial({ color: 0x8a93a3 });
    const root = new THREE.Group(), frames = [], moving = [], joints = [];
    let meshes = 0, missing = [];
    robot.links.forEach((L, i) => {
      const frame = new THREE.Group(), motion = new THREE.Group();
      const o = L.origin || [0, 0, 0, 1, 0, 0, 0];
      frame.position.set(o[0], o[1], o[2]);
      frame.quaternion.copy(quat(o[3], o[4], o[5], o[6]));
      frame.add(motion);
      for (const v of L.visuals || []) { motion.add(visualMesh(v, mat, meshMat)); if (v.shape === "mesh") meshes++; }
      frames[i] = frame; moving[i] = motion;
      if (L.type === "revolute") {
        const q = qcols && qcols[L.joint];
        if (Array.isArray(q)) joints.push({ motion, axis: new THREE.Vector3(...(L.axis || [0, 0, 1])).normalize(), q });
        else missing.push(L.joint);
      }
    });
    robot.links.forEach((L, i) => (L.parent >= 0 && moving[L.parent] ? moving[L.parent] : root).add(frames[i]));
    return { root, joints, meshes, missing };
  }
  function disc(color, r) {
    const m = new THREE.Mesh(new THREE.CircleGeometry(r, 24), new THREE.MeshBasicMaterial({ color, depthTest: false }));
    m.renderOrder = 2;
    return m;
  }
  function loop(color, n) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(3 * n), 3));
    const l = new THREE.LineLoop(g, new THREE.LineBasicMaterial({ color }));
    l.renderOrder = 1;
    return l;
  }
  function setLoop(l, pts, z) {
    const a = l.geometry.attributes.position;
    pts.forEach((p, i) => a.setXYZ(i, p[0], p[1], z));
    a.needsUpdate = true;
    l.geometry.setDrawRange(0, pts.length);
    l.visible = pts.length > 1;
  }
  // Builds the scene in box; returns show(k) drawing frame k. notes: what is not drawn.
  function buildReplay(box, R, notes) {
    const renderer = makeRenderer(box);
    const scene = new THREE.Scene();
    const size = () => [box.clientWidth || 800, box.clientHeight || 520];
    const cam = new THREE.PerspectiveCamera(40, size()[0] / size()[1], 0.01, 100);
    cam.up.set(0, 0, 1);  // world z is up
    const hemi = new THREE.HemisphereLight(0xffffff, 0x8890a0, 1.6);
    hemi.position.set(0, 0, 1);
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(2, -3, 5);
    scene.add(hemi, sun);
    const at = (o, k) => o && Array.isArray(o.x) && isNum(o.x[k]);
    // Where the action is: the object's and the base's start, for the grid and the camera.
    const c0 = at(R.obj, 0) ? [R.obj.x[0], R.obj.y[0]] : at(R.base, 0) ? [R.base.x[0], R.base.y[0]] : [0, 0];
    const centre = [(c0[0] + (at(R.base, 0) ? R.base.x[0] : c0[0])) / 2, (c0[1] + (at(R.base, 0) ? R.base.y[0] : c0[1])) / 2];
    const grid = new THREE.GridHelper(6, 60, 0xc5ccd8, 0xe3e7ee);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(Math.round(centre[0] * 10) / 10, Math.round(centre[1] * 10) / 10, 0);
    scene.add(grid, new THREE.AxesHelper(0.2));
    const said = ["Floor grid 0.1 m; axes at the world origin: x red, y green, z blue. Drag: orbit · shift- or right-drag: pan · wheel: zoom."];

    // The robot.
    let robot = null;
    if (!R.robot) said.push("No robot model in this report (replay.robot is null): the robot is not drawn.");
    else if (!R.base) said.push("The trace has no pose of the robot's root link (replay.base is null): the robot is not drawn.");
    else {
      robot = buildRobot(R.robot, R.q || {});
      scene.add(robot.root);
      if (robot.meshes) said.push(`${robot.meshes} mesh visual(s) of the robot are not drawn (small grey boxes stand in for them).`);
      if (robot.missing.length) said.push(`No joint angles for ${robot.missing.slice(0, 6).join(", ")}${robot.missing.length > 6 ? ", …" : ""}: held at 0.`);
    }
    // The box: origin at its bottom-face centre.
    let box3 = null;
    const sz = get(R, "object", "size_m");
    if (R.obj && Array.isArray(sz)) {
      const g = new THREE.BoxGeometry(sz[0], sz[1], sz[2]).translate(0, 0, sz[2] / 2);
      box3 = new THREE.Group();
      box3.add(new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: 0xd9a35b, transparent: true, opacity: 0.6, depthWrite: false })));
      box3.add(new THREE.LineSegments(new THREE.EdgesGeometry(g), new THREE.LineBasicMaterial({ color: 0x6b4a1a })));
      scene.add(box3);
    } else said.push("No object pose in the trace: the box is not drawn.");
    // Hand forces (by the hand on the object), the floor contact point, the support.
    const fscale = isNum(R.force_scale_m_per_N) ? R.force_scale_m_per_N : 0.01;
    const arrows = [["rh", 0xc62828], ["lh", 0x1a7f37]].filter(([h]) => R[h]).map(([h, col]) => {
      const a = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, col, 0.04, 0.025);
      // Drawn through the box (the hands push into it).
      for (const part of [a.line, a.cone]) { part.material.depthTest = false; part.renderOrder = 3; }
      scene.add(a);
      return { a, d: R[h] };
    });
    const vtx = R.vtx ? new THREE.Mesh(new THREE.SphereGeometry(0.012, 12, 8), new THREE.MeshBasicMaterial({ color: 0x8e44ad })) : null;
    if (vtx) scene.add(vtx);
    // The soles and their support polygon as the analysis computed them (replay.support:
    // an entry from each of its frames on); the page computes no geometry of its own.
    const S = R.support && Array.isArray(R.support.frame) ? R.support : null;
    const soles = S ? [loop(0x5b6475, 4), loop(0x5b6475, 4)] : [];
    soles.forEach(l => scene.add(l));
    const support = loop(0x2f5fb3, 8);
    scene.add(support);
    const dots = [["ps", 0xc62828], ["cop", 0x1a7f37], ["com", 0xd9822b]].filter(([k]) => R[k]).map(([k, col]) => {
      const d = disc(col, 0.012); scene.add(d); return { d, s: R[k] };
    });
    const com3 = R.com && Array.isArray(R.com.z) ? new THREE.Mesh(new THREE.SphereGeometry(0.02, 14, 10), new THREE.MeshBasicMaterial({ color: 0xd9822b })) : null;
    if (com3) scene.add(com3);
    said.push(`Box: the object; arrows: the hands' forces on it (red right, green left; ${num(fscale * 100, 3)} cm per N); purple: its floor contact point; blue outline: the support polygon (hull of the soles in contact, grey outlines); dots on the floor: p_s red, CoP green, CoM orange (the orange ball: the CoM itself).`);
    notes.textContent = said.join(" ");

    // Orbit camera: spherical coordinates about a target, z up.
    // Start from the robot's right, a little ahead: the robot and the box side by side.
    const orb = { target: new THREE.Vector3(centre[0], centre[1], 0.55), r: 2.4, az: -Math.PI / 2 + 0.45, el: 0.3 };
    const place = () => {
      const ce = Math.cos(orb.el);
      cam.position.set(orb.target.x + orb.r * ce * Math.cos(orb.az), orb.target.y + orb.r * ce * Math.sin(orb.az), orb.target.z + orb.r * Math.sin(orb.el));
      cam.lookAt(orb.target);
    };
    const render = () => { place(); renderer.render(scene, cam); };
    const cv = renderer.domElement;
    let drag = null;
    cv.addEventListener("contextmenu", e => e.preventDefault());
    cv.addEventListener("pointerdown", e => { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 }; cv.setPointerCapture(e.pointerId); });
    cv.addEventListener("pointermove", e => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        const k = orb.r * 0.0015, right = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 0), up = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 1);
        orb.target.addScaledVector(right, -dx * k).addScaledVector(up, dy * k);
      } else {
        orb.az -= dx * 0.008;
        orb.el = Math.max(-0.2, Math.min(1.5, orb.el + dy * 0.008));
      }
      render();
    });
    cv.addEventListener("pointerup", () => { drag = null; });
    cv.addEventListener("wheel", e => { e.preventDefault(); orb.r = Math.max(0.2, Math.min(30, orb.r * (e.deltaY > 0 ? 1.12 : 1 / 1.12))); render(); }, { passive: false });
    if (typeof ResizeObserver !== "undefined")
      new ResizeObserver(() => { const [w, h] = size(); renderer.setSize(w, h); cam.aspect = w / h; cam.updateProjectionMatrix(); render(); }).observe(box);

    const v3 = (o, k, z) => new THREE.Vector3(o.x[k], o.y[k], z ?? (o.z ? o.z[k] : 0));
    return k => {
      if (robot && at(R.base, k)) {
        const b = R.base;
        robot.root.position.set(b.x[k], b.y[k], b.z[k]);
        robot.root.quaternion.copy(quat(b.qw[k], b.qx[k], b.qy[k], b.qz[k]));
        for (const j of robot.joints) j.motion.quaternion.setFromAxisAngle(j.axis, isNum(j.q[k]) ? j.q[k] : 0);
      }
      if (box3) {
        box3.visible = at(R.obj, k);
        if (box3.visible) { box3.position.copy(v3(R.obj, k)); box3.quaternion.copy(quat(R.obj.qw[k], R.obj.qx[k], R.obj.qy[k], R.obj.qz[k])); }
      }
      for (const { a, d } of arrows) {
        const f = new THREE.Vector3(d.fx[k], d.fy[k], d.fz[k]), n = f.length();
        a.visible = at(d, k) && isNum(n) && n * fscale > 1e-3;
        if (!a.visible) continue;
        a.position.copy(v3(d, k));
        a.setDirection(f.divideScalar(n));
        const L = n * fscale;
        a.setLength(L, Math.min(0.04, 0.3 * L), Math.min(0.025, 0.2 * L));
      }
      if (vtx) { vtx.visible = at(R.vtx, k); if (vtx.visible) vtx.position.copy(v3(R.vtx, k)); }
      if (S) {
        let e = 0;  // the last entry at or before frame k
        for (let lo = 0, hi = S.frame.length - 1; lo <= hi;) {
          const mid = (lo + hi) >> 1;
          if (S.frame[mid] <= k) { e = mid; lo = mid + 1; } else hi = mid - 1;
        }
        soles.forEach((l, i) => setLoop(l, S.soles[e][i], 0.002));
        setLoop(support, S.polygon[e], 0.003);
      } else support.visible = false;
      for (const { d, s } of dots) { d.visible = at(s, k); if (d.visible) d.position.set(s.x[k], s.y[k], 0.004); }
      if (com3) { com3.visible = at(R.com, k); if (com3.visible) com3.position.copy(v3(R.com, k)); }
      render();
    };
  }

  // ---------------------------------------------------------------- first screen
  // Where a failed check is seen: the plot carrying its "signal", else one picked by
  // keywords of its name, else the checks table. Rules in order, first match wins.
  const CHECK_TAGS = [
    [/friction/, "friction"],
    [/hands? stay|drift/, "handdrift"],
    [/slip|vertex|corner|stays on the floor|rests on/, "vertex"],
    [/grip|hand/, "grip"],
    [/balanc|margin|support|stays up|fell|fall/, "balance"],
    [/ends where|displacement|planned/, "displacement"],
    [/steps where|foot|sole/, "feet"],
    [/identify|residual|mass|com\b|orientation/, "residual"],
  ];
  function plotForCheck(c, ctxs) {
    const name = String(c.name || "").toLowerCase();
    const pref = name.startsWith("margins:") ? "margins" : null;  // a margins check inside simulate
    const pool = plots.filter(p => ctxs.some(c => c.page === p.ctx.page));
    const ordered = pref ? [...pool.filter(p => p.group === pref), ...pool.filter(p => p.group !== pref)] : pool;
    if (c.signal) { const p = ordered.find(p => p.keys.includes(c.signal)); if (p) return p; }
    for (const [re, tag] of CHECK_TAGS) {
      if (!re.test(name)) continue;
      const p = ordered.find(p => p.tags.includes(tag));
      if (p) return p;
    }
    return null;
  }
  // The instant a check refers to: its t_s, else "t = …" in its detail.
  function checkTime(c) {
    if (isNum(c.t_s)) return c.t_s;
    const m = /\bt = (-?[0-9]+(?:\.[0-9]+)?(?:e-?[0-9]+)?) s/.exec(c.detail || "");
    return m ? Number(m[1]) : null;
  }
  // "during step 4 (sequence)": the innermost marks holding t.
  function during(marks, t) {
    if (!Array.isArray(marks) || !isNum(t)) return "";
    // The last band of the kind holding t (at a boundary: the one that starts there).
    const hit = kind => marks.filter(m => m.kind === kind && m.t_start_s <= t && t <= m.t_end_s).pop();
    const inner = hit("foot_step") || hit("step"), phase = hit("phase");
    if (!inner && !phase) return "";
    return ` — during ${inner ? inner.label : phase.label}${inner && phase ? ` (${phase.label})` : ""}`;
  }
  // One sentence: what happened, where and when.
  function checkSentence(c, marks, label) {
    const t = checkTime(c);
    const when = isNum(t) ? ` at t = ${tstr(t)}` : "";
    let what;
    if (!isNum(c.value)) what = /^not evaluated/.test(c.detail || "") ? prose(c.detail)  // the detail says it already
      : `could not be evaluated${c.detail ? `: ${prose(c.detail)}` : ""}`;
    else if (["falls", "failures", ""].includes(c.unit || "") && (c.value === 0 || c.value === 1)) what = prose(c.detail) || "did not hold";
    else if (c.relation === ">=") what = `was only ${qty(c.value, c.unit)} (must be at least ${qty(c.limit, c.unit, 3, true)})${when}`;
    else what = `reached ${qty(c.value, c.unit)} (limit ${qty(c.limit, c.unit, 3, true)})${when}`;
    return `${prose(label || c.name)}: ${what}${during(marks, t)}.`;
  }
  // Scroll to the plot and put the page's time at the instant.
  function goTo(target, t) {
    if (!target) return;
    target.scrollIntoView({ behavior: "smooth", block: "center" });
    if (isNum(t)) Time.set(t, null);
    target.classList.add("flash");
    setTimeout(() => target.classList.remove("flash"), 1600);
  }
  function failedList(items) {
    return el("ul", { class: "failed" }, ...items.map(({ c, marks, ctxs, checksEl, label }) => {
      const p = plotForCheck(c, ctxs), t = checkTime(c), target = p ? p.element : checksEl;
      const link = target ? el("a", { href: `#${target.id}`, class: "golink",
        onclick: e => { e.preventDefault(); goTo(target, t); } }, p ? `→ ${p.title}` : "→ the checks table") : null;
      return el("li", { title: prose(c.detail || "") }, checkSentence(c, marks, label), " ", link);
    }));
  }
  // The page's first lines: a fall, a numerical failure, then one sentence per failed check.
  function firstScreen(host, items, opts = {}) {
    const box = el("section", { class: "first", id: uid("what-happened") });
    host.append(box);
    if (opts.fell) box.append(el("p", { class: "fell" }, `The robot fell at t = ${tstr(opts.fell.fell_t_s)}: ${prose(opts.fell.fell_reason || "no reason given")}.`));
    if (opts.numerical) box.append(el("p", { class: "failtxt" }, `The integration failed at t = ${tstr(opts.numerical.t_s)}: ${prose(opts.numerical.what)}.`));
    for (const p of opts.extra || []) box.append(p);
    if (items.length) box.append(el("h2", {}, `What failed (${items.length})`), failedList(items));
    else if (!opts.fell && !(opts.extra || []).length && !opts.quiet) box.append(el("p", { class: "pass" }, "Every check held."));
    if (opts.after) box.append(...opts.after);
    return box;
  }
  // The table of contents (long pages): every section, grouped by stage.
  function toc(box) {
    const items = [];
    let stage = null, sub = null;
    for (const e of tocEntries) {
      if (e.stage !== stage) {
        stage = e.stage;
        if (stage) { sub = el("ul"); items.push(el("li", {}, el("a", { href: `#stage-${stage}` }, `Stage ${stage}`), sub)); }
        else sub = null;
      }
      const li = el("li", {}, el("a", { href: `#${e.id}` }, e.title));
      (sub || { append: x => items.push(x) }).append(li);
    }
    box.append(el("h2", {}, "Contents"), el("ul", { class: "toc" }, ...items));
  }

  // ---------------------------------------------------------------- checks table
  function checksSection(ctx) {
    const cs = get(ctx, "S", "checks") || [];
    const failed = cs.filter(c => !c.passed);
    const row = c => [prose(c.name), qty(c.value, c.unit), el("span", { style: "white-space:nowrap" }, `${c.relation === ">=" ? "≥" : "≤"} ${qty(c.limit, c.unit, 3, true)}`),
      passCell(c.passed), isNum(checkTime(c)) ? el("span", { style: "white-space:nowrap" }, tstr(checkTime(c))) : "", prose(c.detail)];
    const heads = ["check", "value", "limit", "", "at", "what it means"];
    ctx.checksEl = section(ctx, `Checks (${cs.length - failed.length} of ${cs.length} passed)`, s => {
      if (failed.length) s.append(el("p", { class: "note" }, "Failed:"), table(heads, failed.map(row), () => "fail"));
      s.append(el("details", failed.length ? {} : { open: "" }, el("summary", {}, "all checks"),
        table(heads, cs.map(row), i => cs[i].passed ? "" : "fail")));
    }, { id: "checks" });
    return ctx.checksEl;
  }
  const failedItems = (ctx, cs) => (cs || get(ctx, "S", "checks") || []).filter(c => !c.passed)
    .map(c => ({ c, marks: ctx.data.marks, ctxs: [ctx], checksEl: ctx.checksEl }));

  // A context: the data a view draws, where, and what its plots share.
  function context(data, host, stage) {
    const c = { data, S: data.summary || {}, host, stage: stage || "", marks: Array.isArray(data.marks) ? data.marks : null,
      lines: null, group: null, checksEl: null };
    c.page = c;  // copies of a context (the margins inside simulate) keep the page's identity
    return c;
  }
  // A page's frame: placeholders for the first screen and the contents, filled once the
  // views exist (the links point at their plots).
  function framedPage(ctx, draw, opts = {}) {
    const first = el("div"), contents = el("nav", { class: "tocbox" });
    ctx.host.append(first);
    if (opts.toc) ctx.host.append(contents);
    guard(ctx.host, "page", () => draw(ctx));
    guard(first, "first screen", () => firstScreen(first, failedItems(ctx), {
      fell: get(ctx.S, "robot", "fell") ? ctx.S.robot : null, numerical: ctx.S.numerical_failure, ...(opts.first ? opts.first(ctx) : {}) }));
    if (opts.toc) guard(contents, "contents", () => toc(contents)); else contents.remove();
  }

  // ---------------------------------------------------------------- header
  function header(S) {
    document.getElementById("title").textContent = doc.title;
    const b = document.getElementById("badge");
    b.textContent = S.passed ? "all checks passed" : S.stages ? "the run failed" : "a check failed";
    b.className = "badge " + (S.passed ? "ok" : "bad");
    document.getElementById("meta").textContent =
      [S.command && `pivotal ${S.command}`, S.scenario && `scenario ${S.scenario}`, S.version && `v${S.version}`, isNum(S.wall_s) && `${num(S.wall_s, 3)} s wall`].filter(Boolean).join(" · ");
    document.getElementById("footer").textContent =
      "Self-contained report: the run's data is embedded as JSON (#pivotal-data); plots by uPlot" + (HAS_THREE ? ", 3D by three.js, inlined." : ", inlined.");
  }

  // ---------------------------------------------------------------- views
  const views = {};
  const C = { blue: "#2f5fb3", orange: "#d9822b", green: "#1a7f37", purple: "#8e44ad", red: "#cf222e", grey: "#6e7781" };

  views.plan = function (ctx) {
    const D = ctx.data, S = ctx.S, o = S.object || {}, paper = D.paper || {};
    ctx.group = "plan";
    if (!ctx.marks) ctx.lines = (D.steps || []).map(s => s.t_start_s);
    section(ctx, "Planned object motion", s => {
      const dx = get(o, "displacement_m", 0), dy = get(o, "displacement_m", 1);
      s.append(el("p", { class: "note" }, "Kinematic plan of the pivot sequence: the object's rigid-body motion about each named vertex (no slip, no compliance). The displacement is that of the object's centre of mass projected on the floor, end minus start."),
        table(["quantity", "planned", "paper, simulated (OpenHRP)", "paper, hardware (HRP-2)"], [
          ["displacement x", qty(dx, "m", 4), qty(paper.simulated_displacement_x_m, "m"), qty(paper.hardware_displacement_x_m, "m")],
          ["displacement y", qty(dy, "m", 4), "—", "—"],
          ["planned x minus the paper's", "", qty(dx - paper.simulated_displacement_x_m, "m"), qty(dx - paper.hardware_displacement_x_m, "m")],
          ["final yaw", qty(o.final_yaw_deg, "deg", 4), "—", "—"],
          ["duration", tstr(S.duration_s), "—", "—"],
        ]),
        el("p", { class: "note" }, prose(paper.note)));
    });
    checksSection(ctx);
    const tl = D.timeline || {};
    section(ctx, "Object centre of mass and vertex heights (cf. the paper's Fig. 8)", s => {
      timePlot(ctx, s, { title: "object CoM displacement on the floor, x", y: "Δx (m)", t: tl.t, tags: ["displacement"],
        series: [{ label: "Δx planned (m)", values: tl.com_dx, color: C.blue, key: "com_dx" }] });
      timePlot(ctx, s, { title: "object CoM displacement on the floor, y", y: "Δy (m)", t: tl.t, tags: ["displacement"],
        series: [{ label: "Δy planned (m)", values: tl.com_dy, color: C.orange, key: "com_dy" }] });
      timePlot(ctx, s, { title: "bottom vertex heights", y: "vertex height (m)", t: tl.t, tags: ["vertex"], series: [
        { label: "near-right (m)", values: tl.z_nr, color: C.blue, key: "z_nr" },
        { label: "near-left (m)", values: tl.z_nl, color: C.orange, key: "z_nl" },
        { label: "far-right (m)", values: tl.z_fr, color: C.green, dash: [5, 3], key: "z_fr" },
        { label: "far-left (m)", values: tl.z_fl, color: C.purple, dash: [5, 3], key: "z_fl" }] });
      s.append(el("p", { class: "legend" }, (ctx.marks ? "Shaded bands: the plan's steps. " : "Dashed vertical lines: step starts. ") +
        "During an incline the object stands on the named vertex alone: its height stays 0 while the others rise."));
    });
    if (Array.isArray(D.footprints)) section(ctx, "Top view: the object's footprint at each step's end", s => {
      const n = D.footprints.length;
      const hsl = i => HAS_THREE ? new THREE.Color().setHSL(0.6 - 0.6 * i / n, 0.65, 0.45).getHex() : 0;
      const outlines = D.footprints.map((f, i) => ({ xy: f.xy, color: f.start ? 0x1d2330 : hsl(i) }));
      for (const sole of D.soles || []) outlines.push({ xy: sole.xy, color: 0x8a93a3 });
      topView(ctx, s, { title: "footprints", outlines, extent: D.view_extent, points: [
        { xy: tl.com_xy || [], color: 0xc62828, line: true },
        { xy: D.footprints.map(f => f.com_xy), color: 0xc62828, size: 6 },
        { xy: (D.steps || []).map(s => s.pivot_xy), color: 0x1d2330, size: 8 }] });
      s.append(el("p", { class: "legend" }, "Black outline: start; coloured outlines: the footprint (bottom face projected on the floor) at the end of each step, blue to red in time; red line: the CoM's path; black dots: pivot vertices; grey: the robot's soles at the start; axes: x red, y green."));
    });
    section(ctx, "Steps", s => {
      const rs = D.robot_steps || [];
      s.append(table(["#", "cycle", "type", "vertex", "axis used (world, unit)", "angle", "start", "end", "CoM at end (m)"],
        (D.steps || []).map(s => [s.index, s.cycle, String(s.type).replaceAll("_", " "), String(s.vertex).replaceAll("_", " "), (s.axis_W || []).map(v => num(v, 3)).join(", "), qty(s.angle_deg, "deg", 4),
          tstr(s.t_start_s), tstr(s.t_end_s), (s.com_end_m || []).map(v => num(v, 4)).join(", ")])),
      el("p", { class: "note" }, rs.length
        ? `The robot steps (object moved at least D = ${qty(D.step_threshold_m, "m")} since its last step) after step(s) ${rs.map(r => r.after_step).join(", ")}.`
        : `The object's CoM never moves D = ${qty(D.step_threshold_m, "m")} between robot steps: the robot does not need to step.`));
    });
  };

  // A friction verdict in words: the intervals at the cone, or all judged samples inside.
  const coneText = e => !e || e.judged_samples === undefined ? "" : (e.intervals || []).length
    ? `at the cone ${tstr(e.at_cone_s)} in ${e.intervals.length} interval(s): ` +
      e.intervals.slice(0, 4).map(i => `${num(i.t_start_s, 4)}–${tstr(i.t_end_s)}`).join(", ") + (e.intervals.length > 4 ? ", …" : "")
    : e.judged_samples ? `inside the cone on all ${e.judged_samples} samples with f_n ≥ ${qty(e.min_normal_N, "N")} (least ${qty(e.min_judged_margin_N, "N")})`
    : `not judged: f_n < ${qty(e.min_normal_N, "N")} throughout`;

  // opts.nested: drawn inside the simulate page (no checks, no replay of its own).
  views.margins = function (ctx, opts = {}) {
    const D = ctx.data, S = ctx.S, ts = D.series || {}, w = D.worst || {};
    const f = S.friction || {}, eq = S.equilibrium || {}, bp = S.balancing_point || {}, wd = S.widened || {};
    const prevGroup = ctx.group;
    ctx.group = "margins";
    if (!ctx.marks) ctx.lines = [S.t_min_margin_s].filter(isNum);
    section(ctx, "Stability and friction margins", s => {
      s.append(el("p", { class: "note" }, "The static balancing point p_s (the centre of pressure of the foot forces in quasi-static motion, from the robot's moment balance with the reactions of the hand forces) against the convex hull of the soles in contact; friction at both hands and at the object's floor contact."),
        table(["quantity", "value", "at", "verdict"], [
          ["balance margin, minimum", qty(S.min_margin_m, "m"), tstr(S.t_min_margin_s), `${S.samples_outside ?? "—"} of ${S.samples ?? "—"} samples outside`],
          ["widened margin (soles + object contact, combined CoM), minimum", qty(wd.min_margin_m, "m"), tstr(wd.t_min_margin_s), ""],
          ["grip friction margin, right hand, least over every sample", qty(get(f, "grip_right", "min_margin_N"), "N"), tstr(get(f, "grip_right", "t_min_s")), coneText(f.grip_right)],
          ["grip friction margin, left hand, least over every sample", qty(get(f, "grip_left", "min_margin_N"), "N"), tstr(get(f, "grip_left", "t_min_s")), coneText(f.grip_left)],
          ["floor friction margin at the object's contact, least over every sample", qty(get(f, "floor", "min_margin_N"), "N"), tstr(get(f, "floor", "t_min_s")), coneText(f.floor)],
          ["object equilibrium: largest moment residual about the contact", qty(eq.max_moment_residual_Nm, "N m"), "", ""],
          ["object equilibrium: largest force residual, eq. (2)", qty(eq.max_force_residual_N, "N"), "", get(S, "logged", "floor_force") === false ? "floor force not logged" : ""],
        ]));
      s.append(el("p", { class: "note" }, "Where the paper's print and the physics differ:"),
        table(["paper", "what the print says", "what holds", "difference on this trace"], [
          ["eqs. (4)-(5)", "x_s - x̄ = -Σ [z f^x + (x_i - x_s) f^z] / (M_R g)", "x_s - x̄ = -Σ [z f^x - (x_i - x_s) f^z] / (M_R g)",
            `largest |p_s(printed) - p_s| = ${qty(bp.printed_eq4_5_max_difference_m, "m")} at t = ${tstr(bp.printed_eq4_5_t_max_difference_s)}`],
          ["eq. (3)", "Σ p_i × f_i + p_g × M g = 0", "the same with positions from the contact vertex (the floor reaction has no moment there)",
            `the print's residual about the world origin: up to ${qty(eq.printed_eq3_max_residual_Nm, "N m")}`],
        ]),
        el("p", { class: "note" }, prose([bp.note, eq.note].filter(Boolean).join(" "))),
        wd.assumption ? el("p", { class: "note" }, `Widened support: ${prose(wd.assumption)}.`) : "");
    });
    if (!opts.nested) checksSection(ctx);
    if (!opts.nested && D.replay) section(ctx, "3D replay", s => replaySection(ctx, s), { id: "replay" });
    section(ctx, "Static balancing point and centre of mass (cf. the paper's Fig. 10)", s => {
      const cop = D.has_zmp || ts.cop_x;
      for (const a of ["x", "y"]) timePlot(ctx, s, { title: `balancing point and CoM, ${a}`, y: `${a} on the floor (m)`, t: ts.t, tags: ["balance"], series: [
        { label: `${a}_s (m)`, values: ts[`ps_${a}`], color: C.blue, key: `ps_${a}` },
        { label: `CoM ${a} (m)`, values: ts[`com_${a}`], color: C.orange, key: `com_${a}` },
        { label: `${a}_s as printed (m)`, values: ts[`ps_printed_${a}`], color: C.purple, dash: [5, 3], key: `ps_printed_${a}` },
        ...(cop ? [{ label: "CoP measured (m)", values: ts[`cop_${a}`], color: C.green, dash: [2, 2], key: `cop_${a}` }] : [])] });
    });
    section(ctx, "Margin over time", s => {
      timePlot(ctx, s, { title: "signed distance of p_s to the support boundary (+ inside)", y: "balance margin (m)", t: ts.t, tags: ["balance"],
        lines: ctx.marks ? [S.t_min_margin_s].filter(isNum) : [], series: [
          { label: "balance margin (m)", values: ts.margin_m, color: C.blue, key: "margin_m" },
          { label: "widened margin (m)", values: ts.widened_margin_m, color: C.green, dash: [5, 3], key: "widened_margin_m" },
          ...limitSeries(ctx, ["margin_m"], ts.t || [])] });
      s.append(el("p", { class: "legend" }, `Dashed vertical line: the minimum, ${qty(S.min_margin_m, "m")} at t = ${tstr(S.t_min_margin_s)}.`));
    });
    if (Array.isArray(w.polygon) && w.polygon.length) section(ctx, `Support polygon at the worst instant, t = ${tstr(w.t_s)}`, s => {
      const all = [...w.polygon, ...(w.widened || []), w.ps, w.com].filter(Boolean);
      const xs = all.map(p => p[0]), ys = all.map(p => p[1]);
      // p_s's distance to the boundary: the analysis' margin at that instant.
      const d = isNum(S.min_margin_m) ? S.min_margin_m : isNum(w.margin_m) ? w.margin_m : null;
      if (isNum(d)) s.append(el("p", { class: d >= 0 ? "big" : "big failtxt" },
        `p_s is ${lengthText(Math.abs(d))} ${d >= 0 ? "inside" : "outside"} the support polygon's boundary at t = ${tstr(w.t_s)}.`));
      const outlines = [{ xy: w.polygon, color: 0x2f5fb3 }];
      if (Array.isArray(w.widened) && w.widened.length) outlines.push({ xy: w.widened, color: 0x1a7f37 });
      topView(ctx, s, { title: "worst-instant support polygon", outlines,
        points: [{ xy: [w.ps], color: 0xc62828, size: 9 }, { xy: [w.com], color: 0xd9822b, size: 9 }],
        extent: [Math.min(...xs) - 0.05, Math.max(...xs) + 0.05, Math.min(...ys) - 0.05, Math.max(...ys) + 0.05] });
      s.append(el("p", { class: "legend" }, "Blue: the soles' convex hull; green: widened by the object's floor contact; red dot: p_s; orange dot: the robot's CoM on the floor."));
    });
    section(ctx, "Friction margins (μ f_n − |f_t|; 0: the contact slides on its cone)", s => {
      timePlot(ctx, s, { title: "friction margins", y: "friction margin (N)", t: ts.t, tags: ["friction"], series: [
        { label: "grip, right hand (N)", values: ts.grip_right_N, color: C.blue, key: "grip_right_N" },
        { label: "grip, left hand (N)", values: ts.grip_left_N, color: C.orange, key: "grip_left_N" },
        { label: "floor at the object (N)", values: ts.floor_N, color: C.green, key: "floor_N" }] });
      const r = f.rule;
      if (r) s.append(el("p", { class: "legend" }, `Verdict: ${prose(r.note)} (f_n ≥ ${qty(r.min_grip_normal_N, "N")} at the hands, ${qty(r.min_floor_normal_N, "N")} at the floor; tolerance max(${qty(r.at_cone_tolerance_N, "N")}, ${num(100 * r.at_cone_share, 3)} % of μ f_n); ${tstr(r.min_duration_s)}).`));
    }, { id: "friction" });
    if (D.has_pose || ts.moment_residual_Nm) section(ctx, "Object equilibrium residuals (eq. 3)", s => {
      timePlot(ctx, s, { title: "moment residuals", y: "moment residual (N m)", t: ts.t, tags: ["residual"], series: [
        { label: "about the contact vertex / edge (N m)", values: ts.moment_residual_Nm, color: C.blue, key: "moment_residual_Nm" },
        { label: "as printed, about the world origin (N m)", values: ts.printed_eq3_residual_Nm, color: C.purple, dash: [5, 3], key: "printed_eq3_residual_Nm" }] });
    });
    ctx.group = prevGroup;
  };

  views.simulate = function (ctx) {
    const D = ctx.data, S = ctx.S, o = S.object || {}, g = get(S, "grasp", "force_N") || {}, b = S.balance || {}, p = S.performance || {};
    const ts = D.sim_series || {}, t = ts.t || [];
    ctx.group = "sim";
    if (!ctx.marks) ctx.lines = Object.values(S.phases || {}).length ? Object.values(S.phases) : [get(S, "grasp", "sequence_start_s")].filter(isNum);
    const plant = S.plant || {};
    section(ctx, "Simulation", s => {
      if (plant.model === "high-gain")
        s.append(el("p", { class: "failtxt" }, `A different model of the robot: the high-gain plant — ${prose(plant.description)}. Largest implied torque / effort limit: ${num(plant.max_torque_effort_ratio, 3)} (${plant.max_torque_effort_joint || "—"}); the section "Joint torques the high-gain plant implied" shows them.`));
      s.append(el("p", { class: "note" }, "The HRP-2-class robot in Simbody: it reaches for the box's side faces and closes its hands until each feels the grip force; from then on the impedance-controlled hand (eq. 1, grasp.impedance.hand; both with grasp.impedance.both_hands) holds f_d on its wrist sensor's filtered force, the other holds its closing depth. After the settle time it tracks the planner's hand trajectories; with control.balance the CoM moves so that the balancing point from the wrist sensors stays at the soles' centre (the paper's balance; off, the CoM is held over the centre), and both hands are lowered while they carry more than half the box's weight. With pivot.stepping the robot steps by D where the plan says (phase 'step'), the plan's clock stopped meanwhile. Contacts are compliant with true stiction (models/contact.md), so the robot can fall and the box and the grip can slip."),
        table(["quantity", "value"], [
          ["object CoM displacement on the floor, simulated", xy(o.displacement_m, "m")],
          ["the same, planned", xy(o.planned_displacement_m, "m")],
          ["pivot vertex slip, largest", `${qty(o.max_vertex_slip_m, "m")} (step ${o.slip_step ?? "—"}, t = ${tstr(o.t_max_slip_s)})`],
          ["robot", get(S, "robot", "fell") ? `FELL at t = ${tstr(S.robot.fell_t_s)}: ${prose(S.robot.fell_reason)}` : "stayed up"],
          ["grip normal force right / left: mean", pair(g.mean, "N")],
          ["grip normal force right / left: min", pair(g.min, "N")],
          ["grip normal force right / left: max", pair(g.max, "N")],
          ["balance margin, minimum", `${qty(b.min_margin_m, "m")} at t = ${tstr(b.t_min_margin_s)}`],
          ["p_s − simulated CoP: largest / rms", `${qty(b.max_ps_minus_cop_m, "m")} / ${qty(b.rms_ps_minus_cop_m, "m")}`],
          ["waist shift, largest", qty(b.waist_shift_m, "m")],
          ["object equilibrium residuals: force / moment", `${qty(get(S, "equilibrium", "max_force_residual_N"), "N")} / ${qty(get(S, "equilibrium", "max_moment_residual_Nm"), "N m")}`],
          ["plant (what the joints are)", plant.model || "torque-servo"],
          ["integrator, accuracy", `${p.integrator ?? "—"}, ${num(p.accuracy)}`],
          ["simulated / wall time, real-time factor", `${tstr(p.sim_s)} / ${tstr(p.wall_s)}, ${num(p.realtime_factor, 3)}×`],
          ["sequence starts at", tstr(get(S, "grasp", "sequence_start_s"))],
        ]));
      if (S.numerical_failure) s.append(el("p", { class: "failtxt" }, `Numerical failure at t = ${tstr(S.numerical_failure.t_s)}: ${prose(S.numerical_failure.what)}`));
    });
    const P = S.paper;
    if (P && !P.why_not) section(ctx, "The paper's figures beside the simulation's", s => paperTable(s, P));
    checksSection(ctx);
    if (D.replay) section(ctx, "3D replay", s => replaySection(ctx, s), { id: "replay" });
    const bandNote = () => el("p", { class: "legend" }, ctx.marks ? "Shaded bands: the task's phases (grey), the plan's steps (blue), foot steps (orange)."
      : "Dashed vertical lines: the phases' starts (" + Object.entries(S.phases || {}).map(([k, v]) => `${k} ${tstr(v)}`).join(", ") + ").");
    if (ts.obj_com_dx || ts.obj_yaw_deg) section(ctx, "Object displacement, planned and simulated (the paper's Fig. 8)", s => {
      for (const [a, col] of [["x", C.blue], ["y", C.orange]]) timePlot(ctx, s, { title: `object CoM on the floor from where it started, ${a}`, y: `Δ${a} (m)`, t, tags: ["displacement"], series: [
        { label: `Δ${a} simulated (m)`, values: ts[`obj_com_d${a}`], color: col, key: `obj_com_d${a}` },
        { label: `Δ${a} planned (m)`, values: ts[`plan_com_d${a}`], color: col, dash: [5, 3], key: `plan_com_d${a}` }] });
      timePlot(ctx, s, { title: "object yaw", y: "yaw (deg)", t, tags: ["displacement"], series: [
        { label: "yaw simulated (deg)", values: ts.obj_yaw_deg, color: C.green, key: "obj_yaw_deg" },
        { label: "yaw planned (deg)", values: ts.plan_yaw_deg, color: C.green, dash: [5, 3], key: "plan_yaw_deg" }] });
      s.append(bandNote());
    }, { id: "fig8" });
    section(ctx, "Forces (the paper's Fig. 9)", s => {
      const fd = get(S, "paper", "grip_N", "desired");
      timePlot(ctx, s, { title: "grip: normal force of each hand on its face", y: "grip normal force (N)", t, tags: ["grip"], series: [
        { label: "right (N)", values: ts.grip_right_N, color: C.blue, key: "grip_right_N" },
        { label: "left (N)", values: ts.grip_left_N, color: C.orange, key: "grip_left_N" },
        { label: "f_d (N)", values: isNum(fd) ? constant(t, fd) : null, color: C.grey, dash: [2, 4] },
        ...limitSeries(ctx, ["grip_right_N", "grip_left_N"], t)] });
      timePlot(ctx, s, { title: "grip: tangential force of each hand on its face", y: "grip tangential force (N)", t, tags: ["grip"], series: [
        { label: "right (N)", values: ts.grip_right_tangential_N, color: C.blue, key: "grip_right_tangential_N" },
        { label: "left (N)", values: ts.grip_left_tangential_N, color: C.orange, key: "grip_left_tangential_N" }] });
      timePlot(ctx, s, { title: "floor's normal force on the object", y: "floor normal force (N)", t, tags: ["vertex"], series: [
        { label: "floor on the object, normal (N)", values: ts.floor_normal_N, color: C.green, key: "floor_normal_N" }] });
      timePlot(ctx, s, { title: "sole forces", y: "sole normal force f_z (N)", t, tags: ["feet"], series: [
        { label: "left sole f_z (N)", values: ts.lf_fz, color: C.blue, key: "lf_fz" },
        { label: "right sole f_z (N)", values: ts.rf_fz, color: C.orange, key: "rf_fz" }] });
      s.append(bandNote());
    }, { id: "fig9" });
    if (plant.model === "high-gain") section(ctx, "Joint torques the high-gain plant implied", s => {
      s.append(el("p", { class: "note" }, "The joints followed their references exactly; these are the torques that took (Simbody's motion multipliers), against the URDF's effort limits. The torque-servo plant's joints would have given way at a limit instead."));
      timePlot(ctx, s, { title: "largest |implied torque| / effort limit over the joints", y: "|τ| / limit", t, tags: ["torques"], series: [
        { label: "largest |τ| / limit", values: ts.torque_effort_ratio, color: C.red, key: "torque_effort_ratio" },
        ...limitSeries(ctx, ["torque_effort_ratio"], t)] });
      const rows = (Array.isArray(plant.implied_torques) ? plant.implied_torques : []).slice()
        .sort((a, b) => (isNum(b.ratio) ? b.ratio : -1) - (isNum(a.ratio) ? a.ratio : -1));
      s.append(table(["joint", "largest |τ| (N m)", "at", "effort limit (N m)", "|τ| / limit"],
        rows.map(r => [r.joint, num(r.max_abs_Nm, 4), tstr(r.t_s), isNum(r.effort_Nm) ? num(r.effort_Nm, 4) : "none given", isNum(r.ratio) ? num(r.ratio, 3) : "—"])));
      s.append(bandNote());
    }, { id: "torques" });
    if (ts.ps_x) section(ctx, "Balancing point, CoP and CoM along x, with the soles' front and back (the paper's Fig. 10)", s => {
      const cop = ts.cop_x || resample(get(D, "series", "t"), get(D, "series", "cop_x"), t);
      timePlot(ctx, s, { title: "balance along x", y: "x on the floor (m)", t, tags: ["balance"], series: [
        { label: "p_s x (m)", values: ts.ps_x, color: C.red, key: "ps_x" },
        { label: "CoP x, simulated (m)", values: cop, color: C.green, dash: [2, 2], key: "cop_x" },
        { label: "CoM x (m)", values: ts.com_x, color: C.blue, key: "com_x" },
        { label: "soles' front (m)", values: ts.sole_front_x, color: C.grey, dash: [5, 3], key: "sole_front_x" },
        { label: "soles' back (m)", values: ts.sole_back_x, color: C.grey, dash: [5, 3], key: "sole_back_x" }] });
      s.append(bandNote());
    }, { id: "fig10" });
    if (ts.vertex_drift_m || ts.hand_drift_right_m || ts.hand_drift_left_m) section(ctx, "Drift: the pivot vertex on the floor, the hands on their faces", s => {
      timePlot(ctx, s, { title: "pivot vertex drift on the floor", y: "vertex drift (mm)", t, k: 1000, tags: ["vertex"], series: [
        { label: "vertex drift (mm)", values: ts.vertex_drift_m, color: C.purple, key: "vertex_drift_m" },
        ...limitSeries(ctx, ["vertex_drift_m"], t)] });
      timePlot(ctx, s, { title: "hand drift on the object's faces", y: "hand drift (mm)", t, k: 1000, tags: ["handdrift", "grip"], series: [
        { label: "right hand (mm)", values: ts.hand_drift_right_m, color: C.blue, key: "hand_drift_right_m" },
        { label: "left hand (mm)", values: ts.hand_drift_left_m, color: C.orange, key: "hand_drift_left_m" },
        ...limitSeries(ctx, ["hand_drift_right_m", "hand_drift_left_m"], t)] });
      s.append(el("p", { class: "legend" }, "Red dashed: the check's limit, where a check names the signal."));
    }, { id: "drift" });
    section(ctx, "Object and waist", s => {
      for (const [a, col] of [["x", C.blue], ["y", C.orange], ["z", C.green]])
        timePlot(ctx, s, { title: `object frame origin, ${a}`, y: `object ${a} (m)`, t, height: 200, tags: ["object"], series: [
          { label: `${a} (m)`, values: ts[`obj_${a}`], color: col, key: `obj_${a}` }] });
      timePlot(ctx, s, { title: "waist height", y: "waist height (m)", t, height: 200, series: [{ label: "height (m)", values: ts.waist_z, color: C.blue, key: "waist_z" }] });
      timePlot(ctx, s, { title: "waist tilt", y: "waist tilt (deg)", t, height: 200, tags: ["balance"], series: [{ label: "tilt (deg)", values: ts.waist_tilt_deg, color: C.purple, key: "waist_tilt_deg" }] });
    });
    // The margins of the same trace, below, with their own summary.
    if (D.margins_summary) {
      ctx.host.append(el("h1", { class: "stage" }, "Margins of the simulated trace"));
      const m = Object.assign({}, ctx, { S: D.margins_summary });
      views.margins(m, { nested: true });
    }
  };

  function paperTable(s, P) {
    const a = P.displacement_attribution_m || {}, gp = P.grip_N || {}, ws = P.waist_shift_x_m || {}, st = P.stepping || {};
    const inLoop = ws.balance_in_loop ? "balance in the loop" : "balance not in the loop: the CoM is held over the soles";
    const rot = (a.steps || []).filter(x => x.type === "rotate");
    const rows = [
      ["object displacement x", `${qty(get(P, "displacement_x_m", "paper_simulated"), "m")} simulated, ~${qty(get(P, "displacement_x_m", "paper_hardware"), "m")} HRP-2; plan ${qty(get(P, "displacement_x_m", "planned"), "m")}`, qty(get(P, "displacement_x_m", "simulated"), "m"), "CoM on the floor, end − start"],
      ["simulated − planned displacement", "", xy(a.difference, "m"), "sum of the four rows below (+ sampling)"],
      ["… rotation: the hands turned the box otherwise", "", xy(a.rotation, "m"), `hands' drift on their faces ${pair(a.hand_slip_on_face_m, "m")} (right / left)` +
        (rot.length ? `; rotate steps ${rot.map(x => qty(x.rotation_deg, "deg")).join(", ")} against ${rot.map(x => qty(x.planned_rotation_deg, "deg")).join(", ")}` : "")],
      ["… start pose: what earlier steps left", "", xy(a.start_pose, "m"), ""],
      ["… pivot vertex drift on the floor", "", xy(a.vertex_on_floor, "m"), ""],
      ["… outside the steps (closing, settling, holding)", "", xy(a.outside_steps, "m"), `unexplained ${xy(a.unexplained, "m")}`],
      ["grip force settled before the sequence", `stabilises around f_d = ${qty(gp.desired, "N")}`, pair(gp.settled, "N"), "right / left, mean over the 0.5 s before"],
      ["grip force during the sequence: min – max", "decreases during the manipulation", Array.isArray(gp.min_during) ? `${qty(gp.min_during[0], "N")}–${qty(gp.max_during[0], "N")} / ${qty(gp.min_during[1], "N")}–${qty(gp.max_during[1], "N")}` : "—", "right / left"],
      ["grip force after the sequence", "", pair(gp.after, "N"), "right / left, mean over the hold"],
      ["waist shift along x", qty(ws.paper, "m"), qty(ws.simulated, "m"), inLoop],
      ["balancing point x − soles' centre", "kept at the centre with balance; keeps increasing without", `${qty(get(P, "balancing_point_x_m", "at_start"), "m")} at the start, up to ${qty(get(P, "balancing_point_x_m", "max_during"), "m")}`, inLoop],
      ["p_s (eqs. 4–5) − simulated CoP, quasi-static max", "", `${qty(get(P, "eqs_4_5_against_cop_m", "quasi_static_derived_max"), "m")} derived, ${qty(get(P, "eqs_4_5_against_cop_m", "quasi_static_printed_max"), "m")} as printed`, "last 0.9 s before the sequence"],
      ["p_s − simulated CoP over the sequence, rms", "", `${qty(get(P, "eqs_4_5_against_cop_m", "sequence_derived_rms"), "m")} derived, ${qty(get(P, "eqs_4_5_against_cop_m", "sequence_printed_rms"), "m")} as printed`, "the sequence is not quasi-static"],
      ...Object.entries(get(P, "balancing_point_against_cop_by_phase_m", "phases") || {}).map(([ph, v]) =>
        [`balancing point − simulated CoP, ${ph}: rms / max`, "", `static ${qty(v.static_rms, "m")} / ${qty(v.static_max, "m")}, dynamic ${qty(v.dynamic_rms, "m")} / ${qty(v.dynamic_max, "m")}`, "dynamic: with the robot CoM's acceleration"]),
      st.simulated_steps_m
        ? ["stepping: each foot step", `steps ${qty(st.paper_step_m, "m")} forward`, st.simulated_steps_m.map(v => qty(v, "m")).join(", "), `hands' drift on their faces while stepping ${pair(st.hand_drift_on_face_m, "m")}`]
        : ["stepping", `steps ${qty(st.paper_step_m, "m")} forward`, "—", prose(st.why || "")],
    ];
    s.append(el("p", { class: "note" }, "Each row: what the paper reports, what this run measured, and how it was measured (the summary's \"paper\" block holds the definitions)."),
      table(["quantity", "paper", "this run", "how"], rows));
  }

  views.identify = function (ctx) {
    const S = ctx.S, cf = S.closed_form || {}, nom = S.nominal || {};
    ctx.group = "identify";
    const ci = (lo, hi, u) => (!isNum(lo) || !isNum(hi)) ? "—" : `[${qty(lo, u, 4)}, ${qty(hi, u, 4)}]`;
    const val = (v, u) => v === null || v === undefined ? "not identifiable" : qty(v, u, 4);
    section(ctx, "Estimates", s => {
      const coarse = (v, precise) => v === null || v === undefined || precise ? "" : " (coarse)";
      const rows = [["mass", val(get(S, "mass_kg", "value"), "kg") + coarse(get(S, "mass_kg", "value"), get(S, "mass_kg", "precise")), val(get(S, "mass_kg", "std"), "kg"), S.mass_kg && S.mass_kg.interval_95 ? ci(...S.mass_kg.interval_95, "kg") : "—",
        val(get(cf, "mass_kg", "value"), "kg"), qty(nom.mass_kg, "kg", 4)]];
      ["x", "y", "z"].forEach((a, k) => rows.push([`CoM ${a} (object frame)`, val(get(S, "com_m", "value", k), "m") + coarse(get(S, "com_m", "value", k), get(S, "com_m", "components_precise", k)), val(get(S, "com_m", "std", k), "m"),
        ci(get(S, "com_m", "interval_95_low", k), get(S, "com_m", "interval_95_high", k), "m"), val(get(cf, "com_m", "value", k), "m"), qty(get(nom, "com_m", k), "m")]));
      (S.first_moment_kgm || []).forEach((f, i) => ["x", "y", "z"].forEach((a, k) => rows.push([`M (c − v) ${a} about ${f.vertex}`,
        val(f.value[k], "kg m"), val(f.std[k], "kg m"), ci(f.interval_95_low[k], f.interval_95_high[k], "kg m"), val(get(cf, "first_moment_kgm", i, "value", k), "kg m"), "—"])));
      if (S.hand_bias_N) ["right", "left"].forEach(h => ["x", "y", "z"].forEach((a, k) => rows.push([`${h} hand force bias ${a}`,
        val(S.hand_bias_N[h].value[k], "N"), val(S.hand_bias_N[h].std[k], "N"), ci(S.hand_bias_N[h].interval_95_low[k], S.hand_bias_N[h].interval_95_high[k], "N"),
        val(get(cf, "hand_bias_N", h, "value", k), "N"), "0"])));
      s.append(el("p", { class: "note" }, "The object's Newton-Euler balance about its floor contact (the logged contact point, a single vertex or the edge line), with its motion from a smoothing differentiator of the pose and its inertia from the nominal shape; wrist-force spikes removed by a Hampel filter, sensor offsets tared where a hand is clear of the object, then fitted by iteratively reweighted least squares (Huber, then Tukey). Sigma is the larger of the least-squares sigma inflated by the residuals' autocorrelation time and a block sandwich; the bounds (M > 0, the CoM inside the object) are applied with Ceres. Face-contact samples are used only through a logged contact point or force plate."),
        ...(S.warnings || []).map(w => el("p", { class: "note" }, `Warning: ${prose(w)}`)),
        table(["quantity", "robust (IRLS)", "std", "95 % interval", "closed form (plain LS: a diagnostic, not an estimate)", "scenario's nominal"], rows));
    });
    section(ctx, "What this log determines", s => {
      const I = S.identifiability || {};
      const yes = v => v ? "yes" : "no";
      s.append(table(["quantity", "identifiable", "why"], [
        ["mass", yes(get(S, "mass_kg", "identifiable")), prose(get(S, "mass_kg", "reason"))],
        ["centre of mass", get(S, "com_m", "identifiable") ? "yes" : ((get(S, "com_m", "components_identifiable") || []).some(x => x) ? "partly" : "no"), prose(get(S, "com_m", "reason"))],
        ...(S.first_moment_kgm || []).map(f => [`first moment about ${f.vertex}`, f.identifiable ? "yes" : "partly", prose(f.reason)])]),
      el("p", { class: "note" }, `Jacobian (columns scaled): singular values ${(I.singular_values || []).map(v => num(v, 3)).join(", ")}; ${prose(I.null_space || "")}. Force plate logged: ${yes(I.floor_force_logged)}; palm couples logged (used in the moment balance): ${yes(I.hand_couples_logged)}; floor contact point logged (moments about it on a vertex): ${yes(I.contact_point_logged)}; mass prior: ${I.mass_prior ? `${qty(I.mass_prior[0], "kg")} ± ${qty(I.mass_prior[1], "kg")}` : "none"}; hand-sensor biases estimated: ${yes(I.hand_bias_estimated)}; quasi-static samples only: ${I.max_angular_acceleration_radps2 > 0 ? `below ${num(I.max_angular_acceleration_radps2)} rad/s² of angular acceleration` : "no, every sample"}.`),
      ...((S.advice || []).length ? [el("p", { class: "note" }, "What more this log would need: the standard deviation each addition would bring, predicted from this log's information (— : undetermined with it too)."),
        table(["addition", "σ mass", "σ CoM x", "σ CoM y", "σ CoM z"], S.advice.map(a => [prose(a.addition),
          isNum(a.sigma_with_it.mass_kg) ? qty(a.sigma_with_it.mass_kg, "kg", 3) : "—",
          ...[0, 1, 2].map(k => isNum(a.sigma_with_it.com_m[k]) ? qty(a.sigma_with_it.com_m[k], "m", 3) : "—")]))] : []),
      table(["samples", "count"], Object.entries(S.samples || {}).map(([k, v]) => [k.replaceAll("_", " "), v])),
      el("p", { class: "note" }, `Hand-force noise estimated from the data (MAD of the lever-whitened moment residuals): ${qty(S.noise_hand_force_N, "N")}. Residual rms: ${num(S.residual_rms, 3)} ${prose(S.residual_rms_unit || "")}.`));
    });
    checksSection(ctx);
    const ts = ctx.data.series || {};
    section(ctx, "Residuals over time", s => {
      timePlot(ctx, s, { title: "whitened residual norm", y: "residual (noise scales σ)", t: ts.t, tags: ["residual"], series: [
        { label: "robust fit", values: ts.residual, color: C.blue, key: "residual" },
        { label: "closed form", values: ts.residual_closed_form, color: "#8a93a3", dash: [4, 3], key: "residual_closed_form" },
        { label: "rejected outliers", values: ts.outlier, color: "#c62828", points: true, key: "outlier" }] });
      s.append(el("p", { class: "legend" }, "Red points: samples beyond 4 noise scales, treated as outliers by the robust loss (sensor spikes). Gaps: samples not used (face contact)."));
    });
  };

  // A recorded trace against a reference: per signal its errors and their tolerances.
  // A figure's expectation: its expected value, and/or the bounds it must keep.
  function expectedText(x) {
    const parts = [];
    if (isNum(x.expected)) parts.push(qty(x.expected, x.unit, 4));
    if (isNum(x.at_most)) parts.push(`≤ ${qty(x.at_most, x.unit, 4, true)}`);
    if (isNum(x.at_least)) parts.push(`≥ ${qty(x.at_least, x.unit, 4, true)}`);
    return parts.length ? parts.join(", ") : "—";
  }
  views.validate = function (ctx) {
    const S = ctx.S, Cmp = S.comparison || {}, series = ctx.data.series;
    ctx.group = "validate";
    const sigs = Array.isArray(Cmp.signals) ? Cmp.signals : [], figs = Array.isArray(Cmp.figures) ? Cmp.figures : [];
    section(ctx, "Comparison", s => {
      s.append(table(["", ""], [
        ["compared", Cmp.kind === "figures" ? "figures of the trace against the reference's" : "the trace against a reference trace, sample by sample"],
        ["time shift applied to the reference", tstr(Cmp.shift_s)],
        ["aligned on", Cmp.align_signal ? `${Cmp.align_signal} (correlation ${num(Cmp.correlation, 3)})` : "—"],
        ["overlap", Array.isArray(Cmp.overlap_s) ? `${tstr(Cmp.overlap_s[0])} – ${tstr(Cmp.overlap_s[1])}` : "—"],
      ]));
      const only = (what, xs) => Array.isArray(xs) && xs.length ? el("p", { class: "note" }, `Signals only in the ${what} (not compared): ${xs.join(", ")}.`) : null;
      const a = only("trace", Cmp.only_in_trace), b = only("reference", Cmp.only_in_reference);
      s.append(...[a, b].filter(Boolean));
      if (!a && !b && Cmp.kind !== "figures") s.append(el("p", { class: "note" }, "Every signal is in both traces."));
    });
    if (sigs.length) section(ctx, `Signals (${sigs.filter(x => x.passed).length} of ${sigs.length} within tolerance)`, s => {
      const tol = (v, t, u) => el("span", { style: "white-space:nowrap" }, `${qty(v, u)}${isNum(t) ? ` (≤ ${qty(t, u)})` : ""}`);
      s.append(table(["signal", "samples", "rms error", "largest |error|", "at", "final |error|", "", "why"],
        sigs.map(x => [x.name, x.samples, tol(x.rmse, get(x, "tolerance", "rmse"), x.unit), tol(x.max_abs, get(x, "tolerance", "max_abs"), x.unit), tstr(x.t_max_s),
          tol(x.final_abs, get(x, "tolerance", "final_abs"), x.unit), passCell(x.passed), prose(x.why || "")]), i => sigs[i].passed ? "" : "fail"));
    }, { id: "signals" });
    if (figs.length) section(ctx, `Figures (${figs.filter(x => x.passed).length} of ${figs.length} within tolerance)`, s => {
      s.append(table(["figure", "signal", "statistic", "window", "value", "expected", "tolerance", "", "why"],
        figs.map(x => [x.name, x.signal, String(x.statistic ?? "—").replaceAll("_", " "), Array.isArray(x.window_s) ? `${num(x.window_s[0], 4)}–${tstr(x.window_s[1])}` : "—",
          x.why_not ? `not evaluated: ${prose(x.why_not)}` : qty(x.value, x.unit, 4), expectedText(x), qty(x.tolerance, x.unit), passCell(x.passed), prose(x.why || "")]), i => figs[i].passed ? "" : "fail"));
    }, { id: "figures" });
    checksSection(ctx);
    if (series && Array.isArray(series.t)) section(ctx, "Trace against reference", s => {
      const byName = Object.fromEntries(sigs.map(x => [x.name, x]));
      for (const [name, v] of Object.entries(series)) {
        if (name === "t" || !v || !Array.isArray(v.trace)) continue;
        const info = byName[name] || {}, unit = info.unit || "", tolA = get(info, "tolerance", "max_abs");
        const ref = Array.isArray(v.reference) ? v.reference : null;
        const band = ref && isNum(tolA) ? [ref.map(r => isNum(r) ? r + tolA : null), ref.map(r => isNum(r) ? r - tolA : null)] : null;
        timePlot(ctx, s, { title: `${name}${info.passed === false ? " — outside tolerance" : ""}`, y: `${name}${unit ? ` (${unit})` : ""}`, t: series.t,
          keys: [name], tags: ["validate"], band: band ? [2, 3] : null, series: [
            { label: "trace", values: v.trace, color: C.blue, key: name },
            { label: "reference", values: ref, color: C.orange, dash: [5, 3] },
            ...(band ? [{ label: `reference + ${qty(tolA, unit)}`, values: band[0], color: "rgba(47,95,179,0.35)", width: 0.8 },
              { label: `reference − ${qty(tolA, unit)}`, values: band[1], color: "rgba(47,95,179,0.35)", width: 0.8 }] : [])] });
      }
      s.append(el("p", { class: "legend" }, "Shaded: the reference ± the tolerance on the largest error, where there is one; the reference is resampled at the trace's times after the shift."));
    });
  };
  // Failed comparison rows as first-screen sentences (the checks give theirs too).
  function validateFirst(ctx) {
    const Cmp = ctx.S.comparison || {};
    const bad = [...(Cmp.signals || []), ...(Cmp.figures || [])].filter(x => x.passed === false);
    if (!bad.length) return {};
    const sentence = x => x.statistic !== undefined
      ? (x.why_not ? `Figure ${x.name}: not evaluated — ${prose(x.why_not)}.`
        : `Figure ${x.name}: ${String(x.statistic).replaceAll("_", " ")} of ${x.signal || "the phase"} is ${qty(x.value, x.unit)}, expected ${expectedText(x)}${isNum(x.tolerance) && isNum(x.expected) ? ` ± ${qty(x.tolerance, x.unit)}` : ""}${x.why ? ` (${prose(x.why)})` : ""}.`)
      : `Signal ${x.name}: largest error ${qty(x.max_abs, x.unit)} at t = ${tstr(x.t_max_s)}, rms ${qty(x.rmse, x.unit)}${x.why ? ` — ${prose(x.why)}` : ""}.`;
    return { extra: bad.map(x => {
      const p = plots.find(p => p.ctx.page === ctx.page && p.keys.includes(x.name || x.signal));
      return el("p", { class: "failtxt" }, sentence(x), " ", p ? el("a", { href: `#${p.id}`, class: "golink", onclick: e => { e.preventDefault(); goTo(p.element, x.t_max_s); } }, `→ ${p.title}`) : null);
    }) };
  }

  // The main job: its stages one after another, each drawn by its own view.
  function runPage(ctx) {
    const S = ctx.S, pages = ctx.data.pages || {}, stages = S.stages || {};
    const order = ["plan", "simulate", "identify", "validate"].filter(k => k in stages);
    const st = k => stages[k];
    const status = k => !st(k).ran ? "did not run" : st(k).passed ? "passed" : st(k).numerical_failure ? "numerical failure" : "failed";
    const first = el("div"), contents = el("nav", { class: "tocbox" });
    ctx.host.append(first, contents);
    const stageCtx = {};
    guard(ctx.host, "run", () => {
      section(ctx, "The run", s => s.append(el("p", { class: "note" }, "plan → simulate (with the margins of its trace) → identify the object from the simulated log → validate the simulated trace against the reference (the paper's figures unless the scenario names another). Each stage's files are in the output directory, next to this report; its own report follows below. The run passes only when every stage ran and every check of every stage held." +
        (Array.isArray(S.stages_not_built) && S.stages_not_built.length ? ` Not built yet, so not part of the verdict: ${S.stages_not_built.join(", ")}.` : ""))));
      checksSection(ctx);
      for (const k of order) {
        if (!pages[k] || !views[k]) continue;
        const host = el("div", { class: "stagebox" });
        ctx.host.append(el("h1", { class: "stage", id: `stage-${k}` }, `Stage: ${k}`), host);
        const c = stageCtx[k] = context(pages[k], host, k);
        guard(host, `stage ${k}`, () => views[k](c));
      }
    });
    guard(first, "first screen", () => {
      // Run checks carry their stage as a prefix ("simulate: …"): link into that stage.
      const items = (S.checks || []).filter(c => !c.passed).map(c => {
        const k = order.find(k => String(c.name).startsWith(k + ":")), sc = stageCtx[k];
        const c2 = sc ? Object.assign({}, c, { name: String(c.name).slice(k.length + 1).trim() }) : c;
        return { c: c2, label: sc ? `${k}, ${c2.name}` : c.name, marks: sc ? sc.data.marks : null, ctxs: sc ? [sc] : [ctx], checksEl: (sc && sc.checksEl) || ctx.checksEl };
      });
      const robot = S.robot || get(pages, "simulate", "summary", "robot");
      const files = k => el("span", {}, ...(st(k).files || []).flatMap((f, i) => [i ? ", " : "", el("a", { href: encodeURI(f) }, f)]));
      const stageRows = order.map(k => [el("a", { href: `#stage-${k}` }, k),
        el("span", { class: st(k).ran && st(k).passed ? "pass" : "failtxt" }, status(k)), files(k), prose(st(k).why || "")]);
      const allOk = S.passed && !items.length;
      firstScreen(first, items, { fell: robot && robot.fell ? robot : null, quiet: true,
        extra: allOk ? [el("p", { class: "pass" }, "Every stage ran and every check held.")] : [],
        after: [el("h2", {}, "Stages"), table(["stage", "status", "files", "why"], stageRows, i => st(order[i]).ran && st(order[i]).passed ? "" : "fail")] });
    });
    guard(contents, "contents", () => toc(contents));
  }

  // ---------------------------------------------------------------- start
  function start() {
    report.webgl = HAS_THREE && probeWebGL();
    const ctx = context(doc.data || {}, main, "");
    guard(null, "header", () => header(ctx.S));
    const long = { toc: true };
    if (doc.view === "run") runPage(ctx);
    else if (doc.view === "simulate") framedPage(ctx, views.simulate, long);
    else if (doc.view === "validate") framedPage(ctx, views.validate, { first: validateFirst });
    else if (views[doc.view]) framedPage(ctx, views[doc.view], { toc: false });
    else main.append(el("section", {}, el("h2", {}, "No view"), el("p", {}, `No renderer for '${doc.view}'.`)));
    // The page's time starts at the first sample of the replay, if any (cursors shown).
    if (report.replay) guard(null, "initial time", () => Time.set(report.replay.time(), null));
    report.done = true;
  }
  try { start(); } catch (e) { report.errors.push(`page: ${errText(e)}`); main.append(failNote(errText(e))); report.done = true; }
})();
