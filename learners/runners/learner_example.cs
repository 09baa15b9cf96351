// Example: one "state... reward done" line on standard input -> one action (or "end") per line out.
//
//     mcs -r:System.Numerics.dll -out:learner_example.exe learner_example.cs learner.cs policy_runner.cs
//     mono learner_example.exe policy.json [--save learnt.json] [--bench N] < steps.txt
//
// Each output line is flushed. --save FILE: write the learnt policy at the end (also after a bad
// line); --bench N: time N steps over the lines read (over and over, learning on), print ns/step,
// after a warm-up pass. Bad input: a message on stderr, exit status 2.
using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.IO;
using System.Text;

static class LearnerExample
{
    static readonly char[] Space = { ' ', '\t', '\r', '\v', '\f' };

    static string Parse(string line, int width, out double[] x, out double r, out int done)
    {
        x = null;
        r = 0.0;
        done = 0;
        string[] tokens = line.Split(Space, StringSplitOptions.RemoveEmptyEntries);
        if (tokens.Length != width)
            return "expected " + width + " fields (the state variables, reward, done), got " + tokens.Length;
        x = new double[width - 2];
        for (int i = 0; i + 1 < width; i++)
        {
            double v;
            if (!Steer.PolicyRunner.TryParseNumber(tokens[i], out v)) return "not a number: '" + tokens[i] + "'";
            if (i + 2 < width) x[i] = v;
            else r = v;
        }
        string d = tokens[width - 1];
        if (d != "0" && d != "1" && d != "2") return "done must be 0, 1 or 2, got '" + d + "'";
        done = d[0] - '0';
        return null;
    }

    // --vectors: PCG32's first outputs and log_int for the test vectors of learners/rng.py
    static void Vectors()
    {
        ulong[,] seeds = { { 42, 54 }, { 2026, 0 }, { 9007199254740991, 9007199254740991 } };
        long[] logs = { 1, 2, 3, 10, 1000, 10001, 2147483647, 4294967297, 4503599627382841, 9007199254740991 };
        for (int i = 0; i < 3; i++)
        {
            var rng = new Steer.Pcg32(seeds[i, 0], seeds[i, 1]);
            var parts = new List<string>();
            for (int k = 0; k < 6; k++) parts.Add(rng.Next().ToString(System.Globalization.CultureInfo.InvariantCulture));
            Console.Out.Write(string.Join(" ", parts) + "\n");
        }
        var logParts = new List<string>();
        foreach (long n in logs) logParts.Add(Steer.PolicyRunner.FormatNumber(Steer.Learner.LogInt(n)));
        Console.Out.Write(string.Join(" ", logParts) + "\n");
    }

    static int Main(string[] args)
    {
        if (Array.IndexOf(args, "--vectors") >= 0) { Vectors(); return 0; }
        string path = null, save = null;
        long bench = 0;
        bool usage = false;
        for (int i = 0; i < args.Length; i++)
        {
            if (args[i] == "--save" && i + 1 < args.Length) save = args[++i];
            else if (args[i] == "--bench" && i + 1 < args.Length) bench = long.Parse(args[++i]);
            else if (path == null) path = args[i];
            else usage = true;
        }
        if (path == null || usage)
        {
            Console.Error.WriteLine("usage: learner_example.exe POLICY.json [--save FILE] [--bench N] < steps");
            return 2;
        }
        Steer.Learner learner;
        try { learner = Steer.Learner.Load(path); }
        catch (Steer.LearnerException e) { Console.Error.WriteLine(e.Message); return 2; }
        var input = new StreamReader(Console.OpenStandardInput(), new UTF8Encoding(false));
        var output = new StreamWriter(Console.OpenStandardOutput(), new UTF8Encoding(false)) { NewLine = "\n", AutoFlush = true };
        int width = learner.Variables + 2, status = 0;
        var steps = new List<Tuple<double[], double, int>>();
        string line;
        long n = 0;
        while ((line = input.ReadLine()) != null)
        {
            n++;
            double[] x;
            double r;
            int done;
            string problem = Parse(line, width, out x, out r, out done);
            if (problem == null && bench > 0) { steps.Add(Tuple.Create(x, r, done)); continue; }
            int a = -1;
            if (problem == null)
            {
                try { a = learner.Step(x, r, done); }
                catch (ArgumentException e) { problem = e.Message; }
            }
            if (problem != null)
            {
                Console.Error.WriteLine("line " + n + ": " + problem);
                status = 2;
                break;
            }
            output.WriteLine(a < 0 ? "end" : Steer.PolicyRunner.FormatNumber(learner.Value(a)));
        }
        if (bench > 0 && steps.Count > 0 && status == 0)
        {
            long sum = 0;
            var warm = Steer.Learner.Load(path);
            foreach (var st in steps) sum += warm.Step(st.Item1, st.Item2, st.Item3);
            var fresh = Steer.Learner.Load(path);
            var clock = Stopwatch.StartNew();
            for (long i = 0, j = 0; i < bench; i++)
            {
                var st = steps[(int)j];
                sum += fresh.Step(st.Item1, st.Item2, st.Item3);
                if (++j == steps.Count) j = 0;
            }
            double ns = clock.Elapsed.TotalMilliseconds * 1e6 / bench;
            output.WriteLine("bench: " + bench + " steps, " + ns.ToString("F1", System.Globalization.CultureInfo.InvariantCulture)
                             + " ns/step (checksum " + sum + ")");
        }
        if (save != null) learner.Save(save);
        return status;
    }
}
