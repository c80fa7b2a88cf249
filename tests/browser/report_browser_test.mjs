#!/usr/bin/env node
// Pivotal's browser test: opens report.html files in headless Chromium, with the network
// off, and checks that every plot and the replay drew, that the plots' cursors follow the
// shared time, and that nothing threw or logged an error. No npm dependencies: it speaks
// the Chrome DevTools Protocol over --remote-debugging-pipe (fd 3: to Chromium, fd 4: from
// it; NUL-terminated JSON messages).
//
//   node report_browser_test.mjs --mode webgl|nowebgl --screenshots DIR [--chromium PATH]
//        KIND=PATH/report.html ...
//
// Exit: 0 every report passed, 1 something failed, 77 no Chromium (a skip), 2 bad usage.
// The page's test hook is window.pivotalReport (reports/web/pivotal.js); see README.md.

import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";

// ---------------------------------------------------------------------------------------
// Limits and tolerances. Each has its reason; change them here, nowhere else.

// Loading one report until pivotalReport.done: the run report (every stage's plots, the
// replay in SwiftShader) takes a few seconds on a 2-core machine; 30 s is ample while a
// hung page still fails well inside ctest's TIMEOUT.
const PAGE_TIMEOUT_MS = 30_000;
// One report from its load to its last screenshot: the load (PAGE_TIMEOUT_MS), the checks
// and the screenshots (the run report's full page: 5-8 s in SwiftShader on a busy 2-core
// machine, about 20 s in all).
const REPORT_TIMEOUT_MS = 75_000;
// One DevTools command: a full-page screenshot of the longest report is the slowest.
const COMMAND_TIMEOUT_MS = 20_000;
// Chromium's start until it answers Browser.getVersion.
const LAUNCH_TIMEOUT_MS = 20_000;
// The whole script (one mode, seven reports): a backstop under ctest's 300 s for both modes
// and the reports' generation; past it Chromium is killed and the script fails.
// (A mode took 60 s with a build running alongside.)
const OVERALL_TIMEOUT_MS = 120_000;
// The hook is set by the page's own script, which runs before the load event: when it is
// still missing this long after the load, the page has none (no need to wait the full
// PAGE_TIMEOUT_MS).
const HOOK_APPEAR_MS = 5_000;
// How often pivotalReport.done is polled.
const POLL_INTERVAL_MS = 100;
// After the last check: time for late errors (a throw in a requestAnimationFrame callback,
// a failed request) to arrive before the verdict.
const SETTLE_MS = 300;
// After setTime / the slider: the page may redraw in requestAnimationFrame; we wait this
// many frames (bounded by FRAME_WAIT_MS) before reading the cursors and the pixels.
const FRAMES_AFTER_TIME_CHANGE = 2;
const FRAME_WAIT_MS = 2_000;

// The first screen, as people open the report on a laptop; also the layout width.
const SCREEN = { width: 1280, height: 900 };
// Full-page screenshots are cut at this height (Chromium's largest texture is 16384 px).
const MAX_SCREENSHOT_HEIGHT_PX = 16_384;

// A canvas "drew something" when more than this many pixels differ from its most common
// colour (the background). A blank or merely cleared canvas has 0; a single 1-px line
// across the narrowest plot (480 px) has about 480; a plot with its axes, ticks, labels
// and one series has several thousand. 400 tells "nothing" from "something" with a
// margin on both sides; it cannot tell a plot without its series from one with them.
const MIN_INK_PIXELS = 400;
// A pixel differs from the background when any channel differs by more than this (of
// 255): SwiftShader's and Skia's anti-aliasing leave +-1 noise that is not a drawing.
const INK_CHANNEL_TOLERANCE = 2;

// A plot drew its data, not only its axes: uPlot's axes, grid and labels are grey, the
// page's series are coloured. A pixel is coloured when its largest and smallest channel
// differ by more than MIN_CHROMA (the series' blues, oranges, greens: > 100; the grey
// axes: < 10; the light tint of the phase bands: < 20). A drawn plot needs more than
// MIN_COLOUR_PIXELS of them (one short coloured segment; the plots of the reports have
// thousands).
const MIN_CHROMA = 60;
const MIN_COLOUR_PIXELS = 100;

// Where the shared time is moved: fractions of the span common to the report's time
// arrays (away from the ends, where a cursor may legitimately clamp).
const TIME_FRACTIONS = [0.2, 0.5, 0.8];
// And once through the replay's slider (an 'input' event), at this fraction of its range.
const SLIDER_FRACTION = 0.35;
// A plot's cursor snaps to its nearest sample: it may be up to one sample interval from
// the time asked for. The test takes the largest sample interval of the report's time
// arrays (data...t), since the hook does not say which array a plot draws, plus this much
// for the page's rounding of numbers to 6 significant digits (5e-5 s below t = 100 s).
const CURSOR_ROUNDING_S = 1e-4;
// The replay must redraw when the time moves from the first to the last test time: at
// least this many of its canvas pixels must change (the robot and the box move: about
// 26000 px of the paper run's replay between t = 2.9 and 11.6 s; a static scene: 0).
const MIN_REPLAY_CHANGED_PIXELS = 50;

// The report kinds (the KIND of KIND=PATH) that always have time plots: for them, no plot
// view is a failure. Another kind (e.g. a validate report against figures, tables only)
// may have none.
const KINDS_WITH_PLOTS = ["plan", "simulate", "simulate-high-gain", "margins", "identify", "validate", "run"];

// URL schemes a self-contained report may load: the page itself, inline data and the
// objects it makes. Anything else (http, https, ws, ...) is a failure.
const ALLOWED_SCHEMES = ["file:", "data:", "blob:", "about:"];

// The two modes. WebGL in software: --disable-gpu alone still gives SwiftShader on
// Chromium 156 but warns that the automatic fallback is deprecated; the opt-in is
// --enable-unsafe-swiftshader (with --use-angle=swiftshader to name the backend).
const MODES = {
  webgl: ["--disable-gpu", "--enable-unsafe-swiftshader", "--use-angle=swiftshader"],
  nowebgl: ["--disable-gpu", "--disable-webgl", "--disable-3d-apis"],
};

// ---------------------------------------------------------------------------------------
// Command line

function usage(msg) {
  if (msg) console.error(`report_browser_test: ${msg}`);
  console.error("usage: node report_browser_test.mjs --mode webgl|nowebgl --screenshots DIR [--chromium PATH] KIND=report.html ...");
  process.exit(2);
}

const args = { mode: null, screenshots: null, chromium: process.env.CHROMIUM || null, reports: [] };
{
  const a = process.argv.slice(2);
  for (let i = 0; i < a.length; i++) {
    const v = a[i];
    if (v === "--mode") args.mode = a[++i];
    else if (v === "--screenshots") args.screenshots = a[++i];
    else if (v === "--chromium") args.chromium = a[++i];
    else if (v === "-h" || v === "--help") usage();
    else if (v.startsWith("--")) usage(`unknown option ${v}`);
    else {
      const eq = v.indexOf("=");
      if (eq <= 0) usage(`expected KIND=PATH, got ${v}`);
      args.reports.push({ kind: v.slice(0, eq), file: v.slice(eq + 1) });
    }
  }
  if (!MODES[args.mode]) usage(`--mode must be one of ${Object.keys(MODES).join(", ")}`);
  if (!args.screenshots) usage("--screenshots DIR is required");
  if (!args.reports.length) usage("no reports given");
}
const MODE = args.mode;

// ---------------------------------------------------------------------------------------
// Chromium: found, launched in its own process group, killed on every way out.

function findChromium() {
  const candidates = [];
  if (args.chromium) candidates.push(args.chromium);
  else {
    // Debian's /usr/bin/chromium is a shell wrapper that adds flags of its own (extensions,
    // GPU rasterization); the binary behind it is used when it is there.
    candidates.push("/usr/lib/chromium/chromium");
    for (const dir of (process.env.PATH || "").split(":").filter(Boolean))
      for (const name of ["chromium", "chromium-browser", "google-chrome", "google-chrome-stable"])
        candidates.push(path.join(dir, name));
  }
  for (const c of candidates) {
    try { fs.accessSync(c, fs.constants.X_OK); if (fs.statSync(c).isFile()) return c; } catch { /* next */ }
  }
  return null;
}

let browser = null;       // the running Browser, for the cleanup
let userDataDir = null;

function cleanup() {
  if (browser) browser.kill();
  if (userDataDir) { try { fs.rmSync(userDataDir, { recursive: true, force: true }); } catch { /* best effort */ } userDataDir = null; }
}
process.on("exit", cleanup);
for (const sig of ["SIGINT", "SIGTERM", "SIGHUP"])
  process.on(sig, () => { console.error(`report_browser_test: ${sig}, killing Chromium`); cleanup(); process.exit(1); });
process.on("uncaughtException", e => { console.error(`report_browser_test: internal error: ${e && e.stack || e}`); cleanup(); process.exit(1); });
process.on("unhandledRejection", e => { console.error(`report_browser_test: internal error: ${e && e.stack || e}`); cleanup(); process.exit(1); });

class Browser {
  constructor(exe, flags) {
    userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "pivotal-chromium-"));
    this.argv = [
      "--headless=new", "--no-sandbox", "--remote-debugging-pipe",
      `--user-data-dir=${userDataDir}`, `--window-size=${SCREEN.width},${SCREEN.height}`,
      "--no-first-run", "--no-default-browser-check", "--disable-dev-shm-usage",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--disable-extensions", "--mute-audio", "--hide-scrollbars", "--disable-breakpad", "--disable-crash-reporter",
      ...flags, "about:blank",
    ];
    this.proc = spawn(exe, this.argv, { stdio: ["ignore", "pipe", "pipe", "pipe", "pipe"], detached: true });
    this.alive = true;
    this.stderr = "";
    this.nextId = 0;
    this.pending = new Map();
    this.listeners = new Set();
    this.exitError = null;
    const keepTail = d => { this.stderr = (this.stderr + d).slice(-4000); };
    this.proc.stdout.on("data", keepTail);
    this.proc.stderr.on("data", keepTail);
    this.proc.on("error", e => this._gone(`could not start ${exe}: ${e.message}`));
    this.proc.on("exit", (code, sig) => this._gone(`Chromium exited (${sig || code})`));
    this.toChrome = this.proc.stdio[3];
    this.toChrome.on("error", () => { /* reported by the exit */ });
    let buf = "";
    this.proc.stdio[4].setEncoding("utf8");
    this.proc.stdio[4].on("data", chunk => {
      buf += chunk;
      let i;
      while ((i = buf.indexOf("\0")) >= 0) {
        const text = buf.slice(0, i);
        buf = buf.slice(i + 1);
        let msg;
        try { msg = JSON.parse(text); } catch { continue; }
        if (msg.id !== undefined && this.pending.has(msg.id)) {
          const p = this.pending.get(msg.id);
          this.pending.delete(msg.id);
          clearTimeout(p.timer);
          if (msg.error) p.reject(new Error(`${p.method}: ${msg.error.message}${msg.error.data ? " (" + msg.error.data + ")" : ""}`));
          else p.resolve(msg.result);
        } else if (msg.method) {
          for (const l of this.listeners) l(msg);
        }
      }
    });
  }
  _gone(why) {
    if (!this.alive) return;
    this.alive = false;
    this.exitError = why;
    for (const p of this.pending.values()) { clearTimeout(p.timer); p.reject(new Error(`${p.method}: ${why}`)); }
    this.pending.clear();
  }
  send(method, params = {}, sessionId = undefined, timeoutMs = COMMAND_TIMEOUT_MS) {
    if (!this.alive) return Promise.reject(new Error(`${method}: ${this.exitError}`));
    const id = ++this.nextId;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        this.pending.delete(id);
        reject(new Error(`${method}: no answer in ${timeoutMs / 1000} s`));
      }, timeoutMs);
      this.pending.set(id, { resolve, reject, timer, method });
      this.toChrome.write(JSON.stringify({ id, method, params, ...(sessionId ? { sessionId } : {}) }) + "\0");
    });
  }
  on(fn) { this.listeners.add(fn); return () => this.listeners.delete(fn); }
  kill() {
    if (!this.alive && this.killed) return;
    this.killed = true;
    // The whole process group: the browser and its renderer, GPU and utility processes.
    try { process.kill(-this.proc.pid, "SIGKILL"); } catch { /* already gone */ }
    try { this.proc.kill("SIGKILL"); } catch { /* already gone */ }
  }
  async close() {
    try { await this.send("Browser.close", {}, undefined, 3_000); } catch { /* killed below */ }
    await new Promise(r => { if (!this.alive) r(); else { this.proc.once("exit", r); setTimeout(r, 2_000); } });
    this.kill();
  }
}

const sleep = ms => new Promise(r => setTimeout(r, ms));
const withTimeout = (p, ms, what) => {
  let timer;
  const late = new Promise((_, rej) => { timer = setTimeout(() => rej(new Error(`${what} did not finish in ${ms / 1000} s`)), ms); });
  return Promise.race([p, late]).finally(() => clearTimeout(timer));
};

// ---------------------------------------------------------------------------------------
// Functions run in the page (passed as source; they see only their arguments).

// Counts the ink of every canvas under each view's element (or only view onlyIndex's). 2D canvases are read with
// getImageData; WebGL canvases (preserveDrawingBuffer: true) are first drawn into a 2D one.
function pageInspect(channelTol, minChroma, onlyIndex) {
  const R = window.pivotalReport;
  const canvasInk = c => {
    const w = c.width, h = c.height;
    const rect = c.getBoundingClientRect();
    const info = { w, h, cssW: Math.round(rect.width), cssH: Math.round(rect.height), type: "?", ink: 0, error: null };
    if (!w || !h) return info;
    let pixels;
    try {
      let g = null;
      try { g = c.getContext("2d", { willReadFrequently: true }); } catch { g = null; }
      if (g) { info.type = "2d"; pixels = g.getImageData(0, 0, w, h).data; }
      else {
        info.type = c.getContext("webgl2") ? "webgl2" : c.getContext("webgl") ? "webgl" : "other";
        const s = document.createElement("canvas"); s.width = w; s.height = h;
        const sg = s.getContext("2d", { willReadFrequently: true });
        sg.drawImage(c, 0, 0);
        pixels = sg.getImageData(0, 0, w, h).data;
      }
    } catch (e) { info.error = String(e && e.message || e); return info; }
    const u32 = new Uint32Array(pixels.buffer, pixels.byteOffset, pixels.length / 4);
    const counts = new Map();
    for (let i = 0; i < u32.length; i++) {
      const v = u32[i];
      counts.set(v, (counts.get(v) || 0) + 1);
    }
    let mode = 0, best = -1;
    for (const [v, n] of counts) if (n > best) { best = n; mode = v; }
    const m = [mode & 255, (mode >>> 8) & 255, (mode >>> 16) & 255, mode >>> 24];
    let ink = 0, colour = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const r = pixels[i], g = pixels[i + 1], b = pixels[i + 2], a = pixels[i + 3];
      if (Math.abs(r - m[0]) > channelTol || Math.abs(g - m[1]) > channelTol ||
          Math.abs(b - m[2]) > channelTol || Math.abs(a - m[3]) > channelTol) ink++;
      if (a > 128 && Math.max(r, g, b) - Math.min(r, g, b) > minChroma) colour++;
    }
    info.ink = ink;
    info.colour = colour;
    info.background = `rgba(${m.join(",")})`;
    return info;
  };
  // The report's time arrays (every "t" in the embedded data): their ranges and coarsest step.
  const times = [];
  try {
    const doc = JSON.parse(document.getElementById("pivotal-data").textContent);
    const walk = (v, where, depth) => {
      if (!v || typeof v !== "object" || depth > 8) return;
      if (Array.isArray(v)) return;
      for (const [k, x] of Object.entries(v)) {
        if (k === "t" && Array.isArray(x) && x.length >= 2 && x.every(n => typeof n === "number")) {
          let step = 0;
          for (let i = 1; i < x.length; i++) step = Math.max(step, x[i] - x[i - 1]);
          times.push({ where: `${where}.t`, min: x[0], max: x[x.length - 1], step, n: x.length });
        } else walk(x, `${where}.${k}`, depth + 1);
      }
    };
    walk(doc, "doc", 0);
  } catch { /* no data: the checks below say so */ }
  let hasReplayData = false;
  try {
    const find = (v, depth) => v && typeof v === "object" && depth < 8 && !Array.isArray(v) &&
      Object.entries(v).some(([k, x]) => (k === "replay" && x && typeof x === "object") || find(x, depth + 1));
    hasReplayData = find(JSON.parse(document.getElementById("pivotal-data").textContent), 0);
  } catch { /* as above */ }
  const views = (R.views || []).map((v, i) => {
    const o = { index: i, id: v.id, kind: v.kind, title: v.title, drawn: v.drawn, why: v.why, hasElement: !!v.element, canvases: [] };
    if (v.element && v.element.querySelectorAll && (onlyIndex === null || onlyIndex === i)) o.canvases = Array.from(v.element.querySelectorAll("canvas"), canvasInk);
    return o;
  });
  return {
    done: R.done, errors: Array.isArray(R.errors) ? R.errors.map(String) : R.errors, webgl: R.webgl, views, times, hasReplayData,
    hasSetTime: typeof R.setTime === "function", hasCursorTimes: typeof R.cursorTimes === "function",
    replay: R.replay ? { hasTime: typeof R.replay.time === "function", hasSlider: !!R.replay.slider } : null,
  };
}

// Moves the shared time and returns what the page says afterwards, once FRAMES frames
// have been drawn. how "setTime": R.setTime(x), x in s. how "slider": the slider to the
// fraction x of its range (its units are the page's: a sample index, say) and an 'input'
// event; the time asked for is then what replay.time() says.
async function pageMoveTime(x, how, frames, frameWaitMs) {
  const R = window.pivotalReport;
  let asked = x, before = null, sliderValue = null;
  if (how === "slider") {
    const s = R.replay.slider;
    before = R.replay.time();
    const lo = Number(s.min || 0), hi = Number(s.max || 100);
    s.value = String(lo + x * (hi - lo));
    sliderValue = s.value;   // after the slider's own rounding to its step
    s.dispatchEvent(new Event("input", { bubbles: true }));
    asked = R.replay.time();
  } else {
    R.setTime(x);
  }
  await new Promise(resolve => {
    let n = 0;
    const tick = () => { if (++n >= frames) resolve(); else requestAnimationFrame(tick); };
    requestAnimationFrame(tick);
    setTimeout(resolve, frameWaitMs);
  });
  const cursors = R.cursorTimes();
  return { asked, before, sliderValue, cursors: cursors && typeof cursors === "object" ? { ...cursors } : cursors,
    replayTime: R.replay && typeof R.replay.time === "function" ? R.replay.time() : null };
}

// The replay's pixels over time: "store" keeps a copy of each canvas of view `index`,
// "diff" returns, per canvas, how many pixels differ from the copy (by > channelTol).
function pageReplayPixels(index, channelTol, what) {
  const v = window.pivotalReport.views[index];
  const read = c => {
    const s = document.createElement("canvas"); s.width = c.width; s.height = c.height;
    const g = s.getContext("2d", { willReadFrequently: true });
    g.drawImage(c, 0, 0);
    return g.getImageData(0, 0, c.width, c.height).data;
  };
  const canvases = Array.from(v.element.querySelectorAll("canvas")).filter(c => c.width && c.height);
  if (what === "store") { window.__pivotalBrowserTestPixels = canvases.map(read); return []; }
  const old = window.__pivotalBrowserTestPixels || [];
  return canvases.map((c, i) => {
    const a = old[i], b = read(c);
    if (!a || a.length !== b.length) return b.length / 4;
    let n = 0;
    for (let k = 0; k < a.length; k += 4)
      if (Math.abs(a[k] - b[k]) > channelTol || Math.abs(a[k + 1] - b[k + 1]) > channelTol ||
          Math.abs(a[k + 2] - b[k + 2]) > channelTol || Math.abs(a[k + 3] - b[k + 3]) > channelTol) n++;
    return n;
  });
}

// The section of view `index` (its element's enclosing <section>, controls and legend
// included; else the element), in document coordinates, for a clipped screenshot.
function pageViewRect(index) {
  const v = window.pivotalReport.views[index];
  if (!v || !v.element) return null;
  const r = (v.element.closest("section") || v.element).getBoundingClientRect();
  return { x: r.left + window.scrollX, y: r.top + window.scrollY, width: r.width, height: r.height };
}

// ---------------------------------------------------------------------------------------
// One report in one mode.

const fmtT = t => (t === null || t === undefined || !Number.isFinite(t)) ? String(t) : (Math.abs(t) < 10 ? t.toFixed(3) : t.toFixed(2));
const isAllowedUrl = u => ALLOWED_SCHEMES.some(s => u.startsWith(s));

let currentTarget = null;   // the tab of the report under test, closed if it overruns
async function testReport(b, kind, file, expectWebgl) {
  const fails = [];
  const did = [];          // what was checked, for the one-line verdict
  const shots = [];
  const fail = msg => fails.push(msg);
  const abs = path.resolve(file);
  if (!fs.existsSync(abs)) return { fails: [`no report at ${abs} (not made: the command that makes it failed, or was not run)`], did, shots };

  const { targetId } = await b.send("Target.createTarget", { url: "about:blank" });
  currentTarget = targetId;
  const { sessionId } = await b.send("Target.attachToTarget", { targetId, flatten: true });
  const S = (method, params, timeoutMs) => b.send(method, params, sessionId, timeoutMs);
  const external = new Set();
  const jsErrors = [];
  let loaded = false;
  const off = b.on(msg => {
    if (msg.sessionId !== sessionId) return;
    const p = msg.params || {};
    switch (msg.method) {
      case "Runtime.exceptionThrown": {
        const d = p.exceptionDetails || {};
        const text = (d.exception && d.exception.description) || d.text || "exception";
        jsErrors.push(`uncaught exception: ${text.split("\n").slice(0, 3).join(" | ")}${d.url ? ` (${path.basename(d.url)}:${d.lineNumber + 1})` : ""}`);
        break;
      }
      case "Runtime.consoleAPICalled":
        if (p.type === "error" || p.type === "assert")
          jsErrors.push(`console.${p.type}: ${(p.args || []).map(a => a.value !== undefined ? String(a.value) : a.description || a.type).join(" ").slice(0, 300)}`);
        break;
      case "Log.entryAdded":
        if (p.entry && p.entry.level === "error")
          jsErrors.push(`log error (${p.entry.source}): ${String(p.entry.text).slice(0, 300)}${p.entry.url ? ` [${p.entry.url.slice(0, 120)}]` : ""}`);
        break;
      case "Network.requestWillBeSent":
        if (p.request && !isAllowedUrl(p.request.url)) external.add(p.request.url);
        break;
      case "Network.webSocketCreated":
        external.add(p.url);
        break;
      case "Fetch.requestPaused": {
        const url = p.request.url;
        if (isAllowedUrl(url)) S("Fetch.continueRequest", { requestId: p.requestId }).catch(() => {});
        else { external.add(url); S("Fetch.failRequest", { requestId: p.requestId, errorReason: "InternetDisconnected" }).catch(() => {}); }
        break;
      }
      case "Page.loadEventFired":
        loaded = true;
        break;
    }
  });

  const evaluate = async (expression, awaitPromise = false, timeoutMs = COMMAND_TIMEOUT_MS) => {
    const r = await S("Runtime.evaluate", { expression, returnByValue: true, awaitPromise }, timeoutMs);
    if (r.exceptionDetails) {
      const d = r.exceptionDetails;
      throw new Error((d.exception && d.exception.description || d.text || "exception").split("\n")[0]);
    }
    return r.result.value;
  };
  const call = (fn, ...a) => evaluate(`(${fn.toString()})(${a.map(x => JSON.stringify(x)).join(",")})`, true);
  const shot = async (what, params) => {
    const name = `${kind}-${MODE}-${what}.png`;
    try {
      const r = await S("Page.captureScreenshot", { format: "png", ...params });
      fs.writeFileSync(path.join(args.screenshots, name), Buffer.from(r.data, "base64"));
      shots.push(name);
    } catch (e) { fail(`screenshot ${name}: ${e.message}`); }
  };

  try {
    await S("Runtime.enable");
    await S("Log.enable");
    await S("Page.enable");
    await S("Network.enable");
    // The network off. Chromium 156 still has emulateNetworkConditions (deprecated in
    // favour of overrideNetworkState); either is fine, Fetch below blocks regardless.
    try {
      await S("Network.emulateNetworkConditions", { offline: true, latency: 0, downloadThroughput: -1, uploadThroughput: -1 });
    } catch {
      await S("Network.overrideNetworkState", { offline: true, latency: 0, downloadThroughput: -1, uploadThroughput: -1 });
    }
    await S("Fetch.enable", { patterns: [{ urlPattern: "*" }] });
    await S("Emulation.setDeviceMetricsOverride", { width: SCREEN.width, height: SCREEN.height, deviceScaleFactor: 1, mobile: false });

    // Load, then wait for every view to have been attempted.
    const deadline = Date.now() + PAGE_TIMEOUT_MS;
    loaded = false;   // a load event of the first about:blank does not count
    const nav = await S("Page.navigate", { url: pathToFileURL(abs).href });
    if (nav.errorText) throw new Error(`navigation failed: ${nav.errorText}`);
    while (!loaded && Date.now() < deadline) await sleep(POLL_INTERVAL_MS);
    if (!loaded) throw new Error(`no load event in ${PAGE_TIMEOUT_MS / 1000} s`);
    let state = "none";
    const hookDeadline = Math.min(deadline, Date.now() + HOOK_APPEAR_MS);
    while (Date.now() < deadline) {
      try {
        state = await evaluate("typeof window.pivotalReport !== 'object' || window.pivotalReport === null ? 'none' : window.pivotalReport.done === true ? 'done' : 'pending'");
      } catch {
        state = "none";   // between documents (no execution context yet): ask again
      }
      if (state === "done" || (state === "none" && Date.now() > hookDeadline)) break;
      await sleep(POLL_INTERVAL_MS);
    }
    if (state === "none") {
      await shot("screen", {});
      throw new Error(`no window.pivotalReport ${HOOK_APPEAR_MS / 1000} s after the load event: the page does not expose the test hook (reports/web/pivotal.js: window.pivotalReport = {done, errors, views, webgl, setTime, cursorTimes, replay})`);
    }
    if (state !== "done") {
      await shot("screen", {});
      const v = await evaluate("JSON.stringify((window.pivotalReport.views||[]).map(v => v.id + ':' + v.drawn))").catch(() => "?");
      throw new Error(`pivotalReport.done still false after ${PAGE_TIMEOUT_MS / 1000} s (views: ${v})`);
    }
    const waitedS = (PAGE_TIMEOUT_MS - (deadline - Date.now())) / 1000;
    did.push(`ready in ${waitedS.toFixed(1)} s`);

    // The hook's verdicts and every canvas's ink.
    const R = await call(pageInspect, INK_CHANNEL_TOLERANCE, MIN_CHROMA, null);
    if (!Array.isArray(R.errors)) fail(`pivotalReport.errors is not an array (${JSON.stringify(R.errors)})`);
    else for (const e of R.errors) fail(`view threw: ${e}`);
    if (typeof R.webgl !== "boolean") fail(`pivotalReport.webgl is not a boolean (${JSON.stringify(R.webgl)})`);
    // A page without 3D views need not probe WebGL (its webgl may be false); one with them must.
    const has3d = R.views.some(v => v.kind === "replay" || v.kind === "topview");
    if (expectWebgl.available && has3d && R.webgl !== true) fail("WebGL works in this Chromium but the page reports webgl false");
    if (!expectWebgl.available && MODE === "webgl" && has3d) fail(`this Chromium gave no WebGL with ${MODES.webgl.join(" ")}: the replay cannot be checked (${expectWebgl.why})`);
    if (MODE === "nowebgl" && R.webgl !== false) fail("WebGL is disabled but the page reports webgl true");
    if (KINDS_WITH_PLOTS.includes(kind) && !R.views.some(v => v.kind === "plot"))
      fail(`pivotalReport.views has no plot (a ${kind} report has time plots)`);

    const counts = { plot: 0, topview: 0, replay: 0 };
    const drawnCounts = { plot: 0, topview: 0, replay: 0 };
    let leastInk = Infinity, leastColour = Infinity;
    for (const v of R.views) {
      const name = `${v.kind} '${v.id}'${v.title ? ` (${String(v.title).slice(0, 60)})` : ""}`;
      if (!(v.kind in counts)) { fail(`${name}: unknown kind`); continue; }
      counts[v.kind]++;
      if (typeof v.drawn !== "boolean") { fail(`${name}: drawn is not a boolean`); continue; }
      if (!v.drawn) {
        const why = typeof v.why === "string" && v.why.trim() ? v.why.trim() : null;
        // Without WebGL the 3D views may decline, saying why; 2D plots never may.
        if (MODE === "nowebgl" && v.kind !== "plot") {
          if (!why) fail(`${name}: not drawn and no why`);
        } else fail(`${name}: not drawn${why ? `: ${why}` : " (no why)"}`);
        continue;
      }
      if (MODE === "nowebgl" && v.kind === "replay") fail(`${name}: drawn although WebGL is off`);
      drawnCounts[v.kind]++;
      if (!v.hasElement) { fail(`${name}: drawn but has no element`); continue; }
      const sized = v.canvases.filter(c => c.w > 0 && c.h > 0);
      if (!sized.length) { fail(`${name}: drawn but no canvas of non-zero size in its element (${v.canvases.length} canvas(es))`); continue; }
      for (const [i, c] of sized.entries()) {
        const cn = `${name} canvas ${i} (${c.type} ${c.w}x${c.h})`;
        if (c.error) fail(`${cn}: could not be read: ${c.error}`);
        else if (c.ink <= MIN_INK_PIXELS) fail(`${cn}: blank, ${c.ink} pixels differ from the background ${c.background} (need > ${MIN_INK_PIXELS})`);
        else if (v.kind === "plot" && c.colour <= MIN_COLOUR_PIXELS)
          fail(`${cn}: axes but no data: ${c.colour} coloured pixels (need > ${MIN_COLOUR_PIXELS}; ${c.ink} pixels of ink in all)`);
        else {
          leastInk = Math.min(leastInk, c.ink);
          if (v.kind === "plot") leastColour = Math.min(leastColour, c.colour);
        }
        if (process.env.PIVOTAL_BROWSER_VERBOSE) console.log(`    . ${cn}: ink ${c.ink}, coloured ${c.colour}`);
      }
    }
    if (MODE === "nowebgl" && R.views.some(v => v.kind === "replay" && v.drawn === false))
      did.push("replay declined with a why");
    if (R.hasReplayData && !counts.replay) fail("the report's data has a replay but pivotalReport.views has no replay view");
    did.push(`${drawnCounts.plot}/${counts.plot} plots, ${drawnCounts.topview}/${counts.topview} top views, ${drawnCounts.replay}/${counts.replay} replays drawn` +
      (Number.isFinite(leastInk) ? ` (least ink ${leastInk} px > ${MIN_INK_PIXELS}` +
        (Number.isFinite(leastColour) ? `, least plot data ${leastColour} coloured px > ${MIN_COLOUR_PIXELS})` : ")") : ""));

    // The shared time: setTime at a few times, the slider once; every drawn plot's cursor
    // must follow, and the replay's time and pixels.
    const plotIds = R.views.filter(v => v.kind === "plot" && v.drawn).map(v => v.id);
    if (!R.hasSetTime) fail("pivotalReport.setTime is not a function");
    if (!R.hasCursorTimes) fail("pivotalReport.cursorTimes is not a function");
    if (R.hasSetTime && R.hasCursorTimes && R.times.length) {
      const lo = Math.max(...R.times.map(x => x.min)), hi = Math.min(...R.times.map(x => x.max));
      const [a, z] = hi > lo ? [lo, hi] : [Math.min(...R.times.map(x => x.min)), Math.max(...R.times.map(x => x.max))];
      const tol = Math.max(...R.times.map(x => x.step)) + CURSOR_ROUNDING_S;
      const replayView = R.views.find(v => v.kind === "replay" && v.drawn);
      const moves = TIME_FRACTIONS.map(f => ({ t: a + f * (z - a), how: "setTime" }));
      if (R.replay && R.replay.hasSlider && R.replay.hasTime) moves.splice(1, 0, { t: SLIDER_FRACTION, how: "slider" });
      else if (replayView) fail("a replay is drawn but pivotalReport.replay has no slider and time()");
      const setTimes = moves.filter(m => m.how === "setTime");
      let replayChanged = null;   // pixels changed per canvas, first to last setTime
      let cursorFails = 0;
      for (const m of moves) {
        const r = await call(pageMoveTime, m.t, m.how, FRAMES_AFTER_TIME_CHANGE, FRAME_WAIT_MS);
        const t = r.asked;
        m.t = t;
        if (m.how === "slider") {
          if (typeof t !== "number" || !Number.isFinite(t)) { fail(`after the slider to ${r.sliderValue}: replay.time() is ${JSON.stringify(t)}`); cursorFails++; continue; }
          if (t === r.before) { fail(`the slider to ${r.sliderValue} (an input event) did not move the time from ${fmtT(t)} s`); cursorFails++; }
        }
        if (!r.cursors || typeof r.cursors !== "object") { fail(`after ${m.how}(${fmtT(t)}): cursorTimes() returned ${JSON.stringify(r.cursors)}`); cursorFails++; continue; }
        for (const id of plotIds) {
          const c = r.cursors[id];
          if (typeof c !== "number" || !Number.isFinite(c)) { fail(`after ${m.how}(${fmtT(t)}): plot '${id}' cursor is ${JSON.stringify(c)}`); cursorFails++; }
          else if (Math.abs(c - t) > tol) { fail(`after ${m.how}(${fmtT(t)}): plot '${id}' cursor at ${fmtT(c)} s, off by ${fmtT(Math.abs(c - t))} > ${fmtT(tol)} s`); cursorFails++; }
        }
        if (replayView && R.replay && R.replay.hasTime) {
          if (typeof r.replayTime !== "number" || Math.abs(r.replayTime - t) > tol) {
            fail(`after ${m.how}(${fmtT(t)}): replay.time() is ${JSON.stringify(r.replayTime)}`); cursorFails++;
          }
        }
        if (replayView && m.how === "setTime") {
          const again = await call(pageInspect, INK_CHANNEL_TOLERANCE, MIN_CHROMA, replayView.index);
          for (const [i, c] of again.views[replayView.index].canvases.filter(c => c.w > 0 && c.h > 0).entries())
            if (c.ink <= MIN_INK_PIXELS) fail(`replay canvas ${i} blank after setTime(${fmtT(t)}): ${c.ink} px`);
          if (m === setTimes[0]) await call(pageReplayPixels, replayView.index, INK_CHANNEL_TOLERANCE, "store");
          if (m === setTimes[setTimes.length - 1] && setTimes.length > 1)
            replayChanged = await call(pageReplayPixels, replayView.index, INK_CHANNEL_TOLERANCE, "diff");
        }
      }
      did.push(`cursors of ${plotIds.length} plots ${cursorFails ? `missed ${cursorFails} times at` : "followed"} ` +
        `${moves.map(m => `${m.how}(${fmtT(m.t)})`).join(", ")} within ${fmtT(tol)} s`);
      if (replayChanged) {
        const most = Math.max(0, ...replayChanged);
        const [t0, t1] = [setTimes[0].t, setTimes[setTimes.length - 1].t];
        if (most < MIN_REPLAY_CHANGED_PIXELS)
          fail(`the replay does not follow the time: ${most} pixels changed from t = ${fmtT(t0)} to ${fmtT(t1)} s (need ${MIN_REPLAY_CHANGED_PIXELS})`);
        else did.push(`replay redrew (${most} px changed from t = ${fmtT(t0)} to ${fmtT(t1)} s)`);
      }
      // Leave the page at the first test time for the screenshots.
      await call(pageMoveTime, moves[0].t, "setTime", FRAMES_AFTER_TIME_CHANGE, FRAME_WAIT_MS).catch(() => {});
    } else if (!R.times.length && plotIds.length) fail("no time arrays (data...t) in the report's embedded data: cannot move the time");

    // Screenshots: the first screen, the whole page, each replay's section.
    await evaluate("window.scrollTo(0, 0)");
    await shot("screen", {});
    const lm = await S("Page.getLayoutMetrics");
    const cs = lm.cssContentSize || lm.contentSize;
    const fullH = Math.min(Math.ceil(cs.height), MAX_SCREENSHOT_HEIGHT_PX);
    await shot("full", { captureBeyondViewport: true, clip: { x: 0, y: 0, width: Math.max(SCREEN.width, Math.ceil(cs.width)), height: fullH, scale: 1 } });
    let k = 0;
    for (const v of R.views.filter(v => v.kind === "replay")) {
      const rect = await call(pageViewRect, v.index);
      if (!rect || rect.width < 1 || rect.height < 1) { fail(`replay '${v.id}': its element has no area to screenshot`); continue; }
      await shot(k++ ? `replay-${k}` : "replay", { captureBeyondViewport: true, clip: { ...rect, scale: 1 } });
    }

    await sleep(SETTLE_MS);
  } catch (e) {
    fail(e.message);
  } finally {
    off();
    await b.send("Target.closeTarget", { targetId }).catch(() => {});
  }
  if (external.size) {
    fails.push(`${external.size} request(s) beyond the page (the report must be self-contained): ${[...external].slice(0, 5).join(", ")}`);
  }
  did.push(`${external.size} external requests`);
  for (const e of jsErrors.slice(0, 10)) fails.push(e);
  if (jsErrors.length > 10) fails.push(`... and ${jsErrors.length - 10} more errors`);
  did.push(`${jsErrors.length} JS/console errors`);
  return { fails, did, shots };
}

// ---------------------------------------------------------------------------------------

async function probeWebgl(b) {
  const { targetId } = await b.send("Target.createTarget", { url: "about:blank" });
  const { sessionId } = await b.send("Target.attachToTarget", { targetId, flatten: true });
  try {
    const r = await b.send("Runtime.evaluate", { returnByValue: true, expression: `(() => {
      const c = document.createElement('canvas'); c.width = c.height = 8;
      const g = c.getContext('webgl', { preserveDrawingBuffer: true });
      if (!g) return { available: false, why: 'no WebGL context' };
      g.clearColor(1, 0, 0, 1); g.clear(g.COLOR_BUFFER_BIT);
      const d = document.createElement('canvas'); d.width = d.height = 8;
      const x = d.getContext('2d'); x.drawImage(c, 0, 0);
      const p = x.getImageData(4, 4, 1, 1).data;
      const e = g.getExtension('WEBGL_debug_renderer_info');
      const renderer = e ? g.getParameter(e.UNMASKED_RENDERER_WEBGL) : g.getParameter(g.RENDERER);
      return p[0] === 255 && p[1] === 0 ? { available: true, renderer } : { available: false, why: 'a WebGL clear did not read back: ' + Array.from(p).join(','), renderer };
    })()` }, sessionId);
    return r.result.value;
  } finally {
    await b.send("Target.closeTarget", { targetId }).catch(() => {});
  }
}

async function main() {
  const exe = findChromium();
  if (!exe) {
    console.log("SKIP: no Chromium found (set CHROMIUM=/path/to/chromium, or install Debian's chromium package: scripts/setup.sh)");
    process.exit(77);
  }
  fs.mkdirSync(args.screenshots, { recursive: true });
  const overall = setTimeout(() => {
    console.log(`FAIL: the browser test took over ${OVERALL_TIMEOUT_MS / 1000} s; Chromium killed`);
    cleanup();
    process.exit(1);
  }, OVERALL_TIMEOUT_MS);

  browser = new Browser(exe, MODES[MODE]);
  let version;
  try {
    version = await withTimeout(browser.send("Browser.getVersion", {}, undefined, LAUNCH_TIMEOUT_MS), LAUNCH_TIMEOUT_MS, "Browser.getVersion");
  } catch (e) {
    console.log(`FAIL: Chromium (${exe}) did not start: ${e.message}\n${browser.stderr.trim().split("\n").slice(-8).join("\n")}`);
    process.exit(1);
  }
  const webgl = await probeWebgl(browser);
  console.log(`mode ${MODE}: ${version.product} (${exe} ${MODES[MODE].join(" ")}); WebGL ${webgl.available ? `on (${webgl.renderer})` : `off (${webgl.why})`}`);

  let passed = 0, failed = 0;
  for (const { kind, file } of args.reports) {
    const t0 = Date.now();
    let r;
    try {
      r = await withTimeout(testReport(browser, kind, file, webgl), REPORT_TIMEOUT_MS, "the report's load, checks and screenshots");
    } catch (e) {
      r = { fails: [e.message], did: [], shots: [] };
      if (currentTarget) await browser.send("Target.closeTarget", { targetId: currentTarget }, undefined, 3_000).catch(() => {});
    }
    currentTarget = null;
    const secs = ((Date.now() - t0) / 1000).toFixed(1);
    const what = [...r.did, `screenshots: ${r.shots.length ? r.shots.join(" ") : "none"}`].join("; ");
    if (r.fails.length) {
      failed++;
      console.log(`FAIL ${kind} [${MODE}] (${secs} s): ${r.fails.length} problem(s); ${what}`);
      for (const f of r.fails) console.log(`    - ${f}`);
    } else {
      passed++;
      console.log(`PASS ${kind} [${MODE}] (${secs} s): ${what}`);
    }
    if (!browser.alive) {
      console.log(`FAIL: ${browser.exitError}; the remaining reports were not tested`);
      failed += args.reports.length - passed - failed;
      break;
    }
  }
  console.log(`${MODE}: ${passed} passed, ${failed} failed`);
  clearTimeout(overall);
  await browser.close();
  cleanup();
  process.exit(failed ? 1 : 0);
}

main();
