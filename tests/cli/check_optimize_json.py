"""`h2vtol optimize --json` against the optimize file of the same run (issue 15, item 4).

usage: /usr/bin/python3 check_optimize_json.py SUMMARY.json OPTIMIZE.h5
"""
import json
import math
import sys

import h5py


def main():
    with open(sys.argv[1]) as f:
        j = json.load(f)
    with h5py.File(sys.argv[2], "r") as h:
        o = h["optimization"]
        assert j["format"] == "h2vtol-optimize-summary", j["format"]
        assert j["seed"] == int(o.attrs["seed"]), (j["seed"], o.attrs["seed"])
        assert j["best"]["evaluation"] == int(o["best"].attrs["evaluation"])
        assert math.isclose(j["best"]["objective"], float(o["best/objective"][()]), rel_tol=2e-9)
        assert math.isclose(j["in_sample"]["p_success"], float(o["best/p_success"][()]), rel_tol=2e-9)
        assert j["evaluations"] == len(o["history/objective"]), (j["evaluations"], len(o["history/objective"]))
        assert j["check"]["seeds"][0]["seed"] == int(o["check"].attrs["seed"])
        assert j["check"]["first_seed"]["trials"] == int(o["check/trials"][()])
        assert j["file"] == sys.argv[2]
    print("optimize --json matches the file:", j["evaluations"], "evaluations")


if __name__ == "__main__":
    main()
