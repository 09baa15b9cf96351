// Example: one state per line on standard input -> one action per line on standard output.
//
//     mcs -r:System.Numerics.dll -out:example.exe example.cs policy_runner.cs
//     mono example.exe policy.json < states.txt            (or: dotnet run, with both files)
//
// Options: --expected (the expected action instead of the greedy one), --bench N (time N
// decisions over the states read, print ns/decision), --echo (print each number as read: a check
// of number reading and printing), --each (each input line names a policy file: print "refused"
// and the message, or "ok" and the actions for five probe states; a check of the malformed-policy
// contract). Bad input: a message on stderr, exit status 2. Each answer
// is flushed as soon as its line is read, so a game can keep this running as a co-process.
using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.IO;
using System.Text;

static class Example
{
    static readonly char[] Space = { ' ', '\t', '\r', '\v', '\f' };

    // --each: each input line names a policy file; "refused MESSAGE", or "ok" and the actions for
    // the probe states (every variable 0, -1e300, 1e300, 0.5, -0.5): a check of the contract
    static int Each(bool expected, TextReader input, TextWriter output)
    {
        double[] probes = { 0.0, -1e300, 1e300, 0.5, -0.5 };
        string path;
        while ((path = input.ReadLine()) != null)
        {
            Steer.PolicyRunner runner;
            try { runner = Steer.PolicyRunner.Load(path, expected); }
            catch (Steer.PolicyException e) { output.WriteLine("refused " + e.Message); continue; }
            var line = new StringBuilder("ok");
            foreach (double x in probes)
            {
                var state = new double[runner.Variables];
                for (int k = 0; k < state.Length; k++) state[k] = x;
                line.Append(" ").Append(Steer.PolicyRunner.FormatNumber(runner.Decide(state)));
            }
            output.WriteLine(line.ToString());
        }
        output.Flush();
        return 0;
    }

    // The token as text for a terminal: control characters (C0, DEL, C1) as \xNN
    static string Shown(string token)
    {
        var b = new StringBuilder();
        foreach (char c in token)
        {
            if (c < 0x20 || (c >= 0x7f && c <= 0x9f)) b.Append("\\x").Append(((int)c).ToString("x2"));
            else b.Append(c);
        }
        return b.ToString();
    }

    static int Main(string[] args)
    {
        string path = null;
        bool expected = false, echo = false, usage = false, each = false;
        long bench = 0;
        for (int i = 0; i < args.Length; i++)
        {
            if (args[i] == "--expected") expected = true;
            else if (args[i] == "--echo") echo = true;
            else if (args[i] == "--each") each = true;
            else if (args[i] == "--bench" && i + 1 < args.Length) bench = long.Parse(args[++i]);
            else if (path == null) path = args[i];
            else usage = true;
        }
        if (path == null || usage)
        {
            Console.Error.WriteLine("usage: example.exe POLICY.json [--expected] [--bench N] [--echo] [--each] < states");
            return 2;
        }
        var input = new StreamReader(Console.OpenStandardInput(), new UTF8Encoding(false));
        var output = new StreamWriter(Console.OpenStandardOutput(), new UTF8Encoding(false), 1 << 16);
        output.NewLine = "\n";
        if (each) return Each(expected, input, output);
        Steer.PolicyRunner runner;
        try { runner = Steer.PolicyRunner.Load(path, expected); }
        catch (Steer.PolicyException e) { Console.Error.WriteLine(e.Message); return 2; }
        var states = new List<double[]>();
        int status = 0, n = 0;
        string line;
        while (status == 0 && (line = input.ReadLine()) != null)
        {
            n++;
            string[] tokens = line.Split(Space, StringSplitOptions.RemoveEmptyEntries);
            var state = new double[tokens.Length];
            for (int t = 0; t < tokens.Length; t++)
            {
                if (Steer.PolicyRunner.TryParseNumber(tokens[t], out state[t])) continue;
                output.Flush();
                Console.Error.WriteLine("line " + n + ": not a number: '" + Shown(tokens[t]) + "'");
                status = 2;
                break;
            }
            if (status != 0) break;
            if (echo)
            {
                output.WriteLine(string.Join(" ", Array.ConvertAll(state, Steer.PolicyRunner.FormatNumber)));
                output.Flush();
            }
            else if (state.Length != runner.Variables)
            {
                output.Flush();
                Console.Error.WriteLine("line " + n + ": expected " + runner.Variables + " numbers, got " + state.Length);
                status = 2;
            }
            else if (bench > 0) states.Add(state);
            else
            {
                output.WriteLine(Steer.PolicyRunner.FormatNumber(runner.Decide(state)));
                output.Flush();  // each answer as soon as its line is read: a game can run this as a co-process
            }
        }
        if (bench > 0 && states.Count > 0 && status == 0)
        {
            double sum = 0.0;
            bool two = runner.Variables == 2;
            for (int warm = 0; warm < 2; warm++)  // the first pass lets the JIT compile Decide
            {
                var clock = Stopwatch.StartNew();
                for (long k = 0, s = 0; k < bench; k++)
                {
                    double[] x = states[(int)s];
                    sum += two ? runner.Decide(x[0], x[1]) : runner.Decide(x);
                    if (++s == states.Count) s = 0;
                }
                double ns = clock.Elapsed.TotalMilliseconds * 1e6 / bench;
                if (warm == 1)
                    output.WriteLine("bench: " + bench + " decisions, " + ns.ToString("F1", System.Globalization.CultureInfo.InvariantCulture)
                                     + " ns/decision (checksum " + sum.ToString(System.Globalization.CultureInfo.InvariantCulture) + ")");
            }
        }
        output.Flush();
        return status;
    }
}
