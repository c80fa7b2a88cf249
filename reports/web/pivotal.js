// Pivotal's report renderer. The data of the run is embedded as JSON in
// #pivotal-data; uPlot draws the time series and three.js the spatial views.
(function () {
  "use strict";
  const doc = JSON.parse(document.getElementById("pivotal-data").textContent);
  let data = doc.data;
  let summary = data.summary;  // the simulate view shows its trace's margins summary too
  const el = (tag, attrs, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") e.className = v; else if (k === "html") e.innerHTML = v; else e.setAttribute(k, v);
    }
    for (const k of kids) e.append(k instanceof Node ? k : document.createTextNode(String(k)));
    return e;
  };
  const fmt = (v, digits) => (v === null || v === undefined) ? "—" :
    typeof v !== "number" ? String(v) : Number.isInteger(v) && Math.abs(v) < 1e6 ? String(v) :
    (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0)) ? v.toExponential(3) : v.toFixed(digits ?? 4);
  // A physical quantity for people: fixed decimals (rounding noise of 1e-15 reads 0.0000).
  const fixed = (v, digits) => (v === null || v === undefined) ? "—" : (Math.abs(v) < 0.5 * Math.pow(10, -(digits ?? 4)) ? 0 : v).toFixed(digits ?? 4);
  const main = document.getElementById("main");
  const section = (title, ...kids) => { const s = el("section", {}, el("h2", {}, title), ...kids); main.append(s); return s; };

  function header() {
    document.getElementById("title").textContent = doc.title;
    const b = document.getElementById("badge");
    b.textContent = summary.passed ? "all checks passed" : summary.stages ? "the run failed" : "a check failed";
    b.className = "badge " + (summary.passed ? "ok" : "bad");
    document.getElementById("meta").textContent =
      `pivotal ${summary.command} · scenario ${summary.scenario} · v${summary.version} · ${fmt(summary.wall_s, 3)} s wall`;
    document.getElementById("footer").textContent =
      "Self-contained report: the run's data is embedded as JSON (#pivotal-data); plots by uPlot, 3D by three.js, inlined.";
  }

  function table(headers, rows, rowClass) {
    const t = el("table", {}, el("tr", {}, ...headers.map(h => el("th", {}, h))));
    rows.forEach((r, i) => {
      const tr = el("tr", rowClass ? { class: rowClass(i) } : {});
      r.forEach(c => tr.append(c instanceof Node ? el("td", {}, c) :
        el("td", typeof c === "number" ? { class: "num" } : {}, typeof c === "number" ? fmt(c) : c)));
      t.append(tr);
    });
    return t;
  }

  function checks() {
    const cs = summary.checks;
    const failed = cs.filter(c => !c.passed);
    const row = c => [c.name, c.value, el("span", { style: "white-space:nowrap" }, `${c.relation} ${fmt(c.limit)}`), c.unit,
      el("span", { class: c.passed ? "pass" : "failtxt" }, c.passed ? "pass" : "FAIL"), c.detail];
    const heads = ["check", "value", "limit", "unit", "", "what it means"];
    const s = section(`Checks (${cs.length - failed.length} of ${cs.length} passed)`);
    if (failed.length) s.append(el("p", { class: "note" }, "Failed:"), table(heads, failed.map(row), () => "fail"));
    const d = el("details", failed.length ? {} : { open: "" }, el("summary", {}, "all checks"),
      table(heads, cs.map(row), i => cs[i].passed ? "" : "fail"));
    s.append(d);
  }

  // A time-series plot: x = t, series = [{label, values, color}], vertical marks at `marks`.
  function timePlot(parent, title, t, series, yLabel, marks) {
    const box = el("div", { class: "plot" });
    parent.append(box);
    const markHook = u => {
      if (!marks) return;
      const ctx = u.ctx; ctx.save(); ctx.strokeStyle = "#b9c0cc"; ctx.setLineDash([4, 4]); ctx.lineWidth = 1;
      for (const m of marks) {
        const x = u.valToPos(m, "x", true);
        ctx.beginPath(); ctx.moveTo(x, u.bbox.top); ctx.lineTo(x, u.bbox.top + u.bbox.height); ctx.stroke();
      }
      ctx.restore();
    };
    const width = Math.max(480, (box.clientWidth || parent.clientWidth || 900) - 4);
    new uPlot({
      title, width, height: 300,
      scales: { x: { time: false } },
      axes: [{ label: "t (s)" }, { label: yLabel, size: 70 }],
      series: [{ label: "t (s)" }, ...series.map(s => s.points
        ? { label: s.label, stroke: s.color, fill: s.color, paths: () => null, points: { show: true, size: 6, fill: s.color } }
        : { label: s.label, stroke: s.color, width: 1.6, dash: s.dash, points: { show: false } })],
      hooks: { draw: [markHook] },
    }, [t, ...series.map(s => s.values)], box);
  }

  // Top view of the scene (three.js, orthographic, looking down -z; x up the page is
  // the robot's forward direction, so the page shows x to the right, y up).
  function topView(parent, outlines, points, extent) {
    const box = el("div", { class: "three" });
    parent.append(box);
    const w = box.clientWidth || 600, h = box.clientHeight || 460;
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(w, h);
    renderer.setClearColor(0xfcfcfd);
    box.append(renderer.domElement);
    const scene = new THREE.Scene();
    const [x0, x1, y0, y1] = extent;
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    let half = Math.max(x1 - x0, (y1 - y0) * w / h) / 2 * 1.1;
    const cam = new THREE.OrthographicCamera(-half, half, half * h / w, -half * h / w, -10, 10);
    cam.position.set(cx, cy, 5); cam.up.set(0, 1, 0); cam.lookAt(cx, cy, 0);
    const grid = new THREE.GridHelper(4, 80, 0xd0d5de, 0xe6e9ef);
    grid.rotation.x = Math.PI / 2; grid.position.set(0, 0, -0.01); scene.add(grid);
    const axes = new THREE.AxesHelper(0.1); scene.add(axes);
    for (const o of outlines) {
      const pts = o.xy.map(p => new THREE.Vector3(p[0], p[1], o.z || 0));
      const g = new THREE.BufferGeometry().setFromPoints(pts);
      scene.add(new THREE.LineLoop(g, new THREE.LineBasicMaterial({ color: o.color })));
    }
    for (const p of points) {
      const g = new THREE.BufferGeometry().setFromPoints(p.xy.map(q => new THREE.Vector3(q[0], q[1], 0.01)));
      scene.add(p.line ? new THREE.Line(g, new THREE.LineBasicMaterial({ color: p.color }))
                       : new THREE.Points(g, new THREE.PointsMaterial({ color: p.color, size: p.size || 6, sizeAttenuation: false })));
    }
    const draw = () => renderer.render(scene, cam);
    // Wheel zooms about the view centre; the view stays a true top view.
    renderer.domElement.addEventListener("wheel", e => {
      e.preventDefault(); half *= e.deltaY > 0 ? 1.1 : 1 / 1.1;
      cam.left = -half; cam.right = half; cam.top = half * h / w; cam.bottom = -half * h / w;
      cam.updateProjectionMatrix(); draw();
    }, { passive: false });
    draw();
  }

  const views = {};

  views.plan = function () {
    const o = summary.object, paper = data.paper;
    const dx = o.displacement_m[0], dy = o.displacement_m[1];
    section("Planned object motion",
      el("p", { class: "note" }, "Kinematic plan of the pivot sequence: the object's rigid-body motion about each named vertex (no slip, no compliance). The displacement is that of the object's centre of mass projected on the floor, end minus start."),
      table(["quantity", "planned", "paper, simulated (OpenHRP)", "paper, hardware (HRP-2)"], [
        ["displacement x (m)", fixed(dx), fixed(paper.simulated_displacement_x_m, 3), fixed(paper.hardware_displacement_x_m, 2)],
        ["displacement y (m)", fixed(dy), "—", "—"],
        ["planned x minus the paper's (m)", "", fixed(dx - paper.simulated_displacement_x_m), fixed(dx - paper.hardware_displacement_x_m)],
        ["final yaw (deg)", fixed(o.final_yaw_deg, 3), "—", "—"],
        ["duration (s)", fixed(summary.duration_s, 3), "—", "—"],
      ]),
      el("p", { class: "note" }, data.paper.note));
    checks();
    const tl = data.timeline, marks = data.steps.map(s => s.t_start_s);
    const s = section("Object centre of mass and vertex heights (cf. the paper's Fig. 8)");
    const g = el("div", {}); s.append(g);
    timePlot(g, "CoM displacement on the floor", tl.t, [
      { label: "Δx (m)", values: tl.com_dx, color: "#2f5fb3" },
      { label: "Δy (m)", values: tl.com_dy, color: "#d9822b" }], "m", marks);
    timePlot(g, "Bottom vertex heights", tl.t, [
      { label: "near-right (m)", values: tl.z_nr, color: "#2f5fb3" },
      { label: "near-left (m)", values: tl.z_nl, color: "#d9822b" },
      { label: "far-right (m)", values: tl.z_fr, color: "#1a7f37", dash: [5, 3] },
      { label: "far-left (m)", values: tl.z_fl, color: "#8e44ad", dash: [5, 3] }], "m", marks);
    s.append(el("p", { class: "legend" }, "Dashed vertical lines: step starts. During an incline the object stands on the named vertex alone: its height stays 0 while the others rise."));

    const tv = section("Top view: the object's footprint at each step's end");
    const outlines = data.footprints.map((f, i) => ({ xy: f.xy, color: f.start ? 0x1d2330 : new THREE.Color().setHSL(0.6 - 0.6 * i / data.footprints.length, 0.65, 0.45).getHex() }));
    for (const sole of data.soles) outlines.push({ xy: sole.xy, color: 0x8a93a3 });
    const pts = [
      { xy: tl.com_xy, color: 0xc62828, line: true },
      { xy: data.footprints.map(f => f.com_xy), color: 0xc62828, size: 6 },
      { xy: data.steps.map(s => s.pivot_xy), color: 0x1d2330, size: 8 },
    ];
    topView(tv, outlines, pts, data.view_extent);
    tv.append(el("p", { class: "legend" }, "Black outline: start; coloured outlines: the footprint (bottom face projected on the floor) at the end of each step, blue to red in time; red line: the CoM's path; black dots: pivot vertices; grey: the robot's soles at the start; axes: x red, y green. Wheel to zoom."));

    section("Steps",
      table(["#", "cycle", "type", "vertex", "axis used (world, unit)", "angle (deg)", "t start (s)", "t end (s)", "CoM at end (m)"],
        data.steps.map(s => [s.index, s.cycle, s.type, s.vertex, s.axis_W.map(v => fixed(v)).join(", "), fixed(s.angle_deg, 3),
          fixed(s.t_start_s, 3), fixed(s.t_end_s, 3), s.com_end_m.map(v => fixed(v)).join(", ")])),
      el("p", { class: "note" }, data.robot_steps.length
        ? `The robot steps (object moved at least D = ${data.step_threshold_m} m since its last step) after step(s) ${data.robot_steps.map(r => r.after_step).join(", ")}.`
        : `The object's CoM never moves D = ${data.step_threshold_m} m between robot steps: the robot does not need to step.`));
  };

  views.margins = function (withChecks = true) {
    const S = summary, ts = data.series, w = data.worst;
    const f = S.friction, eq = S.equilibrium, bp = S.balancing_point;
    // A friction verdict: the intervals at the cone (sliding), or the judged samples all inside.
    const cone = e => e.judged_samples === undefined ? "" : e.intervals.length
      ? `at the cone ${fixed(e.at_cone_s, 3)} s in ${e.intervals.length} interval(s): ` +
        e.intervals.slice(0, 4).map(i => `${fixed(i.t_start_s, 3)}–${fixed(i.t_end_s, 3)} s`).join(", ") + (e.intervals.length > 4 ? ", …" : "")
      : e.judged_samples ? `inside the cone on all ${e.judged_samples} samples with f_n ≥ ${e.min_normal_N} N (least ${fixed(e.min_judged_margin_N, 2)} N)`
      : `not judged: f_n < ${e.min_normal_N} N throughout`;
    section("Stability and friction margins",
      el("p", { class: "note" }, "The static balancing point p_s (the centre of pressure of the foot forces in quasi-static motion, from the robot's moment balance with the reactions of the hand forces) against the convex hull of the soles in contact; friction at both hands and at the object's floor contact."),
      table(["quantity", "value", "at t (s)", "verdict"], [
        ["balance margin, minimum (m)", fixed(S.min_margin_m), fixed(S.t_min_margin_s, 3), `${S.samples_outside} of ${S.samples} samples outside`],
        ["widened margin (soles + object contact, combined CoM), minimum (m)", fixed(S.widened.min_margin_m), fixed(S.widened.t_min_margin_s, 3), ""],
        ["grip friction margin, right hand, least over every sample (N)", fixed(f.grip_right.min_margin_N, 2), fixed(f.grip_right.t_min_s, 3), cone(f.grip_right)],
        ["grip friction margin, left hand, least over every sample (N)", fixed(f.grip_left.min_margin_N, 2), fixed(f.grip_left.t_min_s, 3), cone(f.grip_left)],
        ["floor friction margin at the object's contact, least over every sample (N)", fixed(f.floor.min_margin_N, 2), fixed(f.floor.t_min_s, 3), cone(f.floor)],
        ["object equilibrium: max moment residual about the contact (N m)", fixed(eq.max_moment_residual_Nm, 4), "", ""],
        ["object equilibrium: max force residual, eq. (2) (N)", fixed(eq.max_force_residual_N, 4), "", S.logged.floor_force ? "" : "floor force not logged"],
      ]),
      el("p", { class: "note" }, "Where the paper's print and the physics differ:"),
      table(["paper", "what the print says", "what holds", "difference on this trace"], [
        ["eqs. (4)-(5)", "x_s - x̄ = -Σ [z f^x + (x_i - x_s) f^z] / (M_R g)", "x_s - x̄ = -Σ [z f^x - (x_i - x_s) f^z] / (M_R g)",
          `max |p_s(printed) - p_s| = ${fixed(bp.printed_eq4_5_max_difference_m)} m at t = ${fixed(bp.printed_eq4_5_t_max_difference_s, 3)} s`],
        ["eq. (3)", "Σ p_i × f_i + p_g × M g = 0", "the same with positions from the contact vertex (the floor reaction has no moment there)",
          `residual of the print about the world origin up to ${fixed(eq.printed_eq3_max_residual_Nm, 3)} N m`],
      ]),
      el("p", { class: "note" }, `${bp.note} ${eq.note}`),
      el("p", { class: "note" }, `Widened support: ${S.widened.assumption}.`));
    if (withChecks) checks();
    const marks = [S.t_min_margin_s].filter(v => v !== null);
    const s1 = section("Static balancing point and centre of mass (cf. the paper's Fig. 10)");
    const cop = data.has_zmp;
    timePlot(s1, "x", ts.t, [
      { label: "x_s (m)", values: ts.ps_x, color: "#2f5fb3" },
      { label: "x̄ CoM (m)", values: ts.com_x, color: "#d9822b" },
      { label: "x_s as printed (m)", values: ts.ps_printed_x, color: "#8e44ad", dash: [5, 3] },
      ...(cop ? [{ label: "CoP measured (m)", values: ts.cop_x, color: "#1a7f37", dash: [2, 2] }] : [])], "m", marks);
    timePlot(s1, "y", ts.t, [
      { label: "y_s (m)", values: ts.ps_y, color: "#2f5fb3" },
      { label: "ȳ CoM (m)", values: ts.com_y, color: "#d9822b" },
      { label: "y_s as printed (m)", values: ts.ps_printed_y, color: "#8e44ad", dash: [5, 3] },
      ...(cop ? [{ label: "CoP measured (m)", values: ts.cop_y, color: "#1a7f37", dash: [2, 2] }] : [])], "m", marks);
    const s2 = section("Margin over time");
    timePlot(s2, "signed distance to the support boundary (+ inside)", ts.t, [
      { label: "balance margin (m)", values: ts.margin_m, color: "#2f5fb3" },
      { label: "widened margin (m)", values: ts.widened_margin_m, color: "#1a7f37", dash: [5, 3] }], "m", marks);
    s2.append(el("p", { class: "legend" }, `Dashed vertical line: the minimum, ${fixed(S.min_margin_m)} m at t = ${fixed(S.t_min_margin_s, 3)} s.`));
    if (w.polygon && w.polygon.length) {
      const s3 = section(`Support polygon at the worst instant, t = ${fixed(w.t_s, 3)} s`);
      const all = [...w.polygon, ...(w.widened || []), w.ps, w.com];
      const xs = all.map(p => p[0]), ys = all.map(p => p[1]);
      const outlines = [{ xy: w.polygon, color: 0x2f5fb3 }];
      if (w.widened && w.widened.length) outlines.push({ xy: w.widened, color: 0x1a7f37 });
      topView(s3, outlines, [{ xy: [w.ps], color: 0xc62828, size: 9 }, { xy: [w.com], color: 0xd9822b, size: 9 }],
        [Math.min(...xs) - 0.05, Math.max(...xs) + 0.05, Math.min(...ys) - 0.05, Math.max(...ys) + 0.05]);
      s3.append(el("p", { class: "legend" }, "Blue: the soles' convex hull; green: widened by the object's floor contact; red dot: p_s; orange dot: the robot's CoM on the floor. Wheel to zoom."));
    }
    const s4 = section("Friction margins (μ f_n − |f_t|; 0: the contact slides on its cone)");
    timePlot(s4, "friction margins", ts.t, [
      { label: "grip, right hand (N)", values: ts.grip_right_N, color: "#2f5fb3" },
      { label: "grip, left hand (N)", values: ts.grip_left_N, color: "#d9822b" },
      { label: "floor at the object (N)", values: ts.floor_N, color: "#1a7f37" }], "N");
    if (f.rule) s4.append(el("p", { class: "legend" }, `Verdict: ${f.rule.note} (f_n ≥ ${f.rule.min_grip_normal_N} N at the hands, ${f.rule.min_floor_normal_N} N at the floor; tolerance max(${f.rule.at_cone_tolerance_N} N, ${100 * f.rule.at_cone_share} % of μ f_n); ${f.rule.min_duration_s} s).`));
    if (data.has_pose) {
      const s5 = section("Object equilibrium residuals (eq. 3)");
      timePlot(s5, "moment residuals", ts.t, [
        { label: "about the contact vertex / edge (N m)", values: ts.moment_residual_Nm, color: "#2f5fb3" },
        { label: "as printed, about the world origin (N m)", values: ts.printed_eq3_residual_Nm, color: "#8e44ad", dash: [5, 3] }], "N m");
    }
  };

  views.simulate = function () {
    const S = summary, o = S.object, g = S.grasp.force_N, b = S.balance, p = S.performance, ts = data.sim_series;
    const pair = a => `${fixed(a[0], 1)} / ${fixed(a[1], 1)}`;
    section("Simulation",
      el("p", { class: "note" }, "The HRP-2-class robot in Simbody: it reaches for the box's side faces and closes its hands until each feels the grip force; from then on the impedance-controlled hand (eq. 1, grasp.impedance.hand; both with grasp.impedance.both_hands) holds f_d on its wrist sensor's filtered force, the other holds its closing depth. After the settle time it tracks the planner's hand trajectories; with control.balance the CoM moves so that the balancing point from the wrist sensors stays at the soles' centre (the paper's balance; off, the CoM is held over the centre), and both hands are lowered while they carry more than half the box's weight. With pivot.stepping the robot steps by D where the plan says (phase 'step'), the plan's clock stopped meanwhile. Contacts are compliant with true stiction (models/contact.md), so the robot can fall and the box and the grip can slip."),
      table(["quantity", "value"], [
        ["object CoM displacement on the floor, simulated (m)", `(${fixed(o.displacement_m[0])}, ${fixed(o.displacement_m[1])})`],
        ["the same, planned (m)", `(${fixed(o.planned_displacement_m[0])}, ${fixed(o.planned_displacement_m[1])})`],
        ["pivot vertex slip, largest (m)", `${fixed(o.max_vertex_slip_m)} (step ${o.slip_step}, t = ${fixed(o.t_max_slip_s, 3)} s)`],
        ["robot", S.robot.fell ? `FELL at t = ${fixed(S.robot.fell_t_s, 3)} s: ${S.robot.fell_reason}` : "stayed up"],
        ["grip normal force right / left: mean (N)", pair(g.mean)],
        ["grip normal force right / left: min (N)", pair(g.min)],
        ["grip normal force right / left: max (N)", pair(g.max)],
        ["balance margin, minimum (m)", `${fixed(b.min_margin_m)} at t = ${fixed(b.t_min_margin_s, 3)} s`],
        ["p_s − simulated CoP: max / rms (m)", `${fixed(b.max_ps_minus_cop_m)} / ${fixed(b.rms_ps_minus_cop_m)}`],
        ["waist shift, largest (m)", fixed(b.waist_shift_m)],
        ["object equilibrium residuals: force (N) / moment (N m)", `${fixed(S.equilibrium.max_force_residual_N, 3)} / ${fixed(S.equilibrium.max_moment_residual_Nm, 3)}`],
        ["integrator, accuracy", `${p.integrator}, ${p.accuracy}`],
        ["simulated / wall (s), real-time factor", `${fixed(p.sim_s, 2)} / ${fixed(p.wall_s, 2)}, ${fixed(p.realtime_factor, 2)}×`],
        ["sequence starts at (s)", fixed(S.grasp.sequence_start_s, 3)],
      ]),
      ...(S.numerical_failure ? [el("p", { class: "failtxt" }, `Numerical failure at t = ${fixed(S.numerical_failure.t_s, 4)} s: ${S.numerical_failure.what}`)] : []));
    const P = S.paper;
    if (P && !P.why_not) {
      const a = P.displacement_attribution_m, gp = P.grip_N, xyf = v => `(${fixed(v[0], 4)}, ${fixed(v[1], 4)})`;
      const inLoop = P.waist_shift_x_m.balance_in_loop ? "balance in the loop" : "balance not in the loop: the CoM is held over the soles";
      section("The paper's figures beside the simulation's",
        el("p", { class: "note" }, "Each row: what the paper reports, what this run measured, and how it was measured (summary.json \"paper\" holds the definitions)."),
        table(["quantity", "paper", "this run", "how"], [
          ["object displacement x (m)", `${fixed(P.displacement_x_m.paper_simulated, 3)} simulated, ~${fixed(P.displacement_x_m.paper_hardware, 2)} HRP-2; plan ${fixed(P.displacement_x_m.planned)}`, fixed(P.displacement_x_m.simulated), "CoM on the floor, end − start"],
          ["simulated − planned displacement (m)", "", xyf(a.difference), "sum of the four rows below (+ sampling)"],
          ["… rotation: the hands turned the box otherwise", "", xyf(a.rotation), `hands' drift on their faces ${fixed(a.hand_slip_on_face_m[0] * 1000, 1)} / ${fixed(a.hand_slip_on_face_m[1] * 1000, 1)} mm (right / left); rotate steps ${a.steps.filter(x => x.type === "rotate").map(x => fixed(x.rotation_deg, 2) + "°").join(", ")} against ${a.steps.filter(x => x.type === "rotate").map(x => fixed(x.planned_rotation_deg, 0) + "°").join(", ")}`],
          ["… start pose: what earlier steps left", "", xyf(a.start_pose), ""],
          ["… pivot vertex drift on the floor", "", xyf(a.vertex_on_floor), ""],
          ["… outside the steps (closing, settling, holding)", "", xyf(a.outside_steps), `unexplained ${xyf(a.unexplained)}`],
          ["grip force settled before the sequence (N)", `stabilises around f_d = ${fixed(gp.desired, 0)}`, pair(gp.settled), "right / left, mean over the 0.5 s before"],
          ["grip force during the sequence: min – max (N)", "decreases during the manipulation", `${fixed(gp.min_during[0], 1)}–${fixed(gp.max_during[0], 1)} / ${fixed(gp.min_during[1], 1)}–${fixed(gp.max_during[1], 1)}`, "right / left"],
          ["grip force after the sequence (N)", "", pair(gp.after), "right / left, mean over the hold"],
          ["waist shift along x (m)", fixed(P.waist_shift_x_m.paper, 3), fixed(P.waist_shift_x_m.simulated), inLoop],
          ["balancing point x − soles' centre (m)", "kept at the centre with balance; keeps increasing without", `${fixed(P.balancing_point_x_m.at_start)} at the start, up to ${fixed(P.balancing_point_x_m.max_during)}`, inLoop],
          ["p_s (eqs. 4–5) − simulated CoP, quasi-static max (m)", "", `${fixed(P.eqs_4_5_against_cop_m.quasi_static_derived_max)} derived, ${fixed(P.eqs_4_5_against_cop_m.quasi_static_printed_max)} as printed`, "last 0.9 s before the sequence"],
          ["p_s − simulated CoP over the sequence, rms (m)", "", `${fixed(P.eqs_4_5_against_cop_m.sequence_derived_rms)} derived, ${fixed(P.eqs_4_5_against_cop_m.sequence_printed_rms)} as printed`, "the sequence is not quasi-static"],
          ...Object.entries(P.balancing_point_against_cop_by_phase_m.phases).map(([ph, v]) =>
            [`balancing point − simulated CoP, ${ph}: rms / max (mm)`, "", `static ${fixed(v.static_rms * 1000, 1)} / ${fixed(v.static_max * 1000, 1)}, dynamic ${fixed(v.dynamic_rms * 1000, 1)} / ${fixed(v.dynamic_max * 1000, 1)}`, "dynamic: with the robot CoM's acceleration"]),
          P.stepping.simulated_steps_m
            ? ["stepping: each foot step (m)", `steps ${fixed(P.stepping.paper_step_m, 2)} forward`, P.stepping.simulated_steps_m.map(v => fixed(v, 3)).join(", "), `hands' drift on their faces while stepping ${fixed(P.stepping.hand_drift_on_face_m[0] * 1000, 1)} / ${fixed(P.stepping.hand_drift_on_face_m[1] * 1000, 1)} mm`]
            : ["stepping (m)", `steps ${fixed(P.stepping.paper_step_m, 2)} forward`, "—", P.stepping.why],
        ]));
    }
    checks();
    // Every time axis carries the phases' starts (approach, close, settle, sequence, hold).
    const marks = Object.values(S.phases || {}).length ? Object.values(S.phases) : [S.grasp.sequence_start_s];
    const phaseNote = "Dashed vertical lines: the phases' starts (" + Object.entries(S.phases || {}).map(([k, v]) => `${k} ${fixed(v, 2)} s`).join(", ") + ").";
    if (ts.obj_com_dx) {
      const s0 = section("Object displacement (the paper's Fig. 8)");
      timePlot(s0, "object CoM on the floor, from where it started", ts.t, [
        { label: "x simulated (m)", values: ts.obj_com_dx, color: "#2f5fb3" },
        { label: "x planned (m)", values: ts.plan_com_dx, color: "#2f5fb3", dash: [5, 3] },
        { label: "y simulated (m)", values: ts.obj_com_dy, color: "#d9822b" },
        { label: "y planned (m)", values: ts.plan_com_dy, color: "#d9822b", dash: [5, 3] }], "m", marks);
      s0.append(el("p", { class: "legend" }, phaseNote));
    }
    const s1 = section("Forces (the paper's Fig. 9)");
    timePlot(s1, "grip: normal force of each hand on its face", ts.t, [
      { label: "right (N)", values: ts.grip_right_N, color: "#2f5fb3" },
      { label: "left (N)", values: ts.grip_left_N, color: "#d9822b" },
      { label: "f_d (N)", values: ts.t.map(() => S.paper && S.paper.grip_N ? S.paper.grip_N.desired : null), color: "#6e7781", dash: [2, 4] },
      { label: "floor on the object, normal (N)", values: ts.floor_normal_N, color: "#1a7f37", dash: [5, 3] }], "N", marks);
    timePlot(s1, "sole forces", ts.t, [
      { label: "left sole f_z (N)", values: ts.lf_fz, color: "#2f5fb3" },
      { label: "right sole f_z (N)", values: ts.rf_fz, color: "#d9822b" }], "N", marks);
    const s2 = section("Object and waist");
    timePlot(s2, "object frame origin", ts.t, [
      { label: "x (m)", values: ts.obj_x, color: "#2f5fb3" },
      { label: "y (m)", values: ts.obj_y, color: "#d9822b" },
      { label: "z (m)", values: ts.obj_z, color: "#1a7f37" }], "m", marks);
    timePlot(s2, "waist", ts.t, [
      { label: "height (m)", values: ts.waist_z, color: "#2f5fb3" }], "m", marks);
    if (ts.ps_x) {
      timePlot(s2, "balancing point and CoM along x, with the soles' front and back (the paper's Fig. 10)", ts.t, [
        { label: "x_s (m)", values: ts.ps_x, color: "#cf222e" },
        { label: "CoM x (m)", values: ts.com_x, color: "#2f5fb3" },
        { label: "soles' front (m)", values: ts.sole_front_x, color: "#6e7781", dash: [5, 3] },
        { label: "soles' back (m)", values: ts.sole_back_x, color: "#6e7781", dash: [5, 3] }], "m", marks);
    }
    s2.append(el("p", { class: "legend" }, phaseNote));
    const own = summary;
    summary = data.margins_summary;
    views.margins(false);
    summary = own;
  };

  // The main job: its stages one after another, each drawn by its own view.
  views.run = function () {
    const S = summary, pages = data.pages || {};
    const order = ["plan", "simulate", "identify"].filter(k => k in S.stages);
    const st = k => S.stages[k];
    const status = k => !st(k).ran ? "did not run" : st(k).passed ? "passed" : st(k).numerical_failure ? "numerical failure" : "failed";
    // What failed comes first: the stage and why, before any figure.
    const bad = order.filter(k => !(st(k).ran && st(k).passed));
    if (bad.length) section("Why the run failed",
      ...bad.map(k => el("p", { class: "failtxt" }, `Stage ${k} ${status(k)}: ${st(k).why}`)));
    section("The run",
      el("p", { class: "note" }, "plan → simulate (with the margins of its trace) → identify the object from the simulated log. Each stage's files are in the output directory; its own report follows below. The run passes only when every stage ran and every check of every stage held." +
        (S.stages_not_built && S.stages_not_built.length ? ` Not built yet, so not part of the verdict: ${S.stages_not_built.join(", ")}.` : "")),
      table(["stage", "status", "files", "why"], order.map(k => [k,
        el("span", { class: st(k).ran && st(k).passed ? "pass" : "failtxt" }, status(k)), st(k).files.join(", "), st(k).why || ""]),
        i => st(order[i]).ran && st(order[i]).passed ? "" : "fail"));
    checks();
    const own = { data, summary };
    for (const k of order) {
      if (!pages[k] || !views[k]) continue;
      main.append(el("h1", { class: "stage" }, `Stage: ${k}`));
      data = pages[k];
      summary = data.summary;
      views[k]();
    }
    data = own.data;
    summary = own.summary;
  };

  views.identify = function () {
    const S = summary, cf = S.closed_form, nom = S.nominal;
    const ci = (lo, hi) => (lo === null || hi === null) ? "—" : `[${fixed(lo, 4)}, ${fixed(hi, 4)}]`;
    const val = (v, d) => v === null ? "not identifiable" : fixed(v, d ?? 4);
    const rows = [["mass (kg)", val(S.mass_kg.value), val(S.mass_kg.std), S.mass_kg.interval_95 ? ci(...S.mass_kg.interval_95) : "—",
      val(cf.mass_kg.value), fixed(nom.mass_kg, 3)]];
    ["x", "y", "z"].forEach((a, k) => rows.push([`CoM ${a} (m, object frame)`, val(S.com_m.value[k]), val(S.com_m.std[k]),
      ci(S.com_m.interval_95_low[k], S.com_m.interval_95_high[k]), val(cf.com_m.value[k]), fixed(nom.com_m[k], 3)]));
    S.first_moment_kgm.forEach((f, i) => ["x", "y", "z"].forEach((a, k) => rows.push([`M (c − v) ${a} about ${f.vertex} (kg m)`,
      val(f.value[k]), val(f.std[k]), ci(f.interval_95_low[k], f.interval_95_high[k]), val(cf.first_moment_kgm[i].value[k]), "—"])));
    if (S.hand_bias_N) ["right", "left"].forEach(h => ["x", "y", "z"].forEach((a, k) => rows.push([`${h} hand force bias ${a} (N)`,
      val(S.hand_bias_N[h].value[k]), val(S.hand_bias_N[h].std[k]), ci(S.hand_bias_N[h].interval_95_low[k], S.hand_bias_N[h].interval_95_high[k]),
      val(cf.hand_bias_N[h].value[k]), "0"])));
    section("Estimates",
      el("p", { class: "note" }, "The object's Newton-Euler balance about its floor contact (the logged contact point, a single vertex or the edge line), with its motion from a smoothing differentiator of the pose and its inertia from the nominal shape; wrist-force spikes removed by a Hampel filter, sensor offsets tared where a hand is clear of the object, then fitted by iteratively reweighted least squares (Huber, then Tukey). Sigma is the larger of the least-squares sigma inflated by the residuals' autocorrelation time and a block sandwich; the bounds (M > 0, the CoM inside the object) are applied with Ceres. Face-contact samples are used only through a logged contact point or force plate."),
      table(["quantity", "robust (Ceres)", "std", "95 % interval", "closed form (plain LS)", "scenario's nominal"], rows));
    const ident = [["mass", S.mass_kg.identifiable ? "yes" : "no", S.mass_kg.reason],
      ["centre of mass", S.com_m.identifiable ? "yes" : (S.com_m.components_identifiable.some(x => x) ? "partly" : "no"), S.com_m.reason],
      ...S.first_moment_kgm.map(f => [`first moment about ${f.vertex}`, f.identifiable ? "yes" : "partly", `${f.reason}`])];
    const I = S.identifiability;
    section("What this log determines",
      table(["quantity", "identifiable", "why"], ident),
      el("p", { class: "note" }, `Jacobian (columns scaled): singular values ${I.singular_values.map(v => v.toExponential(2)).join(", ")}; ${I.null_space}. Force plate logged: ${I.floor_force_logged ? "yes" : "no"}; palm couples logged (used in the moment balance): ${I.hand_couples_logged ? "yes" : "no"}; floor contact point logged (moments about it on a vertex): ${I.contact_point_logged ? "yes" : "no"}; mass prior: ${I.mass_prior ? I.mass_prior[0] + " ± " + I.mass_prior[1] + " kg" : "none"}; hand-sensor biases estimated: ${I.hand_bias_estimated ? "yes" : "no"}; quasi-static samples only: ${I.max_angular_acceleration_radps2 > 0 ? "below " + I.max_angular_acceleration_radps2 + " rad/s² of angular acceleration" : "no, every sample"}.`),
      table(["samples", "count"], Object.entries(S.samples).map(([k, v]) => [k.replaceAll("_", " "), v])),
      el("p", { class: "note" }, `Hand-force noise estimated from the data (MAD of the lever-whitened moment residuals): ${fixed(S.noise_hand_force_N, 3)} N. Residual rms: ${fixed(S.residual_rms, 3)} ${S.residual_rms_unit}.`));
    checks();
    const ts = data.series;
    const s = section("Residuals over time");
    timePlot(s, "whitened residual norm (noise scales)", ts.t, [
      { label: "robust fit", values: ts.residual, color: "#2f5fb3" },
      { label: "closed form", values: ts.residual_closed_form, color: "#8a93a3", dash: [4, 3] },
      { label: "rejected outliers", values: ts.outlier, color: "#c62828", points: true }], "σ");
    s.append(el("p", { class: "legend" }, "Red points: samples beyond 4 noise scales, treated as outliers by the robust loss (sensor spikes). Gaps: samples not used (face contact)."));
  };

  header();
  (views[doc.view] || (() => section("No view", el("p", {}, `No renderer for '${doc.view}'.`))))();
})();
