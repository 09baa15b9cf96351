# Example: one "state... reward done" line of an input file -> one action (or "end") per line of an output file.
#
#     godot3-server --no-window --quiet -s learner_example.gd -- policy.json steps.txt actions.txt DIR \
#         [--save learnt.json] [--bench N]
#
# (Godot 3 scripts cannot read standard input, and --quiet silences print(): the run script beside
# this file passes its standard input and output through the two files; DIR is the folder a
# relative --save path is taken from.) --save FILE: write the learnt policy at the end (also after
# a bad line); --bench N: time N steps over the lines read (over and over, learning on), write
# ns/step. Bad input: a message on stderr, exit status 2.
extends SceneTree


func _init():
	var status = _main()  # null when a script error stopped it: still quit, never hang
	quit(status if typeof(status) == TYPE_INT else 3)


func _parse(line, width, learner):
	# [x, reward, done] of one line, or the reason (a String) it is not one.
	var tokens = line.replace("\t", " ").replace("\r", " ").replace(char(11), " ").replace(char(12), " ").split(" ", false)
	if tokens.size() != width:
		return "expected " + str(width) + " fields (the state variables, reward, done), got " + str(tokens.size())
	var x = []
	for i in range(width - 1):
		var v = learner._num.parse_number(tokens[i])
		if v == null:
			return "not a number: '" + tokens[i] + "'"
		x.append(v)
	var d = tokens[width - 1]
	if d != "0" and d != "1" and d != "2":
		return "done must be 0, 1 or 2, got '" + d + "'"
	var r = x.pop_back()
	return [x, r, int(d)]


func _main():
	var rest = []
	var seen = false
	for a in OS.get_cmdline_args():
		if seen:
			rest.append(a)
		seen = seen or a == "--"
	var save = ""
	var bench = 0
	var files = []
	var i = 0
	while i < rest.size():
		if rest[i] == "--save" and i + 1 < rest.size():
			i += 1
			save = rest[i]
		elif rest[i] == "--bench" and i + 1 < rest.size():
			i += 1
			bench = int(rest[i])
		elif rest[i] != "--vectors":
			files.append(rest[i])
		i += 1
	if rest.has("--vectors") and files.size() >= 3:
		return _vectors(files[2])
	if files.size() != 4:
		printerr("usage: godot3-server --no-window --quiet -s learner_example.gd -- POLICY.json IN OUT DIR [--save FILE] [--bench N]")
		return 2
	if save != "" and not save.is_abs_path():
		save = files[3].plus_file(save)
	var learner = load(get_script().resource_path.get_base_dir() + "/learner.gd").new()
	if not learner.load_file(files[0]):
		printerr(learner.error)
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
	var status = _lines(learner, lines, out, bench, files[0])
	out.close()
	if save != "" and not learner.save(save):
		printerr(learner.error)
		status = 2
	return status


func _lines(learner, lines, out, bench, path):
	var width = learner.variables + 2
	var texts = []
	for a in range(learner._A):
		texts.append(learner._num.format_number(learner.value(a)))
	var steps = []
	for n in range(lines.size()):
		var parsed = _parse(lines[n], width, learner)
		if typeof(parsed) == TYPE_STRING:
			printerr("line " + str(n + 1) + ": " + parsed)
			return 2
		if bench > 0:
			steps.append(parsed)
			continue
		var a = learner.step(parsed[0], parsed[1], parsed[2])
		if a == -2:
			printerr("line " + str(n + 1) + ": " + learner.error)
			return 2
		out.store_string(("end" if a < 0 else texts[a]) + "\n")
	if bench > 0 and not steps.empty():
		var fresh = load(get_script().resource_path.get_base_dir() + "/learner.gd").new()
		fresh.load_file(path)
		var total = 0
		var k = 0
		var t0 = OS.get_ticks_usec()
		for _j in range(bench):
			var st = steps[k]
			total += fresh.step(st[0], st[1], st[2])
			k += 1
			if k == steps.size():
				k = 0
		var ns = (OS.get_ticks_usec() - t0) * 1000.0 / bench
		out.store_string("bench: " + str(bench) + " steps, " + ("%.1f" % ns) + " ns/step (checksum " + str(total) + ")\n")
	return 0


func _vectors(path):
	# --vectors: PCG32's first outputs and log_int for the test vectors of learners/rng.py
	var learner = load(get_script().resource_path.get_base_dir() + "/learner.gd").new()
	var out = File.new()
	if out.open(path, File.WRITE) != OK:
		printerr(path + ": cannot write")
		return 2
	for pair in [[42, 54], [2026, 0], [9007199254740991, 9007199254740991]]:
		learner.pcg32_seed(pair[0], pair[1])
		var parts = []
		for _k in range(6):
			parts.append(str(learner.pcg32_next()))
		out.store_string(PoolStringArray(parts).join(" ") + "\n")
	var logs = []
	for n in [1, 2, 3, 10, 1000, 10001, 2147483647, 4294967297, 4503599627382841, 9007199254740991]:
		logs.append(learner._num.format_number(learner.log_int(n)))
	out.store_string(PoolStringArray(logs).join(" ") + "\n")
	out.close()
	return 0
