# Example: one state per line of an input file -> one action per line of an output file.
#
#     godot3-server --no-window --quiet -s example.gd -- policy.json states.txt actions.txt
#
# (Godot 3 scripts cannot read standard input, and --quiet silences print(): the run script beside
# this file passes its standard input and output through the two files.) Options: --expected
# (the expected action instead of the greedy one), --bench N (time N decisions over the states
# read, write ns/decision), --echo (write each number as read: a check of number reading and
# printing). Bad input: a message on stderr, exit status 2.
extends SceneTree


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
	var expected = false
	var echo = false
	var bench = 0
	var files = []
	var i = 0
	while i < rest.size():
		if rest[i] == "--expected":
			expected = true
		elif rest[i] == "--echo":
			echo = true
		elif rest[i] == "--bench" and i + 1 < rest.size():
			i += 1
			bench = int(rest[i])
		else:
			files.append(rest[i])
		i += 1
	if files.size() != 3:
		printerr("usage: godot3-server --no-window --quiet -s example.gd -- POLICY.json IN OUT [--expected] [--bench N] [--echo]")
		return 2
	var runner = load(get_script().resource_path.get_base_dir() + "/policy_runner.gd").new()
	if not runner.load_file(files[0], expected):
		printerr(runner.error)
		return 2
	var f = File.new()
	if f.open(files[1], File.READ) != OK:
		printerr(files[1] + ": cannot read")
		return 2
	var lines = f.get_as_text().split("\n")
	f.close()
	if lines.size() > 0 and lines[lines.size() - 1] == "":
		lines.remove(lines.size() - 1)
	var out = File.new()
	if out.open(files[2], File.WRITE) != OK:
		printerr(files[2] + ": cannot write")
		return 2
	var status = _lines(runner, lines, out, echo, bench)
	out.close()
	return status


func _lines(runner, lines, out, echo, bench):
	var texts = {}  # the text of each action value, by its bits
	var states = []
	for n in range(lines.size()):
		var tokens = lines[n].replace("\t", " ").replace("\r", " ").replace(char(11), " ").replace(char(12), " ").split(" ", false)
		var x = []
		for token in tokens:
			var v = runner.parse_number(token)
			if v == null:
				printerr("line " + str(n + 1) + ": not a number: '" + token + "'")
				return 2
			x.append(v)
		if echo:
			var shown = []
			for v in x:
				shown.append(runner.format_number(v))
			out.store_string(PoolStringArray(shown).join(" ") + "\n")
			continue
		if x.size() != runner.variables:
			printerr("line " + str(n + 1) + ": expected " + str(runner.variables) + " numbers, got " + str(x.size()))
			return 2
		if bench > 0:
			states.append(x)
			continue
		var action = runner.decide(x)
		var key = runner._bits(action)
		if not texts.has(key):
			texts[key] = runner.format_number(action)
		out.store_string(texts[key] + "\n")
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
		out.store_string("bench: " + str(bench) + " decisions, " + ("%.1f" % ns) + " ns/decision (checksum " + runner.format_number(total) + ")\n")
	return 0
