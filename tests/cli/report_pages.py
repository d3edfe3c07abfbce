#!/usr/bin/python3
"""`h2vtol report` on every file kind h2vtol writes, each page opened in headless Chromium.

Writes small files of every kind (run of each study kind and sampler, with --no-inputs and
--float32, optimize, simulate, a sensitivity study, the three rare-event estimators, analyze-run,
inputs --out), runs `h2vtol report` on each, and requires of each report:
  - exit 0, FOLDER/index.html and FOLDER/summary.md, no FOLDER.partial left;
  - the page is well-formed XML (xml.etree), has no script, no external reference (src, href);
  - its inline <svg> elements are at least the kind's minimum; a run's histograms sum to the
    summary's count of each output (checked against the file with h5py);
  - Chromium (--headless=new --dump-dom) renders it: the DOM holds as many <svg> as the page, and
    Chromium logs no console message (no "Uncaught", no "ERROR:CONSOLE": the page has no script).
Then the refusals (exit 2, the message naming the file): a truncated file, a foreign HDF5 file,
a text file, a ".partial", complete = 0, an unknown format_version, a missing file; an existing
report folder without --force, a folder that is not a report's even with --force.

  /usr/bin/python3 tests/cli/report_pages.py H2VTOL SOURCE_DIR WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

SVG = "{http://www.w3.org/2000/svg}"
XHTML = "{http://www.w3.org/1999/xhtml}"


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def run(cmd, ok=(0,), **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode not in ok:
        fail(f"{' '.join(cmd)}: exit {r.returncode}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return r


def chromium_dom(chromium, profile, page):
    cmd = ["timeout", "60", chromium, "--headless=new", "--no-sandbox", "--disable-gpu",
           f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0", "--dump-dom",
           "file://" + os.path.abspath(page)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"chromium on {page}: exit {r.returncode}\n{r.stderr[-3000:]}")
    console = [line for line in r.stderr.splitlines()
               if "Uncaught" in line or "ERROR:CONSOLE" in line or ":CONSOLE" in line]
    if console:
        fail(f"chromium on {page}: console messages:\n" + "\n".join(console))
    return r.stdout


def check_page(folder, minimum_svgs, chromium, profile):
    page = os.path.join(folder, "index.html")
    summary = os.path.join(folder, "summary.md")
    for p in (page, summary):
        if not os.path.isfile(p):
            fail(f"{p}: missing")
    if os.path.exists(folder + ".partial"):
        fail(f"{folder}.partial left behind")
    text = open(page, encoding="utf-8").read()
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        fail(f"{page}: not well-formed XML: {e}")
    if root.tag != XHTML + "html":
        fail(f"{page}: root element {root.tag}")
    if root.find(f".//{XHTML}script") is not None or "<script" in text:
        fail(f"{page}: has a script")
    for el in root.iter():
        for attr in ("src", "href"):
            if attr in el.attrib:
                fail(f"{page}: an external reference {attr}={el.attrib[attr]}")
    svgs = root.findall(f".//{SVG}svg")
    if len(svgs) < minimum_svgs:
        fail(f"{page}: {len(svgs)} svg elements, expected at least {minimum_svgs}")
    md = open(summary, encoding="utf-8").read()
    if not md.startswith("# h2vtol report: "):
        fail(f"{summary}: starts {md[:60]!r}")
    dom = chromium_dom(chromium, profile, page)
    rendered = len(re.findall(r"<svg\b", dom))
    if rendered != len(svgs):
        fail(f"{page}: Chromium's DOM holds {rendered} svg elements, the page {len(svgs)}")
    if "h2vtol report" not in dom:
        fail(f"{page}: Chromium's DOM lacks the title")
    return root, md


def histogram_counts(root):
    """{title: sum of the bars' data-count} of the histograms (svgs with bars carrying data-count)."""
    out = {}
    for svg in root.iter(SVG + "svg"):
        bars = [el for el in svg.iter(SVG + "rect") if el.get("class") == "bar" and el.get("data-count")]
        if not bars:
            continue
        title = next((t.text for t in svg.iter(SVG + "text") if t.get("class") == "title"), "")
        out.setdefault(title, sum(int(b.get("data-count")) for b in bars))
    return out


def check_run_histograms(path, root, md):
    with h5py.File(path, "r") as f:
        counts = histogram_counts(root)
        s = f["summary/outputs"]
        checked = 0
        for name in s:
            if name not in f["outputs"]:
                continue  # run --outputs: summarised, not stored, not plotted
            count = int(s[name]["count"][()])
            if s[name]["min"][()] == s[name]["max"][()]:
                continue  # constant: no plot
            if name not in counts:
                fail(f"{path}: no histogram of {name}")
            if counts[name] != count:
                fail(f"{path}: the histogram of {name} counts {counts[name]}, the summary {count}")
            checked += 1
        if checked == 0:
            fail(f"{path}: no histogram checked")
        p = float(f["summary/p_success"][()])
        lo, hi = f["summary/p_success_ci95"][()]
        if 0 < p < 1e-3:
            want = "P(success) = %.3e [%.3e, %.3e]" % (p, lo, hi)
        else:
            want = "P(success) = %s [%s, %s]" % tuple(fmt_num(v) for v in (p, lo, hi))
        if want not in md:
            fail(f"{path}: summary.md lacks {want!r}")


def fmt_num(v):
    return "0" if v == 0 else "%.6g" % v


def main(exe, source, work):
    chromium = shutil.which("chromium")
    if chromium is None:
        fail("chromium is missing: install the Debian package chromium (apt-get install chromium; "
             "bash .ci/setup installs it)")
    tmp = os.path.join(work, "report_pages")
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    profile = os.path.join(tmp, "chromium-profile")
    studies = os.path.join(source, "studies")

    def out(name):
        return os.path.join(tmp, name + ".h5")

    baseline = os.path.join(studies, "baseline.toml")
    # (name, command, exit codes allowed, minimum svgs in the page)
    cases = [
        ("reliability", ["run", baseline, "--samples", "3000"], (0,), 20),
        ("latin_hypercube", ["run", baseline, "--samples", "2000", "--set", "study.sampler=latin_hypercube"], (0,), 20),
        ("sobol", ["run", baseline, "--samples", "2048", "--set", "study.sampler=sobol"], (0,), 20),
        ("no_inputs_float32", ["run", baseline, "--samples", "3000", "--no-inputs", "--float32"], (0,), 20),
        ("design_space", ["run", os.path.join(studies, "design_space.toml"), "--samples", "1000"], (0, 5), 20),
        ("nested", ["run", os.path.join(studies, "nested.toml"), "--samples", "16",
                    "--set", "study.inner_samples=200"], (0, 5), 10),
        ("transition", ["run", os.path.join(studies, "transition.toml"), "--samples", "8",
                        "--set", "transition.step_s=0.01"], (0, 5), 10),
        ("optimize", ["optimize", os.path.join(studies, "robust_design.toml"), "--quiet", "--samples", "500",
                      "--max-evaluations", "12", "--check-samples", "1000", "--check-seeds", "2"], (0, 3, 7), 4),
        ("simulate", ["simulate", os.path.join(studies, "seed_example.toml"), "--set", "transition.step_s=0.01"],
         (0, 4), 9),
        ("sensitivity", ["run", os.path.join(studies, "baseline_sensitivity.toml"), "--set", "study.samples=256",
                         "--set", "sensitivity.bootstrap=100"], (0,), 3),
        ("form", ["run", os.path.join(studies, "baseline_rare.toml"), "--set", "study.estimator=form"], (0,), 1),
        ("importance_sampling", ["run", os.path.join(studies, "baseline_rare.toml"),
                                 "--set", "study.estimator=importance_sampling"], (0,), 1),
        ("subset", ["run", os.path.join(studies, "baseline_rare.toml"), "--set", "study.estimator=subset"], (0,), 2),
    ]
    files = []
    for name, cmd, ok, minimum in cases:
        run([exe] + cmd + ["--out", out(name)], ok=ok)
        if not os.path.isfile(out(name)):
            fail(f"{name}: {out(name)} not written")
        files.append((name, out(name), minimum))
    # Format 1.5: a shard (run --range), a --failures-only file, an --outputs file, and the merge of
    # two shards (it must equal the single run's page but for the file name).
    for name, extra in (("shard_a", ["--range", "0:1700"]), ("shard_b", ["--range", "1700:3000"]),
                        ("failures_only", ["--failures-only"]),
                        ("outputs", ["--outputs", "hydrogen_margin_kg,limit_state"])):
        run([exe, "run", baseline, "--samples", "3000"] + extra + ["--out", out(name)])
    run([exe, "merge", out("merged"), out("shard_a"), out("shard_b")])
    files += [("shard_a", out("shard_a"), 20), ("failures_only", out("failures_only"), 1),
              ("outputs", out("outputs"), 8), ("merged", out("merged"), 20)]
    run([exe, "analyze-run", out("reliability"), "--out", out("analysis")])
    files.append(("analysis", out("analysis"), 2))
    run([exe, "inputs", out("reliability"), "--range", "0:500", "--out", out("inputs")])
    files.append(("inputs", out("inputs"), 4))

    for name, path, minimum in files:
        folder = os.path.join(tmp, name + "_report")
        r = run([exe, "report", path])  # the default folder: next to the file
        if f"wrote {folder}/index.html and {folder}/summary.md" not in r.stdout:
            fail(f"report {path}: stdout {r.stdout!r}")
        root, md = check_page(folder, minimum, chromium, profile)
        with h5py.File(path, "r") as f:
            is_run = "study_kind" in f.attrs and "format" not in f.attrs and f.attrs.get("command", "run") == "run" \
                and f.attrs["study_kind"] != "sensitivity"
            failures_only = int(f.attrs.get("failures_only", 0)) == 1
        if is_run and not failures_only:
            check_run_histograms(path, root, md)
        if failures_only and "failed samples (run --failures-only)" not in md:
            fail(f"{path}: the page does not say it holds the failed rows only")
        if name == "shard_a" and "samples 0 to 1699 of the study's" not in md:
            fail(f"{path}: the page does not say which samples the shard holds")
        if name == "outputs" and "not stored (run --outputs)" not in md:
            fail(f"{path}: the page does not name the outputs summarised but not stored")
        print("ok", name, len(root.findall(f".//{SVG}svg")), "svgs")

    # The report folder: refused without --force, replaced with it, never a folder of other files.
    folder = os.path.join(tmp, "reliability_report")
    r = run([exe, "report", out("reliability")], ok=(2,))
    if "exists; use --force" not in r.stderr or folder not in r.stderr:
        fail(f"an existing report folder: {r.stderr!r}")
    before = os.stat(os.path.join(folder, "index.html")).st_ino
    run([exe, "report", out("reliability"), "--force"])
    if os.stat(os.path.join(folder, "index.html")).st_ino == before:
        fail("--force did not replace the report")
    check_page(folder, 20, chromium, profile)
    other = os.path.join(tmp, "other")
    os.makedirs(other)
    open(os.path.join(other, "notes.txt"), "w").write("mine\n")
    r = run([exe, "report", out("reliability"), "--out", other, "--force"], ok=(2,))
    if "not replaced" not in r.stderr and "holds other files" not in r.stderr:
        fail(f"a folder of other files: {r.stderr!r}")
    if os.listdir(other) != ["notes.txt"]:
        fail(f"{other} was touched: {os.listdir(other)}")
    mine = os.path.join(tmp, "chosen")
    r = run([exe, "report", out("optimize"), "--out", mine])
    check_page(mine, 4, chromium, profile)

    # The refusals: exit 2, the message naming the file and what is wrong.
    def refused(path, words, what):
        r = run([exe, "report", path], ok=(2,))
        for w in [path] + words:
            if w not in r.stderr:
                fail(f"{what}: {w!r} not in {r.stderr!r}")
        if os.path.exists(path + "_report") or os.path.exists(path.removesuffix(".h5") + "_report"):
            fail(f"{what}: a report folder was written")
        print("ok refused:", what)

    data = open(out("reliability"), "rb").read()
    truncated = os.path.join(tmp, "truncated.h5")
    open(truncated, "wb").write(data[: len(data) // 3])
    refused(truncated, ["truncated or damaged"], "a truncated file")
    foreign = os.path.join(tmp, "foreign.h5")
    with h5py.File(foreign, "w") as f:
        f["x"] = np.arange(10.0)
        f.attrs["creator"] = "someone else"
    refused(foreign, ["not one of h2vtol"], "a foreign HDF5 file")
    text = os.path.join(tmp, "text.h5")
    open(text, "w").write("not HDF5\n")
    refused(text, ["not an HDF5 file"], "a text file")
    partial = os.path.join(tmp, "copy.h5.partial")
    shutil.copy(out("reliability"), partial)
    refused(partial, [".partial", "unfinished"], "a .partial file")
    incomplete = os.path.join(tmp, "incomplete.h5")
    shutil.copy(out("reliability"), incomplete)
    with h5py.File(incomplete, "r+") as f:
        f.attrs["complete"] = np.uint64(0)
    refused(incomplete, ["unfinished run", "complete = 0"], "complete = 0")
    future = os.path.join(tmp, "future.h5")
    shutil.copy(out("optimize"), future)
    with h5py.File(future, "r+") as f:
        f.attrs["format_version"] = "9.9"
    refused(future, ['format_version "9.9"', "reads version"], "an unknown format_version")
    refused(os.path.join(tmp, "missing.h5"), ["no such file"], "a missing file")
    # The merged shards' page is the single run's: the same Markdown but for the file's name and
    # its created_utc (the merge's own).
    def body(name):
        text = open(os.path.join(tmp, name + "_report", "summary.md"), encoding="utf-8").read().replace(
            out(name), "FILE").replace(name + ".h5", "FILE")
        return "\n".join(line for line in text.split("\n") if not line.startswith("| created |"))
    if body("merged") != body("reliability"):
        fail("the merged shards' summary.md differs from the single run's")
    print("ok", len(files), "reports rendered")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3])
