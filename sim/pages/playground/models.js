// The kinematic models of the two vehicles, in JavaScript (an ES module, no dependencies), for the
// run page's playground. The same equations, in the same order, as the Python models they mirror
// (the tests compare 1000-step trajectories to 1e-9):
//
// - RaceModel: sim/race/kinematic.py and sim/race/env.py (model "kinematic"): the thesis's point car
//   on the track's exact geometry (straights and circular bends, sim/track/pieces.py), moving
//   V*dt along its heading in `substeps` parts (5.2.1), then turning by the nudge (5.2.2);
//   d = W/2 - lateral, v = V*sin(theta(s) - alpha) (5.2.4-5.2.6); reward -1 off the track, +1 at
//   the finish.
// - CaravanModel: sim/caravan/kinematic.py and sim/caravan/env.py (model "kinematic"): thesis
//   (4.3.1)-(4.3.4), the discrete form of (A2.5.1): nudge phi (clamped to the lock), reverse dt,
//   the tow ball follows, the caravan turns by asin(v/M); reward -1 at a jack-knife.

const TWO_PI = 2.0 * Math.PI;
const RAD = Math.PI / 180.0, DEG = 180.0 / Math.PI; // Python's math.radians and math.degrees

/* An angle [rad] folded into (-pi, pi] (sim/angles.py wrap). */
export function wrap(angle) {
  let a = (angle + Math.PI) % TWO_PI; // fmod: the sign of the dividend, as C's
  if (a <= 0.0) a += TWO_PI;
  return a - Math.PI;
}

class Straight {
  constructor(p, width) {
    this.x = p.x; this.y = p.y; this.heading = p.heading; this.length = p.length; this.width = width;
  }

  headingAt() { return this.heading; }

  position(s, lateral) {
    const c = Math.cos(this.heading), n = Math.sin(this.heading);
    return [this.x + s * c - lateral * n, this.y + s * n + lateral * c];
  }

  local(px, py) {
    const dx = px - this.x, dy = py - this.y, c = Math.cos(this.heading), n = Math.sin(this.heading);
    return [dx * c + dy * n, -dx * n + dy * c];
  }
}

class Bend {
  constructor(p, width) {
    this.x = p.x; this.y = p.y; this.heading = p.heading; this.radius = p.radius; this.angle = p.angle;
    this.sign = p.turn === "left" ? 1.0 : -1.0; this.width = width;
    this.length = this.radius * this.angle;
    this.cx = this.x - this.sign * this.radius * Math.sin(this.heading);
    this.cy = this.y + this.sign * this.radius * Math.cos(this.heading);
  }

  phi(s) { return this.heading - this.sign * Math.PI / 2 + this.sign * s / this.radius; }

  headingAt(s) { return this.heading + this.sign * s / this.radius; }

  position(s, lateral) {
    const r = this.radius - this.sign * lateral, phi = this.phi(s);
    return [this.cx + r * Math.cos(phi), this.cy + r * Math.sin(phi)];
  }

  local(px, py) {
    const r = Math.hypot(px - this.cx, py - this.cy), phi = Math.atan2(py - this.cy, px - this.cx);
    const mid = this.phi(this.length / 2);
    return [this.length / 2 + this.sign * wrap(phi - mid) * this.radius, this.sign * (this.radius - r)];
  }
}

/* Pieces of one width chained from a start pose (sim/track/track.py), straights and bends only. */
export class Track {
  constructor(desc) {
    this.width = desc.width;
    this.closed = desc.closed;
    this.pieces = desc.pieces.map((p) => (p.kind === "straight" ? new Straight(p, desc.width) : new Bend(p, desc.width)));
    this.offsets = [0.0];
    for (const p of this.pieces) this.offsets.push(this.offsets[this.offsets.length - 1] + p.length);
    this.length = this.offsets[this.offsets.length - 1];
    this.hint = 0;
  }

  pieceAt(s) {
    let i = 0;
    while (i + 1 < this.offsets.length && this.offsets[i + 1] <= s) i++;
    return Math.min(Math.max(i, 0), this.pieces.length - 1);
  }

  position(s, lateral = 0.0) {
    const i = this.pieceAt(s);
    return this.pieces[i].position(s - this.offsets[i], lateral);
  }

  headingAt(s) {
    const i = this.pieceAt(s);
    return this.pieces[i].headingAt(s - this.offsets[i]);
  }

  /* [s, lateral] of a point: the hinted piece if it holds it, else the nearest centre line. */
  locate(px, py) {
    let piece = this.pieces[this.hint];
    let [s, lat] = piece.local(px, py);
    if (s >= 0.0 && s <= piece.length && Math.abs(lat) <= this.width / 2 + 1e-12) return [this.offsets[this.hint] + s, lat];
    let best = null;
    this.pieces.forEach((p, i) => {
      const [ps, pl] = p.local(px, py);
      const outside = Math.max(0.0, -ps, ps - p.length), score = outside * 1e6 + Math.abs(pl);
      if (best === null || score < best[0]) best = [score, i, ps, pl];
    });
    [, this.hint, s, lat] = best;
    return [this.offsets[this.hint] + s, lat];
  }

  /* The kerb at `lateral` as points every `step` metres or less (for drawing). */
  kerb(lateral, step = 0.02) {
    const n = Math.max(2, Math.ceil(this.length / step) + 1), out = [];
    for (let k = 0; k < n; k++) out.push(this.position(this.length * k / (n - 1), lateral));
    return out;
  }
}

/* The race env on the kinematic model: reset(start) -> [d, v]; step(a) -> {obs, reward, done, event}. */
export class RaceModel {
  constructor(desc) {
    this.track = new Track(desc.track);
    this.car = desc.car; // speed, dt, substeps, radius, kerb_thickness
    this.actions = desc.actions; // nudges [deg]
    this.maxSteps = desc.max_steps;
    this.dRange = [-this.track.width, 4 * this.track.width + 1.0];
    this.x = 0.0; this.y = 0.0; this.heading = 0.0; this.s = 0.0; this.lateral = 0.0;
    this.steps = 0; this.event = "";
  }

  /* start: {s, d, angle [deg]} or {s, d, v} (sim/race/env.py start_pose). */
  reset(start) {
    const t = this.track;
    const angle = "v" in start ? Math.acos(Math.min(1.0, Math.max(-1.0, start.v / this.car.speed)))
      : start.angle * RAD;
    [this.x, this.y] = t.position(start.s, t.width / 2 - start.d);
    this.heading = t.headingAt(start.s) - Math.PI / 2 + angle;
    [this.s, this.lateral] = t.locate(this.x, this.y);
    this.steps = 0; this.event = "";
    return this.obs();
  }

  advance(turn) {
    const car = this.car, t = this.track, n = car.substeps, step = car.speed * car.dt / n;
    const dx = step * Math.cos(this.heading), dy = step * Math.sin(this.heading);
    const half = t.width / 2 - car.radius, r = car.radius, length = t.length;
    const back = t.closed ? r - car.kerb_thickness : r;
    this.event = "";
    for (let k = 0; k < n; k++) {
      this.x += dx;
      this.y += dy;
      let [s, lat] = t.locate(this.x, this.y);
      if (t.closed) s += length * Math.round((this.s - s) / length);
      this.s = s; this.lateral = lat;
      if (Math.abs(lat) >= half) this.event = "off track";
      else if (s >= length - r) {
        const end = t.headingAt(length);
        this.event = dx * Math.cos(end) + dy * Math.sin(end) > 0 ? "finish" : "off track";
      } else if (s <= back) this.event = "off track";
      if (this.event) break;
    }
    this.heading += turn;
    return this.event;
  }

  state() {
    const t = this.track, L = t.length;
    const s = t.closed ? ((this.s % L) + L) % L : Math.min(Math.max(this.s, 0.0), L);
    return [t.width / 2 - this.lateral, this.car.speed * Math.sin(t.headingAt(s) - this.heading)];
  }

  obs() {
    const [d, v] = this.state(), V = this.car.speed;
    return [Math.min(this.dRange[1], Math.max(this.dRange[0], d)), Math.min(V, Math.max(-V, v))];
  }

  step(a) {
    const event = this.advance(this.actions[a] * RAD);
    this.steps++;
    const reward = (event === "off track" ? -1.0 : 0.0) + (event === "finish" ? 1.0 : 0.0);
    const done = event ? 1 : this.steps >= this.maxSteps ? 2 : 0;
    return { obs: this.obs(), reward, done, event: event || (done === 2 ? "truncated" : "") };
  }

  /* The car's pose for drawing: [x, y, heading]. */
  pose() { return [this.x, this.y, this.heading]; }
}

/* The reversing caravan on the thesis's kinematics: reset({phi, psi} [deg]) -> [phi, psi] [deg]. */
export class CaravanModel {
  constructor(desc) {
    this.rig = desc.rig; // wheelbase, hitch_offset, caravan_length, speed, dt, lock [deg], jackknife [deg]
    this.actions = desc.actions;
    this.maxSteps = desc.max_steps;
    this.limit = this.rig.jackknife * RAD;
    this.lockRad = this.rig.lock * RAD;
  }

  clamp(phi) { return phi > this.lockRad ? this.lockRad : phi < -this.lockRad ? -this.lockRad : phi; }

  reset(start) {
    const lock = this.rig.lock;
    this.phiDeg = Math.min(lock, Math.max(-lock, start.phi));
    this.ax = 0.0; this.ay = 0.0; this.theta = 0.0;
    this.van = start.psi * RAD;
    this.phi = this.clamp(this.phiDeg * RAD);
    this.steps = 0;
    return this.obs();
  }

  psi() { return wrap(this.van - this.theta); }

  obs() { return [this.phiDeg, this.psi() * DEG]; }

  move(phiRad) {
    const r = this.rig, phi = this.phi = this.clamp(phiRad), dt = r.dt, q = r.speed, b = r.hitch_offset;
    const turn = q * Math.sin(phi) / r.wheelbase * dt, half = turn / 2.0;
    const chord = Math.abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : Math.sin(half) / half;
    const dist = q * Math.cos(phi) * dt * chord, mid = this.theta + turn / 2.0;
    const bx0 = this.ax - b * Math.cos(this.theta), by0 = this.ay - b * Math.sin(this.theta);
    this.ax += dist * Math.cos(mid);
    this.ay += dist * Math.sin(mid);
    this.theta += turn;
    const bx1 = this.ax - b * Math.cos(this.theta), by1 = this.ay - b * Math.sin(this.theta);
    const v = -(bx1 - bx0) * Math.sin(this.van) + (by1 - by0) * Math.cos(this.van);
    this.van += Math.asin(Math.max(-1.0, Math.min(1.0, v / r.caravan_length)));
  }

  step(a) {
    const lock = this.rig.lock;
    this.phiDeg = Math.min(lock, Math.max(-lock, this.phiDeg + this.actions[a]));
    this.move(this.phiDeg * RAD);
    this.steps++;
    const psi = this.psi(), jack = Math.abs(psi) > this.limit;
    const done = jack ? 1 : this.steps >= this.maxSteps ? 2 : 0;
    return { obs: [this.phiDeg, psi * DEG], reward: jack ? -1.0 : 0.0, done,
      event: jack ? "jack-knife" : done === 2 ? "truncated" : "" };
  }

  /* Car (rear axle) and caravan (tow ball) poses for drawing. */
  poses() {
    const b = this.rig.hitch_offset;
    return [[this.ax, this.ay, this.theta], [this.ax - b * Math.cos(this.theta), this.ay - b * Math.sin(this.theta), this.van]];
  }
}
