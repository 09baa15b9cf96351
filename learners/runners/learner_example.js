// Example: one "state... reward done" line on standard input -> one action (or "end") per line out.
//
//     node learner_example.js policy.json [--save learnt.json] [--bench N] < steps.txt
//
// Each output line is flushed as it is written. --save FILE: write the learnt policy at the end
// (also after a bad line); --bench N: time N steps over the lines read (over and over, learning on),
// print ns/step. Bad input: a message on stderr, exit status 2.
import { readFileSync, renameSync, writeFileSync } from "node:fs";
import { createInterface } from "node:readline";
import { Learner, LearnerError, Pcg32, formatNumber, logInt, parseNumber } from "./learner.js";

function parse(line, width) {
  const tokens = line.split(/[ \t\r\v\f]+/).filter((t) => t !== "");
  if (tokens.length !== width) {
    throw new RangeError(`expected ${width} fields (the state variables, reward, done), got ${tokens.length}`);
  }
  const numbers = [];
  for (const t of tokens.slice(0, -1)) {
    const x = parseNumber(t);
    if (x === undefined) throw new RangeError(`not a number: '${t}'`);
    numbers.push(x);
  }
  const done = tokens[tokens.length - 1];
  if (done !== "0" && done !== "1" && done !== "2") throw new RangeError(`done must be 0, 1 or 2, got '${done}'`);
  return [numbers.slice(0, -1), numbers[numbers.length - 1], Number(done)];
}

function save(learner, path) {
  writeFileSync(path + ".tmp", learner.toText());
  renameSync(path + ".tmp", path);
}

// --vectors: PCG32's first outputs and log_int for the test vectors of learners/rng.py
const SEEDS = [[42, 54], [2026, 0], [9007199254740991, 9007199254740991]];
const LOGS = [1, 2, 3, 10, 1000, 10001, 2147483647, 4294967297, 4503599627382841, 9007199254740991];

function vectors() {
  for (const [seed, stream] of SEEDS) {
    const rng = new Pcg32(seed, stream);
    process.stdout.write(Array.from({ length: 6 }, () => rng.next()).join(" ") + "\n");
  }
  process.stdout.write(LOGS.map((n) => formatNumber(logInt(n))).join(" ") + "\n");
}

async function main(argv) {
  if (argv.includes("--vectors")) { vectors(); return 0; }
  let path, savePath, bench = 0;
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === "--save" && i + 1 < argv.length) savePath = argv[++i];
    else if (argv[i] === "--bench" && i + 1 < argv.length) bench = Number(argv[++i]);
    else if (path === undefined) path = argv[i];
    else path = null;
  }
  if (!path) {
    process.stderr.write("usage: learner_example.js POLICY.json [--save FILE] [--bench N] < steps\n");
    return 2;
  }
  let text, learner;
  try {
    text = readFileSync(path, "utf8");
  } catch {
    process.stderr.write(`${path}: no such policy file\n`);
    return 2;
  }
  try {
    learner = Learner.fromText(text, path);
  } catch (exc) {
    if (!(exc instanceof LearnerError)) throw exc;
    process.stderr.write(exc.message + "\n");
    return 2;
  }
  const width = learner.variables + 2;
  const steps = [];
  let n = 0, status = 0;
  for await (const line of createInterface({ input: process.stdin, crlfDelay: Infinity })) {
    n++;
    try {
      const [x, r, done] = parse(line, width);
      if (bench) { steps.push([x, r, done]); continue; }
      const a = learner.step(x, r, done);
      process.stdout.write((a === null ? "end" : formatNumber(a)) + "\n");
    } catch (exc) {
      if (!(exc instanceof RangeError)) throw exc;
      process.stderr.write(`line ${n}: ${exc.message}\n`);
      status = 2;
      break;
    }
  }
  if (bench && steps.length && !status) {
    let sum = 0, k = 0;
    const fresh = Learner.fromText(text, path);
    const t0 = process.hrtime.bigint();
    for (let i = 0; i < bench; i++) { // the lines over and over: a start line is then a step like any other
      const [x, r, done] = steps[k];
      sum += fresh.stepIndex(x, r, done);
      if (++k === steps.length) k = 0;
    }
    const ns = Number(process.hrtime.bigint() - t0) / bench;
    process.stdout.write(`bench: ${bench} steps, ${ns.toFixed(1)} ns/step (checksum ${sum})\n`);
  }
  if (savePath) save(learner, savePath);
  return status;
}

process.exitCode = await main(process.argv.slice(2));
