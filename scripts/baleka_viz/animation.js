// SPDX-License-Identifier: MIT
// The Baleka II animation: draws the joints that scripts/baleka_viz computed from the program's
// kinematics (model.json) at time t; the page computes no kinematics of its own.
//
// URL parameters: t=SECONDS (show that time, paused), scrub=FRACTION (moves the time slider as a
// user would), speed=0.1..2, play=1. window.baleka.setTime(t) / .state() for scripts.
// #status holds JSON of what was drawn last (time, view, the feet's screen positions, errors).
"use strict";
(function () {
  const status = { ready: false, errors: window.balekaErrors || [] };
  const statusEl = document.getElementById("status");
  function writeStatus() { statusEl.textContent = JSON.stringify(status); }
  window.addEventListener("error", () => writeStatus());

  const D = JSON.parse(document.getElementById("run-data").textContent);
  const view = document.getElementById("view"), ctx = view.getContext("2d");
  const plot = document.getElementById("plot"), pctx = plot.getContext("2d");
  const scrub = document.getElementById("scrub"), playButton = document.getElementById("play");
  const speedInput = document.getElementById("speed");
  const W = view.width, H = view.height;
  const GROUND = H - 60;        // screen y of the ground (Y = 0)
  // px per m: 560, or less if the robot rises higher than the view (a drop from 0.95 m).
  let top = 0.3;
  for (const m of D.motions) {
    for (const row of m.points) for (let k = 1; k < row.length; k += 2) top = Math.max(top, row[k]);
    for (const row of m.body) top = Math.max(top, row[1] + 0.08);
  }
  const SCALE = Math.min(560, (GROUND - 70) / top);
  const LINKS = D.colours.links, FEET = D.colours.feet;
  const NP = D.point_order.length;  // points per leg
  const P = {};                 // point name -> index within a leg
  D.point_order.forEach((name, i) => { P[name] = i; });
  const motions = D.motions;
  const solid = motions[motions.length - 1];             // the simulation if there is one
  const ghost = motions.length > 1 ? motions[0] : null;  // its plan, drawn faint

  scrub.min = D.t0; scrub.max = D.t1; scrub.step = "any";

  function frameAt(t) {
    const f = Math.min(Math.max((t - D.t0) / D.dt, 0), D.frames - 1);
    const i = Math.min(Math.floor(f), D.frames - 2);
    return { i: i, a: f - i };
  }
  function lerp(row0, row1, a, k) { return row0[k] * (1 - a) + row1[k] * a; }
  function sample(m, key, fr) {  // one interpolated row of m[key]
    const r0 = m[key][fr.i], r1 = m[key][Math.min(fr.i + 1, D.frames - 1)];
    return r0.map((_, k) => lerp(r0, r1, fr.a, k));
  }

  let camera = 0;  // world X at the centre of the view
  const sx = (x) => W / 2 + SCALE * (x - camera);
  const sy = (y) => GROUND - SCALE * y;

  function drawGround() {
    ctx.strokeStyle = "#333"; ctx.lineWidth = 2; ctx.setLineDash([]);
    ctx.beginPath(); ctx.moveTo(0, sy(0)); ctx.lineTo(W, sy(0)); ctx.stroke();
    ctx.fillStyle = "#555"; ctx.font = "11px sans-serif"; ctx.textAlign = "center";
    ctx.lineWidth = 1;
    const left = camera - W / 2 / SCALE, right = camera + W / 2 / SCALE;
    for (let k = Math.ceil(left * 10); k <= right * 10; ++k) {
      const x = sx(k / 10), major = k % 5 === 0;
      ctx.beginPath(); ctx.moveTo(x, sy(0)); ctx.lineTo(x, sy(0) + (major ? 10 : 5)); ctx.stroke();
      if (major) ctx.fillText((k / 10).toFixed(1) + " m", x, sy(0) + 24);
    }
  }

  function drawRobot(m, fr, faint) {
    const pts = sample(m, "points", fr), body = sample(m, "body", fr);
    const pt = (leg, name) => {
      const k = 2 * (leg * NP + P[name]);
      return [sx(pts[k]), sy(pts[k + 1])];
    };
    ctx.globalAlpha = faint ? 0.3 : 1;
    // Body first, so the legs and feet stay visible over it: a box above the hips' bar, its
    // reference point (x_b, y_b) at the bar's centre.
    const bx = sx(body[0]), by = sy(body[1]);
    ctx.fillStyle = faint ? "#aaa" : "#9a9a9a";
    ctx.fillRect(bx - 0.1 * SCALE, by - 0.07 * SCALE, 0.2 * SCALE, 0.075 * SCALE);
    ctx.strokeStyle = faint ? "#888" : "#333"; ctx.lineWidth = 1; ctx.setLineDash([]);
    ctx.strokeRect(bx - 0.1 * SCALE, by - 0.07 * SCALE, 0.2 * SCALE, 0.075 * SCALE);
    const feet = {};
    // Leg B behind leg A; B dashed as in the plots.
    for (const leg of [1, 0]) {
      const name = leg === 0 ? "A" : "B";
      ctx.setLineDash(leg === 1 ? [8, 4] : []);
      const seg = (a, b, colour, width) => {
        ctx.strokeStyle = faint ? "#777" : colour; ctx.lineWidth = width;
        const p = pt(leg, a), q = pt(leg, b);
        ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
      };
      seg("hip_left", "knee_left", LINKS.UL, 5);
      seg("knee_left", "ankle_left", LINKS.LL, 4);
      seg("hip_right", "knee_right", LINKS.UR, 5);
      seg("knee_right", "ankle_right", LINKS.LR, 4);
      seg("ankle_right", "foot", "#222", 3);  // the sole, sliding by the deflection
      ctx.setLineDash([]);
      const f = pt(leg, "foot");
      feet[name] = f;
      // The foot's marker: its own colour, drawn nowhere else at full opacity.
      ctx.fillStyle = faint ? "#999" : FEET[name];
      ctx.beginPath();
      if (name === "A") ctx.arc(f[0], f[1], 7, 0, 2 * Math.PI);
      else ctx.rect(f[0] - 6, f[1] - 6, 12, 12);
      ctx.fill();
      if (m.grf && !faint) {
        const g = sample(m, "grf", fr), gx = g[2 * leg], gy = g[2 * leg + 1];
        if (Math.hypot(gx, gy) > 1) arrow(f[0], f[1], gx * D.grf_scale * SCALE,
                                          -gy * D.grf_scale * SCALE, FEET[name]);
      }
    }
    // The hips (the motors' axes).
    ctx.fillStyle = faint ? "#888" : "#222";
    for (const h of ["hip_left", "hip_right"]) {
      const p = pt(0, h);
      ctx.beginPath(); ctx.arc(p[0], p[1], 4, 0, 2 * Math.PI); ctx.fill();
    }
    ctx.globalAlpha = 1;
    return { feet: feet, body: [bx, by] };
  }

  function arrow(x, y, dx, dy, colour) {
    ctx.save();
    ctx.globalAlpha = 0.75; ctx.strokeStyle = colour; ctx.fillStyle = colour; ctx.lineWidth = 3;
    const len = Math.hypot(dx, dy), ux = dx / len, uy = dy / len, h = Math.min(12, len / 2);
    // The shaft stops at the head, so that no pixel is painted twice at 75 %.
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + dx - h * ux, y + dy - h * uy); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(x + dx, y + dy);
    ctx.lineTo(x + dx - h * ux - 0.5 * h * uy, y + dy - h * uy + 0.5 * h * ux);
    ctx.lineTo(x + dx - h * ux + 0.5 * h * uy, y + dy - h * uy - 0.5 * h * ux);
    ctx.closePath(); ctx.fill();
    ctx.restore();
  }

  function drawOverlay(t, fr) {
    ctx.fillStyle = "#222"; ctx.font = "14px sans-serif"; ctx.textAlign = "left";
    let phase = "";
    for (const p of D.phases) if (t >= p[1] - 1e-12 && t <= p[2] + 1e-12) phase = p[0];
    ctx.fillText(D.title + "   t = " + t.toFixed(3) + " s" + (phase ? "   (" + phase + ")" : ""),
                 10, 20);
    ctx.font = "12px sans-serif";
    ctx.fillText((ghost ? "solid: simulation, faint: plan" : "plan") +
                 ";  leg A solid, leg B dashed;  foot A \u25cf, foot B \u25a0;  links UL, LL, UR, LR:",
                 10, 38);
    ["UL", "LL", "UR", "LR"].forEach((name, k) => {
      ctx.fillStyle = LINKS[name];
      ctx.fillRect(10 + k * 34, 46, 26, 6);
    });
    ctx.fillStyle = "#222";
    // The boom seen from the side: a dial of its pitch, and its yaw as text.
    const boom = sample(solid, "boom", fr);
    const cx = W - 80, cy = 60, r = 34;
    ctx.strokeStyle = "#888"; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.arc(cx, cy, r, 0, 2 * Math.PI); ctx.stroke();
    const a = boom[0] * Math.PI / 180;
    ctx.strokeStyle = "#222"; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(cx - r * Math.cos(a), cy + r * Math.sin(a));
    ctx.lineTo(cx + r * Math.cos(a), cy - r * Math.sin(a)); ctx.stroke();
    ctx.fillStyle = "#222"; ctx.textAlign = "center";
    ctx.fillText("boom pitch " + boom[0].toFixed(1) + "\u00b0", cx, cy + r + 16);
    ctx.fillText("yaw " + boom[1].toFixed(1) + "\u00b0 (" + (boom[1] / 360).toFixed(2) + " turns)",
                 cx, cy + r + 30);
    // The GRF arrows' scale.
    if (solid.grf) {
      const len = 200 * D.grf_scale * SCALE;
      ctx.textAlign = "left";
      arrow(10, H - 14, len, 0, "#444");
      ctx.fillStyle = "#222";
      ctx.fillText("GRF 200 N", 18 + len, H - 10);
    }
  }

  // The small plot of Y_b and X_b' with the time cursor.
  const PL = 60, PR = 60, PT = 10, PB = 26;
  function range(arrays) {
    let lo = Infinity, hi = -Infinity;
    for (const a of arrays) for (const v of a) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (hi - lo < 0.02) { const c = 0.5 * (hi + lo); lo = c - 0.01; hi = c + 0.01; }
    const pad = 0.08 * (hi - lo);
    return [lo - pad, hi + pad];
  }
  const yRange = range(motions.map((m) => m.plot.y_b));
  const vRange = range(motions.map((m) => m.plot.dx_b));
  const px = (t) => PL + (plot.width - PL - PR) * (t - D.t0) / Math.max(D.t1 - D.t0, 1e-9);
  const py = (v, r) => PT + (plot.height - PT - PB) * (1 - (v - r[0]) / (r[1] - r[0]));
  function drawPlot(t) {
    pctx.clearRect(0, 0, plot.width, plot.height);
    pctx.fillStyle = "#fff"; pctx.fillRect(0, 0, plot.width, plot.height);
    for (const p of D.phases) if (p[0] !== "steady") {
      pctx.fillStyle = p[0] === "acceleration" ? "#E8E8E8" : "#C8C8C8";
      pctx.fillRect(px(p[1]), PT, px(p[2]) - px(p[1]), plot.height - PT - PB);
    }
    const series = (m, key, r, colour, dash, width) => {
      pctx.strokeStyle = colour; pctx.setLineDash(dash); pctx.lineWidth = width;
      pctx.beginPath();
      m.plot.t.forEach((tt, k) => {
        const x = px(tt), y = py(m.plot[key][k], r);
        if (k === 0) pctx.moveTo(x, y); else pctx.lineTo(x, y);
      });
      pctx.stroke(); pctx.setLineDash([]);
    };
    for (const m of motions) {
      const sim = ghost && m === solid;
      series(m, "y_b", yRange, "#666", sim ? [2, 3] : [7, 3, 2, 3], sim ? 1 : 1.6);
      series(m, "dx_b", vRange, "#000", sim ? [2, 3] : [], sim ? 1 : 1.6);
    }
    pctx.fillStyle = "#222"; pctx.font = "11px sans-serif";
    pctx.textAlign = "right";
    pctx.fillText(yRange[1].toFixed(2), PL - 4, PT + 8);
    pctx.fillText(yRange[0].toFixed(2), PL - 4, plot.height - PB);
    pctx.fillText("Y_b [m] (dash-dot)", PL + 120, plot.height - 8);
    pctx.textAlign = "left";
    pctx.fillText(vRange[1].toFixed(2), plot.width - PR + 4, PT + 8);
    pctx.fillText(vRange[0].toFixed(2), plot.width - PR + 4, plot.height - PB);
    pctx.fillText("X_b' [m/s] (solid)", plot.width - PR - 130, plot.height - 8);
    pctx.textAlign = "center";
    pctx.fillText("t [s]", plot.width / 2, plot.height - 8);
    pctx.strokeStyle = "#c00000"; pctx.lineWidth = 2;
    pctx.beginPath(); pctx.moveTo(px(t), PT); pctx.lineTo(px(t), plot.height - PB); pctx.stroke();
  }

  let time = D.t0, playing = false, speed = 1, last = null;
  function draw() {
    const fr = frameAt(time);
    camera = sample(solid, "body", fr)[0];
    ctx.clearRect(0, 0, W, H);
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
    drawGround();
    if (ghost) drawRobot(ghost, fr, true);
    const drawn = drawRobot(solid, fr, false);
    drawOverlay(time, fr);
    drawPlot(time);
    scrub.value = time;
    document.getElementById("time").textContent = "t = " + time.toFixed(3) + " s";
    const rect = view.getBoundingClientRect();
    status.ready = true;
    status.t = time;
    status.frame = fr.i;
    status.solid = solid.label;
    status.ghost = ghost ? ghost.label : null;
    status.canvas = { left: rect.left + view.clientLeft, top: rect.top + view.clientTop,
                      width: W, height: H };
    status.view = { scale: SCALE, camera: camera, centre_px: W / 2, ground_px: GROUND };
    status.feet = drawn.feet;   // canvas pixels of the solid motion's foot points
    status.body = drawn.body;
    status.playing = playing;
    status.speed = speed;
    writeStatus();
  }
  function setTime(t) {
    const v = Number(t);
    if (!Number.isFinite(v)) return;  // e.g. ?t=abc: keep the current time
    time = Math.min(Math.max(v, D.t0), D.t1);
    draw();
  }
  // Advances the motion by `ms` of wall-clock time at the playback speed, looping at the end.
  function step(ms) {
    time += speed * ms / 1000;
    if (time > D.t1) time = D.t0 + ((time - D.t0) % Math.max(D.t1 - D.t0, 1e-9));
    draw();
  }
  function tick(now) {
    if (!playing) return;
    if (last !== null) step(now - last);
    else draw();
    last = now;
    requestAnimationFrame(tick);
  }
  function play(on) {
    playing = on; last = null;
    playButton.textContent = on ? "Pause" : "Play";
    if (on) requestAnimationFrame(tick); else draw();
  }
  function setSpeed(v) {
    speed = Math.min(Math.max(Number(v), 0.1), 2);
    speedInput.value = speed;
    document.getElementById("speed-value").textContent = speed.toFixed(1) + "x";
  }
  playButton.addEventListener("click", () => play(!playing));
  scrub.addEventListener("input", () => { if (playing) play(false); setTime(scrub.value); });
  speedInput.addEventListener("input", () => { setSpeed(speedInput.value); draw(); });
  plot.addEventListener("click", (e) => {
    const r = plot.getBoundingClientRect();
    const f = (e.clientX - r.left - PL) / (plot.width - PL - PR);
    setTime(D.t0 + f * (D.t1 - D.t0));
  });
  // Keys: space plays or pauses, the arrows step by one data frame.
  document.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLInputElement && e.key !== " ") return;
    if (e.key === " ") { e.preventDefault(); play(!playing); }
    else if (e.key === "ArrowRight") { play(false); setTime(time + D.dt); }
    else if (e.key === "ArrowLeft") { play(false); setTime(time - D.dt); }
  });
  window.baleka = { setTime: setTime, play: play, setSpeed: setSpeed, step: step,
                    state: () => status };

  const q = new URLSearchParams(window.location.search);
  if (q.has("speed")) setSpeed(q.get("speed"));
  if (q.has("t")) setTime(q.get("t"));
  else draw();
  if (q.has("scrub")) {  // as a user drags the slider: the input event draws the frame
    const f = Number(q.get("scrub"));
    scrub.value = D.t0 + f * (D.t1 - D.t0);
    scrub.dispatchEvent(new Event("input"));
  }
  if (q.has("step")) step(Number(q.get("step")));  // as playing for that many ms would
  if (q.get("play") === "1") play(true);
})();
