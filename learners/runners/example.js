// Example: one state per line on standard input -> one action per line on standard output.
//
//     node example.js policy.json < states.txt          (package.json beside it: "type": "module")
//
// Options: --expected (the expected action instead of the greedy one), --bench N (time N
// decisions over the states read, print ns/decision), --echo (print each number as read: a check
// of number reading and printing). Bad input: a message on stderr, exit status 2.
import { readFileSync } from "node:fs";
import { PolicyError, PolicyRunner, formatNumber, parseNumber } from "./policy_runner.js";

function main(argv) {
  let path, expected = false, echo = false, bench = 0;
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === "--expected") expected = true;
    else if (argv[i] === "--echo") echo = true;
    else if (argv[i] === "--bench" && i + 1 < argv.length) bench = Number(argv[++i]);
    else if (path === undefined) path = argv[i];
    else path = null;
  }
  if (!path) {
    process.stderr.write("usage: example.js POLICY.json [--expected] [--bench N] [--echo] < states\n");
    return 2;
  }
  let runner;
  try {
    runner = PolicyRunner.fromText(readFileSync(path, "utf8"), path, { expected });
  } catch (exc) {
    if (exc instanceof PolicyError) process.stderr.write(exc.message + "\n");
    else process.stderr.write(`${path}: cannot read the policy file\n`);
    return 2;
  }
  const lines = readFileSync(0, "utf8").split("\n");
  if (lines[lines.length - 1] === "") lines.pop();
  const out = [], states = [];
  let status = 0;
  for (let n = 0; n < lines.length; n++) {
    const tokens = lines[n].split(/[ \t\r\v\f]+/).filter((t) => t !== "");
    const state = [];
    for (const token of tokens) {
      const x = parseNumber(token);
      if (x === undefined) {
        process.stderr.write(`line ${n + 1}: not a number: '${token}'\n`);
        status = 2;
        break;
      }
      state.push(x);
    }
    if (status) break;
    if (echo) {
      out.push(state.map(formatNumber).join(" "));
    } else if (state.length !== runner.variables) {
      process.stderr.write(`line ${n + 1}: expected ${runner.variables} numbers, got ${state.length}\n`);
      status = 2;
      break;
    } else if (bench) {
      states.push(state);
    } else {
      out.push(formatNumber(runner.decide(state)));
    }
  }
  if (out.length) process.stdout.write(out.join("\n") + "\n");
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
  return status;
}

process.exitCode = main(process.argv.slice(2));
