"""`h2vtol run --json` against the results file of the same run (issue 15, item 4).

usage: /usr/bin/python3 check_run_json.py SUMMARY.json RESULTS.h5

The JSON summary must carry the same numbers as the file's /summary, read by h5py alone: the
counts exactly, P(success) and its intervals, and every output's count, mean, std, min, max,
quantiles and their intervals to the JSON writer's 10 significant digits.
"""
import json
import math
import sys

import h5py


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def close(a, b):
    return math.isclose(a, b, rel_tol=2e-9, abs_tol=1e-300)


def main():
    with open(sys.argv[1]) as f:
        j = json.load(f)
    with h5py.File(sys.argv[2], "r") as h:
        s = h["summary"]
        assert j["format"] == "h2vtol-run-summary", j["format"]
        assert j["study"] == text(h.attrs["study_name"]), (j["study"], h.attrs["study_name"])
        assert j["kind"] == text(h.attrs["study_kind"]) and j["sampler"] == text(h.attrs["sampler"])
        assert j["seed"] == int(h.attrs["seed"]), (j["seed"], h.attrs["seed"])
        assert j["samples"] == int(h.attrs["samples"])
        assert j["trials"] == int(s["trials"][0]) and j["successes"] == int(s["successes"][0])
        assert close(j["p_success"], float(s["p_success"][()]))
        for key, ds in (("p_success_ci95", "p_success_ci95"), ("wilson", "p_success_ci95_wilson"),
                        ("clopper_pearson", "p_success_ci95_clopper_pearson")):
            assert all(close(a, b) for a, b in zip(j[key], s[ds][()])), key
        names = [text(n) for n in s["status_counts"].attrs["names"]]
        for name, count in zip(names, s["status_counts"][()]):
            assert j["status_counts"][name] == int(count), name
        modes = {m["name"]: m for m in j["failure_modes"]}
        bits = [text(n) for n in s["failure_mode_counts"].attrs["names"]]
        for b, name in enumerate(bits):
            count = int(s["failure_mode_counts"][b])
            assert (count == 0 and name not in modes) or modes[name]["count"] == count, name
            if count:
                assert all(close(a, c) for a, c in zip(modes[name]["share_ci95"], s["failure_mode_share_ci95"][b]))
        assert len(j["outputs"]) == len(s["outputs"]), (len(j["outputs"]), list(s["outputs"]))
        for o in j["outputs"]:
            g = s["outputs"][o["name"]]
            for key in ("mean", "std", "min", "max"):
                assert close(o[key], float(g[key][()])), (o["name"], key, o[key], float(g[key][()]))
            assert o["count"] == int(g["count"][()]), o["name"]
            assert all(close(a, b) for a, b in zip(o["mean_ci95"], g["mean_ci95"][()])), o["name"]
            for q, value, ci in zip(o["quantiles"], g["quantiles"][()], g["quantiles_ci95"][()]):
                assert close(q["value"], value), (o["name"], q)
                assert all(close(a, b) for a, b in zip(q["ci95"], ci)), (o["name"], q)
    print("run --json matches the file's summary:", len(j["outputs"]), "outputs")


if __name__ == "__main__":
    main()
