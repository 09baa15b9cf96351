// Steer policy runner for JavaScript (an ES module, no dependencies): raw state variables -> action.
//
// The same semantics as learners/policy_runner.py, bit for bit: the cell of each variable is
// bisect_right(edges, x) - 1 clipped to the grid's end cells (NaN goes to the last cell), the
// greedy action is the lowest index among the tied maxima of Q, the expected action is the sum of
// the tied values (in index order, from 0.0) divided by their number.
//
//     import { PolicyRunner } from "./policy_runner.js";
//     const runner = PolicyRunner.fromText(await (await fetch("policy.json")).text(), "policy.json");
//     const nudge = runner.decide([d, v]);            // e.g. -20 (degrees)
//
// A malformed file throws PolicyError with the Python runner's one-line message.

export class PolicyError extends Error {}

const NUMBER = /^[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf|infinity|nan)$/i;
const CONSTANT = /"(?:[^"\\]|\\.)*"|(-?Infinity|NaN)/g; // outside strings: what Python's json calls constants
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

function isObject(x) {
  return x !== null && typeof x === "object" && !Array.isArray(x);
}

export class PolicyRunner {
  /** Parse a steer-policy JSON text (version 1); name is used in messages (e.g. the file's path). */
  static fromText(text, name = "policy.json", { expected = false } = {}) {
    let doc;
    try {
      // JSON "-0" is Python's int 0, which is +0.0 (JSON.parse would give -0)
      doc = JSON.parse(text.replace(/([[,:]\s*)-0(?=\s*[,\]}])/g, "$10"));
    } catch (exc) {
      const constant = [...text.matchAll(CONSTANT)].find((m) => m[1]);
      if (constant) throw new PolicyError(`${constant[1]} is not allowed in a policy file`);
      throw new PolicyError(`${name}: not valid JSON (${exc.message.split("\n")[0]})`);
    }
    return new PolicyRunner(doc, name, expected);
  }

  /** From a parsed document (JSON.parse of the file). */
  constructor(doc, name = "policy.json", expected = false) {
    this.name = name;
    const v = isObject(doc) ? doc.version : undefined;
    if (!isObject(doc) || doc.format !== "steer-policy" || !(v === 1 || v === true)) {
      throw new PolicyError(`${name}: not a version-1 steer-policy file`);
    }
    this._build(doc, expected);
  }

  _get(obj, key) {
    if (!isObject(obj)) this._type(`cannot look up '${key}' in a JSON ${Array.isArray(obj) ? "array" : typeof obj}`);
    if (!Object.prototype.hasOwnProperty.call(obj, key)) {
      throw new PolicyError(`${this.name}: malformed steer-policy file (KeyError: '${key}')`);
    }
    return obj[key];
  }

  _type(what) {
    throw new PolicyError(`${this.name}: malformed steer-policy file (TypeError: ${what})`);
  }

  _list(x, what) {
    if (!Array.isArray(x)) this._type(`'${what}' is not a list`);
    return x;
  }

  _float(x) { // Python's float(): numbers, booleans and numeric strings
    if (typeof x === "number") return x;
    if (typeof x === "boolean") return x ? 1 : 0;
    if (typeof x === "string") {
      const value = parseNumber(x.replace(SPACE, ""));
      if (value === undefined) throw new PolicyError(`could not convert string to float: '${x}'`);
      return value;
    }
    return this._type("float() argument must be a string or a real number");
  }

  _build(doc, expected) {
    const axes = this._list(this._get(this._get(doc, "grid"), "axes"), "axes");
    this.edges = axes.map((axis) => Float64Array.from(this._list(this._get(axis, "edges"), "edges"), (e) => this._float(e)));
    this.cells = this.edges.map((e) => e.length - 1);
    this.strides = this.cells.map(() => 1);
    for (let k = this.cells.length - 2; k >= 0; k--) this.strides[k] = this.strides[k + 1] * this.cells[k + 1];
    const values = this._list(this._get(this._get(doc, "actions"), "values"), "values").map((x) => this._float(x));
    const q = this._list(this._get(doc, "q"), "q");
    const table = new Float64Array(q.length);
    q.forEach((row, r) => {
      if (!Array.isArray(row)) this._type("a row of 'q' is not a list");
      if (!values.length || row.length !== values.length) this._shape();
      if (row.some((x) => typeof x !== "number" && typeof x !== "boolean")) this._type("a Q value is not a number");
      const qs = row.map((x) => this._float(x));
      let best = qs[0]; // max(row): the first of the largest
      for (let a = 1; a < qs.length; a++) if (qs[a] > best) best = qs[a];
      let sum = 0.0, tied = 0, first = -1;
      for (let a = 0; a < qs.length; a++) {
        if (qs[a] === best) {
          if (first < 0) first = a;
          sum += values[a];
          tied++;
        }
      }
      table[r] = expected ? sum / tied : values[first];
    });
    if (!this.cells.length || table.length !== this.strides[0] * this.cells[0]) this._shape();
    this.table = table;
  }

  _shape() {
    throw new PolicyError(`${this.name}: table shape does not match the grid and actions`);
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
