// Steer policy runner for C# (Unity, Godot 4 .NET, any .NET; C# 7, the base class library only):
// raw state variables -> action.
//
// The same semantics as learners/policy_runner.py, bit for bit: the cell of each variable is
// bisect_right(edges, x) - 1 clipped to the grid's end cells (NaN goes to the last cell), the
// greedy action is, among the tied maxima of Q, the one the file's tie rule picks (version 1
// and "lowest-index": the lowest index; "smallest-nudge": the smallest |value|, then the
// lowest index), the expected action is the sum of
// the tied values (in index order, from 0.0) divided by their number.
//
//     var runner = Steer.PolicyRunner.Load("policy.json");   // Unity: FromText(asset.text, "policy.json")
//     double nudge = runner.Decide(d, v);                     // e.g. -20.0 (degrees)
//
// A file that breaks the malformed-policy contract (GUIDE.md, "What every runner refuses") throws
// Steer.PolicyException with the contract's one-line message, the same in every Steer runner.
// Numbers are read and written exactly (correctly rounded, shortest round trip) whatever the
// culture: some runtimes' double.Parse and ToString("R") are not (Mono's, .NET Framework's).
using System;
using System.Collections.Generic;
using System.IO;
using System.Numerics;
using System.Text;

namespace Steer
{
    public sealed class PolicyException : Exception
    {
        public PolicyException(string message) : base(message) { }
    }

    public sealed class PolicyRunner
    {
        readonly double[][] edges;
        readonly int[] cells, strides;
        readonly double[] table;
        readonly string name;

        const int Depth = 64;  // deepest nesting of JSON arrays and objects accepted

        /// <summary>Load a version-1 steer-policy JSON file.</summary>
        public static PolicyRunner Load(string path, bool expected = false)
        {
            byte[] bytes;
            try { bytes = File.ReadAllBytes(path); }
            catch (Exception e) when (e is IOException || e is UnauthorizedAccessException || e is ArgumentException
                                      || e is NotSupportedException)
            {
                throw new PolicyException(path + ": cannot read the policy file");
            }
            return FromBytes(bytes, path, expected);
        }

        /// <summary>From the bytes of a policy file (strict UTF-8; a byte order mark is not JSON).</summary>
        public static PolicyRunner FromBytes(byte[] bytes, string name, bool expected = false)
        {
            string text;
            try { text = new UTF8Encoding(false, true).GetString(bytes); }
            catch (DecoderFallbackException) { throw new PolicyException(name + ": not valid JSON"); }
            return FromText(text, name, expected);
        }

        /// <summary>From JSON text in memory; name is used in messages (e.g. the file's path).</summary>
        public static PolicyRunner FromText(string text, string name, bool expected = false)
        {
            object doc;
            try { doc = new Json(text).Document(); }
            catch (Json.Invalid e)
            {
                throw new PolicyException(name + ": " + (e.Deep ? "nested more than " + Depth + " levels deep" : "not valid JSON"));
            }
            return new PolicyRunner(doc, name, expected);
        }

        PolicyRunner(object doc, string name, bool expected)
        {
            this.name = name;
            var d = doc as Dictionary<string, object>;
            object format = null, version = null;
            if (d != null) { d.TryGetValue("format", out format); d.TryGetValue("version", out version); }
            if (d == null || !"steer-policy".Equals(format as string) || !(version is double)
                || ((double)version != 1.0 && (double)version != 2.0))
                throw new PolicyException(name + ": not a version-1 or version-2 steer-policy file");
            bool nudge = false;
            if ((double)version == 2.0)  // the tie rule
            {
                object ties;
                if (!d.TryGetValue("ties", out ties)) throw Refuse("ties", "missing");
                if (!"lowest-index".Equals(ties as string) && !"smallest-nudge".Equals(ties as string))
                    throw Refuse("ties", "not \"lowest-index\" or \"smallest-nudge\"");
                nudge = "smallest-nudge".Equals(ties as string);
            }
            var axes = (List<object>)Member(Member(doc, "grid", false, "grid"), "axes", true, "grid.axes");
            if (axes.Count == 0) throw Refuse("grid.axes", "empty");
            edges = new double[axes.Count][];
            cells = new int[axes.Count];
            strides = new int[axes.Count];
            for (int k = 0; k < axes.Count; k++)
            {
                if (!(axes[k] is Dictionary<string, object>)) throw Refuse("grid.axes[" + k + "]", "not an object");
                string where = "grid.axes[" + k + "].edges";
                var e = (List<object>)Member(axes[k], "edges", true, where);
                if (e.Count < 2) throw Refuse(where, "fewer than 2 edges");
                edges[k] = new double[e.Count];
                for (int i = 0; i < e.Count; i++)
                {
                    edges[k][i] = Edge(e[i], where + "[" + i + "]");
                    if (i > 0 && !(edges[k][i] > edges[k][i - 1])) throw Refuse(where + "[" + i + "]", "not above the edge before it");
                }
                cells[k] = e.Count - 1;
            }
            var jvalues = (List<object>)Member(Member(doc, "actions", false, "actions"), "values", true, "actions.values");
            if (jvalues.Count == 0) throw Refuse("actions.values", "empty");
            var values = new double[jvalues.Count];
            for (int a = 0; a < values.Length; a++) values[a] = Number(jvalues[a], "actions.values[" + a + "]");
            var q = (List<object>)Member(doc, "q", true, "q");
            long states = 1;  // checked against the rows before the product can grow past them
            foreach (int c in cells)
            {
                if (states > q.Count / c) { states = -1; break; }
                states *= c;
            }
            if (states != q.Count) throw Refuse("q", q.Count + " rows, not one per state of the grid");
            strides[cells.Length - 1] = 1;
            for (int k = cells.Length - 2; k >= 0; k--) strides[k] = strides[k + 1] * cells[k + 1];
            table = new double[q.Count];
            for (int r = 0; r < q.Count; r++)
            {
                var row = q[r] as List<object>;
                if (row == null) throw Refuse("q[" + r + "]", "not a list");
                if (row.Count != values.Length) throw Refuse("q[" + r + "]", row.Count + " values, not one per action");
                var qs = new double[row.Count];
                for (int a = 0; a < qs.Length; a++) qs[a] = Number(row[a], "q[" + r + "][" + a + "]");
                double best = qs[0], sum = 0.0;  // max(row)
                for (int a = 1; a < qs.Length; a++) if (qs[a] > best) best = qs[a];
                int tied = 0, first = -1;
                for (int a = 0; a < qs.Length; a++)
                {
                    if (qs[a] != best) continue;
                    if (first < 0 || (nudge && Math.Abs(values[a]) < Math.Abs(values[first]))) first = a;
                    sum += values[a];
                    tied++;
                }
                table[r] = expected ? sum / tied : values[first];
            }
        }

        /// <summary>How many state variables a decision takes, in the policy's order.</summary>
        public int Variables { get { return edges.Length; } }

        /// <summary>The state index of the raw state variables (clipped to the grid's end cells).</summary>
        public int State(params double[] variables)
        {
            if (variables.Length != edges.Length)
                throw new ArgumentException("the policy has " + edges.Length + " state variables, got " + variables.Length);
            int s = 0;
            for (int k = 0; k < edges.Length; k++) s += strides[k] * Cell(k, variables[k]);
            return s;
        }

        /// <summary>The action value for the raw state variables.</summary>
        public double Decide(params double[] variables) { return At(State(variables)); }

        /// <summary>The action value for a two-variable grid (the race's (d, v), the caravan's (φ, Ψ)).</summary>
        public double Decide(double x0, double x1)
        {
            if (edges.Length != 2)
                throw new ArgumentException("the policy has " + edges.Length + " state variables, got 2");
            return At(strides[0] * Cell(0, x0) + strides[1] * Cell(1, x1));
        }

        int Cell(int k, double x)
        {
            double[] a = edges[k];
            int lo = 0, hi = a.Length;
            while (lo < hi)  // bisect_right: NaN compares false, so it goes past every edge
            {
                int mid = (lo + hi) >> 1;
                if (x < a[mid]) hi = mid; else lo = mid + 1;
            }
            int i = lo - 1, c = cells[k];
            return i < 0 ? 0 : i >= c ? c - 1 : i;
        }

        double At(int s)
        {
            int i = s < 0 ? s + table.Length : s;  // a Python list's negative index
            return i >= 0 && i < table.Length ? table[i] : double.NaN;
        }

        PolicyException Refuse(string where, string what) { return new PolicyException(name + ": " + where + ": " + what); }

        object Member(object obj, string key, bool list, string where)
        {
            object value;
            if (!((Dictionary<string, object>)obj).TryGetValue(key, out value)) throw Refuse(where, "missing");
            if (list ? !(value is List<object>) : !(value is Dictionary<string, object>))
                throw Refuse(where, list ? "not a list" : "not an object");
            return value;
        }

        double Number(object x, string where)
        {
            if (!(x is double)) throw Refuse(where, "not a number");
            double v = (double)x;
            if (double.IsInfinity(v)) throw Refuse(where, "out of range");
            return v;
        }

        double Edge(object x, string where)
        {
            var s = x as string;
            if (s == "-inf") return double.NegativeInfinity;
            if (s == "+inf" || s == "inf") return double.PositiveInfinity;
            if (!(x is double)) throw Refuse(where, "not a number, \"-inf\" or \"+inf\"");
            return Number(x, where);
        }

        // ---- numbers ---------------------------------------------------------------------------

        static readonly double[] Pow10 = {
            1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
            1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };

        /// <summary>Decimal text ([+-] digits [. digits] [e [+-] digits], inf, infinity, nan) to the
        /// double Python's float() gives (correctly rounded); false when it is not such a number.</summary>
        public static bool TryParseNumber(string s, out double value)
        {
            value = 0.0;
            int i = 0, n = s.Length;
            bool negative = n > 0 && s[0] == '-';
            if (n > 0 && (s[0] == '+' || s[0] == '-')) i = 1;
            string word = s.Substring(i).ToLowerInvariant();
            if (word == "inf" || word == "infinity" || word == "nan")
            {
                value = word == "nan" ? double.NaN : negative ? double.NegativeInfinity : double.PositiveInfinity;
                return true;
            }
            var digits = new StringBuilder();
            int fraction = 0;
            while (i < n && s[i] >= '0' && s[i] <= '9') digits.Append(s[i++]);
            if (i < n && s[i] == '.')
            {
                i++;
                while (i < n && s[i] >= '0' && s[i] <= '9') { digits.Append(s[i++]); fraction++; }
            }
            if (digits.Length == 0) return false;
            long exponent = 0;
            if (i < n && (s[i] == 'e' || s[i] == 'E'))
            {
                i++;
                bool minus = i < n && s[i] == '-';
                if (i < n && (s[i] == '+' || s[i] == '-')) i++;
                if (i == n || s[i] < '0' || s[i] > '9') return false;
                while (i < n && s[i] >= '0' && s[i] <= '9')
                {
                    if (exponent < 100000000) exponent = exponent * 10 + (s[i] - '0');
                    i++;
                }
                if (minus) exponent = -exponent;
            }
            if (i != n) return false;
            value = FromDecimal(digits.ToString(), exponent - fraction, negative);
            return true;
        }

        /// <summary>The double nearest to digits × 10^exponent (ties to even).</summary>
        static double FromDecimal(string digits, long exponent, bool negative)
        {
            int a = 0, b = digits.Length;
            while (a < b && digits[a] == '0') a++;
            while (b > a && digits[b - 1] == '0') { b--; exponent++; }
            double x;
            if (a == b) x = 0.0;
            else if (b - a + exponent > 310) x = double.PositiveInfinity;
            else if (b - a + exponent < -326) x = 0.0;
            else if (b - a <= 15 && Math.Abs(exponent) <= 22)  // both exact: one correctly rounded operation
            {
                double m = long.Parse(digits.Substring(a, b - a));
                x = exponent < 0 ? m / Pow10[-exponent] : m * Pow10[exponent];
            }
            else x = Exact(BigInteger.Parse(digits.Substring(a, b - a)), (int)exponent);
            return negative ? -x : x;
        }

        static readonly BigInteger Two52 = BigInteger.One << 52, Two53 = BigInteger.One << 53;

        static int BitLength(BigInteger v)
        {
            int n = 0;
            byte[] bytes = v.ToByteArray();
            int top = bytes.Length - 1;
            while (top > 0 && bytes[top] == 0) top--;
            for (int t = bytes[top]; t > 0; t >>= 1) n++;
            return n + 8 * top;
        }

        static double Exact(BigInteger digits, int exponent)
        {
            BigInteger num = digits, den = BigInteger.One;
            if (exponent >= 0) num *= BigInteger.Pow(10, exponent); else den = BigInteger.Pow(10, -exponent);
            int k = BitLength(num) - BitLength(den) - 53;  // value = q × 2^k with 2^52 <= q < 2^53, ±1
            BigInteger q, r, d;
            for (;;)
            {
                if (k < -1074) k = -1074;
                BigInteger n2 = k < 0 ? num << -k : num;
                d = k > 0 ? den << k : den;
                q = BigInteger.DivRem(n2, d, out r);
                if (q >= Two53) { k++; continue; }
                if (q < Two52 && k > -1074) { k--; continue; }
                break;
            }
            int half = (r * 2).CompareTo(d);
            if (half > 0 || (half == 0 && !q.IsEven)) q += 1;
            if (q == Two53) { q >>= 1; k++; }
            if (k > 971) return double.PositiveInfinity;
            long m = (long)q;
            long bits = m >= (1L << 52) ? ((long)(k + 1075) << 52) | (m - (1L << 52)) : m;
            return BitConverter.Int64BitsToDouble(bits);
        }

        /// <summary>The shortest text that reads back as x, laid out as Python's repr(float):
        /// "-20.0", "0.1", "1e-05", "1.5e+300", "inf", "nan".</summary>
        public static string FormatNumber(double x)
        {
            if (double.IsNaN(x)) return "nan";
            if (double.IsInfinity(x)) return x > 0 ? "inf" : "-inf";
            long bits = BitConverter.DoubleToInt64Bits(x);
            if (x == 0.0) return bits < 0 ? "-0.0" : "0.0";
            int e;
            string d = Shortest(Math.Abs(x), out e);
            int decpt = e + 1;  // x = 0.ddd × 10^decpt
            string body;
            if (decpt > -4 && decpt <= 16)
            {
                if (decpt <= 0) body = "0." + new string('0', -decpt) + d;
                else if (decpt >= d.Length) body = d + new string('0', decpt - d.Length) + ".0";
                else body = d.Substring(0, decpt) + "." + d.Substring(decpt);
            }
            else
            {
                int abs = Math.Abs(e);
                body = d.Substring(0, 1) + (d.Length > 1 ? "." + d.Substring(1) : "") + "e" + (e < 0 ? "-" : "+")
                       + (abs < 10 ? "0" : "") + abs;
            }
            return (x < 0 ? "-" : "") + body;
        }

        /// <summary>The shortest digits that read back as x > 0, the nearest to x of those (Python's
        /// repr, David Gay's mode 0), and e with x ≈ d.ddd × 10^e.</summary>
        static string Shortest(double x, out int e)
        {
            long bits = BitConverter.DoubleToInt64Bits(x);
            int field = (int)(bits >> 52);
            long m = bits & ((1L << 52) - 1);
            int k = field == 0 ? -1074 : field - 1075;
            if (field != 0) m |= 1L << 52;
            // exact decimal expansion: x = all × 10^shift
            string all = k >= 0 ? (new BigInteger(m) << k).ToString() : (new BigInteger(m) * BigInteger.Pow(5, -k)).ToString();
            int shift = k >= 0 ? 0 : k;
            string trimmed = all.TrimEnd('0');
            e = all.Length - 1 + shift;
            for (int p = 1; p <= 17; p++)
            {
                if (p >= trimmed.Length) return trimmed;
                string c = trimmed.Substring(0, p);
                int ce = e;
                int cmp = string.CompareOrdinal(trimmed.Substring(p), "5".PadRight(trimmed.Length - p, '0'));
                if (cmp > 0 || (cmp == 0 && (c[p - 1] - '0') % 2 == 1)) c = Step(c, ref ce, +1);
                if (ReadsBack(c, ce, x)) { e = ce; return c.TrimEnd('0'); }
                // next to an exact power of two the gap below is half the gap above: the correctly
                // rounded p digits may miss while their neighbour one unit away reads back
                int ue = ce, de = ce;
                string up = Step(c, ref ue, +1), down = Step(c, ref de, -1);
                if (ReadsBack(up, ue, x)) { e = ue; return up.TrimEnd('0'); }
                if (ReadsBack(down, de, x)) { e = de; return down.TrimEnd('0'); }
            }
            return trimmed;  // not reached: 17 digits always read back
        }

        /// <summary>The p-digit decimal one unit in the last place above (+1) or below (-1).</summary>
        static string Step(string c, ref int e, int by)
        {
            char[] d = c.ToCharArray();
            int i = d.Length - 1;
            char wrap = by > 0 ? '9' : '0';
            while (i >= 0 && d[i] == wrap) { d[i] = by > 0 ? '0' : '9'; i--; }
            if (i >= 0) d[i] = (char)(d[i] + by);
            string s = new string(d);
            if (by > 0 && i < 0) { e++; return "1" + s.Substring(1); }
            if (by < 0 && s[0] == '0') { e--; return s.Substring(1) + "9"; }
            return s;
        }

        static bool ReadsBack(string digits, int e, double x)
        {
            return FromDecimal(digits, e - (digits.Length - 1), false) == x;
        }

        // ---- a small JSON reader (only what a policy file needs) --------------------------------

        sealed class Json
        {
            public sealed class Invalid : Exception
            {
                public readonly bool Deep;  // nested more than Depth levels (else: not valid JSON)
                public Invalid(bool deep) { Deep = deep; }
            }

            readonly string s;
            int i;

            public Json(string text) { s = text; }

            public object Document()
            {
                object v = Value(0);
                Space();
                if (i != s.Length) throw Bad("extra data after the document");
                return v;
            }

            static Invalid Bad(string what) { return new Invalid(false); }  // (what: for a reader of this code)

            void Space() { while (i < s.Length && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) i++; }

            bool Word(string w)
            {
                if (string.CompareOrdinal(s, i, w, 0, w.Length) != 0) return false;
                i += w.Length;
                return true;
            }

            object Value(int depth)  // depth: the containers around the value
            {
                Space();
                if (i >= s.Length) throw Bad("expecting a value");
                char c = s[i];
                if ((c == '{' || c == '[') && depth >= Depth) throw new Invalid(true);
                if (c == '{' || c == '[') return Container(depth, c == '{');
                if (c == '"') return Str();
                if (Word("null")) return null;
                if (Word("true")) return true;
                if (Word("false")) return false;
                return Number();  // (NaN, Infinity and -Infinity are not JSON)
            }

            object Container(int depth, bool isObject)
            {
                char close = isObject ? '}' : ']';
                var obj = new Dictionary<string, object>();
                var list = new List<object>();
                i++;
                Space();
                if (i < s.Length && s[i] == close) { i++; return isObject ? (object)obj : list; }
                for (;;)
                {
                    Space();
                    string key = null;
                    if (isObject)
                    {
                        if (i >= s.Length || s[i] != '"') throw Bad("expecting a key");
                        key = Str();
                        Space();
                        if (i >= s.Length || s[i] != ':') throw Bad("expecting ':'");
                        i++;
                    }
                    object v = Value(depth + 1);
                    if (isObject) obj[key] = v; else list.Add(v);  // the last of equal keys wins, as in Python
                    Space();
                    if (i < s.Length && s[i] == ',') { i++; continue; }
                    if (i < s.Length && s[i] == close) { i++; return isObject ? (object)obj : list; }
                    throw Bad("expecting ',' or a closing bracket");
                }
            }

            string Str()
            {
                var b = new StringBuilder();
                i++;
                while (i < s.Length)
                {
                    char c = s[i++];
                    if (c == '"') return b.ToString();
                    if (c < ' ') throw Bad("control character in string");
                    if (c != '\\') { b.Append(c); continue; }
                    if (i >= s.Length) break;
                    c = s[i++];
                    switch (c)
                    {
                        case '"': case '\\': case '/': b.Append(c); break;
                        case 'b': b.Append('\b'); break;
                        case 'f': b.Append('\f'); break;
                        case 'n': b.Append('\n'); break;
                        case 'r': b.Append('\r'); break;
                        case 't': b.Append('\t'); break;
                        case 'u':
                            int u;
                            if (i + 4 > s.Length || !int.TryParse(s.Substring(i, 4), System.Globalization.NumberStyles.AllowHexSpecifier,
                                                                   System.Globalization.CultureInfo.InvariantCulture, out u))
                                throw Bad("bad \\u escape");
                            i += 4;
                            b.Append((char)u);
                            break;
                        default: throw Bad("bad escape");
                    }
                }
                throw Bad("unterminated string");
            }

            object Number()
            {
                int start = i;
                if (i < s.Length && s[i] == '-') i++;
                if (i < s.Length && s[i] == '0') i++;
                else if (i < s.Length && s[i] >= '1' && s[i] <= '9') while (i < s.Length && s[i] >= '0' && s[i] <= '9') i++;
                else throw Bad("expecting a value");
                bool integer = true;
                if (i + 1 < s.Length && s[i] == '.' && s[i + 1] >= '0' && s[i + 1] <= '9')
                {
                    integer = false;
                    i++;
                    while (i < s.Length && s[i] >= '0' && s[i] <= '9') i++;
                }
                if (i < s.Length && (s[i] == 'e' || s[i] == 'E'))
                {
                    int j = i + 1;
                    if (j < s.Length && (s[j] == '+' || s[j] == '-')) j++;
                    if (j < s.Length && s[j] >= '0' && s[j] <= '9')
                    {
                        integer = false;
                        i = j;
                        while (i < s.Length && s[i] >= '0' && s[i] <= '9') i++;
                    }
                }
                double x;
                TryParseNumber(s.Substring(start, i - start), out x);
                if (integer && x == 0.0) x = 0.0;  // JSON -0 is Python's int 0, which is +0.0
                return x;
            }
        }
    }
}
