"""Holds README's "Your first study in five minutes" equal to what this build prints.

usage: check_walkthrough.py H2VTOL README.md WORKDIR

README marks the walkthrough's blocks with HTML comments:
  <!-- walkthrough file NAME -->  the next fenced block is written to WORKDIR/NAME;
  <!-- walkthrough -->            the next fenced block holds `$ command` lines, each followed by
                                  the output it shows.
A command runs in WORKDIR (`h2vtol` is the binary under test); every output line shown must be a
line of its stdout or stderr, in order within that stream; `...` skips any number of lines and
`‹…›` inside a line matches any text (a time, a thread count). A command must exit 0.
"""
import os
import re
import shutil
import subprocess
import sys

WILDCARD = "‹…›"


def blocks(readme):
    lines = open(readme, encoding="utf-8").read().split("\n")
    i, found = 0, []
    while i < len(lines):
        m = re.fullmatch(r"<!-- walkthrough(?: file (\S+))? -->", lines[i].strip())
        if not m:
            i += 1
            continue
        j = i + 1
        assert lines[j].startswith("```"), f"README line {j + 1}: a fenced block must follow the marker"
        k = j + 1
        while not lines[k].startswith("```"):
            k += 1
        found.append((m.group(1), lines[j + 1:k], j + 2))
        i = k + 1
    return found


def line_matcher(shown):
    parts = [re.escape(p) for p in shown.split(WILDCARD)]
    return re.compile(".*?".join(parts) + r"\Z")


def check_output(command, shown, out, err, where):
    streams = {"stdout": out.split("\n"), "stderr": err.split("\n")}
    pos = {"stdout": 0, "stderr": 0}
    for n, want in enumerate(shown):
        if want == "...":
            continue
        rx = line_matcher(want)
        hit = None
        for name in ("stdout", "stderr"):
            lines = streams[name]
            for k in range(pos[name], len(lines)):
                if rx.match(lines[k]):
                    hit = (name, k)
                    break
            if hit:
                break
        if not hit:
            sys.exit(f"README line {where + n}: `{command}` does not print (after the lines matched so far):\n"
                     f"  {want}\nit printed:\n--- stdout\n{out}\n--- stderr\n{err}")
        pos[hit[0]] = hit[1] + 1


def main():
    exe, readme, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "results"))
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(os.path.abspath(exe)) + os.pathsep + env["PATH"]
    commands = 0
    found = blocks(readme)
    assert found, "README has no walkthrough blocks"
    for name, body, where in found:
        if name:
            with open(os.path.join(work, name), "w", encoding="utf-8") as f:
                f.write("\n".join(body) + "\n")
            continue
        i = 0
        while i < len(body):
            assert body[i].startswith("$ "), f"README line {where + i}: expected a `$ command` line"
            command = body[i][2:]
            j = i + 1
            while j < len(body) and not body[j].startswith("$ "):
                j += 1
            p = subprocess.run(command, shell=True, cwd=work, env=env, capture_output=True, text=True,
                               timeout=300)
            if p.returncode != 0:
                sys.exit(f"README line {where + i}: `{command}` exited {p.returncode}:\n{p.stderr}")
            check_output(command, body[i + 1:j], p.stdout, p.stderr, where + i + 1)
            commands += 1
            i = j
    print(f"README walkthrough: {commands} commands print what README shows")


if __name__ == "__main__":
    main()
