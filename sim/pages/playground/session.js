// The playground's session (an ES module, no DOM): the vehicle's kinematic model driven by the
// learnt policy (greedy, with the vehicle's tie rule as its validation uses it: the race keeps the
// smallest nudge, the caravan the lowest index) or by the run-time learner (learner.js).
//
//     const session = new Session(data);          // data: sim/runtime/playground.py's JSON
//     session.reset();                            // an empty table: learn the task from nothing
//     session.learning = true;                    // "keep learning"
//     while (session.episodes < data.budget) session.tick(1000);
//     session.validate();                         // {passed, total}: the learnt policy from every start
import { Learner } from "./learner.js";
import { CaravanModel, RaceModel } from "./models.js";

export class Session {
  constructor(data) {
    this.data = data;
    this.model = data.task === "race" ? new RaceModel(data.model) : new CaravanModel(data.model);
    this.values = data.model.actions;
    this.load(data.policy);
    this.learning = false;
    this.start = data.learn_start;
    this.trail = [];
    this.episodes = 0; // learning episodes run
    this.successes = 0; // of them, finished (race) or held without a jack-knife (caravan)
    this.last = ""; // how the last episode ended
    this.moves = 0; // decision steps taken, learning or not
    this.obs = null;
  }

  /* Start from a policy JSON text (meta.learner holds the learner's settings). */
  load(text) {
    this.learner = Learner.fromText(text, "policy.json");
    this.obs = null;
  }

  /* An empty table: learning starts from nothing. */
  reset() {
    this.load(this.data.empty);
    this.episodes = 0;
    this.successes = 0;
    this.trail = [];
  }

  /* The greedy action index of raw state variables x: the largest Q, ties by the vehicle's rule. */
  greedy(x) {
    const L = this.learner, s = L.state(x), order = this.order;
    let best = order[0];
    for (const a of order) if (L.q[s * L.A + a] > L.q[s * L.A + best]) best = a;
    return best;
  }

  get order() { // actions in tie order: the race's smallest |nudge| first, else by index
    if (!this._order) {
      const idx = this.values.map((_, i) => i);
      this._order = this.data.task === "race"
        ? idx.sort((a, b) => Math.abs(this.values[a]) - Math.abs(this.values[b]) || a - b) : idx;
    }
    return this._order;
  }

  begin(start) {
    this.start = start || (this.learning ? this.data.learn_start : this.start);
    this.obs = this.model.reset(this.start);
    this.trail = [this.pose()];
    if (this.learning) this.action = this.learner.stepIndex(this.obs, 0.0, 0);
  }

  pose() {
    return this.data.task === "race" ? this.model.pose() : this.model.poses();
  }

  /* One decision step; true when it ended the episode. */
  step() {
    if (this.obs === null) this.begin(this.learning ? this.data.learn_start : this.start);
    const a = this.learning ? this.action : this.greedy(this.obs);
    const r = this.model.step(a);
    this.obs = r.obs;
    this.moves++;
    this.trail.push(this.pose());
    if (this.learning) this.action = this.learner.stepIndex(r.obs, r.reward, r.done);
    if (!r.done) return false;
    this.last = r.event;
    if (this.learning) {
      this.episodes++;
      if (this.success(r)) this.successes++;
    }
    this.obs = null;
    return true;
  }

  success(r) {
    return this.data.task === "race" ? r.event === "finish" : r.event !== "jack-knife";
  }

  /* Up to n steps; stops after an episode ends when `pauseAtEnd`. Returns the steps taken. */
  tick(n, pauseAtEnd = false) {
    for (let k = 0; k < n; k++) if (this.step() && pauseAtEnd) return k + 1;
    return n;
  }

  /* The current greedy policy from every validation start: how many finish (race) or hold (caravan). */
  validate() {
    const model = this.data.task === "race" ? new RaceModel(this.data.model) : new CaravanModel(this.data.model);
    let passed = 0;
    for (const start of this.data.starts) {
      let obs = model.reset(start), ok = false;
      for (let t = 0; t < this.data.validate_steps; t++) {
        const r = model.step(this.greedy(obs));
        obs = r.obs;
        if (r.done === 1) { ok = r.event === "finish"; break; }
        if (t + 1 === this.data.validate_steps) ok = this.data.task === "caravan";
      }
      if (ok) passed++;
    }
    return { passed, total: this.data.starts.length };
  }

  /* The greedy action label and visits of every state, for the table. */
  cells() {
    const L = this.learner, out = [];
    for (let s = 0; s < L.S; s++) {
      let best = this.order[0], visits = 0;
      for (const a of this.order) {
        if (L.q[s * L.A + a] > L.q[s * L.A + best]) best = a;
        visits += L.n[s * L.A + a];
      }
      out.push({ action: best, visits });
    }
    return out;
  }
}
