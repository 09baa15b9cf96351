// Steer policy runner for JavaScript (an ES module, no dependencies): raw state variables -> action.
//
// The same semantics as learners/policy_runner.py, bit for bit: the cell of each variable is
// bisect_right(edges, x) - 1 clipped to the grid's end cells (NaN goes to the last cell), the
// greedy action is, among the tied maxima of Q, the one the file's tie rule picks (version 1
// and "lowest-index": the lowest index; "smallest-nudge": the smallest |value|, then the
// lowest index), the expected action is the sum of
// the tied values (in index order, from 0.0) divided by their number.
//
//     import { PolicyRunner } from "./policy_runner.js";
//     const bytes = new Uint8Array(await (await fetch("policy.json")).arrayBuffer());
//     const runner = PolicyRunner.fromBytes(bytes, "policy.json");
//     const nudge = runner.decide([d, v]);            // e.g. -20 (degrees)
//
// A file that breaks the malformed-policy contract (GUIDE.md, "What every runner refuses") throws
// PolicyError with the contract's one-line message, the same in every Steer runner.

export class PolicyError extends Error {}

const NUMBER = /^[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf|infinity|nan)$/i;
const SPACE = /^[ \t\n\r\v\f]+|[ \t\n\r\v\f]+$/g;

/** Decimal text to the number Python's float() gives ("1e-3", "-inf", "nan"); undefined if not a number. */
export function parseNumber(text) {
  if (!NUMBER.test(text)) return undefined;
  const word = text.replace(/^[+-]/, "").toLowerCase();
  if (word === "nan") return NaN;
  if (word === "inf" || word === "infinity") return text[0] === "-" ? -Infinity : Infinity;
  return Number(text);
}

/** The shortest text that reads back as x, laid out as Python's repr(float): "-20.0", "1e-05". */
export function formatNumber(x) {
  if (Number.isNaN(x)) return "nan";
  if (x === Infinity) return "inf";
  if (x === -Infinity) return "-inf";
  if (x === 0) return Object.is(x, -0) ? "-0.0" : "0.0";
  const [mantissa, exponent] = Math.abs(x).toExponential().split("e");
  const d = mantissa.replace(".", "");
  const e = Number(exponent);
  const decpt = e + 1; // x = 0.ddd x 10^decpt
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

const DEPTH = 64; // deepest nesting of JSON arrays and objects accepted
const INF = { "-inf": -Infinity, "+inf": Infinity, inf: Infinity };

class Invalid extends Error {} // not valid JSON (deep: nested more than DEPTH levels)

/** A JSON reader that reports the first problem from the left, as every Steer runner does. */
function parseJson(s) {
  let i = 0;
  const bad = (deep = false) => {
    const e = new Invalid();
    e.deep = deep;
    throw e;
  };
  const space = () => {
    while (i < s.length && (s[i] === " " || s[i] === "\t" || s[i] === "\n" || s[i] === "\r")) i++;
  };
  const string = () => {
    let out = "";
    i++;
    for (;;) {
      if (i >= s.length) bad();
      const c = s[i++];
      if (c === '"') return out;
      if (c < " ") bad();
      if (c !== "\\") {
        out += c;
        continue;
      }
      const e = s[i++];
      const simple = { '"': '"', "\\": "\\", "/": "/", b: "\b", f: "\f", n: "\n", r: "\r", t: "\t" }[e];
      if (simple !== undefined) out += simple;
      else if (e === "u" && /^[0-9a-fA-F]{4}$/.test(s.slice(i, i + 4))) {
        out += String.fromCharCode(parseInt(s.slice(i, i + 4), 16));
        i += 4;
      } else bad();
    }
  };
  const NUMBER = /-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?/y;
  const value = (depth) => {
    space();
    if (i >= s.length) bad();
    const c = s[i];
    if (c === "{" || c === "[") {
      if (depth >= DEPTH) bad(true);
      return container(depth, c === "{");
    }
    if (c === '"') return string();
    for (const [word, v] of [["null", null], ["true", true], ["false", false]]) {
      if (s.startsWith(word, i)) {
        i += word.length;
        return v;
      }
    }
    NUMBER.lastIndex = i;
    const m = NUMBER.exec(s);
    if (!m) bad();
    i += m[0].length;
    const x = Number(m[0]);
    return x === 0 && !/[.eE]/.test(m[0]) ? 0 : x; // JSON -0 is the integer 0: +0.0
  };
  const container = (depth, isObject) => {
    const close = isObject ? "}" : "]";
    const out = isObject ? Object.create(null) : [];
    i++;
    space();
    if (s[i] === close) {
      i++;
      return out;
    }
    for (;;) {
      space();
      if (isObject) {
        if (s[i] !== '"') bad();
        const key = string();
        space();
        if (s[i++] !== ":") bad();
        out[key] = value(depth + 1); // the last of equal keys wins, as in Python
      } else out.push(value(depth + 1));
      space();
      if (s[i] === ",") {
        i++;
        continue;
      }
      if (s[i++] === close) return out;
      bad();
    }
  };
  const doc = value(0);
  space();
  if (i !== s.length) bad();
  return doc;
}

function isObject(x) {
  return x !== null && typeof x === "object" && !Array.isArray(x);
}

export class PolicyRunner {
  /** From the bytes of a steer-policy JSON file (version 1); name is used in messages (e.g. the path). */
  static fromBytes(bytes, name = "policy.json", { expected = false } = {}) {
    let text;
    try {
      text = new TextDecoder("utf-8", { fatal: true, ignoreBOM: true }).decode(bytes);
    } catch {
      throw new PolicyError(`${name}: not valid JSON`);
    }
    return PolicyRunner.fromText(text, name, { expected });
  }

  /** From the text of a steer-policy JSON file (version 1); name is used in messages. */
  static fromText(text, name = "policy.json", { expected = false } = {}) {
    let doc;
    try {
      doc = parseJson(text);
    } catch (exc) {
      if (!(exc instanceof Invalid)) throw exc;
      throw new PolicyError(`${name}: ${exc.deep ? `nested more than ${DEPTH} levels deep` : "not valid JSON"}`);
    }
    return new PolicyRunner(doc, name, expected);
  }

  /** From a parsed document (parse a file with fromBytes or fromText: JSON.parse differs on -0 and depth). */
  constructor(doc, name = "policy.json", expected = false) {
    this.name = name;
    const v = isObject(doc) ? doc.version : undefined;
    if (!isObject(doc) || doc.format !== "steer-policy" || (v !== 1 && v !== 2)) {
      throw new PolicyError(`${name}: not a version-1 or version-2 steer-policy file`);
    }
    this.ties = "lowest-index";
    if (v === 2) {
      if (!Object.prototype.hasOwnProperty.call(doc, "ties")) this._refuse("ties", "missing");
      if (doc.ties !== "lowest-index" && doc.ties !== "smallest-nudge") {
        this._refuse("ties", 'not "lowest-index" or "smallest-nudge"');
      }
      this.ties = doc.ties;
    }
    this._build(doc, expected);
  }

  _refuse(where, what) {
    throw new PolicyError(`${this.name}: ${where}: ${what}`);
  }

  _member(obj, key, list, where) {
    if (!Object.prototype.hasOwnProperty.call(obj, key)) this._refuse(where, "missing");
    const x = obj[key];
    if (list ? !Array.isArray(x) : !isObject(x)) this._refuse(where, list ? "not a list" : "not an object");
    return x;
  }

  _number(x, where) {
    if (typeof x !== "number") this._refuse(where, "not a number");
    if (!Number.isFinite(x)) this._refuse(where, "out of range");
    return x;
  }

  _edge(x, where) {
    if (typeof x === "string" && Object.prototype.hasOwnProperty.call(INF, x)) return INF[x];
    if (typeof x !== "number") this._refuse(where, 'not a number, "-inf" or "+inf"');
    return this._number(x, where);
  }

  _build(doc, expected) {
    const axes = this._member(this._member(doc, "grid", false, "grid"), "axes", true, "grid.axes");
    if (!axes.length) this._refuse("grid.axes", "empty");
    this.edges = axes.map((axis, k) => {
      if (!isObject(axis)) this._refuse(`grid.axes[${k}]`, "not an object");
      const where = `grid.axes[${k}].edges`;
      const edges = this._member(axis, "edges", true, where);
      if (edges.length < 2) this._refuse(where, "fewer than 2 edges");
      const row = new Float64Array(edges.length);
      edges.forEach((e, i) => {
        row[i] = this._edge(e, `${where}[${i}]`);
        if (i && !(row[i] > row[i - 1])) this._refuse(`${where}[${i}]`, "not above the edge before it");
      });
      return row;
    });
    const jvalues = this._member(this._member(doc, "actions", false, "actions"), "values", true, "actions.values");
    if (!jvalues.length) this._refuse("actions.values", "empty");
    const values = jvalues.map((x, a) => this._number(x, `actions.values[${a}]`));
    const q = this._member(doc, "q", true, "q");
    this.cells = this.edges.map((e) => e.length - 1);
    let states = 1;
    for (const c of this.cells) { // checked against the rows before the product can grow past them
      if (states > Math.floor(q.length / c)) {
        states = -1;
        break;
      }
      states *= c;
    }
    if (states !== q.length) this._refuse("q", `${q.length} rows, not one per state of the grid`);
    this.strides = this.cells.map(() => 1);
    for (let k = this.cells.length - 2; k >= 0; k--) this.strides[k] = this.strides[k + 1] * this.cells[k + 1];
    const table = new Float64Array(q.length);
    const nudge = this.ties === "smallest-nudge";
    q.forEach((row, r) => {
      if (!Array.isArray(row)) this._refuse(`q[${r}]`, "not a list");
      if (row.length !== values.length) this._refuse(`q[${r}]`, `${row.length} values, not one per action`);
      const qs = row.map((x, a) => this._number(x, `q[${r}][${a}]`));
      let best = qs[0]; // max(row)
      for (let a = 1; a < qs.length; a++) if (qs[a] > best) best = qs[a];
      let sum = 0.0, tied = 0, first = -1;
      for (let a = 0; a < qs.length; a++) {
        if (qs[a] === best) {
          if (first < 0 || (nudge && Math.abs(values[a]) < Math.abs(values[first]))) first = a;
          sum += values[a];
          tied++;
        }
      }
      table[r] = expected ? sum / tied : values[first];
    });
    this.table = table;
  }

  /** The number of state variables a decision takes, in the policy's order. */
  get variables() {
    return this.edges.length;
  }

  /** The state index of the raw state variables (clipped to the grid's end cells). */
  state(variables) {
    if (variables.length !== this.edges.length) {
      throw new RangeError(`the policy has ${this.edges.length} state variables, got ${variables.length}`);
    }
    let s = 0;
    for (let k = 0; k < this.edges.length; k++) {
      const a = this.edges[k], x = variables[k], c = this.cells[k];
      let lo = 0, hi = a.length;
      while (lo < hi) { // bisect_right: NaN compares false, so it goes past every edge
        const mid = (lo + hi) >> 1;
        if (x < a[mid]) hi = mid;
        else lo = mid + 1;
      }
      const i = lo - 1;
      s += this.strides[k] * (i < 0 ? 0 : i >= c ? c - 1 : i);
    }
    return s;
  }

  /** The action value for the raw state variables. */
  decide(variables) {
    const s = this.state(variables), n = this.table.length;
    const i = s < 0 ? s + n : s; // a Python list's negative index
    return i >= 0 && i < n ? this.table[i] : NaN;
  }
}
