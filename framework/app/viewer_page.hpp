#pragma once
// The page of flight.html (viewer.hpp): style, markup and script inline, drawn on canvases, no
// library and no network address. @VIEWER_JSON@ and @METRICS_JSON@ are replaced by the flight's
// viewer.json and metrics.json. The script sets document.body's data-status to "ok" once it has
// drawn, or to "error: ..." on any script error (the browser tests read it); "#t=SECONDS" in the
// address opens the flight at that time.

namespace e2coop::cli {

inline const char* const kViewerPage = R"VIEWERPAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>E2Coop flight</title>
<style>
  body { font: 13px/1.4 sans-serif; margin: 0; color: #222; background: #fafafa; }
  header { padding: 6px 12px; background: #263238; color: #eceff1; }
  header b { font-size: 15px; }
  #main { display: flex; flex-wrap: wrap; gap: 8px; padding: 8px; align-items: flex-start; }
  #scene { background: #fff; border: 1px solid #ccc; cursor: crosshair; }
  #side { display: flex; flex-direction: column; gap: 8px; }
  canvas.chart { background: #fff; border: 1px solid #ccc; }
  #controls { padding: 4px 12px; display: flex; gap: 10px; align-items: center; }
  #slider { flex: 1; }
  #tip { position: absolute; pointer-events: none; background: rgba(255,255,255,0.95);
         border: 1px solid #888; padding: 4px 6px; display: none; font-size: 12px; }
  table { border-collapse: collapse; margin: 8px 12px; font-size: 12px; }
  td, th { border: 1px solid #ddd; padding: 2px 6px; text-align: left; }
  .legend span { display: inline-block; margin-right: 12px; }
  .sw { display: inline-block; width: 12px; height: 12px; vertical-align: middle; margin-right: 3px; }
</style>
</head>
<body data-status="loading">
<header><b id="title">E2Coop flight</b> <span id="subtitle"></span></header>
<div id="controls">
  <button id="play">Play</button>
  <label>speed <select id="speed"><option>0.5</option><option selected>1</option><option>2</option>
  <option>5</option><option>10</option><option>20</option></select>x</label>
  <input id="slider" type="range" min="0" max="0" step="1" value="0">
  <span id="clock">t = 0 s</span>
</div>
<div class="legend" style="padding: 0 12px">
  <span><i class="sw" style="background:#1f77b4"></i>member, nominal</span>
  <span><i class="sw" style="background:#ff7f0e"></i>member, avoiding</span>
  <span><i class="sw" style="background:#d62728"></i>obstacle (dashed: D_obs)</span>
  <span><i class="sw" style="background:#7f7f7f"></i>building</span>
  <span><i class="sw" style="background:#17becf"></i>field contours (E2Coop)</span>
  <span><i class="sw" style="background:#9467bd"></i>virtual leader</span>
  <span><i class="sw" style="background:#2ca02c"></i>destination</span>
  <span><i class="sw" style="background:#000"></i>collision / violation</span>
</div>
<div id="main">
  <canvas id="scene" width="760" height="620"></canvas>
  <div id="side">
    <canvas id="energy" class="chart" width="460" height="200"></canvas>
    <canvas id="flight_energy" class="chart" width="460" height="200"></canvas>
    <canvas id="distance" class="chart" width="460" height="200"></canvas>
    <canvas id="altitude" class="chart" width="460" height="200" style="display:none"></canvas>
  </div>
</div>
<div id="tip"></div>
<div style="display:flex; flex-wrap: wrap; align-items: flex-start">
  <table id="scene_table"><tr><th colspan="2">Scenario and planner</th></tr></table>
  <table id="metrics_table"><tr><th colspan="2">Metrics</th></tr></table>
</div>
<script type="application/json" id="viewer-data">@VIEWER_JSON@</script>
<script type="application/json" id="metrics-data">@METRICS_JSON@</script>
<script>
"use strict";
window.onerror = function (message, source, line) {
  document.body.setAttribute("data-status", "error: " + message + " (line " + line + ")");
};
(function () {
  const D = JSON.parse(document.getElementById("viewer-data").textContent);
  const M = JSON.parse(document.getElementById("metrics-data").textContent);
  const S = D.scene, T = D.t, N = S.members, F = T.length;
  const COLORS = { nominal: "#1f77b4", avoiding: "#ff7f0e", obstacle: "#d62728", building: "#7f7f7f",
                   contour: "#17becf", leader: "#9467bd", goal: "#2ca02c", event: "#000000" };
  document.getElementById("title").textContent = S.name + " \u2014 " + S.planner;
  document.getElementById("subtitle").textContent = " (" + S.planner_type + ", " + N + " UAVs, " +
      (M.reached_goal ? "reached the destination" : "did not reach the destination") + " after " +
      T[F - 1] + " s)";

  // The scene's extent: every member position, the obstacles' and the destination.
  let x0 = S.destination[0], x1 = x0, y0 = S.destination[1], y1 = y0;
  function grow(x, y) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
  for (let f = 0; f < F; ++f) {
    const m = D.members[f];
    for (let i = 0; i < N; ++i) grow(m[5 * i], m[5 * i + 1]);
  }
  // Obstacles count toward the extent only while they are near the swarm's path.
  const near = Math.max(S.d_obs * 3, 60), sx0 = x0 - near, sx1 = x1 + near, sy0 = y0 - near, sy1 = y1 + near;
  for (let f = 0; f < F; ++f) {
    const o = D.obstacles[f];
    for (let j = 0; j < o.length / 2; ++j)
      if (o[2 * j] > sx0 && o[2 * j] < sx1 && o[2 * j + 1] > sy0 && o[2 * j + 1] < sy1)
        grow(o[2 * j], o[2 * j + 1]);
  }
  for (const b of S.static) grow(b.center[0], b.center[1]);
  const pad = 0.06 * Math.max(x1 - x0, y1 - y0, 20);
  x0 -= pad; x1 += pad; y0 -= pad; y1 += pad;
  const scene = document.getElementById("scene"), g = scene.getContext("2d");
  const W = scene.width, H = scene.height;
  const scale = Math.min(W / (x1 - x0), H / (y1 - y0));
  const ox = (W - scale * (x1 - x0)) / 2, oy = (H - scale * (y1 - y0)) / 2;
  function px(x) { return ox + (x - x0) * scale; }
  function py(y) { return H - oy - (y - y0) * scale; }

  function nearestContour(t) {
    let best = -1;
    for (let k = 0; k < D.contours.length; ++k) if (D.contours[k].t <= t + 1e-9) best = k;
    return best;
  }

  function drawScene(f) {
    const t = T[f];
    g.clearRect(0, 0, W, H);
    g.fillStyle = "#ffffff"; g.fillRect(0, 0, W, H);
    // Field contours of the snapshot at or before t.
    const k = nearestContour(t);
    if (k >= 0) {
      const c = D.contours[k];
      g.strokeStyle = COLORS.contour; g.lineWidth = 1.5;
      for (const level of c.levels) {
        const s = level.segments;
        g.beginPath();
        for (let i = 0; i + 3 < s.length; i += 4) { g.moveTo(px(s[i]), py(s[i + 1])); g.lineTo(px(s[i + 2]), py(s[i + 3])); }
        g.stroke();
      }
      g.fillStyle = COLORS.leader;
      const lx = px(c.leader[0]), ly = py(c.leader[1]);
      g.beginPath(); g.moveTo(lx, ly - 7); g.lineTo(lx + 7, ly); g.lineTo(lx, ly + 7); g.lineTo(lx - 7, ly); g.closePath(); g.fill();
    }
    // Buildings.
    g.fillStyle = COLORS.building;
    for (const b of S.static) {
      if (b.shape === "box") {
        const c = Math.cos(b.yaw), s = Math.sin(b.yaw), hx = b.size[0] / 2, hy = b.size[1] / 2;
        g.beginPath();
        [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]].forEach(function (p, i) {
          const x = b.center[0] + c * p[0] - s * p[1], y = b.center[1] + s * p[0] + c * p[1];
          if (i === 0) g.moveTo(px(x), py(y)); else g.lineTo(px(x), py(y));
        });
        g.closePath(); g.fill();
      } else {
        g.beginPath(); g.arc(px(b.center[0]), py(b.center[1]), Math.max(2, b.radius * scale), 0, 2 * Math.PI); g.fill();
      }
    }
    // Destination.
    g.strokeStyle = COLORS.goal; g.lineWidth = 3;
    const gx = px(S.destination[0]), gy = py(S.destination[1]);
    g.beginPath(); g.moveTo(gx - 8, gy - 8); g.lineTo(gx + 8, gy + 8); g.moveTo(gx - 8, gy + 8); g.lineTo(gx + 8, gy - 8); g.stroke();
    // Trajectories so far.
    g.lineWidth = 3;
    for (let i = 0; i < N; ++i) {
      g.strokeStyle = COLORS.nominal;
      g.beginPath();
      for (let q = 0; q <= f; ++q) {
        const m = D.members[q];
        if (q === 0) g.moveTo(px(m[5 * i]), py(m[5 * i + 1])); else g.lineTo(px(m[5 * i]), py(m[5 * i + 1]));
      }
      g.stroke();
    }
    // Obstacles now: bodies and D_obs rings.
    const o = D.obstacles[f];
    for (let j = 0; j < o.length / 2; ++j) {
      const r = (S.obstacles[j] ? S.obstacles[j].radius : 0.5);
      g.fillStyle = COLORS.obstacle;
      g.beginPath(); g.arc(px(o[2 * j]), py(o[2 * j + 1]), Math.max(6, r * scale), 0, 2 * Math.PI); g.fill();
      g.strokeStyle = COLORS.obstacle; g.lineWidth = 1; g.setLineDash([5, 4]);
      g.beginPath(); g.arc(px(o[2 * j]), py(o[2 * j + 1]), (r + S.d_obs) * scale, 0, 2 * Math.PI); g.stroke();
      g.setLineDash([]);
    }
    // Members now, coloured by mode, with their heading.
    const m = D.members[f];
    for (let i = 0; i < N; ++i) {
      const x = px(m[5 * i]), y = py(m[5 * i + 1]), h = m[5 * i + 2];
      g.fillStyle = m[5 * i + 4] ? COLORS.avoiding : COLORS.nominal;
      g.beginPath(); g.arc(x, y, 6, 0, 2 * Math.PI); g.fill();
      g.strokeStyle = "#000"; g.lineWidth = 1.5;
      g.beginPath(); g.moveTo(x, y); g.lineTo(x + 12 * Math.cos(h), y - 12 * Math.sin(h)); g.stroke();
    }
    // Collisions and violations up to now.
    for (const e of D.events) {
      if (e.t > t + 1e-9) continue;
      const x = px(e.x), y = py(e.y);
      g.strokeStyle = COLORS.event; g.lineWidth = e.kind.indexOf("collision") >= 0 ? 3 : 1.5;
      g.beginPath(); g.moveTo(x - 5, y - 5); g.lineTo(x + 5, y + 5); g.moveTo(x - 5, y + 5); g.lineTo(x + 5, y - 5); g.stroke();
    }
    // Scale bar.
    const bar = Math.pow(10, Math.floor(Math.log10((x1 - x0) / 5)));
    g.strokeStyle = "#000"; g.lineWidth = 2;
    g.beginPath(); g.moveTo(12, H - 12); g.lineTo(12 + bar * scale, H - 12); g.stroke();
    g.fillStyle = "#000"; g.fillText(bar + " m", 14, H - 16);
  }

  // A chart of series over time with a cursor at t.
  function chart(id, title, unit, lines, marks) {
    const c = document.getElementById(id), ctx = c.getContext("2d");
    const w = c.width, h = c.height, l = 52, r = 10, top = 22, bottom = 28;
    let lo = Infinity, hi = -Infinity;
    for (const s of lines) for (const v of s.values) if (v !== null && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    for (const m of marks) { lo = Math.min(lo, m.value); hi = Math.max(hi, m.value); }
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) hi = lo + 1;
    const tmax = Math.max(T[F - 1], 1e-9);
    function X(t) { return l + (w - l - r) * t / tmax; }
    function Y(v) { return h - bottom - (h - top - bottom) * (v - lo) / (hi - lo); }
    return function (f) {
      ctx.clearRect(0, 0, w, h);
      ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, w, h);
      ctx.fillStyle = "#000"; ctx.font = "12px sans-serif";
      ctx.fillText(title + " (" + unit + ")", l, 14);
      ctx.strokeStyle = "#888"; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(l, top); ctx.lineTo(l, h - bottom); ctx.lineTo(w - r, h - bottom); ctx.stroke();
      ctx.fillText(lo.toPrecision(3), 2, h - bottom); ctx.fillText(hi.toPrecision(3), 2, top + 8);
      ctx.fillText("0 s", l, h - 10); ctx.fillText(tmax + " s", w - r - 40, h - 10);
      for (const m of marks) {
        ctx.strokeStyle = m.color; ctx.setLineDash([4, 3]);
        ctx.beginPath(); ctx.moveTo(l, Y(m.value)); ctx.lineTo(w - r, Y(m.value)); ctx.stroke();
        ctx.setLineDash([]); ctx.fillStyle = m.color; ctx.fillText(m.label, w - r - 60, Y(m.value) - 3);
      }
      for (const s of lines) {
        ctx.strokeStyle = s.color; ctx.lineWidth = s.width;
        ctx.beginPath();
        let started = false;
        for (let q = 0; q < F; ++q) {
          const v = s.values[q];
          if (v === null || !isFinite(v)) { started = false; continue; }
          if (!started) { ctx.moveTo(X(T[q]), Y(v)); started = true; } else ctx.lineTo(X(T[q]), Y(v));
        }
        ctx.stroke();
      }
      ctx.strokeStyle = "#000"; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(X(T[f]), top); ctx.lineTo(X(T[f]), h - bottom); ctx.stroke();
      let y = top + 12;
      for (const s of lines) {
        if (!s.label) continue;
        const v = s.values[f];
        ctx.fillStyle = s.color;
        ctx.fillText(s.label + ": " + (v === null ? "-" : Number(v).toPrecision(4)), l + 8, y);
        y += 14;
      }
    };
  }
  const total = function (key) { return D[key].map(function (row) { return row.reduce(function (a, b) { return a + b; }, 0); }); };
  const energyLines = [];
  for (let i = 0; i < N && N <= 40; ++i)
    energyLines.push({ values: D.turning.map(function (row) { return row[i]; }), color: "rgba(31,119,180,0.35)", width: 1 });
  energyLines.push({ values: total("turning"), color: "#1f77b4", width: 2.5, label: "turning energy, total" });
  const drawEnergy = chart("energy", "Turning energy so far: per member and total", "J", energyLines, []);
  const flightLines = [];
  for (let i = 0; i < N && N <= 40; ++i)
    flightLines.push({ values: D.flight.map(function (row) { return row[i] / 1000; }), color: "rgba(140,86,75,0.35)", width: 1 });
  flightLines.push({ values: total("flight").map(function (v) { return v / 1000; }), color: "#8c564b", width: 2.5,
                     label: "flight energy, total" });
  const drawFlight = chart("flight_energy", "Flight energy so far: per member and total", "kJ", flightLines, []);
  const drawDistance = chart("distance", "Closest distances at the steps (the metrics are continuous)", "m", [
    { values: D.closest_obstacle, color: COLORS.obstacle, width: 2, label: "to an obstacle" },
    { values: D.closest_member, color: COLORS.nominal, width: 2, label: "between members" }],
    [{ value: S.d_obs, color: COLORS.obstacle, label: "D_obs" }, { value: S.d_v2v, color: COLORS.nominal, label: "D_v2v" }]);

  // 3-D: the altitude profile (members, obstacles, the band) under the top view's charts.
  let drawAltitude = null;
  if (S.three_d && D.altitudes) {
    const altitudeLines = [];
    for (let i = 0; i < N && N <= 40; ++i)
      altitudeLines.push({ values: D.altitudes.map(function (row) { return row[i]; }), color: "rgba(44,160,44,0.6)", width: 1.2 });
    for (let j = 0; j < S.obstacles.length && j < 40; ++j)
      altitudeLines.push({ values: D.obstacle_altitudes.map(function (row) { return row[j]; }), color: COLORS.obstacle, width: 2,
                           label: j === 0 ? "obstacle 0" : undefined });
    const mean = D.altitudes.map(function (row) { return row.reduce(function (a, b) { return a + b; }, 0) / Math.max(row.length, 1); });
    altitudeLines.push({ values: mean, color: "#2ca02c", width: 2.5, label: "members, mean" });
    const marks = [{ value: S.floor, color: "#888", label: "floor" }];
    if (S.ceiling !== null) marks.push({ value: S.ceiling, color: "#888", label: "ceiling" });
    document.getElementById("altitude").style.display = "";
    drawAltitude = chart("altitude", "Altitude: members (green), obstacles (red)", "m", altitudeLines, marks);
  }

  // Tables.
  function rows(id, entries) {
    const table = document.getElementById(id);
    for (const e of entries) {
      const tr = document.createElement("tr");
      const a = document.createElement("td"), b = document.createElement("td");
      a.textContent = e[0]; b.textContent = e[1];
      tr.appendChild(a); tr.appendChild(b); table.appendChild(tr);
    }
  }
  rows("scene_table", [["scenario", S.name], ["planner", S.planner + " (" + S.planner_type + ")"],
    ["members", N], ["cruise speed", S.cruise_speed + " m/s"], ["time step", S.time_step + " s"],
    ["D_obs", S.d_obs + " m"], ["D_v2v", S.d_v2v + " m"], ["obstacles", S.obstacles.length],
    ["buildings", S.static.length]].concat(Object.keys(S.params).map(function (k) { return ["planner." + k, S.params[k]]; })));
  rows("metrics_table", Object.keys(M).filter(function (k) { return typeof M[k] !== "object" || M[k] === null; })
    .map(function (k) { return [k, M[k] === null ? "-" : (typeof M[k] === "number" ? Number(M[k].toPrecision(6)) : String(M[k]))]; }));

  // Time: slider, play/pause, speed, "#t=" in the address.
  const slider = document.getElementById("slider"), clock = document.getElementById("clock");
  slider.max = String(F - 1);
  let frame = 0, playing = false, last = 0;
  function show(f) {
    frame = Math.max(0, Math.min(F - 1, f));
    slider.value = String(frame);
    clock.textContent = "t = " + T[frame].toFixed(1) + " s";
    drawScene(frame); drawEnergy(frame); drawFlight(frame); drawDistance(frame);
    if (drawAltitude) drawAltitude(frame);
  }
  function frameAt(t) { let f = 0; while (f + 1 < F && T[f + 1] <= t + 1e-9) ++f; return f; }
  slider.addEventListener("input", function () { show(Number(slider.value)); });
  const play = document.getElementById("play");
  play.addEventListener("click", function () {
    playing = !playing; play.textContent = playing ? "Pause" : "Play";
    if (playing && frame >= F - 1) show(0);
    last = performance.now(); if (playing) requestAnimationFrame(tick);
  });
  function tick(now) {
    if (!playing) return;
    const speed = Number(document.getElementById("speed").value);
    const t = T[frame] + speed * (now - last) / 1000;
    last = now;
    const f = frameAt(t);
    show(f > frame ? f : Math.min(F - 1, frame + (t > T[frame] ? 0 : 0)));
    if (frame >= F - 1) { playing = false; play.textContent = "Play"; return; }
    requestAnimationFrame(tick);
  }
  // Hover: the member under the pointer.
  const tip = document.getElementById("tip");
  scene.addEventListener("mousemove", function (ev) {
    const r = scene.getBoundingClientRect(), x = ev.clientX - r.left, y = ev.clientY - r.top;
    const m = D.members[frame];
    let best = -1, bd = 10;
    for (let i = 0; i < N; ++i) {
      const d = Math.hypot(px(m[5 * i]) - x, py(m[5 * i + 1]) - y);
      if (d < bd) { bd = d; best = i; }
    }
    if (best < 0) { tip.style.display = "none"; return; }
    tip.style.display = "block";
    tip.style.left = (ev.pageX + 12) + "px"; tip.style.top = (ev.pageY + 12) + "px";
    tip.textContent = "UAV " + best + ": (" + m[5 * best].toFixed(1) + ", " + m[5 * best + 1].toFixed(1) + ") m, heading " +
      (m[5 * best + 2] * 180 / Math.PI).toFixed(0) + " deg, " + m[5 * best + 3].toFixed(1) + " m/s, " +
      (m[5 * best + 4] ? "avoiding" : "nominal") + ", turning " + D.turning[frame][best].toFixed(1) + " J, flight " +
      (D.flight[frame][best] / 1000).toFixed(2) + " kJ";
  });
  scene.addEventListener("mouseleave", function () { tip.style.display = "none"; });
  const hash = /#t=([0-9.]+)/.exec(window.location.hash);
  show(hash ? frameAt(Number(hash[1])) : 0);
  // Where the scene is on the page, for the browser tests' pixel checks.
  const box = scene.getBoundingClientRect();
  document.body.setAttribute("data-scene", [box.left, box.top, box.width, box.height].map(Math.round).join(","));
  document.body.setAttribute("data-status", "ok");
})();
</script>
</body>
</html>
)VIEWERPAGE";

}  // namespace e2coop::cli

namespace e2coop::cli {

/// The page of a bench's report.html (viewer.hpp, benchReportHtml): @TITLE@ and @SUMMARY_CSV@
/// (the bench's summary.csv) are replaced. Per metric a plot against the first swept value, one
/// line per planner (and per value of any other swept key) with its runs' min-max band; the
/// turning and avoidance energy savings of E2Coop against each other planner per point. The
/// body's data-status is "ok" once drawn (or "error: ...").
inline const char* const kReportPage = R"REPORTPAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>E2Coop bench report</title>
<style>
  body { font: 13px/1.4 sans-serif; margin: 0; color: #222; background: #fafafa; }
  header { padding: 6px 12px; background: #263238; color: #eceff1; }
  #plots { display: flex; flex-wrap: wrap; gap: 8px; padding: 8px; align-items: flex-start; }
  canvas { background: #fff; border: 1px solid #ccc; }
  table { border-collapse: collapse; margin: 8px 12px; font-size: 12px; }
  td, th { border: 1px solid #ddd; padding: 2px 6px; text-align: right; }
</style>
</head>
<body data-status="loading">
<header><b>@TITLE@</b> <span id="subtitle"></span></header>
<div id="plots"></div>
<h3 style="margin: 4px 12px">Savings of E2Coop (mean over the runs of each point)</h3>
<table id="savings"></table>
<div id="tip" style="position:absolute; pointer-events:none; background:rgba(255,255,255,0.95); border:1px solid #888; padding:4px 6px; display:none; font-size:12px"></div>
<h3 style="margin: 4px 12px">A flight of each point (run 0, as the bench flew it)</h3>
<table id="views"></table>
<script type="text/csv" id="summary">@SUMMARY_CSV@</script>
<script type="application/json" id="flights">@FLIGHTS_JSON@</script>
<script>
"use strict";
window.onerror = function (message, source, line) {
  document.body.setAttribute("data-status", "error: " + message + " (line " + line + ")");
};
(function () {
  const lines = document.getElementById("summary").textContent.trim().split("\n");
  const head = lines[0].split(",");
  const rows = lines.slice(1).map(function (l) {
    const v = l.split(","), o = {};
    head.forEach(function (h, i) { o[h] = (h === "planner") ? v[i] : (v[i] === "" ? NaN : Number(v[i])); });
    return o;
  });
  const p0 = head.indexOf("point"), pl = head.indexOf("planner");
  const keys = head.slice(p0 + 1, pl);  // the swept keys
  const xkey = keys[0];
  const others = keys.slice(1);
  document.getElementById("subtitle").textContent = " (" + rows.length + " rows; swept: " + keys.join(", ") + ")";
  const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"];
  function seriesName(r) { return r.planner + others.map(function (k) { return " " + k + "=" + r[k]; }).join(""); }
  const names = [];
  rows.forEach(function (r) { const n = seriesName(r); if (names.indexOf(n) < 0) names.push(n); });
  const metrics = [["turning_energy", "turning energy (J)"], ["avoidance_energy", "avoidance energy (J)"],
    ["flight_energy", "flight energy (J)"], ["min_obstacle_distance", "closest to an obstacle (m)"],
    ["min_uav_distance", "closest between members (m)"], ["time", "planning time per run (s)"],
    ["reached_goal", "reached the goal (share)"], ["obstacle_violations", "obstacle violation steps"]];
  const plots = document.getElementById("plots");
  let drawn = 0;
  for (const m of metrics) {
    if (head.indexOf(m[0] + "_mean") < 0) continue;
    const c = document.createElement("canvas");
    c.width = 420; c.height = 300; c.setAttribute("data-metric", m[0]);
    plots.appendChild(c);
    const g = c.getContext("2d"), w = c.width, h = c.height, l = 60, r = 10, top = 24, bottom = 34;
    const marks = [];  // the plotted means, for the hover
    c.addEventListener("mousemove", function (ev) {
      const box = c.getBoundingClientRect(), x = ev.clientX - box.left, y = ev.clientY - box.top;
      let best = null, bd = 12;
      marks.forEach(function (mk) { const d = Math.hypot(mk.x - x, mk.y - y); if (d < bd) { bd = d; best = mk; } });
      const tip = document.getElementById("tip");
      if (!best) { tip.style.display = "none"; return; }
      tip.style.display = "block"; tip.style.left = (ev.pageX + 12) + "px"; tip.style.top = (ev.pageY + 12) + "px";
      tip.textContent = m[1] + " \u2014 " + best.text;
    });
    c.addEventListener("mouseleave", function () { document.getElementById("tip").style.display = "none"; });
    let xlo = Infinity, xhi = -Infinity, lo = Infinity, hi = -Infinity;
    rows.forEach(function (row) {
      xlo = Math.min(xlo, row[xkey]); xhi = Math.max(xhi, row[xkey]);
      [row[m[0] + "_min"], row[m[0] + "_max"], row[m[0] + "_mean"]].forEach(function (v) { if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } });
    });
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-12) { hi = lo + 1; }
    if (xhi - xlo < 1e-12) { xhi = xlo + 1; }
    const X = function (x) { return l + (w - l - r) * (x - xlo) / (xhi - xlo); };
    const Y = function (v) { return h - bottom - (h - top - bottom) * (v - lo) / (hi - lo); };
    g.fillStyle = "#000"; g.font = "12px sans-serif";
    g.fillText(m[1] + " against " + xkey, l, 14);
    g.strokeStyle = "#888"; g.beginPath(); g.moveTo(l, top); g.lineTo(l, h - bottom); g.lineTo(w - r, h - bottom); g.stroke();
    g.fillText(lo.toPrecision(3), 2, h - bottom); g.fillText(hi.toPrecision(3), 2, top + 8);
    g.fillText(String(xlo), l, h - 18); g.fillText(String(xhi), w - r - 30, h - 18);
    names.forEach(function (name, k) {
      const pts = rows.filter(function (row) { return seriesName(row) === name; }).sort(function (a, b) { return a[xkey] - b[xkey]; });
      const color = PALETTE[k % PALETTE.length];
      g.fillStyle = color + "33";
      g.beginPath();
      pts.forEach(function (p, i) { const y = Y(p[m[0] + "_max"]); if (i === 0) g.moveTo(X(p[xkey]), y); else g.lineTo(X(p[xkey]), y); });
      pts.slice().reverse().forEach(function (p) { g.lineTo(X(p[xkey]), Y(p[m[0] + "_min"])); });
      g.closePath(); g.fill();
      g.strokeStyle = color; g.lineWidth = 2.5;
      g.beginPath();
      pts.forEach(function (p, i) { const y = Y(p[m[0] + "_mean"]); if (i === 0) g.moveTo(X(p[xkey]), y); else g.lineTo(X(p[xkey]), y); });
      g.stroke();
      pts.forEach(function (p) {
        const y = Y(p[m[0] + "_mean"]);
        g.beginPath(); g.arc(X(p[xkey]), y, 2.5, 0, 2 * Math.PI); g.fillStyle = color; g.fill();
        marks.push({ x: X(p[xkey]), y: y, text: name + ", " + xkey + " = " + p[xkey] + ": mean " +
          Number(p[m[0] + "_mean"]).toPrecision(4) + " (min " + Number(p[m[0] + "_min"]).toPrecision(4) + ", max " +
          Number(p[m[0] + "_max"]).toPrecision(4) + ", " + p.runs + " runs)" });
      });
      g.fillStyle = color; g.fillText(name, l + 8, top + 14 + 14 * k);
    });
    ++drawn;
  }
  // Savings: E2Coop's mean against each other planner's at the same point.
  const table = document.getElementById("savings");
  const e2 = names.filter(function (n) { return n.indexOf("E2Coop") === 0; });
  function cell(tr, text, th) { const td = document.createElement(th ? "th" : "td"); td.textContent = text; tr.appendChild(td); }
  if (e2.length > 0) {
    const hr = document.createElement("tr");
    cell(hr, keys.join(", "), true); cell(hr, "against", true); cell(hr, "turning energy saving", true);
    cell(hr, "avoidance energy saving", true); table.appendChild(hr);
    const points = {};
    rows.forEach(function (row) { (points[row.point] = points[row.point] || []).push(row); });
    Object.keys(points).forEach(function (p) {
      const group = points[p], mine = group.filter(function (row) { return row.planner.indexOf("E2Coop") === 0; })[0];
      if (!mine) return;
      group.forEach(function (row) {
        if (row === mine) return;
        const tr = document.createElement("tr");
        cell(tr, keys.map(function (k) { return row[k]; }).join(", ")); cell(tr, row.planner);
        ["turning_energy_mean", "avoidance_energy_mean"].forEach(function (k) {
          const s = isFinite(mine[k]) && isFinite(row[k]) && row[k] !== 0 ? (100 * (1 - mine[k] / row[k])).toFixed(1) + " %" : "-";
          cell(tr, s);
        });
        table.appendChild(tr);
      });
    });
  }
  // Links to the views of run 0 of each point: flights/POINT_PLANNER/flight.html.
  const views = JSON.parse(document.getElementById("flights").textContent);
  const vt = document.getElementById("views");
  const byPoint = {};
  rows.forEach(function (row) { byPoint[row.point] = byPoint[row.point] || row; });
  const planners = [];
  rows.forEach(function (row) { if (planners.indexOf(row.planner) < 0) planners.push(row.planner); });
  const label = function (p) { return ("0000" + p).slice(-4); };
  const safe = function (n) { return n.replace(/[^A-Za-z0-9._-]/g, "_"); };
  let links = 0;
  if (views.length > 0) {
    const hr = document.createElement("tr");
    cell(hr, keys.join(", "), true);
    planners.forEach(function (p) { cell(hr, p, true); });
    vt.appendChild(hr);
    Object.keys(byPoint).forEach(function (p) {
      const tr = document.createElement("tr");
      cell(tr, keys.map(function (k) { return byPoint[p][k]; }).join(", "));
      planners.forEach(function (name) {
        const key = label(p) + "_" + safe(name), td = document.createElement("td");
        if (views.indexOf(key) >= 0) {
          const a = document.createElement("a");
          a.href = "flights/" + key + "/flight.html"; a.textContent = "view"; td.appendChild(a); ++links;
        } else {
          td.textContent = "-";
        }
        tr.appendChild(td);
      });
      vt.appendChild(tr);
    });
  }
  document.body.setAttribute("data-links", String(links));
  document.body.setAttribute("data-plots", String(drawn));
  document.body.setAttribute("data-status", drawn > 0 ? "ok" : "error: no metric to plot");
})();
</script>
</body>
</html>
)REPORTPAGE";

}  // namespace e2coop::cli
