// The run page's playground (an ES module): the track or rig on a canvas, the car driven by the
// learnt policy, and "keep learning" with the run-time learner, in front of the designer.
//
//     import { mount } from "./playground.js";
//     mount(document.getElementById("playground"), data);   // data: sim/runtime/playground.py
//
// Click the track (race) or a cell of the table to start there; play, pause, speed x1-x50;
// "keep learning" switches to the learner (episodes from the experiment's learning start);
// "reset" empties the table. With the page's address ending in #playground-test the panel
// learns from an empty table at full speed and writes what it reached into data-* attributes.
import { Session } from "./session.js";

const COLOURS = ["#3b6fb6", "#9bb8e0", "#dddddd", "#e8b07a", "#c8602a", "#7a4a9a"];
const STEP_MS = 50; // the animation's tick; x1 is one decision per 0.1 s

function el(root, selector) {
  return root.querySelector(selector);
}

function colour(a, n) {
  if (n === 3) return [COLOURS[0], COLOURS[2], COLOURS[4]][a];
  if (n === 4) return [COLOURS[0], COLOURS[1], COLOURS[3], COLOURS[4]][a];
  return COLOURS[a % COLOURS.length];
}

class View {
  constructor(canvas, session) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.session = session;
    if (session.data.task === "race") this.fitTrack();
  }

  fitTrack() {
    const t = this.session.model.track, w = t.width / 2;
    this.left = t.kerb(w);
    this.right = t.kerb(-w);
    const pts = this.left.concat(this.right);
    const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
    const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
    const pad = 20, W = this.canvas.width, H = this.canvas.height;
    this.scale = Math.min((W - 2 * pad) / (x1 - x0 || 1), (H - 2 * pad) / (y1 - y0 || 1));
    this.ox = pad - x0 * this.scale + (W - 2 * pad - (x1 - x0) * this.scale) / 2;
    this.oy = H - pad + y0 * this.scale - (H - 2 * pad - (y1 - y0) * this.scale) / 2;
  }

  px(x, y) { return [this.ox + x * this.scale, this.oy - y * this.scale]; }

  world(cx, cy) { return [(cx - this.ox) / this.scale, (this.oy - cy) / this.scale]; }

  line(points, style, width) {
    const c = this.ctx;
    c.beginPath();
    points.forEach((p, i) => { const [x, y] = this.px(p[0], p[1]); if (i) c.lineTo(x, y); else c.moveTo(x, y); });
    c.strokeStyle = style;
    c.lineWidth = width;
    c.stroke();
  }

  draw() {
    const c = this.ctx;
    c.fillStyle = "#f7f7f2";
    c.fillRect(0, 0, this.canvas.width, this.canvas.height);
    if (this.session.data.task === "race") this.drawRace();
    else this.drawCaravan();
  }

  drawRace() {
    const c = this.ctx, t = this.session.model.track;
    c.beginPath();
    this.left.concat(this.right.slice().reverse()).forEach((p, i) => {
      const [x, y] = this.px(p[0], p[1]);
      if (i) c.lineTo(x, y); else c.moveTo(x, y);
    });
    c.fillStyle = "#d9d9d4";
    c.fill();
    this.line(this.left, "#b03030", 2);
    this.line(this.right, "#303030", 2);
    const w = t.width / 2;
    this.line([t.position(0, w), t.position(0, -w)], "#2a8a2a", 3);
    this.line([t.position(t.length, w), t.position(t.length, -w)], "#111111", 4);
    const trail = this.session.trail;
    if (trail.length > 1) this.line(trail, "#3b6fb6", 1.5);
    const [x, y, h] = this.session.model.pose(), [cx, cy] = this.px(x, y);
    c.beginPath();
    c.arc(cx, cy, 5, 0, 2 * Math.PI);
    c.fillStyle = "#c8602a";
    c.fill();
    c.beginPath();
    c.moveTo(cx, cy);
    c.lineTo(cx + 14 * Math.cos(h), cy - 14 * Math.sin(h));
    c.strokeStyle = "#c8602a";
    c.lineWidth = 2;
    c.stroke();
  }

  drawCaravan() {
    const c = this.ctx, W = this.canvas.width, H = this.canvas.height, rig = this.session.data.model.rig;
    const [[ax, ay, th], [bx, by, van]] = this.session.model.poses();
    this.scale = 28;
    this.ox = W / 2 - bx * this.scale;
    this.oy = H / 2 + by * this.scale;
    c.strokeStyle = "#e4e4dc";
    c.lineWidth = 1;
    const g0 = Math.floor(bx - W / 2 / this.scale), g1 = Math.ceil(bx + W / 2 / this.scale);
    for (let g = g0; g <= g1; g++) { const [x] = this.px(g, 0); c.beginPath(); c.moveTo(x, 0); c.lineTo(x, H); c.stroke(); }
    const h0 = Math.floor(by - H / 2 / this.scale), h1 = Math.ceil(by + H / 2 / this.scale);
    for (let g = h0; g <= h1; g++) { const [, y] = this.px(0, g); c.beginPath(); c.moveTo(0, y); c.lineTo(W, y); c.stroke(); }
    const trail = this.session.trail.map((p) => p[0]);
    if (trail.length > 1) this.line(trail, "#3b6fb6", 1.5);
    this.box(ax, ay, th, -0.9, rig.wheelbase + 0.8, 1.8, "#c8602a");
    this.box(bx, by, van, -rig.caravan_length - 0.6, 0.0, 2.2, "#7a8a9a");
    this.line([[ax, ay], [bx, by]], "#333333", 3);
  }

  box(x, y, heading, back, front, width, fill) { // a rectangle along heading from back to front [m]
    const c = this.ctx, cs = Math.cos(heading), sn = Math.sin(heading), w = width / 2;
    const corners = [[back, -w], [front, -w], [front, w], [back, w]].map(([u, v]) => [x + u * cs - v * sn, y + u * sn + v * cs]);
    c.beginPath();
    corners.forEach((p, i) => { const [px, py] = this.px(p[0], p[1]); if (i) c.lineTo(px, py); else c.moveTo(px, py); });
    c.closePath();
    c.fillStyle = fill;
    c.globalAlpha = 0.75;
    c.fill();
    c.globalAlpha = 1;
  }
}

function buildTable(table, session, onPick) {
  const d = session.data, [rows, cols] = d.axes, A = d.labels.length;
  table.textContent = "";
  const head = table.createTHead().insertRow();
  const corner = document.createElement("th");
  corner.textContent = `${rows.name} \\ ${cols.name}`;
  head.appendChild(corner);
  cols.midpoints.forEach((m) => { const th = document.createElement("th"); th.textContent = String(Number(m.toFixed(3))); head.appendChild(th); });
  const body = table.createTBody();
  const cells = [];
  for (let i = rows.midpoints.length - 1; i >= 0; i--) {
    const tr = body.insertRow(), th = document.createElement("th");
    th.textContent = String(Number(rows.midpoints[i].toFixed(3)));
    tr.appendChild(th);
    for (let j = 0; j < cols.midpoints.length; j++) {
      const td = tr.insertCell();
      td.addEventListener("click", () => onPick(i, j));
      cells[i * cols.midpoints.length + j] = td;
    }
  }
  return () => {
    session.cells().forEach((cell, s) => {
      const td = cells[s];
      td.textContent = d.labels[cell.action];
      td.style.background = colour(cell.action, A);
      td.style.opacity = cell.visits ? "1" : "0.45";
      td.title = `${cell.visits} visits`;
    });
  };
}

/* Build the panel's behaviour inside root (a section holding the canvas, controls and table). */
export function mount(root, data) {
  const session = new Session(data);
  const dt = data.task === "race" ? data.model.car.dt : data.model.rig.dt; // [s] one decision
  const canvas = el(root, "canvas"), status = el(root, ".pg-status"), view = new View(canvas, session);
  const state = { running: false, speed: 1, carry: 0, validation: null, pause: 0 };
  const paint = buildTable(el(root, "table.pg-policy"), session, (i, j) => {
    const [r, c] = [data.axes[0].midpoints[i], data.axes[1].midpoints[j]];
    const start = data.task === "race" ? { s: data.starts[0].s, d: r, v: c } : { phi: r, psi: c };
    session.learning = false;
    session.learner.endEpisode();
    el(root, "[data-act=learn]").checked = false;
    session.begin(start);
    state.running = true;
    show();
  });

  function show() {
    const v = state.validation ? ` · validation ${state.validation.passed}/${state.validation.total} ${data.task === "race" ? "finish" : "hold"}` : "";
    const what = session.learning ? `learning (${data.rule})` : "driving the policy";
    status.textContent = `${what} · episodes learnt ${session.episodes} · ${data.task === "race" ? "finished" : "held"} ${session.successes}`
      + `${session.last ? " · last: " + session.last : ""}${v}`;
    root.dataset.episodes = String(session.episodes);
    root.dataset.moves = String(session.moves);
    view.draw();
    paint();
  }

  function advance(n) {
    for (let k = 0; k < n; k++) {
      const before = session.episodes;
      if (session.step()) {
        if (session.learning && session.episodes !== before && session.episodes % 25 === 0) state.validation = session.validate();
        if (!session.learning) { state.pause = 10; return; } // show the end a moment, then drive again
      }
    }
  }

  function tick() {
    if (!state.running) return;
    if (state.pause > 0) { state.pause--; if (!state.pause) session.begin(session.start); show(); return; }
    state.carry += state.speed * STEP_MS / (1000 * dt);
    const n = Math.floor(state.carry);
    state.carry -= n;
    advance(n);
    show();
  }

  root.addEventListener("click", (e) => {
    const act = e.target.dataset && e.target.dataset.act;
    if (act === "play") state.running = true;
    else if (act === "pause") state.running = false;
    else if (act === "reset") { session.reset(); state.validation = null; session.obs = null; }
    else if (act === "validate") state.validation = session.validate();
    show();
  });
  el(root, "[data-act=speed]").addEventListener("change", (e) => { state.speed = Number(e.target.value); });
  el(root, "[data-act=learn]").addEventListener("change", (e) => {
    session.learning = e.target.checked;
    session.learner.endEpisode(); // an episode in progress is dropped, never learnt from across modes
    session.obs = null;
    state.running = true;
    show();
  });
  canvas.addEventListener("click", (e) => {
    if (data.task !== "race") return;
    const box = canvas.getBoundingClientRect();
    const [x, y] = view.world((e.clientX - box.left) * canvas.width / box.width, (e.clientY - box.top) * canvas.height / box.height);
    const [s, lat] = session.model.track.locate(x, y);
    const t = session.model.track;
    if (s < 0 || s > t.length || Math.abs(lat) >= t.width / 2) return;
    session.learning = false;
    session.learner.endEpisode();
    el(root, "[data-act=learn]").checked = false;
    session.begin({ s, d: t.width / 2 - lat, angle: data.learn_start.angle });
    state.running = true;
    show();
  });

  session.begin(data.learn_start);
  show();
  setInterval(tick, STEP_MS);
  if (location.hash === "#playground-test") selfTest();

  function selfTest() { // learn from an empty table at full speed, in slices so the page stays alive
    session.reset();
    session.learning = true;
    el(root, "[data-act=learn]").checked = true;
    const p0 = JSON.stringify(session.pose());
    const slice = () => {
      for (let k = 0; k < 5000 && session.episodes < data.budget; k++) session.step();
      if (session.episodes < data.budget) { show(); setTimeout(slice, 0); return; }
      state.validation = session.validate();
      root.dataset.validation = `${state.validation.passed}/${state.validation.total}`;
      root.dataset.moved = String(session.moves > 0 && JSON.stringify(session.pose()) !== p0);
      root.dataset.test = "done";
      show();
    };
    setTimeout(slice, 0);
  }
}
