#!/usr/bin/python3
"""Item 6 of issue 16, the motor-out table: each motor 1-5 failing at a fixed representative time
of the hover hold, the tilt and the cruise hold of studies/motor_failure.toml's aircraft, flown
by `h2vtol run` (failure.model = probability 1, failure.timing = fixed), in calm air (the
study's nominal values: every distribution replaced by its nominal, one sample) and, with
--turbulence W20, under Dryden turbulence of that W20 (the other values nominal, --samples
flights with their own turbulence seeds). Prints a Markdown table: the outcome (continued /
landed / lost counts), the failure modes, the largest bank, pitch and altitude loss.
--back: the back flight instead (transition.phase = "back": cruise, back-transition, landing),
each motor failing 1 s into the 2 s cruise hold, 4 s into the back-transition or 5 s into the
landing (the hover after the tilt is back, then the descent); the largest bank, pitch and
altitude loss are the landing's.

  motor_out_table.py H2VTOL STUDY.toml [--back] [--turbulence W20 --samples N] [--check README.md]

--check: exit 1 unless README.md holds the table's rows as printed (the test
motor_out_table_readme runs that for the calm-air tables).
"""
import json
import os
import re
import subprocess
import sys
import tempfile

TIMES = {"hover": 2.5, "transition": 4.0, "cruise": 5.0}  # s after the phase's start
BACK_TIMES = {"cruise": 1.0, "back_transition": 4.0, "landing": 5.0}


def nominal_study(text):
    # Every `{ dist = ..., nominal = X }` becomes X (the study's nominal flight).
    def repl(m):
        n = re.search(r"nominal\s*=\s*([-0-9.eE+]+)", m.group(0))
        return n.group(1) if n else m.group(0)
    return re.sub(r"\{[^{}]*dist\s*=[^{}]*\}", repl, text)


def main(argv):
    exe, study = argv[1], argv[2]
    w20 = None
    samples = 1
    check = None
    back = False
    i = 3
    while i < len(argv):
        if argv[i] == "--turbulence":
            w20 = float(argv[i + 1]); i += 2
        elif argv[i] == "--samples":
            samples = int(argv[i + 1]); i += 2
        elif argv[i] == "--check":
            check = argv[i + 1]; i += 2
        elif argv[i] == "--back":
            back = True; i += 1
        else:
            sys.exit(f"unknown argument {argv[i]}")
    text = nominal_study(open(study).read())
    rows = []
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(text)
        path = f.name
    head = ("| motor | phase (failure at) | continued / landed / lost | failure modes | "
            "max bank deg | max pitch deg | altitude loss m |")
    rows.append(head)
    rows.append("|---|---|---|---|---|---|---|")
    for rotor in range(1, 6):
        for phase, t in (BACK_TIMES if back else TIMES).items():
            sets = [f"failure.rotor=\"{rotor}\"", f"failure.phase=\"{phase}\"",
                    "failure.timing=\"fixed\"", f"failure.fixed_time_s={t}"]
            if back:
                sets.append("transition.phase=\"back\"")
            if w20 is not None:
                sets.append(f"transition.turbulence_wind_at_20ft_m_s={w20}")
            args = [exe, "run", path, "--samples", str(samples), "--no-write", "--json"]
            for s in sets:
                args += ["--set", s]
            p = subprocess.run(args, capture_output=True, text=True)
            if p.returncode not in (0, 5):
                sys.exit(f"h2vtol run failed ({p.returncode}): {p.stderr}")
            j = json.loads(p.stdout)
            case = next(c for c in j["motor_failure"] if c["rotor"] == -2)
            modes = ", ".join(m["name"].replace("transition_", "") + (f" {m['count']}" if samples > 1 else "")
                              for m in j["failure_modes"]) or "none"
            out = {o["name"]: o for o in j["outputs"]}
            def stat(name):
                o = out["landing_" + name if back else name]
                return f"{o['mean']:.1f}" if samples == 1 else f"{o['mean']:.1f} (max {o['max']:.1f})"
            rows.append(f"| {rotor} | {phase} ({t:g} s) | {case['continued']} / {case['landed']} / "
                        f"{case['lost']} | {modes} | {stat('max_bank_deg')} | {stat('max_pitch_deg')} | "
                        f"{stat('altitude_loss_m')} |")
    os.unlink(path)
    print("\n".join(rows))
    if check:
        readme = open(check).read()
        missing = [r for r in rows if r not in readme]
        if missing:
            print("README lacks these rows (rerun the command in README and paste the table):",
                  *missing, sep="\n", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
