# Steer run-time learner for GDScript (Godot 3.x, no add-ons): SARSA(0) in the game.
#
# The same learner as learners/live.py, bit for bit: the policy's grid (cells [edge, next edge),
# clipped to the end cells), SARSA(0) with alpha = 1/n(s, a) and the policy's gamma, the selection
# rules egreedy / ucb / eta-ucb with the per-state counters, random draws from PCG32 and UCB's
# logarithm from log_int (both specified in learners/rng.py). Numbers are read and printed with
# policy_runner.gd's exact routines (parse_number, format_number): keep it beside this file.
#
#     var learner = load("res://steer/learner.gd").new()
#     if not learner.load_file("res://steer/policy.json"):
#         push_error(learner.error)                 # the Python learner's one-line message
#     var a = learner.step([d, v], 0.0, 0)          # an episode's first state: the action index
#     a = learner.step([d, v], reward, done)        # done 0 going on, 1 terminated, 2 truncated: -1
#     var nudge = learner.value(a)                  # -2: bad input, learner.error says why
#     learner.save("user://learnt.json")            # the policy, meta.learner holding ssd and rng
#
# GDScript's int is 64-bit (PCG32's state wraps as in C); its float is a 64-bit double.
extends Reference

var error = ""      # why the last load or step failed
var variables = 0   # how many state variables a step takes, in the policy's order

var _num = null     # policy_runner.gd: exact number reading and printing
var _edges = []
var _cells = []
var _strides = []
var _clip = true
var _values = []
var _q = []
var _n = []
var _ssd = []
var _S = 0
var _A = 0
var _rule = 0
var _clock_global = true
var _round_robin = false
var _epsilon = 0.0
var _c = 2.0
var _gamma = 0.9
var _eta = 4
var _seed = 0
var _stream = 0
var _updates = 0
var _state = 0  # PCG32
var _inc = 1
var _s = -1
var _a = 0
var _pending = -1
var _text = ""
var _actions_span = ""
var _grid_span = ""
var _meta_rest = ""
var _scores = []
var _counts = []

# the constants of log_int and 2^-32, read exactly at _init (Godot 3 does not parse every float
# literal correctly rounded, and float(int) rounds through 32 bits: ints become floats as n * 1.0)
const _CONSTANTS = ["6.93147180369123816490e-01", "1.90821492927058770002e-10", "6.666666666666735130e-01",
		"3.999999999940941908e-01", "2.857142874366239149e-01", "2.222219843214978396e-01",
		"1.818357216161805012e-01", "1.531383769920937332e-01", "1.479819860511658591e-01",
		"1.4142135623730951", "2.3283064365386963e-10", "1e300"]
var _k = []
const _MUL = 6364136223846793005
const _M32 = 4294967295
const _RULES = ["egreedy", "ucb", "eta-ucb"]


func _init():
	_num = load(get_script().resource_path.get_base_dir() + "/policy_runner.gd").new()
	for text in _CONSTANTS:
		_k.append(_num.parse_number(text))


# ---- PCG32 and log_int (learners/rng.py) --------------------------------------------------------

func pcg32_seed(initstate, initseq):
	_inc = (initseq << 1) | 1
	_state = 0
	pcg32_next()
	_state += initstate
	pcg32_next()


func pcg32_next():
	var old = _state
	_state = old * _MUL + _inc
	var x = ((((old >> 18) & 70368744177663) ^ old) >> 27) & _M32
	var rot = (old >> 59) & 31
	return ((x >> rot) | (x << ((32 - rot) & 31))) & _M32


func _draw():
	return pcg32_next() * _k[10]


func log_int(n):
	var k = 0
	var p = 1
	while p <= n / 2:
		p *= 2
		k += 1
	var m = (n * 1.0) / (p * 1.0)
	if m >= _k[9]:
		m *= 0.5
		k += 1
	var f = m - 1.0
	var s = f / (2.0 + f)
	var z = s * s
	var w = z * z
	var t1 = w * (_k[3] + w * (_k[5] + w * _k[7]))
	var t2 = z * (_k[2] + w * (_k[4] + w * (_k[6] + w * _k[8])))
	var r = t2 + t1
	var hfsq = 0.5 * f * f
	var dk = k * 1.0
	return dk * _k[0] - ((hfsq - (s * (hfsq + r) + dk * _k[1])) - f)


# ---- loading -------------------------------------------------------------------------------------

func load_file(path):
	# Load a learner's policy file; false (and error set) when it cannot.
	var f = File.new()
	if not f.file_exists(path):
		error = path + ": no such policy file"
		return false
	if f.open(path, File.READ) != OK:
		error = path + ": cannot read policy file"
		return false
	var text = f.get_as_text()
	f.close()
	return load_text(text, path)


func load_text(text, name):
	# The same from JSON text in memory; name is used in messages (e.g. the file's path).
	error = ""
	var reader = _Json.new(text, name, _num)
	var doc = reader.document()
	if reader.error != "":
		error = reader.error
		return false
	_text = text
	return _build(doc, name)


func _fail(what):
	error = what
	return false


func _member(obj, key):  # the last of equal keys, as a Python dict keeps it
	if obj.k != "o":
		return null
	for j in range(obj.ks.size() - 1, -1, -1):
		if obj.ks[j].v == key:
			return obj.items[j]
	return null


func _span(v):
	return _text.substr(v.start, v.end - v.start)


func _finite(v):
	return v != null and v.k == "n" and not is_nan(v.v) and not is_inf(v.v)


func _py_str(s):
	var q = "\"" if s.find("'") >= 0 and s.find("\"") < 0 else "'"
	var out = q
	for i in range(s.length()):
		var c = s[i]
		var o = s.ord_at(i)
		if c == q or c == "\\":
			out += "\\" + c
		elif c == "\n":
			out += "\\n"
		elif c == "\r":
			out += "\\r"
		elif c == "\t":
			out += "\\t"
		elif o < 32 or o == 127:
			out += "\\x%02x" % o
		else:
			out += c
	return out + q


func _py_repr(v):
	if v.k == "s":
		return _py_str(v.v)
	if v.k == "b":
		return "True" if v.v else "False"
	if v.k == "z":
		return "None"
	if v.k == "n":
		if not v.isint:
			return _num.format_number(v.v)
		return "0" if v.raw == "-0" else v.raw
	var parts = []
	if v.k == "a":
		for x in v.items:
			parts.append(_py_repr(x))
		return "[" + PoolStringArray(parts).join(", ") + "]"
	for j in range(v.items.size()):
		parts.append(_py_str(v.ks[j].v) + ": " + _py_repr(v.items[j]))
	return "{" + PoolStringArray(parts).join(", ") + "}"


func _tuple_repr(xs):
	var parts = []
	for x in xs:
		parts.append(_num.format_number(x))
	return "(" + PoolStringArray(parts).join(", ") + (",)" if xs.size() == 1 else ")")


func _label(name):
	return _py_str(name.v) if name.k == "s" else _py_str(_py_repr(name))


func _type_name(v):
	var names = {"s": "str", "b": "bool", "z": "NoneType", "o": "dict"}
	if names.has(v.k):
		return names[v.k]
	return "int" if v.isint else "float"


func _build(doc, where):
	if doc.k != "o":
		return _fail(where + ": not a JSON object")
	if _member(doc, "format") == null:
		return _fail(where + ": not a steer-policy file (no 'format' key; a policy is the policy.json a learning run writes)")
	for key in ["format", "version", "grid", "actions", "q", "counts", "meta"]:
		if _member(doc, key) == null:
			return _fail(where + ": missing key '" + key + "'")
	var format = _member(doc, "format")
	var version = _member(doc, "version")
	if not (format.k == "s" and format.v == "steer-policy"):
		return _fail(where + ": format is " + _py_repr(format) + ", expected 'steer-policy'")
	if not (version.k == "n" and version.v == 1.0):
		return _fail(where + ": version " + _py_repr(version) + " not supported (this build reads 1)")
	if not _read_grid(_member(doc, "grid"), where + ".grid"):
		return false
	if not _read_actions(_member(doc, "actions"), where + ".actions"):
		return false
	_q = []
	_n = []
	_ssd = []
	for _i in range(_S * _A):
		_q.append(0.0)
		_n.append(0)
		_ssd.append(0.0)
	_scores = []
	_counts = []
	for _i in range(_A):
		_scores.append(0.0)
		_counts.append(0)
	if not _read_table(_member(doc, "q"), where + ".q", false):
		return false
	if not _read_table(_member(doc, "counts"), where + ".counts", true):
		return false
	var meta = _member(doc, "meta")
	if meta.k != "o":
		return _fail(where + ".meta: must be an object")
	var learner = _member(meta, "learner")
	if learner == null:
		return _fail(where + ": meta.learner missing (a learner's policy comes from steer learner export)")
	var w = where + ".meta.learner"
	if not _read_settings(learner, w):
		return false
	var rows = _member(learner, "ssd")
	if rows != null:
		var ok = rows.k == "a" and rows.items.size() == _S
		var i = 0
		while ok and i < _S:
			var row = rows.items[i]
			ok = row.k == "a" and row.items.size() == _A
			var j = 0
			while ok and j < _A:
				ok = _finite(row.items[j]) and row.items[j].v >= 0.0
				if ok:
					_ssd[i * _A + j] = row.items[j].v
				j += 1
			i += 1
		if not ok:
			return _fail(w + ".ssd: expected " + str(_S) + " rows of " + str(_A) + " finite numbers ≥ 0")
	pcg32_seed(_seed, _stream)
	var rng = _member(learner, "rng")
	if rng != null:
		var ok = rng.k == "s" and rng.v.length() == 16
		var st = 0
		if ok:
			for i in range(16):
				var h = "0123456789abcdef".find(rng.v[i])
				ok = ok and h >= 0
				st = (st << 4) | (h if h >= 0 else 0)
		if not ok:
			return _fail(w + ".rng: must be 16 lowercase hexadecimal digits")
		_state = st
	_updates = 0
	for k in _n:
		_updates += k
	_actions_span = _span(_member(doc, "actions"))
	_grid_span = _span(_member(doc, "grid"))
	_meta_rest = ""
	for j in range(meta.items.size()):
		if meta.ks[j].v != "learner":
			_meta_rest += "  " + _span(meta.ks[j]) + ": " + _span(meta.items[j]) + ",\n"
	_s = -1
	_pending = -1
	variables = _edges.size()
	return true


func _read_grid(g, where):
	if g.k != "o":
		return _fail(where + ": must be an object")
	var axes = _member(g, "axes")
	if axes == null:
		return _fail(where + ": malformed grid (KeyError: 'axes')")
	if axes.k != "a":
		return _fail(where + ": malformed grid (TypeError: axes is not a list)")
	_edges = []
	for k in range(axes.items.size()):
		var axis = axes.items[k]
		if axis.k != "o":
			return _fail(where + ": malformed grid (TypeError: an axis is not an object)")
		for key in ["name", "unit", "edges"]:
			if _member(axis, key) == null:
				return _fail(where + ": malformed grid (KeyError: '" + key + "')")
		var list = _member(axis, "edges")
		if list.k != "a":
			return _fail(where + ": malformed grid (TypeError: edges is not a list)")
		var e = []
		for x in list.items:
			if x.k == "s" and (x.v == "+inf" or x.v == "-inf" or x.v == "inf"):
				e.append(-INF if x.v == "-inf" else INF)
			elif _finite(x):
				e.append(x.v)
			else:
				return _fail(where + ".axes[" + str(k) + "].edges: edge must be a finite number or '+inf'/'-inf', got " + _py_repr(x).substr(0, 60))
		var label = _label(_member(axis, "name"))
		if e.size() < 2:
			return _fail(where + ": axis " + label + ": needs at least 2 edges, got " + str(e.size()))
		for j in range(1, e.size()):
			if not (e[j] > e[j - 1]):
				return _fail(where + ": axis " + label + ": edges must be strictly increasing, got " + _tuple_repr(e))
		var inner = false
		for j in range(1, e.size() - 1):
			inner = inner or is_inf(e[j])
		if inner or e[0] == INF or e[e.size() - 1] == -INF:
			return _fail(where + ": axis " + label + ": only the first edge may be -inf and the last +inf")
		_edges.append(e)
	if _edges.empty():
		return _fail(where + ": grid: needs at least one axis")
	var outside = _member(g, "outside")
	var mode = "clip" if outside == null else (outside.v if outside.k == "s" else "")
	if mode != "clip" and mode != "report":
		return _fail(where + ": grid: outside must be 'clip' or 'report', got " + _py_repr(outside))
	_clip = mode == "clip"
	_cells = []
	_strides = []
	for e in _edges:
		_cells.append(e.size() - 1)
		_strides.append(1)
	for k in range(_edges.size() - 2, -1, -1):
		_strides[k] = _strides[k + 1] * _cells[k + 1]
	_S = _strides[0] * _cells[0]
	return true


func _read_actions(act, where):
	if act.k != "o":
		return _fail(where + ": must be an object")
	var list = _member(act, "values")
	if list == null:
		return _fail(where + ": malformed action set (KeyError: 'values')")
	var numbers = list.k == "a"
	if numbers:
		for x in list.items:
			numbers = numbers and x.k == "n"
	if not numbers:
		return _fail(where + ".values: must be numbers, got " + _py_repr(list))
	for key in ["name", "unit"]:
		if _member(act, key) == null:
			return _fail(where + ": malformed action set (KeyError: '" + key + "')")
	var label = _label(_member(act, "name"))
	_values = []
	var finite = true
	for x in list.items:
		_values.append(x.v)
		finite = finite and _finite(x)
	if _values.empty():
		return _fail(where + ": action set " + label + ": needs at least one value")
	if not finite:
		return _fail(where + ": action set " + label + ": values must be finite, got " + _tuple_repr(_values))
	_A = _values.size()
	return true


func _is_count(x):
	if x.k != "n" or not x.isint:
		return false
	if x.raw.begins_with("-"):
		return x.raw == "-0"
	return x.raw.length() < 19 or (x.raw.length() == 19 and x.raw < "9223372036854775808")


func _read_table(rows, where, ints):
	if rows.k != "a" or rows.items.size() != _S:
		var got = str(rows.items.size()) if rows.k == "a" else _type_name(rows)
		return _fail(where + ": expected " + str(_S) + " rows of " + str(_A) + ", got " + got + " rows")
	for i in range(_S):
		var row = rows.items[i]
		if row.k != "a" or row.items.size() != _A:
			return _fail(where + "[" + str(i) + "]: expected " + str(_A) + " values")
		for j in range(_A):
			var x = row.items[j]
			var ok = _is_count(x) if ints else _finite(x)
			if not ok:
				return _fail(where + "[" + str(i) + "]: bad value " + _py_repr(x) + " (expected a finite " + ("count in [0, 2⁶³)" if ints else "number") + ")")
			if ints:
				_n[i * _A + j] = 0 if x.raw == "-0" else x.raw.to_int()
			else:
				_q[i * _A + j] = x.v
	return true


func _int53(v, lo):
	if v == null or v.k != "n" or not v.isint:
		return false
	if v.raw.begins_with("-"):
		return lo == 0 and v.raw == "-0"
	if v.raw.length() > 16 or (v.raw.length() == 16 and v.raw >= "9007199254740992"):
		return false
	return v.raw.to_int() >= lo


func _one_of(v, choices):
	return v.k == "s" and choices.has(v.v)


func _int_of(v):
	return 0 if v.raw == "-0" else v.raw.to_int()


func _read_settings(d, w):
	if d.k != "o":
		return _fail(w + ": must be an object")
	for key in ["rule", "epsilon", "eta", "c", "clock", "gamma", "first_action", "seed", "stream"]:
		if _member(d, key) == null:
			return _fail(w + ": missing key '" + key + "'")
	if not _one_of(_member(d, "rule"), _RULES):
		return _fail(w + ".rule: must be one of egreedy, ucb, eta-ucb")
	if not _one_of(_member(d, "clock"), ["global", "state"]):
		return _fail(w + ".clock: must be one of global, state")
	if not _one_of(_member(d, "first_action"), ["rule", "round-robin"]):
		return _fail(w + ".first_action: must be one of rule, round-robin")
	var e = _member(d, "epsilon")
	var g = _member(d, "gamma")
	var c = _member(d, "c")
	if not (e.k == "n" and e.v >= 0.0 and e.v <= 1.0):
		return _fail(w + ".epsilon: must be a number in [0, 1]")
	if not (g.k == "n" and g.v >= 0.0 and g.v <= 1.0):
		return _fail(w + ".gamma: must be a number in [0, 1]")
	if not (c.k == "n" and c.v >= 0.0 and c.v <= _k[11]):
		return _fail(w + ".c: must be a number in [0, 1e300]")
	if not _int53(_member(d, "eta"), 1):
		return _fail(w + ".eta: must be an integer in [1, 2^53)")
	if not _int53(_member(d, "seed"), 0):
		return _fail(w + ".seed: must be an integer in [0, 2^53)")
	if not _int53(_member(d, "stream"), 0):
		return _fail(w + ".stream: must be an integer in [0, 2^53)")
	_rule = _RULES.find(_member(d, "rule").v)
	_clock_global = _member(d, "clock").v == "global"
	_round_robin = _member(d, "first_action").v == "round-robin"
	_epsilon = e.v
	_gamma = g.v
	_c = c.v
	_eta = _int_of(_member(d, "eta"))
	_seed = _int_of(_member(d, "seed"))
	_stream = _int_of(_member(d, "stream"))
	return true


# ---- the learner ---------------------------------------------------------------------------------

func value(a):
	# The value of action index a (e.g. a steering nudge in degrees).
	return _values[a]


func state(x):
	# The state index of the raw state variables (-1: outside a "report" grid).
	var s = 0
	for k in range(_edges.size()):
		var e = _edges[k]
		var c = _cells[k]
		var v = x[k]
		var lo = 0
		var hi = e.size()
		while lo < hi:
			var mid = (lo + hi) >> 1
			if v < e[mid]:
				hi = mid
			else:
				lo = mid + 1
		var i = lo - 1
		if i < 0 or i >= c:
			if i >= c and v == INF and e[c] == INF:
				i = c - 1
			elif _clip:
				i = 0 if i < 0 else c - 1
			else:
				return -1
		s += i * _strides[k]
	return s


func _argmax_random(row, offset):
	var best = row[offset]
	for b in range(1, _A):
		if row[offset + b] > best:
			best = row[offset + b]
	var tied = 0
	var first = -1
	for b in range(_A):
		if row[offset + b] == best:
			if first < 0:
				first = b
			tied += 1
	if tied == 1:
		return first
	var k = int(_draw() * tied)
	var b = first
	while true:
		if row[offset + b] == best:
			if k == 0:
				return b
			k -= 1
		b += 1


func _visits(s):
	for b in range(_A):
		_counts[b] = _n[s * _A + b]
	if _pending == s:
		_counts[_a] += 1
	return _counts


func _ucb(s):
	var c = _visits(s)
	var total = 0
	var zeros = 0
	for b in range(_A):
		if c[b] == 0:
			zeros += 1
		total += c[b]
	if zeros > 0:
		for b in range(_A):
			_scores[b] = 1.0 if c[b] == 0 else 0.0
		return _argmax_random(_scores, 0)
	var u = _updates if _clock_global else total
	var log_term = _c * log_int(u + 1)
	for b in range(_A):
		_scores[b] = _q[s * _A + b] + sqrt(log_term / (c[b] * 1.0))
	return _argmax_random(_scores, 0)


func _eta_ucb(s):
	var c = _visits(s)
	var visit = 0
	var low = c[0]
	for b in range(_A):
		visit += c[b]
		if c[b] < low:
			low = c[b]
	if _A < 2 or visit == 0 or visit % _eta != 0 or low < 2:
		return _ucb(s)
	var base = s * _A
	var a1 = 0
	for b in range(1, _A):
		if _q[base + b] > _q[base + a1]:
			a1 = b
	var a2 = 1 if a1 == 0 else 0
	for b in range(_A):
		if b != a1 and _q[base + b] > _q[base + a2]:
			a2 = b
	var k1 = _n[base + a1]
	var k2 = _n[base + a2]
	var v1 = _ssd[base + a1] / ((k1 - 1) * 1.0) if k1 > 1 else NAN
	var v2 = _ssd[base + a2] / ((k2 - 1) * 1.0) if k2 > 1 else NAN
	if k1 < 2 or k2 < 2 or is_nan(v1) or is_inf(v1) or is_nan(v2) or is_inf(v2):
		return a1 if k1 <= k2 else a2
	return a1 if v1 / (k1 * k1 * 1.0) > v2 / (k2 * k2 * 1.0) else a2


func _select(s):
	var b = 0
	if _rule == 0:
		if _draw() < _epsilon:
			b = int(_draw() * _A)
			if b > _A - 1:
				b = _A - 1
		else:
			b = _argmax_random(_q, s * _A)
	elif _rule == 1:
		b = _ucb(s)
	else:
		b = _eta_ucb(s)
	_pending = s
	return b


func _update(s, a, r, s2, a2, terminated):
	var i = s * _A + a
	var q_sa = _q[i]
	var target = r if terminated else r + _gamma * _q[s2 * _A + a2]
	var delta = target - q_sa
	var k = _n[i] + 1
	_n[i] = k
	var nq = q_sa + delta / (k * 1.0)
	_q[i] = nq
	_ssd[i] += (target - nq) * delta
	_updates += 1


func step(x, reward, done):
	# One decision: the action index for x, -1 when done ends the episode, -2 on bad input (error says why).
	for v in x:
		if is_nan(v):
			error = "a state variable is NaN"
			return -2
	var s = state(x)
	if _s < 0:
		if done != 0:
			error = "an episode's first line must have done 0"
			return -2
		if s < 0:
			error = "the state lies outside the grid"
			return -2
		var first = 0
		if _round_robin:
			var total = 0
			for b in range(_A):
				total += _n[s * _A + b]
			first = total % _A
			_pending = s
		else:
			first = _select(s)
		_s = s
		_a = first
		return first
	if is_nan(reward) or is_inf(reward):
		error = "the reward is not finite"
		return -2
	if done == 1:
		_update(_s, _a, reward, 0, 0, true)
		_s = -1
		_pending = -1
		return -1
	if s < 0:
		error = "the state lies outside the grid"
		return -2
	var a2 = _select(s)
	_update(_s, _a, reward, s, a2, false)
	if done == 2:
		_s = -1
		_pending = -1
		return -1
	_s = s
	_a = a2
	return a2


func _rows(table, ints, indent):
	var lines = []
	for s in range(_S):
		var row = []
		for b in range(_A):
			row.append(str(table[s * _A + b]) if ints else _num.format_number(table[s * _A + b]))
		lines.append(indent + " [" + PoolStringArray(row).join(", ") + "]")
	return "[\n" + PoolStringArray(lines).join(",\n") + "\n" + indent + "]"


func to_text():
	# The learnt policy as JSON text: the file's other parts as they were, meta.learner with ssd and rng.
	var t = "{\n \"actions\": " + _actions_span + ",\n \"counts\": " + _rows(_n, true, " ")
	t += ",\n \"format\": \"steer-policy\",\n \"grid\": " + _grid_span + ",\n \"meta\": {\n" + _meta_rest
	t += "  \"learner\": {\n   \"c\": " + _num.format_number(_c)
	t += ",\n   \"clock\": \"" + ("global" if _clock_global else "state")
	t += "\",\n   \"epsilon\": " + _num.format_number(_epsilon)
	t += ",\n   \"eta\": " + str(_eta)
	t += ",\n   \"first_action\": \"" + ("round-robin" if _round_robin else "rule")
	t += "\",\n   \"gamma\": " + _num.format_number(_gamma)
	t += ",\n   \"rng\": \"" + ("%08x" % ((_state >> 32) & _M32)) + ("%08x" % (_state & _M32))
	t += "\",\n   \"rule\": \"" + _RULES[_rule]
	t += "\",\n   \"seed\": " + str(_seed)
	t += ",\n   \"ssd\": " + _rows(_ssd, false, "   ")
	t += ",\n   \"stream\": " + str(_stream) + "\n  }\n },\n \"q\": " + _rows(_q, false, " ")
	return t + ",\n \"version\": 1\n}\n"


func save(path):
	# Write to_text() to path (through a temporary file); false (and error set) when it cannot.
	var f = File.new()
	if f.open(path + ".tmp", File.WRITE) != OK:
		error = path + ": cannot write"
		return false
	f.store_string(to_text())
	f.close()
	var d = Directory.new()
	if d.rename(path + ".tmp", path) != OK:
		error = path + ": cannot write"
		return false
	return true


# ---- JSON as Python's json module reads it, keeping each value's text span ----------------------

class _Json:
	var t = ""
	var i = 0
	var n = 0
	var name = ""
	var error = ""
	var numbers = null

	func _init(text, file_name, runner):
		t = text
		n = text.length()
		name = file_name
		numbers = runner

	func _bad(what):
		if error == "":
			error = name + ": not valid policy JSON (" + what + ": char " + str(i) + ")"
		return null

	func _ws():
		while i < n and (t[i] == " " or t[i] == "\t" or t[i] == "\n" or t[i] == "\r"):
			i += 1

	func _at(w):
		return t.substr(i, w.length()) == w

	func document():
		_ws()
		var v = _value(0)
		if error != "":
			return null
		_ws()
		if i != n:
			return _bad("Extra data")
		return v

	func _value(depth):
		if depth > 64:
			if error == "":
				error = name + ": nested more than 64 levels deep"
			return null
		if i >= n:
			return _bad("Expecting value")
		var start = i
		var c = t[i]
		if c == "{" or c == "[":
			return _container(depth, c == "{")
		if c == "\"":
			return _string()
		for w in ["true", "false", "null"]:
			if _at(w):
				i += w.length()
				return {"k": "z" if w == "null" else "b", "v": w == "true", "start": start, "end": i}
		for w in ["NaN", "Infinity", "-Infinity"]:
			if _at(w):
				return _bad("NaN or Infinity is not allowed")
		var p = i
		if p < n and t[p] == "-":
			p += 1
		if p >= n or not _digit(t[p]):
			return _bad("Expecting value")
		if t[p] == "0":
			p += 1
		else:
			while p < n and _digit(t[p]):
				p += 1
		var is_int = true
		if p + 1 < n and t[p] == "." and _digit(t[p + 1]):
			is_int = false
			p += 1
			while p < n and _digit(t[p]):
				p += 1
		if p < n and (t[p] == "e" or t[p] == "E"):
			var q = p + 1
			if q < n and (t[q] == "+" or t[q] == "-"):
				q += 1
			if q < n and _digit(t[q]):
				is_int = false
				p = q
				while p < n and _digit(t[p]):
					p += 1
		var raw = t.substr(i, p - i)
		i = p
		return {"k": "n", "v": numbers.parse_number(raw), "isint": is_int, "raw": raw, "start": start, "end": p}

	func _digit(c):
		return c >= "0" and c <= "9" and c.length() == 1

	func _container(depth, is_object):
		var v = {"k": "o" if is_object else "a", "items": [], "ks": [], "start": i, "end": i}
		var close = "}" if is_object else "]"
		i += 1
		_ws()
		if i < n and t[i] == close:
			i += 1
			v.end = i
			return v
		while true:
			if is_object:
				if i >= n or t[i] != "\"":
					return _bad("Expecting property name enclosed in double quotes")
				var key = _string()
				if key == null:
					return null
				v.ks.append(key)
				_ws()
				if i >= n or t[i] != ":":
					return _bad("Expecting ':' delimiter")
				i += 1
				_ws()
			var item = _value(depth + 1)
			if item == null:
				return null
			v.items.append(item)
			_ws()
			if i < n and t[i] == ",":
				i += 1
				_ws()
				continue
			if i < n and t[i] == close:
				i += 1
				break
			return _bad("Expecting ',' delimiter")
		v.end = i
		return v

	func _string():
		var start = i
		var out = ""
		i += 1
		while true:
			if i >= n:
				return _bad("Unterminated string starting at")
			var c = t[i]
			var o = t.ord_at(i)
			i += 1
			if c == "\"":
				break
			if o < 32:
				return _bad("Invalid control character at")
			if c != "\\":
				out += c
				continue
			var e = t[i] if i < n else ""
			i += 1
			var at = "\"\\/bfnrt".find(e) if e != "" else -1
			if at >= 0:
				out += ["\"", "\\", "/", char(8), char(12), "\n", "\r", "\t"][at]
				continue
			var u = 0
			for _k in range(4):
				var h = "0123456789abcdef".find(t[i].to_lower()) if e == "u" and i < n else -1
				if h < 0:
					return _bad("Invalid \\escape")
				u = u * 16 + h
				i += 1
			out += char(u)
		return {"k": "s", "v": out, "start": start, "end": i}
