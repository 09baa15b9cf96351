// Steer run-time learner for JavaScript (an ES module, no dependencies): SARSA(0) in the game.
//
// The same learner as learners/live.py, bit for bit: the policy's grid (cells [edge, next edge),
// clipped to the end cells), SARSA(0) with alpha = 1/n(s, a) and the policy's gamma, the selection
// rules egreedy / ucb / eta-ucb with the per-state counters, the random draws from PCG32 and UCB's
// logarithm from logInt (both specified in learners/rng.py), so the same steps give the same
// actions and the same Q, repr for repr, as Python and the C, C# and GDScript learners.
//
//     import { Learner } from "./learner.js";
//     const learner = Learner.fromText(text, "policy.json");   // a policy from steer learner export
//     let a = learner.step([d, v], 0, 0);       // an episode's first state: the action value to play
//     a = learner.step([d, v], reward, done);   // done 0 going on, 1 terminated, 2 truncated: null
//     const saved = learner.toText();           // the policy JSON, meta.learner holding ssd and rng
//
// A bad file throws LearnerError with the Python learner's one-line message.

export class LearnerError extends Error {}

// ---- PCG32 (PCG-XSH-RR 64/32), the 64-bit state in two 32-bit halves -------------------------

const MUL_HI = 0x5851f42d, MUL_LO = 0x4c957f2d; // 6364136223846793005

function mul64(ahi, alo, bhi, blo) { // (a * b) mod 2^64 as [hi, lo]
  const a0 = alo & 0xffff, a1 = alo >>> 16, b0 = blo & 0xffff, b1 = blo >>> 16;
  const p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const mid = (p00 >>> 16) + (p01 & 0xffff) + (p10 & 0xffff);
  const lo = (((mid & 0xffff) << 16) | (p00 & 0xffff)) >>> 0;
  const hi = (p11 + (p01 >>> 16) + (p10 >>> 16) + Math.floor(mid / 65536) + Math.imul(alo, bhi) + Math.imul(ahi, blo)) >>> 0;
  return [hi, lo];
}

export class Pcg32 {
  /* pcg32_srandom_r(seed, stream); seed and stream are integers in [0, 2^53). */
  constructor(seed, stream) {
    const slo = stream % 4294967296, shi = Math.floor(stream / 4294967296);
    this.inclo = ((slo * 2) % 4294967296 + 1) >>> 0;
    this.inchi = ((shi * 2) % 4294967296 + Math.floor(slo / 2147483648)) >>> 0;
    this.hi = 0; this.lo = 0;
    this._step();
    const lo = this.lo + (seed % 4294967296);
    this.hi = (this.hi + Math.floor(seed / 4294967296) + (lo >= 4294967296 ? 1 : 0)) >>> 0;
    this.lo = lo >>> 0;
    this._step();
  }

  _step() {
    const [hi, lo] = mul64(this.hi, this.lo, MUL_HI, MUL_LO);
    const sum = lo + this.inclo;
    this.lo = sum >>> 0;
    this.hi = (hi + this.inchi + (sum >= 4294967296 ? 1 : 0)) >>> 0;
  }

  /* The next 32-bit output. */
  next() {
    const hi = this.hi, lo = this.lo;
    this._step();
    const xhi = hi ^ (hi >>> 18), xlo = lo ^ ((lo >>> 18) | (hi << 14));
    const x = ((xhi << 5) | (xlo >>> 27)) >>> 0, rot = hi >>> 27;
    return ((x >>> rot) | (x << ((32 - rot) & 31))) >>> 0;
  }

  /* A uniform draw in [0, 1): next() * 2^-32. */
  random() {
    return this.next() * 2.3283064365386963e-10;
  }

  get state() {
    return this.hi.toString(16).padStart(8, "0") + this.lo.toString(16).padStart(8, "0");
  }

  set state(hex) {
    this.hi = parseInt(hex.slice(0, 8), 16) >>> 0;
    this.lo = parseInt(hex.slice(8), 16) >>> 0;
  }
}

// ---- ln n for integers 1 <= n < 2^53 (learners/rng.py log_int: fdlibm's kernel) --------------

const LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
const LG1 = 6.666666666666735130e-01, LG2 = 3.999999999940941908e-01, LG3 = 2.857142874366239149e-01;
const LG4 = 2.222219843214978396e-01, LG5 = 1.818357216161805012e-01, LG6 = 1.531383769920937332e-01;
const LG7 = 1.479819860511658591e-01, SQRT2 = 1.4142135623730951;

export function logInt(n) {
  let k = 0, p = 1;
  while (p * 2 <= n) { p *= 2; k++; }
  let m = n / p;
  if (m >= SQRT2) { m *= 0.5; k++; }
  const f = m - 1.0, s = f / (2.0 + f), z = s * s, w = z * z;
  const t1 = w * (LG2 + w * (LG4 + w * LG6)), t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
  const r = t2 + t1, hfsq = 0.5 * f * f;
  return k * LN2_HI - ((hfsq - (s * (hfsq + r) + k * LN2_LO)) - f);
}

// ---- numbers as Python's float() reads them and repr() prints them ---------------------------

const NUMBER = /^[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf|infinity|nan)$/i;

/* Decimal text to the number Python's float() gives; undefined if not a number. */
export function parseNumber(text) {
  if (!NUMBER.test(text)) return undefined;
  const word = text.replace(/^[+-]/, "").toLowerCase();
  if (word === "nan") return NaN;
  if (word === "inf" || word === "infinity") return text[0] === "-" ? -Infinity : Infinity;
  return Number(text);
}

/* Python's repr(float): "-20.0", "1e-05", "inf". */
export function formatNumber(x) {
  if (Number.isNaN(x)) return "nan";
  if (x === Infinity) return "inf";
  if (x === -Infinity) return "-inf";
  if (x === 0) return Object.is(x, -0) ? "-0.0" : "0.0";
  const [mantissa, exponent] = Math.abs(x).toExponential().split("e");
  const d = mantissa.replace(".", ""), e = Number(exponent), decpt = e + 1;
  let body;
  if (decpt > -4 && decpt <= 16) {
    if (decpt <= 0) body = "0." + "0".repeat(-decpt) + d;
    else if (decpt >= d.length) body = d + "0".repeat(decpt - d.length) + ".0";
    else body = d.slice(0, decpt) + "." + d.slice(decpt);
  } else {
    const a = Math.abs(e);
    body = d[0] + (d.length > 1 ? "." + d.slice(1) : "") + "e" + (e < 0 ? "-" : "+") + (a < 10 ? "0" : "") + a;
  }
  return (x < 0 ? "-" : "") + body;
}

// ---- JSON as Python's json module reads it, keeping each value's text span ---------------------

class Json {
  constructor(text, name) { this.t = text; this.i = 0; this.name = name; }

  bad(what) {
    throw new LearnerError(`${this.name}: not valid policy JSON (${what}: char ${this.i})`);
  }

  ws() {
    const t = this.t;
    while (this.i < t.length && " \t\n\r".includes(t[this.i])) this.i++;
  }

  document() {
    this.ws();
    const v = this.value(0);
    this.ws();
    if (this.i !== this.t.length) this.bad("Extra data");
    return v;
  }

  value(depth) {
    const t = this.t, c = t[this.i], start = this.i;
    if (depth > 64) throw new LearnerError(`${this.name}: nested more than 64 levels deep`);
    if (c === "{" || c === "[") return this.container(depth, c === "{");
    if (c === '"') return { k: "s", v: this.string(), start, end: this.i };
    for (const [word, k, v] of [["true", "b", true], ["false", "b", false], ["null", "z", null]]) {
      if (t.startsWith(word, this.i)) { this.i += word.length; return { k, v, start, end: this.i }; }
    }
    for (const word of ["NaN", "Infinity", "-Infinity"]) {
      if (t.startsWith(word, this.i)) this.bad(`${word} is not allowed`);
    }
    const m = /^-?(?:0|[1-9]\d*)(\.\d+)?([eE][-+]?\d+)?/.exec(t.slice(this.i, this.i + 400));
    if (!m) this.bad("Expecting value");
    this.i += m[0].length;
    const isInt = m[1] === undefined && m[2] === undefined;
    return { k: "n", v: Number(m[0]), int: isInt, raw: m[0], start, end: this.i };
  }

  container(depth, isObject) {
    const start = this.i, items = [], keys = [];
    this.i++;
    this.ws();
    const close = isObject ? "}" : "]";
    if (this.t[this.i] === close) { this.i++; return { k: isObject ? "o" : "a", items, keys, start, end: this.i }; }
    for (;;) {
      if (isObject) {
        if (this.t[this.i] !== '"') this.bad("Expecting property name enclosed in double quotes");
        const kstart = this.i;
        keys.push({ v: this.string(), start: kstart, end: this.i });
        this.ws();
        if (this.t[this.i] !== ":") this.bad("Expecting ':' delimiter");
        this.i++;
        this.ws();
      }
      items.push(this.value(depth + 1));
      this.ws();
      if (this.t[this.i] === ",") { this.i++; this.ws(); continue; }
      if (this.t[this.i] === close) { this.i++; break; }
      this.bad("Expecting ',' delimiter");
    }
    return { k: isObject ? "o" : "a", items, keys, start, end: this.i };
  }

  string() {
    const t = this.t;
    let out = "";
    this.i++;
    for (;;) {
      if (this.i >= t.length) this.bad("Unterminated string starting at");
      const c = t[this.i++];
      if (c === '"') return out;
      if (c < " ") this.bad("Invalid control character at");
      if (c !== "\\") { out += c; continue; }
      const e = t[this.i++];
      const simple = { '"': '"', "\\": "\\", "/": "/", b: "\b", f: "\f", n: "\n", r: "\r", t: "\t" }[e];
      if (simple !== undefined) { out += simple; continue; }
      if (e !== "u" || !/^[0-9a-fA-F]{4}$/.test(t.slice(this.i, this.i + 4))) this.bad("Invalid \\escape");
      out += String.fromCharCode(parseInt(t.slice(this.i, this.i + 4), 16));
      this.i += 4;
    }
  }
}

function get(obj, key) { // the last of equal keys, as a Python dict keeps it
  for (let j = obj.keys.length - 1; j >= 0; j--) if (obj.keys[j].v === key) return obj.items[j];
  return undefined;
}

function pyStr(s) {
  const q = s.includes("'") && !s.includes('"') ? '"' : "'";
  let out = q;
  for (const c of s) {
    if (c === q || c === "\\") out += "\\" + c;
    else if (c === "\n") out += "\\n";
    else if (c === "\r") out += "\\r";
    else if (c === "\t") out += "\\t";
    else if (c < " " || c === "\x7f") out += "\\x" + c.charCodeAt(0).toString(16).padStart(2, "0");
    else out += c;
  }
  return out + q;
}

function pyRepr(v) { // repr() of the Python value json.loads gives
  switch (v.k) {
    case "s": return pyStr(v.v);
    case "b": return v.v ? "True" : "False";
    case "z": return "None";
    case "n": return v.int ? BigInt(v.raw).toString() : formatNumber(v.v);
    case "a": return "[" + v.items.map(pyRepr).join(", ") + "]";
    default: return "{" + v.items.map((x, j) => pyStr(v.keys[j].v) + ": " + pyRepr(x)).join(", ") + "}";
  }
}

function finite(v) { return v.k === "n" && Number.isFinite(v.v); }

// ---- the policy file, checked as learners/policy.py and learners/live.py check it --------------

const SETTINGS = ["rule", "epsilon", "eta", "c", "clock", "gamma", "first_action", "seed", "stream"];
const CHOICES = { rule: ["egreedy", "ucb", "eta-ucb"], clock: ["global", "state"], first_action: ["rule", "round-robin"] };

function readEdge(e, where) {
  if (e.k === "s" && ["+inf", "-inf", "inf"].includes(e.v)) return e.v === "-inf" ? -Infinity : Infinity;
  if (!finite(e)) throw new LearnerError(`${where}: edge must be a finite number or '+inf'/'-inf', got ${pyRepr(e).slice(0, 60)}`);
  return e.v;
}

function tupleRepr(xs) {
  return "(" + xs.map(formatNumber).join(", ") + (xs.length === 1 ? ",)" : ")");
}

function readGrid(g, where) {
  if (g.k !== "o") throw new LearnerError(`${where}: must be an object`);
  const axes = get(g, "axes");
  if (axes === undefined) throw new LearnerError(`${where}: malformed grid (KeyError: 'axes')`);
  if (axes.k !== "a") throw new LearnerError(`${where}: malformed grid (TypeError: axes is not a list)`);
  const edges = [];
  axes.items.forEach((a, k) => {
    if (a.k !== "o") throw new LearnerError(`${where}: malformed grid (TypeError: an axis is not an object)`);
    for (const key of ["name", "unit", "edges"]) {
      if (get(a, key) === undefined) throw new LearnerError(`${where}: malformed grid (KeyError: '${key}')`);
    }
    const list = get(a, "edges"), name = get(a, "name");
    if (list.k !== "a") throw new LearnerError(`${where}: malformed grid (TypeError: edges is not a list)`);
    const e = list.items.map((x) => readEdge(x, `${where}.axes[${k}].edges`));
    const label = name.k === "s" ? pyStr(name.v) : pyStr(pyRepr(name));
    if (e.length < 2) throw new LearnerError(`${where}: axis ${label}: needs at least 2 edges, got ${e.length}`);
    for (let j = 1; j < e.length; j++) {
      if (!(e[j] > e[j - 1])) throw new LearnerError(`${where}: axis ${label}: edges must be strictly increasing, got ${tupleRepr(e)}`);
    }
    if (e.slice(1, -1).some((x) => !Number.isFinite(x)) || e[0] === Infinity || e[e.length - 1] === -Infinity) {
      throw new LearnerError(`${where}: axis ${label}: only the first edge may be -inf and the last +inf`);
    }
    edges.push(e);
  });
  if (!edges.length) throw new LearnerError(`${where}: grid: needs at least one axis`);
  const outside = get(g, "outside");
  const mode = outside === undefined ? "clip" : outside.k === "s" ? outside.v : null;
  if (mode !== "clip" && mode !== "report") {
    throw new LearnerError(`${where}: grid: outside must be 'clip' or 'report', got ${pyRepr(outside)}`);
  }
  return { edges, clip: mode === "clip" };
}

function readActions(a, where) {
  if (a.k !== "o") throw new LearnerError(`${where}: must be an object`);
  const values = get(a, "values");
  if (values === undefined) throw new LearnerError(`${where}: malformed action set (KeyError: 'values')`);
  if (values.k !== "a" || values.items.some((v) => v.k !== "n")) {
    throw new LearnerError(`${where}.values: must be numbers, got ${pyRepr(values)}`);
  }
  for (const key of ["name", "unit"]) {
    if (get(a, key) === undefined) throw new LearnerError(`${where}: malformed action set (KeyError: '${key}')`);
  }
  const name = get(a, "name");
  const label = name.k === "s" ? pyStr(name.v) : pyStr(pyRepr(name));
  if (!values.items.length) throw new LearnerError(`${where}: action set ${label}: needs at least one value`);
  if (values.items.some((v) => !Number.isFinite(v.v))) {
    throw new LearnerError(`${where}: action set ${label}: values must be finite, got ${tupleRepr(values.items.map((v) => v.v))}`);
  }
  return values.items.map((v) => v.v);
}

const TYPE_NAMES = { s: "str", b: "bool", z: "NoneType", o: "dict" };

function readTable(rows, S, A, where, ints) {
  if (rows.k !== "a" || rows.items.length !== S) {
    const got = rows.k === "a" ? rows.items.length : TYPE_NAMES[rows.k] || (rows.int ? "int" : "float");
    throw new LearnerError(`${where}: expected ${S} rows of ${A}, got ${got} rows`);
  }
  const out = new Float64Array(S * A);
  rows.items.forEach((row, i) => {
    if (row.k !== "a" || row.items.length !== A) throw new LearnerError(`${where}[${i}]: expected ${A} values`);
    row.items.forEach((x, j) => {
      const ok = ints ? x.k === "n" && x.int && x.raw[0] !== "-" || x.raw === "-0" : finite(x);
      if (!ok || (ints && BigInt(x.raw) >= (1n << 63n))) {
        throw new LearnerError(`${where}[${i}]: bad value ${pyRepr(x)} (expected a finite ${ints ? "count in [0, 2⁶³)" : "number"})`);
      }
      out[i * A + j] = x.v;
    });
  });
  return out;
}

function readSettings(d, where) {
  if (d.k !== "o") throw new LearnerError(`${where}: must be an object`);
  const s = {};
  for (const key of SETTINGS) {
    const v = get(d, key);
    if (v === undefined) throw new LearnerError(`${where}: missing key '${key}'`);
    s[key] = v;
  }
  for (const key of ["rule", "clock", "first_action"]) {
    if (s[key].k !== "s" || !CHOICES[key].includes(s[key].v)) {
      throw new LearnerError(`${where}.${key}: must be one of ${CHOICES[key].join(", ")}`);
    }
    s[key] = s[key].v;
  }
  for (const key of ["epsilon", "gamma"]) {
    if (!(s[key].k === "n" && s[key].v >= 0 && s[key].v <= 1)) throw new LearnerError(`${where}.${key}: must be a number in [0, 1]`);
    s[key] = s[key].v;
  }
  if (!(s.c.k === "n" && s.c.v >= 0 && s.c.v <= 1e300)) throw new LearnerError(`${where}.c: must be a number in [0, 1e300]`);
  s.c = s.c.v;
  const int53 = (v, lo) => v.k === "n" && v.int && BigInt(v.raw) >= BigInt(lo) && BigInt(v.raw) < (1n << 53n);
  if (!int53(s.eta, 1)) throw new LearnerError(`${where}.eta: must be an integer in [1, 2^53)`);
  s.eta = s.eta.v;
  for (const key of ["seed", "stream"]) {
    if (!int53(s[key], 0)) throw new LearnerError(`${where}.${key}: must be an integer in [0, 2^53)`);
    s[key] = s[key].v;
  }
  return s;
}

// ---- the learner -------------------------------------------------------------------------------

export class Learner {
  /* Parse a policy JSON text from steer learner export (or saved by a learner); name for messages. */
  static fromText(text, name = "policy.json") {
    return new Learner(new Json(text, name).document(), text, name);
  }

  constructor(doc, text, where) {
    if (doc.k !== "o") throw new LearnerError(`${where}: not a JSON object`);
    if (get(doc, "format") === undefined) {
      throw new LearnerError(`${where}: not a steer-policy file (no 'format' key; a policy is the policy.json a learning run writes)`);
    }
    for (const key of ["format", "version", "grid", "actions", "q", "counts", "meta"]) {
      if (get(doc, key) === undefined) throw new LearnerError(`${where}: missing key '${key}'`);
    }
    const format = get(doc, "format"), version = get(doc, "version");
    if (!(format.k === "s" && format.v === "steer-policy")) {
      throw new LearnerError(`${where}: format is ${pyRepr(format)}, expected 'steer-policy'`);
    }
    if (!(version.k === "n" && version.v === 1)) {
      throw new LearnerError(`${where}: version ${pyRepr(version)} not supported (this build reads 1)`);
    }
    const grid = readGrid(get(doc, "grid"), `${where}.grid`);
    this.values = readActions(get(doc, "actions"), `${where}.actions`);
    this.edges = grid.edges;
    this.clip = grid.clip;
    this.cells = this.edges.map((e) => e.length - 1);
    this.strides = this.cells.map(() => 1);
    for (let k = this.cells.length - 2; k >= 0; k--) this.strides[k] = this.strides[k + 1] * this.cells[k + 1];
    const S = this.strides[0] * this.cells[0], A = this.values.length;
    this.S = S; this.A = A;
    this.q = readTable(get(doc, "q"), S, A, `${where}.q`, false);
    this.n = readTable(get(doc, "counts"), S, A, `${where}.counts`, true);
    const meta = get(doc, "meta");
    if (meta.k !== "o") throw new LearnerError(`${where}.meta: must be an object`);
    const learner = get(meta, "learner");
    if (learner === undefined) {
      throw new LearnerError(`${where}: meta.learner missing (a learner's policy comes from steer learner export)`);
    }
    const lw = `${where}.meta.learner`;
    const s = readSettings(learner, lw);
    this.settings = s;
    this.ssd = new Float64Array(S * A);
    if (learner.k === "o" && get(learner, "ssd") !== undefined) {
      const rows = get(learner, "ssd");
      const ok = rows.k === "a" && rows.items.length === S && rows.items.every(
        (r) => r.k === "a" && r.items.length === A && r.items.every((x) => finite(x) && x.v >= 0));
      if (!ok) throw new LearnerError(`${lw}.ssd: expected ${S} rows of ${A} finite numbers ≥ 0`);
      rows.items.forEach((r, i) => r.items.forEach((x, j) => { this.ssd[i * A + j] = x.v; }));
    }
    this.rng = new Pcg32(s.seed, s.stream);
    const rng = get(learner, "rng");
    if (rng !== undefined) {
      if (!(rng.k === "s" && /^[0-9a-f]{16}$/.test(rng.v))) throw new LearnerError(`${lw}.rng: must be 16 lowercase hexadecimal digits`);
      this.rng.state = rng.v;
    }
    this.updates = this.n.reduce((x, y) => x + y, 0);
    this.text = text;
    this.doc = doc;
    this.s = -1; // the state of the pending pair; -1: between episodes
    this.a = 0;
    this.pendingState = -1; // the pair chosen but not yet updated (UCB counts it as visited)
    this.rule = { egreedy: 0, ucb: 1, "eta-ucb": 2 }[s.rule];
    this.scores = new Float64Array(A);
    this.counts = new Float64Array(A);
  }

  /* The number of state variables a step takes, in the policy's order. */
  get variables() {
    return this.edges.length;
  }

  /* The state index of the raw state variables (-1: outside a "report" grid). */
  state(x) {
    let s = 0;
    for (let k = 0; k < this.edges.length; k++) {
      const e = this.edges[k], c = this.cells[k], v = x[k];
      let lo = 0, hi = e.length;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (v < e[mid]) hi = mid;
        else lo = mid + 1;
      }
      let i = lo - 1;
      if (i < 0 || i >= c) {
        if (i >= c && v === Infinity && e[e.length - 1] === Infinity) i = c - 1;
        else if (this.clip) i = i < 0 ? 0 : c - 1;
        else return -1;
      }
      s += i * this.strides[k];
    }
    return s;
  }

  _argmaxRandom(row) { // the first maximum, or the k-th tied one with one draw (k uniform)
    const A = this.A;
    let best = row[0];
    for (let a = 1; a < A; a++) if (row[a] > best) best = row[a];
    let tied = 0, first = -1;
    for (let a = 0; a < A; a++) if (row[a] === best) { if (first < 0) first = a; tied++; }
    if (tied === 1) return first;
    let k = Math.floor(this.rng.random() * tied);
    for (let a = first; ; a++) if (row[a] === best && k-- === 0) return a;
  }

  _visits(s) {
    const A = this.A, c = this.counts;
    for (let a = 0; a < A; a++) c[a] = this.n[s * A + a];
    if (this.pendingState === s) c[this.a] += 1;
    return c;
  }

  _ucb(s) {
    const A = this.A, c = this._visits(s), sc = this.scores;
    let zeros = 0, total = 0;
    for (let a = 0; a < A; a++) { if (c[a] === 0) zeros++; total += c[a]; }
    if (zeros) {
      for (let a = 0; a < A; a++) sc[a] = c[a] === 0 ? 1 : 0;
      return this._argmaxRandom(sc);
    }
    const u = this.settings.clock === "global" ? this.updates : total;
    const logTerm = this.settings.c * logInt(u + 1);
    for (let a = 0; a < A; a++) sc[a] = this.q[s * A + a] + Math.sqrt(logTerm / c[a]);
    return this._argmaxRandom(sc);
  }

  _etaUcb(s) {
    const A = this.A, c = this._visits(s);
    let visit = 0, low = Infinity;
    for (let a = 0; a < A; a++) { visit += c[a]; if (c[a] < low) low = c[a]; }
    if (A < 2 || visit === 0 || visit % this.settings.eta !== 0 || low < 2) return this._ucb(s);
    const q = this.q, base = s * A;
    let a1 = 0;
    for (let a = 1; a < A; a++) if (q[base + a] > q[base + a1]) a1 = a;
    let a2 = a1 === 0 ? 1 : 0;
    for (let a = 0; a < A; a++) if (a !== a1 && q[base + a] > q[base + a2]) a2 = a;
    const k1 = this.n[base + a1], k2 = this.n[base + a2];
    const v1 = k1 > 1 ? this.ssd[base + a1] / (k1 - 1) : NaN, v2 = k2 > 1 ? this.ssd[base + a2] / (k2 - 1) : NaN;
    if (k1 < 2 || k2 < 2 || !Number.isFinite(v1) || !Number.isFinite(v2)) return k1 <= k2 ? a1 : a2;
    return v1 / (k1 * k1) > v2 / (k2 * k2) ? a1 : a2;
  }

  _select(s) {
    let a;
    if (this.rule === 0) {
      if (this.rng.random() < this.settings.epsilon) {
        a = Math.min(Math.floor(this.rng.random() * this.A), this.A - 1);
      } else {
        a = this._argmaxRandom(this.q.subarray(s * this.A, (s + 1) * this.A));
      }
    } else {
      a = this.rule === 1 ? this._ucb(s) : this._etaUcb(s);
    }
    this.pendingState = s;
    return a;
  }

  _update(s, a, r, s2, a2, terminated) {
    const i = s * this.A + a, qsa = this.q[i];
    const target = terminated ? r : r + this.settings.gamma * this.q[s2 * this.A + a2];
    const delta = target - qsa;
    const k = this.n[i] + 1;
    this.n[i] = k;
    const q = qsa + delta / k;
    this.q[i] = q;
    this.ssd[i] += (target - q) * delta;
    this.updates++;
  }

  /* One decision: the action index for x, or -1 when done ends the episode (Error on bad input). */
  stepIndex(x, reward, done) {
    if (x.some((v) => Number.isNaN(v))) throw new RangeError("a state variable is NaN");
    const s = this.state(x);
    if (this.s < 0) {
      if (done !== 0) throw new RangeError("an episode's first line must have done 0");
      if (s < 0) throw new RangeError("the state lies outside the grid");
      let a;
      if (this.settings.first_action === "round-robin") {
        let total = 0;
        for (let b = 0; b < this.A; b++) total += this.n[s * this.A + b];
        a = total % this.A;
        this.pendingState = s;
      } else {
        a = this._select(s);
      }
      this.s = s; this.a = a;
      return a;
    }
    if (!Number.isFinite(reward)) throw new RangeError("the reward is not finite");
    if (done === 1) {
      this._update(this.s, this.a, reward, 0, 0, true);
      this.s = -1; this.pendingState = -1;
      return -1;
    }
    if (s < 0) throw new RangeError("the state lies outside the grid");
    const a2 = this._select(s);
    this._update(this.s, this.a, reward, s, a2, false);
    if (done === 2) {
      this.s = -1; this.pendingState = -1;
      return -1;
    }
    this.s = s; this.a = a2;
    return a2;
  }

  /* Drop the episode in progress without learning from its last pair (Python's end_episode). */
  endEpisode() {
    this.s = -1; this.pendingState = -1;
  }

  /* One decision: the action value to play, or null when done ends the episode. */
  step(x, reward, done) {
    const a = this.stepIndex(x, reward, done);
    return a < 0 ? null : this.values[a];
  }

  _rows(table, ints) {
    const rows = [];
    for (let s = 0; s < this.S; s++) {
      const row = [];
      for (let a = 0; a < this.A; a++) {
        const v = table[s * this.A + a];
        row.push(ints ? String(v) : formatNumber(v));
      }
      rows.push("[" + row.join(", ") + "]");
    }
    return "[\n  " + rows.join(",\n  ") + "\n ]";
  }

  /* The learnt policy as JSON text: the file's other parts as they were, meta.learner with ssd and rng. */
  toText() {
    const doc = this.doc, t = this.text, span = (v) => t.slice(v.start, v.end);
    const meta = get(doc, "meta"), st = this.settings;
    const members = [];
    meta.keys.forEach((k, j) => { if (k.v !== "learner") members.push(`  ${t.slice(k.start, k.end)}: ${span(meta.items[j])}`); });
    const learner = [
      `"c": ${formatNumber(st.c)}`, `"clock": "${st.clock}"`, `"epsilon": ${formatNumber(st.epsilon)}`,
      `"eta": ${st.eta}`, `"first_action": "${st.first_action}"`, `"gamma": ${formatNumber(st.gamma)}`,
      `"rng": "${this.rng.state}"`, `"rule": "${st.rule}"`, `"seed": ${st.seed}`,
      `"ssd": ${this._rows(this.ssd, false).replace(/\n/g, "\n  ")}`, `"stream": ${st.stream}`];
    members.push(`  "learner": {\n   ${learner.join(",\n   ")}\n  }`);
    return `{\n "actions": ${span(get(doc, "actions"))},\n "counts": ${this._rows(this.n, true)},\n`
      + ` "format": "steer-policy",\n "grid": ${span(get(doc, "grid"))},\n "meta": {\n${members.join(",\n")}\n },\n`
      + ` "q": ${this._rows(this.q, false)},\n "version": 1\n}\n`;
  }
}
