# Example: one state per line -> one action per line.
#
#     godot3-server --no-window --quiet -s example.gd -- policy.json states.txt actions.txt
#     godot3-server --no-window -s example.gd -- policy.json IN --follow END
#
# Godot 3 scripts cannot read standard input (nor open a pipe), so the states come from the file
# IN. With an output file the actions go there; without one they are printed, each as soon as its
# line is read, after a line "@steer-answers" (Godot prints its banner first). --follow END: IN
# grows while it is read (the run script beside this file copies its standard input into it) and
# ends when the file END exists: the co-process mode, one answer per line as the lines arrive.
# Options: --expected (the expected action instead of the greedy one), --bench N (time N
# decisions over the states read, write ns/decision), --echo (write each number as read: a check
# of number reading and printing), --each (each input line names a policy file: write "refused"
# and the message, or "ok" and the actions for five probe states; a check of the malformed-policy
# contract). Bad input: a message on stderr, exit status 2.
extends SceneTree

const MARKER = "@steer-answers"


func _init():
	var status = _main()  # null when a script error stopped it: still quit, never hang
	quit(status if typeof(status) == TYPE_INT else 3)


func _main():
	var args = OS.get_cmdline_args()
	var rest = []
	var seen = false
	for a in args:
		if seen:
			rest.append(a)
		seen = seen or a == "--"
	var options = {"expected": false, "echo": false, "each": false, "bench": 0, "follow": ""}
	var files = []
	var i = 0
	while i < rest.size():
		if rest[i] == "--expected" or rest[i] == "--echo" or rest[i] == "--each":
			options[rest[i].substr(2, 8)] = true
		elif (rest[i] == "--bench" or rest[i] == "--follow") and i + 1 < rest.size():
			i += 1
			options[rest[i - 1].substr(2, 8)] = int(rest[i]) if rest[i - 1] == "--bench" else rest[i]
		else:
			files.append(rest[i])
		i += 1
	if files.size() < 2 or files.size() > 3:
		printerr("usage: godot3-server --no-window -s example.gd -- POLICY.json IN [OUT] [--follow END] [--expected] [--bench N] [--echo]")
		return 2
	var runner = load(get_script().resource_path.get_base_dir() + "/policy_runner.gd").new()
	if not options["each"] and not runner.load_file(files[0], options["expected"]):
		printerr(runner.error)
		return 2
	var f = File.new()
	if f.open(files[1], File.READ) != OK:
		printerr(files[1] + ": cannot read")
		return 2
	var out = null
	if files.size() == 3:
		out = File.new()
		if out.open(files[2], File.WRITE) != OK:
			printerr(files[2] + ": cannot write")
			return 2
	else:
		print(MARKER)
	var status = _lines(runner, f, out, options)
	f.close()
	if out != null:
		out.close()
	return status


func _read_lines(f, follow, pending):
	# The complete lines that have arrived in f (pending[0]: the bytes of a line not yet ended), or
	# null at the end of the input (then pending[0] holds the last line, if it did not end).
	while true:
		var ended = follow == "" or File.new().file_exists(follow)  # checked before the length
		var n = f.get_len() - f.get_position()
		if n > 0:
			var chunk = f.get_buffer(n)
			var buf = pending[0]  # (a PoolByteArray is a value: change a copy, then store it)
			buf.append_array(chunk)
			var at = buf.size() - 1
			var stop = at - chunk.size()
			while at > stop:  # (GDScript 3 does not stop an "and" at a false left side)
				if buf[at] == 10:
					break
				at -= 1
			if at > stop:
				var text = "" if at == 0 else buf.subarray(0, at - 1).get_string_from_utf8()
				pending[0] = PoolByteArray() if at + 1 == buf.size() else buf.subarray(at + 1, buf.size() - 1)
				return text.split("\n")
			pending[0] = buf
			continue
		if ended:
			return null
		OS.delay_msec(1)


func _emit(out, text):
	if out == null:
		print(text)  # Godot flushes standard output at each print
	else:
		out.store_string(text + "\n")


func _lines(runner, f, out, options):
	var texts = {}  # the text of each action value, by its bits
	var states = []
	var pending = [PoolByteArray()]
	var n = 0
	while true:
		var lines = _read_lines(f, options["follow"], pending)
		if lines == null:
			if pending[0].empty():
				break
			lines = [pending[0].get_string_from_utf8()]
			pending[0] = PoolByteArray()
		for line in lines:
			n += 1
			var status = _line(runner, line, n, out, options, texts, states)
			if status != 0:
				return status
	var bench = options["bench"]
	if bench > 0 and not states.empty():
		var total = 0.0
		var s = 0
		var t0 = OS.get_ticks_usec()
		for _k in range(bench):
			total += runner.decide(states[s])
			s += 1
			if s == states.size():
				s = 0
		var ns = (OS.get_ticks_usec() - t0) * 1000.0 / bench
		_emit(out, "bench: " + str(bench) + " decisions, " + ("%.1f" % ns) + " ns/decision (checksum " + runner.format_number(total) + ")")
	return 0


func _shown(token):
	# The token as text for a terminal: control characters (C0, DEL, C1) as \xNN.
	var out = ""
	for i in range(token.length()):
		var c = token.ord_at(i)
		out += ("\\x%02x" % c) if c < 32 or (c >= 127 and c <= 159) else token[i]
	return out


func _each(runner, path, out, expected):
	# --each: the line names a policy file; "refused MESSAGE", or "ok" and the actions for the probe
	# states (every variable 0, -1e300, 1e300, 0.5, -0.5): a check of the contract
	if not runner.load_file(path, expected):
		_emit(out, "refused " + runner.error)
		return 0
	var shown = ["ok"]
	for v in [0.0, runner.parse_number("-1e300"), runner.parse_number("1e300"), 0.5, -0.5]:
		var x = []
		for _k in range(runner.variables):
			x.append(v)
		shown.append(runner.format_number(runner.decide(x)))
	_emit(out, PoolStringArray(shown).join(" "))
	return 0


func _line(runner, line, n, out, options, texts, states):
	if options["each"]:
		return _each(runner, line, out, options["expected"])
	var tokens = line.replace("\t", " ").replace("\r", " ").replace(char(11), " ").replace(char(12), " ").split(" ", false)
	var x = []
	for token in tokens:
		var v = runner.parse_number(token)
		if v == null:
			printerr("line " + str(n) + ": not a number: '" + _shown(token) + "'")
			return 2
		x.append(v)
	if options["echo"]:
		var shown = []
		for v in x:
			shown.append(runner.format_number(v))
		_emit(out, PoolStringArray(shown).join(" "))
		return 0
	if x.size() != runner.variables:
		printerr("line " + str(n) + ": expected " + str(runner.variables) + " numbers, got " + str(x.size()))
		return 2
	if options["bench"] > 0:
		states.append(x)
		return 0
	var action = runner.decide(x)
	var key = runner._bits(action)
	if not texts.has(key):
		texts[key] = runner.format_number(action)
	_emit(out, texts[key])
	return 0
