// Steer run-time learner for C# (Unity, Godot 4 .NET, any .NET; C# 7, the base class library only):
// SARSA(0) in the game.
//
// The same learner as learners/live.py, bit for bit: the policy's grid (cells [edge, next edge),
// clipped to the end cells), SARSA(0) with alpha = 1/n(s, a) and the policy's gamma, the selection
// rules egreedy / ucb / eta-ucb with the per-state counters, random draws from PCG32 and UCB's
// logarithm from LogInt (both specified in learners/rng.py). Numbers are read and printed with
// policy_runner.cs's exact routines (Steer.PolicyRunner.TryParseNumber / FormatNumber): compile
// the two files together.
//
//     var learner = Steer.Learner.Load("policy.json");     // Unity: FromText(asset.text, "policy.json")
//     int a = learner.Step(new[] { d, v }, 0.0, 0);         // an episode's first state: the action index
//     a = learner.Step(new[] { d, v }, reward, done);       // done 0 going on, 1 terminated, 2 truncated: -1
//     double nudge = learner.Value(a);
//     File.WriteAllText("learnt.json", learner.ToText());   // the policy, meta.learner holding ssd and rng
//
// A bad file throws Steer.LearnerException with the Python learner's one-line message.
using System;
using System.Collections.Generic;
using System.IO;
using System.Text;

namespace Steer
{
    public sealed class LearnerException : Exception
    {
        public LearnerException(string message) : base(message) { }
    }

    /// <summary>PCG32 (PCG-XSH-RR 64/32): pcg32_srandom_r and pcg32_random_r of the reference.</summary>
    public sealed class Pcg32
    {
        public ulong State, Inc;

        public Pcg32(ulong seed, ulong stream)
        {
            State = 0UL;
            Inc = (stream << 1) | 1UL;
            Next();
            State += seed;
            Next();
        }

        public uint Next()
        {
            ulong old = State;
            State = unchecked(old * 6364136223846793005UL + Inc);
            uint x = (uint)(((old >> 18) ^ old) >> 27);
            int rot = (int)(old >> 59);
            return (x >> rot) | (x << ((-rot) & 31));
        }

        /// <summary>A uniform draw in [0, 1): Next() * 2^-32.</summary>
        public double Random() { return Next() * 2.3283064365386963e-10; }
    }

    public sealed class Learner
    {
        // ---- ln n for integers 1 <= n < 2^53 (learners/rng.py log_int: fdlibm's kernel) ----------

        public static double LogInt(long n)
        {
            int k = 0;
            long p = 1;
            while (p <= n / 2) { p *= 2; k++; }
            double m = (double)n / (double)p;
            if (m >= 1.4142135623730951) { m *= 0.5; k++; }
            double f = m - 1.0, s = f / (2.0 + f), z = s * s, w = z * z;
            double t1 = w * (3.999999999940941908e-01 + w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01));
            double t2 = z * (6.666666666666735130e-01 + w * (2.857142874366239149e-01 + w * (1.818357216161805012e-01
                        + w * 1.479819860511658591e-01)));
            double r = t2 + t1, hfsq = 0.5 * f * f, dk = k;
            return dk * 6.93147180369123816490e-01 - ((hfsq - (s * (hfsq + r) + dk * 1.90821492927058770002e-10)) - f);
        }

        // ---- JSON as Python's json module reads it, keeping each value's text span ---------------

        sealed class Node
        {
            public char K;  // o a s n b z
            public double Num;
            public bool IsInt, Truth;
            public string Str, Raw;
            public int Start, End;
            public List<Node> Items = new List<Node>();
            public List<Node> Keys = new List<Node>();

            public Node Get(string key)
            {
                if (K != 'o') return null;
                for (int j = Keys.Count - 1; j >= 0; j--) if (Keys[j].Str == key) return Items[j];
                return null;
            }
        }

        sealed class Json
        {
            readonly string t, name;
            int i;

            public Json(string text, string name) { t = text; this.name = name; }

            LearnerException Bad(string what)
            {
                return new LearnerException(name + ": not valid policy JSON (" + what + ": char " + i + ")");
            }

            void Ws() { while (i < t.Length && (t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) i++; }

            public Node Document()
            {
                Ws();
                Node v = Value(0);
                Ws();
                if (i != t.Length) throw Bad("Extra data");
                return v;
            }

            bool At(string w) { return string.CompareOrdinal(t, i, w, 0, w.Length) == 0 && i + w.Length <= t.Length; }

            Node Value(int depth)
            {
                if (depth > 64) throw new LearnerException(name + ": nested more than 64 levels deep");
                if (i >= t.Length) throw Bad("Expecting value");
                int start = i;
                char c = t[i];
                if (c == '{' || c == '[') return Container(depth, c == '{');
                if (c == '"') return String();
                if (At("true") || At("false")) { bool v = At("true"); i += v ? 4 : 5; return new Node { K = 'b', Truth = v, Start = start, End = i }; }
                if (At("null")) { i += 4; return new Node { K = 'z', Start = start, End = i }; }
                if (At("NaN") || At("Infinity") || At("-Infinity")) throw Bad("NaN or Infinity is not allowed");
                int p = i;
                if (p < t.Length && t[p] == '-') p++;
                if (p >= t.Length || !Digit(t[p])) throw Bad("Expecting value");
                if (t[p] == '0') p++;
                else while (p < t.Length && Digit(t[p])) p++;
                bool isInt = true;
                if (p + 1 < t.Length && t[p] == '.' && Digit(t[p + 1]))
                {
                    isInt = false;
                    p++;
                    while (p < t.Length && Digit(t[p])) p++;
                }
                if (p < t.Length && (t[p] == 'e' || t[p] == 'E'))
                {
                    int q = p + 1;
                    if (q < t.Length && (t[q] == '+' || t[q] == '-')) q++;
                    if (q < t.Length && Digit(t[q]))
                    {
                        isInt = false;
                        p = q;
                        while (p < t.Length && Digit(t[p])) p++;
                    }
                }
                string raw = t.Substring(i, p - i);
                double num;
                PolicyRunner.TryParseNumber(raw, out num);
                i = p;
                return new Node { K = 'n', Num = num, IsInt = isInt, Raw = raw, Start = start, End = p };
            }

            static bool Digit(char c) { return c >= '0' && c <= '9'; }

            Node Container(int depth, bool isObject)
            {
                var v = new Node { K = isObject ? 'o' : 'a', Start = i };
                char close = isObject ? '}' : ']';
                i++;
                Ws();
                if (i < t.Length && t[i] == close) { i++; v.End = i; return v; }
                for (;;)
                {
                    if (isObject)
                    {
                        if (i >= t.Length || t[i] != '"') throw Bad("Expecting property name enclosed in double quotes");
                        v.Keys.Add(String());
                        Ws();
                        if (i >= t.Length || t[i] != ':') throw Bad("Expecting ':' delimiter");
                        i++;
                        Ws();
                    }
                    v.Items.Add(Value(depth + 1));
                    Ws();
                    if (i < t.Length && t[i] == ',') { i++; Ws(); continue; }
                    if (i < t.Length && t[i] == close) { i++; break; }
                    throw Bad("Expecting ',' delimiter");
                }
                v.End = i;
                return v;
            }

            Node String()
            {
                var v = new Node { K = 's', Start = i };
                var b = new StringBuilder();
                i++;
                for (;;)
                {
                    if (i >= t.Length) throw Bad("Unterminated string starting at");
                    char c = t[i++];
                    if (c == '"') break;
                    if (c < ' ') throw Bad("Invalid control character at");
                    if (c != '\\') { b.Append(c); continue; }
                    char e = i < t.Length ? t[i++] : '\0';
                    int at = "\"\\/bfnrt".IndexOf(e);
                    if (e != '\0' && at >= 0) { b.Append("\"\\/\b\f\n\r\t"[at]); continue; }
                    int u = 0;
                    for (int k = 0; k < 4; k++)
                    {
                        int h = e == 'u' && i < t.Length ? Uri.IsHexDigit(t[i]) ? Convert.ToInt32(t[i].ToString(), 16) : -1 : -1;
                        if (h < 0) throw Bad("Invalid \\escape");
                        u = u * 16 + h;
                        i++;
                    }
                    b.Append((char)u);
                }
                v.Str = b.ToString();
                v.End = i;
                return v;
            }
        }

        static string PyStr(string s)
        {
            char q = s.IndexOf('\'') >= 0 && s.IndexOf('"') < 0 ? '"' : '\'';
            var b = new StringBuilder();
            b.Append(q);
            foreach (char c in s)
            {
                if (c == q || c == '\\') b.Append('\\').Append(c);
                else if (c == '\n') b.Append("\\n");
                else if (c == '\r') b.Append("\\r");
                else if (c == '\t') b.Append("\\t");
                else if (c < ' ' || c == '\x7f') b.Append("\\x").Append(((int)c).ToString("x2"));
                else b.Append(c);
            }
            return b.Append(q).ToString();
        }

        static string PyRepr(Node v)
        {
            switch (v.K)
            {
                case 's': return PyStr(v.Str);
                case 'b': return v.Truth ? "True" : "False";
                case 'z': return "None";
                case 'n':
                    if (!v.IsInt) return PolicyRunner.FormatNumber(v.Num);
                    return v.Raw == "-0" ? "0" : v.Raw;
                case 'a':
                    var parts = new List<string>();
                    foreach (var x in v.Items) parts.Add(PyRepr(x));
                    return "[" + string.Join(", ", parts) + "]";
                default:
                    var members = new List<string>();
                    for (int j = 0; j < v.Items.Count; j++) members.Add(PyStr(v.Keys[j].Str) + ": " + PyRepr(v.Items[j]));
                    return "{" + string.Join(", ", members) + "}";
            }
        }

        static bool Finite(Node v) { return v != null && v.K == 'n' && !double.IsNaN(v.Num) && !double.IsInfinity(v.Num); }

        static string TupleRepr(double[] xs)
        {
            var parts = new List<string>();
            foreach (double x in xs) parts.Add(PolicyRunner.FormatNumber(x));
            return "(" + string.Join(", ", parts) + (xs.Length == 1 ? ",)" : ")");
        }

        static string Label(Node name) { return name.K == 's' ? PyStr(name.Str) : PyStr(PyRepr(name)); }

        static string TypeName(Node v)
        {
            switch (v.K)
            {
                case 's': return "str";
                case 'b': return "bool";
                case 'z': return "NoneType";
                case 'o': return "dict";
                default: return v.IsInt ? "int" : "float";
            }
        }

        // ---- the learner -------------------------------------------------------------------------

        double[][] edges;
        int[] cells, strides;
        bool clip;
        double[] values, q, ssd, scores, counts;
        long[] n;
        int S, A, rule;
        bool clockGlobal, roundRobin;
        double epsilon, c, gamma;
        long eta, seed, stream, updates;
        Pcg32 rng;
        int s = -1, a, pending = -1;
        string text, metaRest;
        Node actionsNode, gridNode;

        /// <summary>Load a learner's policy file (steer learner export, or saved by a learner).</summary>
        public static Learner Load(string path)
        {
            string text;
            try { text = File.ReadAllText(path, new UTF8Encoding(false)); }
            catch (FileNotFoundException) { throw new LearnerException(path + ": no such policy file"); }
            catch (Exception e) when (e is IOException || e is UnauthorizedAccessException)
            {
                throw new LearnerException(path + ": cannot read policy file");
            }
            return FromText(text, path);
        }

        /// <summary>From JSON text in memory; name is used in messages (e.g. the file's path).</summary>
        public static Learner FromText(string text, string name) { return new Learner(new Json(text, name).Document(), text, name); }

        /// <summary>How many state variables a step takes, in the policy's order.</summary>
        public int Variables { get { return edges.Length; } }

        /// <summary>The value of action index a (e.g. a steering nudge in degrees).</summary>
        public double Value(int action) { return values[action]; }

        Learner(Node doc, string text, string where)
        {
            if (doc.K != 'o') throw new LearnerException(where + ": not a JSON object");
            if (doc.Get("format") == null)
                throw new LearnerException(where + ": not a steer-policy file (no 'format' key; a policy is the policy.json a learning run writes)");
            foreach (string key in new[] { "format", "version", "grid", "actions", "q", "counts", "meta" })
                if (doc.Get(key) == null) throw new LearnerException(where + ": missing key '" + key + "'");
            Node format = doc.Get("format"), version = doc.Get("version");
            if (!(format.K == 's' && format.Str == "steer-policy"))
                throw new LearnerException(where + ": format is " + PyRepr(format) + ", expected 'steer-policy'");
            if (!(version.K == 'n' && version.Num == 1.0))
                throw new LearnerException(where + ": version " + PyRepr(version) + " not supported (this build reads 1)");
            ReadGrid(doc.Get("grid"), where + ".grid");
            ReadActions(doc.Get("actions"), where + ".actions");
            q = new double[S * A];
            ssd = new double[S * A];
            n = new long[S * A];
            scores = new double[A];
            counts = new double[A];
            ReadTable(doc.Get("q"), where + ".q", false);
            ReadTable(doc.Get("counts"), where + ".counts", true);
            Node meta = doc.Get("meta");
            if (meta.K != 'o') throw new LearnerException(where + ".meta: must be an object");
            Node learner = meta.Get("learner");
            if (learner == null)
                throw new LearnerException(where + ": meta.learner missing (a learner's policy comes from steer learner export)");
            string w = where + ".meta.learner";
            ReadSettings(learner, w);
            Node rows = learner.Get("ssd");
            if (rows != null)
            {
                bool ok = rows.K == 'a' && rows.Items.Count == S;
                for (int i = 0; ok && i < S; i++)
                {
                    Node row = rows.Items[i];
                    ok = row.K == 'a' && row.Items.Count == A;
                    for (int j = 0; ok && j < A; j++)
                    {
                        ok = Finite(row.Items[j]) && row.Items[j].Num >= 0.0;
                        if (ok) ssd[i * A + j] = row.Items[j].Num;
                    }
                }
                if (!ok) throw new LearnerException(w + ".ssd: expected " + S + " rows of " + A + " finite numbers ≥ 0");
            }
            rng = new Pcg32((ulong)seed, (ulong)stream);
            Node state = learner.Get("rng");
            if (state != null)
            {
                bool ok = state.K == 's' && state.Str.Length == 16;
                for (int i = 0; ok && i < 16; i++) ok = "0123456789abcdef".IndexOf(state.Str[i]) >= 0;
                if (!ok) throw new LearnerException(w + ".rng: must be 16 lowercase hexadecimal digits");
                rng.State = Convert.ToUInt64(state.Str, 16);
            }
            foreach (long k in n) updates += k;
            this.text = text;
            actionsNode = doc.Get("actions");
            gridNode = doc.Get("grid");
            var rest = new StringBuilder();
            for (int j = 0; j < meta.Items.Count; j++)
            {
                if (meta.Keys[j].Str == "learner") continue;
                rest.Append("  ").Append(Span(meta.Keys[j])).Append(": ").Append(Span(meta.Items[j])).Append(",\n");
            }
            metaRest = rest.ToString();
        }

        string Span(Node v) { return text.Substring(v.Start, v.End - v.Start); }

        void ReadGrid(Node g, string where)
        {
            if (g.K != 'o') throw new LearnerException(where + ": must be an object");
            Node axes = g.Get("axes");
            if (axes == null) throw new LearnerException(where + ": malformed grid (KeyError: 'axes')");
            if (axes.K != 'a') throw new LearnerException(where + ": malformed grid (TypeError: axes is not a list)");
            var all = new List<double[]>();
            for (int k = 0; k < axes.Items.Count; k++)
            {
                Node axis = axes.Items[k];
                if (axis.K != 'o') throw new LearnerException(where + ": malformed grid (TypeError: an axis is not an object)");
                foreach (string key in new[] { "name", "unit", "edges" })
                    if (axis.Get(key) == null) throw new LearnerException(where + ": malformed grid (KeyError: '" + key + "')");
                Node list = axis.Get("edges");
                if (list.K != 'a') throw new LearnerException(where + ": malformed grid (TypeError: edges is not a list)");
                var e = new double[list.Items.Count];
                for (int j = 0; j < e.Length; j++)
                {
                    Node x = list.Items[j];
                    if (x.K == 's' && (x.Str == "+inf" || x.Str == "-inf" || x.Str == "inf"))
                        e[j] = x.Str == "-inf" ? double.NegativeInfinity : double.PositiveInfinity;
                    else if (Finite(x)) e[j] = x.Num;
                    else
                    {
                        string r = PyRepr(x);
                        throw new LearnerException(where + ".axes[" + k + "].edges: edge must be a finite number or '+inf'/'-inf', got "
                                                   + (r.Length > 60 ? r.Substring(0, 60) : r));
                    }
                }
                string label = Label(axis.Get("name"));
                if (e.Length < 2) throw new LearnerException(where + ": axis " + label + ": needs at least 2 edges, got " + e.Length);
                for (int j = 1; j < e.Length; j++)
                    if (!(e[j] > e[j - 1]))
                        throw new LearnerException(where + ": axis " + label + ": edges must be strictly increasing, got " + TupleRepr(e));
                bool inner = false;
                for (int j = 1; j + 1 < e.Length; j++) inner |= double.IsInfinity(e[j]);
                if (inner || e[0] == double.PositiveInfinity || e[e.Length - 1] == double.NegativeInfinity)
                    throw new LearnerException(where + ": axis " + label + ": only the first edge may be -inf and the last +inf");
                all.Add(e);
            }
            if (all.Count == 0) throw new LearnerException(where + ": grid: needs at least one axis");
            Node outside = g.Get("outside");
            string mode = outside == null ? "clip" : outside.K == 's' ? outside.Str : null;
            if (mode != "clip" && mode != "report")
                throw new LearnerException(where + ": grid: outside must be 'clip' or 'report', got " + PyRepr(outside));
            clip = mode == "clip";
            edges = all.ToArray();
            cells = new int[edges.Length];
            strides = new int[edges.Length];
            for (int k = 0; k < edges.Length; k++) cells[k] = edges[k].Length - 1;
            strides[edges.Length - 1] = 1;
            for (int k = edges.Length - 2; k >= 0; k--) strides[k] = strides[k + 1] * cells[k + 1];
            S = strides[0] * cells[0];
        }

        void ReadActions(Node act, string where)
        {
            if (act.K != 'o') throw new LearnerException(where + ": must be an object");
            Node list = act.Get("values");
            if (list == null) throw new LearnerException(where + ": malformed action set (KeyError: 'values')");
            bool numbers = list.K == 'a';
            if (numbers) foreach (Node x in list.Items) numbers &= x.K == 'n';
            if (!numbers) throw new LearnerException(where + ".values: must be numbers, got " + PyRepr(list));
            foreach (string key in new[] { "name", "unit" })
                if (act.Get(key) == null) throw new LearnerException(where + ": malformed action set (KeyError: '" + key + "')");
            string label = Label(act.Get("name"));
            values = new double[list.Items.Count];
            bool finite = true;
            for (int j = 0; j < values.Length; j++) { values[j] = list.Items[j].Num; finite &= Finite(list.Items[j]); }
            if (values.Length == 0) throw new LearnerException(where + ": action set " + label + ": needs at least one value");
            if (!finite) throw new LearnerException(where + ": action set " + label + ": values must be finite, got " + TupleRepr(values));
            A = values.Length;
        }

        static bool IsCount(Node x)
        {
            if (x.K != 'n' || !x.IsInt) return false;
            if (x.Raw[0] == '-') return x.Raw == "-0";
            return x.Raw.Length < 19 || (x.Raw.Length == 19 && string.CompareOrdinal(x.Raw, "9223372036854775808") < 0);
        }

        void ReadTable(Node rows, string where, bool ints)
        {
            if (rows.K != 'a' || rows.Items.Count != S)
                throw new LearnerException(where + ": expected " + S + " rows of " + A + ", got "
                                           + (rows.K == 'a' ? rows.Items.Count.ToString() : TypeName(rows)) + " rows");
            for (int i = 0; i < S; i++)
            {
                Node row = rows.Items[i];
                if (row.K != 'a' || row.Items.Count != A) throw new LearnerException(where + "[" + i + "]: expected " + A + " values");
                for (int j = 0; j < A; j++)
                {
                    Node x = row.Items[j];
                    if (ints ? !IsCount(x) : !Finite(x))
                        throw new LearnerException(where + "[" + i + "]: bad value " + PyRepr(x) + " (expected a finite "
                                                   + (ints ? "count in [0, 2⁶³)" : "number") + ")");
                    if (ints) n[i * A + j] = x.Raw == "-0" ? 0 : long.Parse(x.Raw);
                    else q[i * A + j] = x.Num;
                }
            }
        }

        static bool Int53(Node v, int lo)
        {
            if (v == null || v.K != 'n' || !v.IsInt) return false;
            if (v.Raw[0] == '-') return lo == 0 && v.Raw == "-0";
            if (v.Raw.Length > 16 || (v.Raw.Length == 16 && string.CompareOrdinal(v.Raw, "9007199254740992") >= 0)) return false;
            return long.Parse(v.Raw) >= lo;
        }

        static bool OneOf(Node v, params string[] choices) { return v.K == 's' && Array.IndexOf(choices, v.Str) >= 0; }

        static long IntOf(Node v) { return v.Raw == "-0" ? 0 : long.Parse(v.Raw); }

        void ReadSettings(Node d, string w)
        {
            if (d.K != 'o') throw new LearnerException(w + ": must be an object");
            foreach (string key in new[] { "rule", "epsilon", "eta", "c", "clock", "gamma", "first_action", "seed", "stream" })
                if (d.Get(key) == null) throw new LearnerException(w + ": missing key '" + key + "'");
            if (!OneOf(d.Get("rule"), "egreedy", "ucb", "eta-ucb")) throw new LearnerException(w + ".rule: must be one of egreedy, ucb, eta-ucb");
            if (!OneOf(d.Get("clock"), "global", "state")) throw new LearnerException(w + ".clock: must be one of global, state");
            if (!OneOf(d.Get("first_action"), "rule", "round-robin"))
                throw new LearnerException(w + ".first_action: must be one of rule, round-robin");
            Node e = d.Get("epsilon"), g = d.Get("gamma"), cc = d.Get("c");
            if (!(e.K == 'n' && e.Num >= 0.0 && e.Num <= 1.0)) throw new LearnerException(w + ".epsilon: must be a number in [0, 1]");
            if (!(g.K == 'n' && g.Num >= 0.0 && g.Num <= 1.0)) throw new LearnerException(w + ".gamma: must be a number in [0, 1]");
            if (!(cc.K == 'n' && cc.Num >= 0.0 && cc.Num <= 1e300)) throw new LearnerException(w + ".c: must be a number in [0, 1e300]");
            if (!Int53(d.Get("eta"), 1)) throw new LearnerException(w + ".eta: must be an integer in [1, 2^53)");
            if (!Int53(d.Get("seed"), 0)) throw new LearnerException(w + ".seed: must be an integer in [0, 2^53)");
            if (!Int53(d.Get("stream"), 0)) throw new LearnerException(w + ".stream: must be an integer in [0, 2^53)");
            rule = Array.IndexOf(new[] { "egreedy", "ucb", "eta-ucb" }, d.Get("rule").Str);
            clockGlobal = d.Get("clock").Str == "global";
            roundRobin = d.Get("first_action").Str == "round-robin";
            epsilon = e.Num;
            gamma = g.Num;
            c = cc.Num;
            eta = IntOf(d.Get("eta"));
            seed = IntOf(d.Get("seed"));
            stream = IntOf(d.Get("stream"));
        }

        /// <summary>The state index of the raw state variables (-1: outside a "report" grid).</summary>
        public int State(double[] x)
        {
            int st = 0;
            for (int k = 0; k < edges.Length; k++)
            {
                double[] e = edges[k];
                int lo = 0, hi = e.Length, cl = cells[k];
                double v = x[k];
                while (lo < hi)
                {
                    int mid = (lo + hi) >> 1;
                    if (v < e[mid]) hi = mid;
                    else lo = mid + 1;
                }
                int i = lo - 1;
                if (i < 0 || i >= cl)
                {
                    if (i >= cl && double.IsPositiveInfinity(v) && double.IsPositiveInfinity(e[cl])) i = cl - 1;
                    else if (clip) i = i < 0 ? 0 : cl - 1;
                    else return -1;
                }
                st += i * strides[k];
            }
            return st;
        }

        int ArgmaxRandom(double[] row, int offset)
        {
            double best = row[offset];
            for (int b = 1; b < A; b++) if (row[offset + b] > best) best = row[offset + b];
            int tied = 0, first = -1;
            for (int b = 0; b < A; b++) if (row[offset + b] == best) { if (first < 0) first = b; tied++; }
            if (tied == 1) return first;
            int k = (int)(rng.Random() * tied);
            for (int b = first; ; b++) if (row[offset + b] == best && k-- == 0) return b;
        }

        double[] Visits(int st)
        {
            for (int b = 0; b < A; b++) counts[b] = n[st * A + b];
            if (pending == st) counts[a] += 1.0;
            return counts;
        }

        int Ucb(int st)
        {
            double[] cn = Visits(st);
            double total = 0.0;
            int zeros = 0;
            for (int b = 0; b < A; b++) { if (cn[b] == 0.0) zeros++; total += cn[b]; }
            if (zeros > 0)
            {
                for (int b = 0; b < A; b++) scores[b] = cn[b] == 0.0 ? 1.0 : 0.0;
                return ArgmaxRandom(scores, 0);
            }
            long u = clockGlobal ? updates : (long)total;
            double logTerm = c * LogInt(u + 1);
            for (int b = 0; b < A; b++) scores[b] = q[st * A + b] + Math.Sqrt(logTerm / cn[b]);
            return ArgmaxRandom(scores, 0);
        }

        int EtaUcb(int st)
        {
            double[] cn = Visits(st);
            long visit = 0;
            double low = double.PositiveInfinity;
            for (int b = 0; b < A; b++) { visit += (long)cn[b]; if (cn[b] < low) low = cn[b]; }
            if (A < 2 || visit == 0 || visit % eta != 0 || low < 2.0) return Ucb(st);
            int bas = st * A, a1 = 0;
            for (int b = 1; b < A; b++) if (q[bas + b] > q[bas + a1]) a1 = b;
            int a2 = a1 == 0 ? 1 : 0;
            for (int b = 0; b < A; b++) if (b != a1 && q[bas + b] > q[bas + a2]) a2 = b;
            long k1 = n[bas + a1], k2 = n[bas + a2];
            double v1 = k1 > 1 ? ssd[bas + a1] / (double)(k1 - 1) : double.NaN;
            double v2 = k2 > 1 ? ssd[bas + a2] / (double)(k2 - 1) : double.NaN;
            if (k1 < 2 || k2 < 2 || double.IsNaN(v1) || double.IsInfinity(v1) || double.IsNaN(v2) || double.IsInfinity(v2))
                return k1 <= k2 ? a1 : a2;
            return v1 / (double)(k1 * k1) > v2 / (double)(k2 * k2) ? a1 : a2;
        }

        int Select(int st)
        {
            int b;
            if (rule == 0)
            {
                if (rng.Random() < epsilon) b = Math.Min((int)(rng.Random() * A), A - 1);
                else b = ArgmaxRandom(q, st * A);
            }
            else b = rule == 1 ? Ucb(st) : EtaUcb(st);
            pending = st;
            return b;
        }

        void Update(int s0, int a0, double r, int s2, int a2, bool terminated)
        {
            int i = s0 * A + a0;
            double qsa = q[i];
            double target = terminated ? r : r + gamma * q[s2 * A + a2];
            double delta = target - qsa;
            long k = n[i] + 1;
            n[i] = k;
            double nq = qsa + delta / (double)k;
            q[i] = nq;
            ssd[i] += (target - nq) * delta;
            updates++;
        }

        /// <summary>One decision: the action index for x, or -1 when done ends the episode.
        /// A NaN state, a non-finite reward or a bad done throws ArgumentException.</summary>
        public int Step(double[] x, double reward, int done)
        {
            foreach (double v in x) if (double.IsNaN(v)) throw new ArgumentException("a state variable is NaN");
            int st = State(x);
            if (s < 0)
            {
                if (done != 0) throw new ArgumentException("an episode's first line must have done 0");
                if (st < 0) throw new ArgumentException("the state lies outside the grid");
                int first;
                if (roundRobin)
                {
                    long total = 0;
                    for (int b = 0; b < A; b++) total += n[st * A + b];
                    first = (int)(total % A);
                    pending = st;
                }
                else first = Select(st);
                s = st;
                a = first;
                return first;
            }
            if (double.IsNaN(reward) || double.IsInfinity(reward)) throw new ArgumentException("the reward is not finite");
            if (done == 1)
            {
                Update(s, a, reward, 0, 0, true);
                s = -1;
                pending = -1;
                return -1;
            }
            if (st < 0) throw new ArgumentException("the state lies outside the grid");
            int a2 = Select(st);
            Update(s, a, reward, st, a2, false);
            if (done == 2)
            {
                s = -1;
                pending = -1;
                return -1;
            }
            s = st;
            a = a2;
            return a2;
        }

        string Rows(double[] table, long[] ints, string indent)
        {
            var b = new StringBuilder("[\n");
            for (int st = 0; st < S; st++)
            {
                b.Append(indent).Append(" [");
                for (int k = 0; k < A; k++)
                {
                    if (k > 0) b.Append(", ");
                    b.Append(ints != null ? ints[st * A + k].ToString(System.Globalization.CultureInfo.InvariantCulture)
                                          : PolicyRunner.FormatNumber(table[st * A + k]));
                }
                b.Append(st + 1 < S ? "],\n" : "]\n");
            }
            return b.Append(indent).Append("]").ToString();
        }

        /// <summary>The learnt policy as JSON text: the file's other parts as they were, meta.learner with ssd and rng.</summary>
        public string ToText()
        {
            var inv = System.Globalization.CultureInfo.InvariantCulture;
            var b = new StringBuilder("{\n \"actions\": ").Append(Span(actionsNode));
            b.Append(",\n \"counts\": ").Append(Rows(null, n, " "));
            b.Append(",\n \"format\": \"steer-policy\",\n \"grid\": ").Append(Span(gridNode));
            b.Append(",\n \"meta\": {\n").Append(metaRest);
            b.Append("  \"learner\": {\n   \"c\": ").Append(PolicyRunner.FormatNumber(c));
            b.Append(",\n   \"clock\": \"").Append(clockGlobal ? "global" : "state");
            b.Append("\",\n   \"epsilon\": ").Append(PolicyRunner.FormatNumber(epsilon));
            b.Append(",\n   \"eta\": ").Append(eta.ToString(inv));
            b.Append(",\n   \"first_action\": \"").Append(roundRobin ? "round-robin" : "rule");
            b.Append("\",\n   \"gamma\": ").Append(PolicyRunner.FormatNumber(gamma));
            b.Append(",\n   \"rng\": \"").Append(rng.State.ToString("x16"));
            b.Append("\",\n   \"rule\": \"").Append(new[] { "egreedy", "ucb", "eta-ucb" }[rule]);
            b.Append("\",\n   \"seed\": ").Append(seed.ToString(inv));
            b.Append(",\n   \"ssd\": ").Append(Rows(ssd, null, "   "));
            b.Append(",\n   \"stream\": ").Append(stream.ToString(inv)).Append("\n  }\n },\n \"q\": ").Append(Rows(q, null, " "));
            return b.Append(",\n \"version\": 1\n}\n").ToString();
        }

        /// <summary>Write ToText() to path through a temporary file.</summary>
        public void Save(string path)
        {
            File.WriteAllText(path + ".tmp", ToText(), new UTF8Encoding(false));
            if (File.Exists(path)) File.Delete(path);
            File.Move(path + ".tmp", path);
        }
    }
}
