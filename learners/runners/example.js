// Example: one state per line on standard input -> one action per line on standard output.
//
//     node example.js policy.json < states.txt          (package.json beside it: "type": "module")
//
// Options: --expected (the expected action instead of the greedy one), --bench N (time N
// decisions over the states read, print ns/decision), --echo (print each number as read: a check
// of number reading and printing), --each (each input line names a policy file: print "refused"
// and the message, or "ok" and the actions for five probe states; a check of the malformed-policy
// contract). Bad input: a message on stderr, exit status 2. Each answer
// is written as soon as its line is read, so a game can keep this running as a co-process.
import { readFileSync } from "node:fs";
import { StringDecoder } from "node:string_decoder";
import { PolicyError, PolicyRunner, formatNumber, parseNumber } from "./policy_runner.js";

function load(path, expected) {
  let bytes;
  try {
    bytes = readFileSync(path);
  } catch {
    throw new PolicyError(`${path}: cannot read the policy file`);
  }
  return PolicyRunner.fromBytes(bytes, path, { expected });
}

/** The token as text for a terminal: control characters (C0, DEL, C1) as \\xNN. */
function shown(token) {
  return token.replace(/[\x00-\x1f\x7f-\x9f]/g, (c) => "\\x" + c.charCodeAt(0).toString(16).padStart(2, "0"));
}

const PROBES = [0, -1e300, 1e300, 0.5, -0.5];

function each(expected) { // --each: each input line names a policy file (a check of the contract)
  const lines = readFileSync(0, "utf8").split("\n");
  if (lines[lines.length - 1] === "") lines.pop();
  const out = lines.map((path) => {
    try {
      const runner = load(path, expected);
      return "ok " + PROBES.map((x) => formatNumber(runner.decide(runner.edges.map(() => x)))).join(" ");
    } catch (exc) {
      if (!(exc instanceof PolicyError)) throw exc;
      return "refused " + exc.message;
    }
  });
  process.stdout.write(out.map((line) => line + "\n").join(""));
  return 0;
}

function main(argv) {
  let path, expected = false, echo = false, bench = 0, check = false;
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === "--expected") expected = true;
    else if (argv[i] === "--echo") echo = true;
    else if (argv[i] === "--each") check = true;
    else if (argv[i] === "--bench" && i + 1 < argv.length) bench = Number(argv[++i]);
    else if (path === undefined) path = argv[i];
    else path = null;
  }
  if (!path) {
    process.stderr.write("usage: example.js POLICY.json [--expected] [--bench N] [--echo] [--each] < states\n");
    return 2;
  }
  if (check) return each(expected);
  let runner;
  try {
    runner = load(path, expected);
  } catch (exc) {
    process.stderr.write(exc.message + "\n");
    return 2;
  }
  // one answer per line as the lines arrive (a game can keep this running as a co-process)
  const states = [];
  let n = 0, pending = "";
  const decoder = new StringDecoder("utf8");
  const finish = (status) => {
    if (bench && states.length && !status) {
      let sum = 0;
      const t0 = process.hrtime.bigint();
      for (let k = 0, s = 0; k < bench; k++) {
        sum += runner.decide(states[s]);
        if (++s === states.length) s = 0;
      }
      const ns = Number(process.hrtime.bigint() - t0) / bench;
      process.stdout.write(`bench: ${bench} decisions, ${ns.toFixed(1)} ns/decision (checksum ${sum})\n`);
    }
    process.exitCode = status;
    process.stdin.destroy();
  };
  const lines = (text, last) => { // the answers to the complete lines of text; false after a bad line
    const parts = (pending + text).split("\n");
    pending = last ? "" : parts.pop();
    if (last && parts[parts.length - 1] === "") parts.pop();
    const out = [];
    for (const line of parts) {
      const answer = one(line, ++n);
      if (answer === null) {
        if (out.length) process.stdout.write(out.join("\n") + "\n");
        return false;
      }
      if (answer !== undefined) out.push(answer);
    }
    if (out.length) process.stdout.write(out.join("\n") + "\n"); // synchronous for files and pipes
    return true;
  };
  const one = (line, number) => { // the answer's text, undefined (nothing to print) or null (stop)
    const state = [];
    for (const token of line.split(/[ \t\r\v\f]+/).filter((t) => t !== "")) {
      const x = parseNumber(token);
      if (x === undefined) {
        process.stderr.write(`line ${number}: not a number: '${shown(token)}'\n`);
        return null;
      }
      state.push(x);
    }
    if (echo) return state.map(formatNumber).join(" ");
    if (state.length !== runner.variables) {
      process.stderr.write(`line ${number}: expected ${runner.variables} numbers, got ${state.length}\n`);
      return null;
    }
    if (bench) {
      states.push(state);
      return undefined;
    }
    return formatNumber(runner.decide(state));
  };
  let done = false;
  process.stdin.on("data", (chunk) => {
    if (!done && !lines(decoder.write(chunk), false)) {
      done = true;
      finish(2);
    }
  });
  process.stdin.on("end", () => {
    if (done) return;
    done = true;
    const rest = decoder.end();
    finish(rest || pending ? (lines(rest, true) ? 0 : 2) : 0);
  });
  return undefined;
}

const status = main(process.argv.slice(2));
if (status !== undefined) process.exitCode = status;
