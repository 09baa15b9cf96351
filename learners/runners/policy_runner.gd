# Steer policy runner for GDScript (Godot 3.x, no add-ons): raw state variables -> action.
#
# The same semantics as learners/policy_runner.py, bit for bit: the cell of each variable is
# bisect_right(edges, x) - 1 clipped to the grid's end cells (NaN goes to the last cell), the
# greedy action is, among the tied maxima of Q, the one the file's tie rule picks (version 1
# and "lowest-index": the lowest index; "smallest-nudge": the smallest |value|, then the
# lowest index), the expected action is the sum of
# the tied values (in index order, from 0.0) divided by their number.
#
#     var runner = load("res://steer/policy_runner.gd").new()
#     if not runner.load_file("res://steer/policy.json"):
#         push_error(runner.error)                # the contract's one-line message (GUIDE.md)
#     var nudge = runner.decide([d, v])           # e.g. -20.0 (degrees)
#
# It reads the JSON itself and converts numbers exactly (correctly rounded, in 64-bit floats):
# Godot 3's String.to_float() and JSON.parse() round through 32-bit floats or inexactly, and a
# grid edge that is one unit in the last place off moves a state into the next cell.

var error = ""      # why the last load failed ("" when it did not)
var variables = 0   # how many state variables a decision takes, in the policy's order

var _edges = []
var _cells = []
var _strides = []
var _table = []
var _name = ""
var _buf = StreamPeerBuffer.new()
var _pow10 = []
var _ipow10 = []
var _pow5 = {}

const DEPTH = 64  # deepest nesting of JSON arrays and objects accepted
const _DIGITS = "0123456789"
const _MASK = 16777215  # big integers: Arrays of 24-bit limbs, least significant first


func _init():
	var p = 1.0
	var k = 1
	for i in range(23):
		_pow10.append(p)  # 10^0 .. 10^22, all exact
		p *= 10.0
		if i < 19:
			_ipow10.append(k)
			k *= 10


func load_file(path, expected = false):
	# Load a version-1 steer-policy JSON file; false (and error set) when it cannot.
	var f = File.new()
	if f.open(path, File.READ) != OK:
		error = path + ": cannot read the policy file"
		return false
	var data = f.get_buffer(f.get_len())
	f.close()
	return load_bytes(data, path, expected)


func load_bytes(data, name, expected = false):
	# The same from the bytes of a policy file (a PoolByteArray): strict UTF-8, no byte order mark.
	if not _utf8_valid(data):
		error = name + ": not valid JSON"
		return false
	return load_text(data.get_string_from_utf8(), name, expected)


func load_text(text, name, expected = false):
	# The same from JSON text in memory; name is used in messages (e.g. the file's path).
	error = ""
	variables = 0
	_name = name
	var reader = _Json.new(text, self)
	var doc = reader.document()
	if reader.failed:
		error = name + (": nested more than " + str(DEPTH) + " levels deep" if reader.deep else ": not valid JSON")
		return false
	var ok = typeof(doc) == TYPE_DICTIONARY
	if ok:
		var f = doc.get("format")
		var v = doc.get("version")
		ok = typeof(f) == TYPE_STRING and f == "steer-policy"
		ok = ok and typeof(v) == TYPE_REAL and (v == 1.0 or v == 2.0)
	if not ok:
		error = name + ": not a version-1 or version-2 steer-policy file"
		return false
	var nudge = false
	if doc["version"] == 2.0:  # the tie rule
		if not doc.has("ties"):
			_refuse("ties", "missing")
			return false
		var t = doc["ties"]
		if typeof(t) != TYPE_STRING or (t != "lowest-index" and t != "smallest-nudge"):
			_refuse("ties", "not \"lowest-index\" or \"smallest-nudge\"")
			return false
		nudge = t == "smallest-nudge"
	_build(doc, expected, nudge)
	return error == ""


func _utf8_valid(b):
	# Strict UTF-8 as Python decodes it (no overlong forms, surrogates or values above U+10FFFF),
	# and neither NUL (never JSON, and Godot's decoder stops there) nor a byte order mark at the
	# start (Godot's decoder drops it; it is not JSON).
	var n = b.size()
	if n >= 3 and b[0] == 0xEF and b[1] == 0xBB and b[2] == 0xBF:
		return false
	var i = 0
	while i < n:
		var c = b[i]
		if c < 0x80:
			if c == 0:
				return false
			i += 1
			continue
		var more = 0
		var lo = 0x80
		var hi = 0xBF
		if c >= 0xC2 and c <= 0xDF:
			more = 1
		elif c >= 0xE0 and c <= 0xEF:
			more = 2
			if c == 0xE0:
				lo = 0xA0
			if c == 0xED:
				hi = 0x9F
		elif c >= 0xF0 and c <= 0xF4:
			more = 3
			if c == 0xF0:
				lo = 0x90
			if c == 0xF4:
				hi = 0x8F
		else:
			return false
		if n - i <= more or b[i + 1] < lo or b[i + 1] > hi:
			return false
		for k in range(2, more + 1):
			if b[i + k] < 0x80 or b[i + k] > 0xBF:
				return false
		i += more + 1
	return true


func state(x):
	# The state index of the raw state variables (clipped to the grid's end cells); -1 (and
	# decide() NAN) when x does not hold one value per variable.
	if x.size() != _edges.size():
		return -1
	var s = 0
	for k in range(_edges.size()):
		var a = _edges[k]
		var lo = 0
		var hi = a.size()
		var v = x[k]
		while lo < hi:  # bisect_right: NaN compares false, so it goes past every edge
			var mid = (lo + hi) >> 1
			if v < a[mid]:
				hi = mid
			else:
				lo = mid + 1
		var i = lo - 1
		var c = _cells[k]
		if i >= c:
			i = c - 1
		if i < 0:
			i = 0
		s += _strides[k] * i
	return s


func decide(x):
	# The action value for the raw state variables (NAN when x does not hold one per variable).
	if x.size() != _edges.size():
		return NAN
	var s = state(x)
	var n = _table.size()
	if s < 0:
		s += n  # a Python list's negative index
	if s >= 0 and s < n:
		return _table[s]
	return NAN


# ---- the policy -----------------------------------------------------------------------------

func _refuse(where, what):
	# The contract's refusal "NAME: WHERE: WHAT" (GUIDE.md, "What every runner refuses").
	if error == "":
		error = _name + ": " + where + ": " + what
	return null


func _member(obj, key, kind, where):
	if not obj.has(key):
		return _refuse(where, "missing")
	var x = obj[key]
	if typeof(x) != kind:
		return _refuse(where, "not a list" if kind == TYPE_ARRAY else "not an object")
	return x


func _number(x, where):
	if typeof(x) != TYPE_REAL:
		return _refuse(where, "not a number")
	if is_inf(x):
		return _refuse(where, "out of range")
	return x


func _edge(x, where):
	if typeof(x) == TYPE_STRING and (x == "-inf" or x == "+inf" or x == "inf"):
		return -INF if x == "-inf" else INF
	if typeof(x) != TYPE_REAL:
		return _refuse(where, "not a number, \"-inf\" or \"+inf\"")
	return _number(x, where)


func _build(doc, expected, nudge):
	var grid = _member(doc, "grid", TYPE_DICTIONARY, "grid")
	if error != "":
		return
	var axes = _member(grid, "axes", TYPE_ARRAY, "grid.axes")
	if error != "":
		return
	if axes.empty():
		_refuse("grid.axes", "empty")
		return
	_edges = []
	_cells = []
	_strides = []
	for k in range(axes.size()):
		if typeof(axes[k]) != TYPE_DICTIONARY:
			_refuse("grid.axes[" + str(k) + "]", "not an object")
			return
		var where = "grid.axes[" + str(k) + "].edges"
		var edges = _member(axes[k], "edges", TYPE_ARRAY, where)
		if error != "":
			return
		if edges.size() < 2:
			_refuse(where, "fewer than 2 edges")
			return
		var row = []
		for i in range(edges.size()):
			row.append(_edge(edges[i], where + "[" + str(i) + "]"))
			if error != "":
				return
			if i > 0 and not (row[i] > row[i - 1]):
				_refuse(where + "[" + str(i) + "]", "not above the edge before it")
				return
		_edges.append(row)
		_cells.append(edges.size() - 1)
		_strides.append(1)
	var actions = _member(doc, "actions", TYPE_DICTIONARY, "actions")
	if error != "":
		return
	var jvalues = _member(actions, "values", TYPE_ARRAY, "actions.values")
	if error != "":
		return
	if jvalues.empty():
		_refuse("actions.values", "empty")
		return
	var values = []
	for a in range(jvalues.size()):
		values.append(_number(jvalues[a], "actions.values[" + str(a) + "]"))
		if error != "":
			return
	var q = _member(doc, "q", TYPE_ARRAY, "q")
	if error != "":
		return
	var states = 1  # checked against the rows before the product can grow past them
	for c in _cells:
		if states > q.size() / c:
			states = -1
			break
		states *= c
	if states != q.size():
		_refuse("q", str(q.size()) + " rows, not one per state of the grid")
		return
	for k in range(_cells.size() - 2, -1, -1):
		_strides[k] = _strides[k + 1] * _cells[k + 1]
	_table = []
	for r in range(q.size()):
		var row = q[r]
		var where = "q[" + str(r) + "]"
		if typeof(row) != TYPE_ARRAY:
			_refuse(where, "not a list")
			return
		if row.size() != values.size():
			_refuse(where, str(row.size()) + " values, not one per action")
			return
		for a in range(row.size()):
			_number(row[a], where + "[" + str(a) + "]")
			if error != "":
				return
		var best = row[0]  # max(row)
		for a in range(1, row.size()):
			if row[a] > best:
				best = row[a]
		var total = 0.0
		var tied = 0
		var first = -1
		for a in range(row.size()):
			if row[a] == best:
				if first < 0 or (nudge and abs(values[a]) < abs(values[first])):
					first = a
				total += values[a]
				tied += 1
		_table.append(total / tied if expected else values[first])
	variables = _edges.size()


# ---- numbers ----------------------------------------------------------------------------------

func parse_number(s):
	# Decimal text ([+-] digits [. digits] [e [+-] digits], inf, infinity, nan) to the float
	# Python's float() gives (correctly rounded); null when it is not such a number.
	var t = s.to_lower()
	var negative = t.begins_with("-")
	if negative or t.begins_with("+"):
		t = t.substr(1, t.length() - 1)
	if t == "inf" or t == "infinity":
		return -INF if negative else INF
	if t == "nan":
		return NAN
	var exponent = 0
	var at = t.find("e")
	if at >= 0:
		var x = t.substr(at + 1, t.length() - at - 1)
		var minus = x.begins_with("-")
		if minus or x.begins_with("+"):
			x = x.substr(1, x.length() - 1)
		if x.empty() or not _all_digits(x):
			return null
		x = x.lstrip("0")
		exponent = 999999999 if x.length() > 9 else x.to_int()
		if minus:
			exponent = -exponent
		t = t.substr(0, at)
	var dot = t.find(".")
	var whole = t if dot < 0 else t.substr(0, dot)
	var fraction = "" if dot < 0 else t.substr(dot + 1, t.length() - dot - 1)
	if (whole.empty() and fraction.empty()) or not _all_digits(whole) or not _all_digits(fraction):
		return null
	var x = _from_decimal(whole + fraction, exponent - fraction.length())
	return -x if negative else x


func _all_digits(s):
	return s.lstrip(_DIGITS).empty()


func format_number(x):
	# The shortest text that reads back as x, laid out as Python's repr(float): "-20.0", "1e-05".
	if is_nan(x):
		return "nan"
	if is_inf(x):
		return "inf" if x > 0 else "-inf"
	if x == 0.0:
		return "-0.0" if _bits(x) < 0 else "0.0"
	var r = _shortest(-x if x < 0 else x)
	var d = r[0]
	var e = r[1]
	var decpt = e + 1  # x = 0.ddd x 10^decpt
	var body = ""
	if decpt > -4 and decpt <= 16:
		if decpt <= 0:
			body = "0." + _zeros(-decpt) + d
		elif decpt >= d.length():
			body = d + _zeros(decpt - d.length()) + ".0"
		else:
			body = d.substr(0, decpt) + "." + d.substr(decpt, d.length() - decpt)
	else:
		body = d.substr(0, 1)
		if d.length() > 1:
			body += "." + d.substr(1, d.length() - 1)
		body += ("e-" if e < 0 else "e+") + ("%02d" % (-e if e < 0 else e))
	return ("-" if x < 0 else "") + body


func _zeros(n):
	var z = ""
	for _i in range(n):
		z += "0"
	return z


func _bits(x):
	_buf.seek(0)
	_buf.put_double(x)
	_buf.seek(0)
	return _buf.get_64()


func _significand(bits):
	# [m, k] with x = m x 2^k exactly, for the bits of a finite x >= 0 (the hidden bit made explicit).
	var field = bits >> 52
	var m = bits & 4503599627370495
	if field != 0:
		m |= 4503599627370496
	return [m, -1074 if field == 0 else field - 1075]


func _from_bits(b):
	_buf.seek(0)
	_buf.put_64(b)
	_buf.seek(0)
	return _buf.get_double()


func _int_of(d, from, to):
	# The integer of the decimal digits d[from, to) (at most 18 of them).
	var v = 0
	var i = from
	while i < to:
		var j = i + 9 if i + 9 < to else to
		v = v * _ipow10[j - i] + d.substr(i, j - i).to_int()  # to_int() is 32-bit: 9 digits at a time
		i = j
	return v


func _from_decimal(digits, e):
	# The float nearest to digits x 10^e (ties to even).
	var a = 0
	var b = digits.length()
	while a < b and digits[a] == "0":
		a += 1
	while b > a and digits[b - 1] == "0":
		b -= 1
		e += 1
	var n = b - a
	if n == 0 or n + e < -326:
		return 0.0
	if n + e > 310:
		return INF
	if n <= 15 and e >= -22 and e <= 22:  # both exact: one correctly rounded operation
		var m = 0.0 + _int_of(digits, a, b)  # float(int) would round through 32 bits
		return m / _pow10[-e] if e < 0 else m * _pow10[e]
	return _exact(digits.substr(a, n), e)


func _exact(d, e):
	var top = d.length() if d.length() < 18 else 18
	var x = 0.0 + _int_of(d, 0, top)  # a first guess within a few units in the last place
	var p = e + d.length() - top
	while p > 0:
		var step = p if p < 22 else 22
		x *= _pow10[step]
		p -= step
	while p < 0:
		var step = -p if -p < 22 else 22
		x /= _pow10[step]
		p += step
	if is_inf(x):
		x = _from_bits(0x7FEFFFFFFFFFFFFF)
	if x == 0.0:
		x = _from_bits(1)
	var left = _big_digits(d)  # d x 10^e against h x 2^j: d x 5^e x 2^e against h x 2^j
	var p5 = [1]
	if e >= 0:
		left = _mul(left, _pow5_big(e))
	else:
		p5 = _pow5_big(-e)
	for _i in range(200):  # then exact comparisons with the halfway points move it
		var bits = _bits(x)
		var field = bits >> 52
		var mk = _significand(bits)
		var m = mk[0]
		var k = mk[1]
		var c = _compare(left, e, p5, 2 * m + 1, k - 1)
		if c > 0 or (c == 0 and (m & 1) == 1):
			if bits + 1 >= 0x7FF0000000000000:
				return INF
			x = _from_bits(bits + 1)
			continue
		if bits > 0:
			if m == 4503599627370496 and field > 1:  # the gap below a power of two is half
				c = _compare(left, e, p5, 4 * m - 1, k - 2)
			else:
				c = _compare(left, e, p5, 2 * m - 1, k - 1)
			if c < 0 or (c == 0 and (m & 1) == 1):
				x = _from_bits(bits - 1)
				continue
		return x
	return x


func _compare(left, e, p5, h, j):
	# Sign of left x 2^e - h x p5 x 2^j.
	var right = _mul(p5, _big(h))
	var s = e - j
	if s >= 0:
		return _cmp(_shl(left, s), right)
	return _cmp(left, _shl(right, -s))


func _shortest(x):
	# [digits, e]: the shortest digits that read back as x > 0, the nearest to x of those
	# (Python's repr, David Gay's mode 0), x ~ d.ddd x 10^e.
	var mk = _significand(_bits(x))
	var m = mk[0]
	var k = mk[1]
	var all = _decimal(_shl(_big(m), k)) if k >= 0 else _decimal(_mul(_big(m), _pow5_big(-k)))
	var e = all.length() - 1 + (0 if k >= 0 else k)
	var t = all
	while t.length() > 1 and t[t.length() - 1] == "0":
		t = t.substr(0, t.length() - 1)
	for p in range(1, 18):
		if p >= t.length():
			return [t, e]
		var c = [t.substr(0, p), e]
		var rest = t.substr(p, t.length() - p)  # its last digit is not 0
		if rest[0] > "5" or (rest[0] == "5" and (rest.length() > 1 or _DIGITS.find(c[0][p - 1]) % 2 == 1)):
			c = _step(c, 1)
		if _reads_back(c, x):
			return _trimmed(c)
		# next to an exact power of two the gap below is half the gap above: the correctly
		# rounded p digits may miss while their neighbour one unit away reads back
		var up = _step(c, 1)
		if _reads_back(up, x):
			return _trimmed(up)
		var down = _step(c, -1)
		if _reads_back(down, x):
			return _trimmed(down)
	return [t, e]


func _trimmed(c):
	var d = c[0]
	while d.length() > 1 and d[d.length() - 1] == "0":
		d = d.substr(0, d.length() - 1)
	return [d, c[1]]


func _reads_back(c, x):
	return _from_decimal(c[0], c[1] - (c[0].length() - 1)) == x


func _step(c, by):
	# The p-digit decimal one unit in the last place above (by = 1) or below (by = -1).
	var d = c[0]
	var e = c[1]
	var i = d.length() - 1
	var wrap = "9" if by > 0 else "0"
	var out = ""
	while i >= 0 and d[i] == wrap:
		out = ("0" if by > 0 else "9") + out
		i -= 1
	if i < 0:
		return ["1" + out.substr(1, out.length() - 1), e + 1]  # 99..9 + 1
	out = d.substr(0, i) + _DIGITS[_DIGITS.find(d[i]) + by] + out
	if out[0] == "0":
		return [out.substr(1, out.length() - 1) + "9", e - 1]  # 10..0 - 1
	return [out, e]


# ---- big integers -----------------------------------------------------------------------------

func _big(v):
	var a = []
	while v > 0:
		a.append(v & _MASK)
		v >>= 24
	return a


func _big_digits(d):
	var n = d.length()
	var i = n % 9
	if i == 0:
		i = 9
	var a = _big(_int_of(d, 0, i))
	while i < n:
		var carry = _int_of(d, i, i + 9)
		for k in range(a.size()):
			var t = a[k] * 1000000000 + carry
			a[k] = t & _MASK
			carry = t >> 24
		while carry > 0:
			a.append(carry & _MASK)
			carry >>= 24
		i += 9
	return a


func _pow5_big(k):
	if not _pow5.has(k):
		var r = [1]
		var left = k
		while left > 0:
			var step = left if left < 13 else 13
			var f = 1
			for _i in range(step):
				f *= 5
			r = _mul(r, _big(f))
			left -= step
		_pow5[k] = r
	return _pow5[k]


func _mul(a, b):
	if a.empty() or b.empty():
		return []
	var r = []
	for _i in range(a.size() + b.size()):
		r.append(0)
	for i in range(a.size()):
		var carry = 0
		var ai = a[i]
		for j in range(b.size()):
			var t = r[i + j] + ai * b[j] + carry
			r[i + j] = t & _MASK
			carry = t >> 24
		var k = i + b.size()
		while carry > 0:
			var t = r[k] + carry
			r[k] = t & _MASK
			carry = t >> 24
			k += 1
	while not r.empty() and r[r.size() - 1] == 0:
		r.pop_back()
	return r


func _shl(a, s):
	if a.empty():
		return []
	var r = []
	for _i in range(s / 24):
		r.append(0)
	var bits = s % 24
	var carry = 0
	for v in a:
		var t = (v << bits) | carry
		r.append(t & _MASK)
		carry = t >> 24
	if carry > 0:
		r.append(carry)
	return r


func _cmp(a, b):
	if a.size() != b.size():
		return -1 if a.size() < b.size() else 1
	for i in range(a.size() - 1, -1, -1):
		if a[i] != b[i]:
			return -1 if a[i] < b[i] else 1
	return 0


func _decimal(a):
	if a.empty():
		return "0"
	a = a.duplicate()
	var chunks = []
	while not a.empty():
		var rem = 0
		for i in range(a.size() - 1, -1, -1):
			var cur = rem * 16777216 + a[i]
			a[i] = cur / 1000000
			rem = cur % 1000000
		while not a.empty() and a[a.size() - 1] == 0:
			a.pop_back()
		chunks.append(rem)
	var s = str(chunks[chunks.size() - 1])
	for i in range(chunks.size() - 2, -1, -1):
		s += "%06d" % chunks[i]
	return s


# ---- a small JSON reader (only what a policy file needs) ----------------------------------------

class _Json:
	var s = ""
	var i = 0
	var n = 0
	var failed = false  # not valid JSON
	var deep = false  # nested more than DEPTH levels
	var numbers = null

	func _init(text, runner):
		s = text
		n = text.length()
		numbers = runner

	func document():
		var v = _value(0)
		_space()
		if not failed and i != n:
			_bad()
		return v

	func _bad():
		failed = true
		return null

	func _space():
		while i < n and (s[i] == " " or s[i] == "\t" or s[i] == "\n" or s[i] == "\r"):
			i += 1

	func _word(w):
		if s.substr(i, w.length()) != w:
			return false
		i += w.length()
		return true

	func _value(depth):  # depth: the containers around the value
		_space()
		if i >= n:
			return _bad()
		var c = s[i]
		if c == "{" or c == "[":
			if depth >= numbers.DEPTH:
				deep = true
				return _bad()
			return _container(depth, c == "{")
		if c == "\"":
			return _string()
		if _word("null"):
			return null
		if _word("true"):
			return true
		if _word("false"):
			return false
		return _number()  # (NaN, Infinity and -Infinity are not JSON)

	func _container(depth, is_object):
		var close = "}" if is_object else "]"
		var obj = {}
		var list = []
		i += 1
		_space()
		if i < n and s[i] == close:
			i += 1
			return obj if is_object else list
		while not failed:
			_space()
			var key = ""
			if is_object:
				if i >= n or s[i] != "\"":
					return _bad()
				key = _string()
				_space()
				if failed or i >= n or s[i] != ":":
					return _bad()
				i += 1
			var v = _value(depth + 1)
			if failed:
				return null
			if is_object:
				obj[key] = v  # the last of equal keys wins, as in Python
			else:
				list.append(v)
			_space()
			if i < n and s[i] == ",":
				i += 1
				continue
			if i < n and s[i] == close:
				i += 1
				return obj if is_object else list
			return _bad()
		return null

	func _string():
		var out = ""
		var nul = false  # a string that held U+0000 can equal no key or word a policy has
		i += 1
		var start = i
		while i < n:
			var c = s[i]
			if c == "\"":
				out += s.substr(start, i - start)
				i += 1
				return char(127) + char(127) if nul else out
			if c < " ":
				return _bad()
			if c != "\\":
				i += 1
				continue
			out += s.substr(start, i - start)
			i += 1
			if i >= n:
				break
			c = s[i]
			i += 1
			if c == "\"" or c == "\\" or c == "/":
				out += c
			elif c == "b":
				out += char(8)
			elif c == "f":
				out += char(12)
			elif c == "n":
				out += "\n"
			elif c == "r":
				out += "\r"
			elif c == "t":
				out += "\t"
			elif c == "u":
				var hexa = s.substr(i, 4)
				if hexa.length() != 4 or not hexa.lstrip("0123456789abcdefABCDEF").empty():
					return _bad()
				var u = ("0x" + hexa).hex_to_int()
				nul = nul or u == 0
				out += char(u)
				i += 4
			else:
				return _bad()
			start = i
		return _bad()

	func _number():
		var start = i
		var integer = true
		if i < n and s[i] == "-":
			i += 1
		if i < n and s[i] == "0":
			i += 1
		elif i < n and s[i] >= "1" and s[i] <= "9":
			while i < n and s[i] >= "0" and s[i] <= "9":
				i += 1
		else:
			return _bad()
		if i + 1 < n and s[i] == "." and s[i + 1] >= "0" and s[i + 1] <= "9":
			integer = false
			i += 1
			while i < n and s[i] >= "0" and s[i] <= "9":
				i += 1
		if i < n and (s[i] == "e" or s[i] == "E"):
			var j = i + 1
			if j < n and (s[j] == "+" or s[j] == "-"):
				j += 1
			if j < n and s[j] >= "0" and s[j] <= "9":
				integer = false
				i = j
				while i < n and s[i] >= "0" and s[i] <= "9":
					i += 1
		var x = numbers.parse_number(s.substr(start, i - start))
		if integer and x == 0.0:
			x = 0.0  # JSON -0 is Python's int 0, which is +0.0
		return x
