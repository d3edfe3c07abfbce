"""README's OpenTURNS example (engine/python/examples/openturns_baseline.py) runs and its estimate
holds (issue 15, item 4).

usage: PYTHONPATH=<module folder> /usr/bin/python3 check_openturns_example.py EXAMPLE.py STUDY

1. the example runs as printed (its own argv: the study);
2. its OpenTURNS function is h2vtol.evaluate's limit state at the same points;
3. its Monte Carlo estimate reached the coefficient of variation it asks for (0.05), and agrees
   with an independent estimate: h2vtol.evaluate directly on 200 000 points OpenTURNS draws from
   the same distributions with another seed, within 4 standard deviations of the difference
   (each estimate's variance p (1 - p) / N: a false alarm about once in 16 000 runs).
"""
import math
import runpy
import sys
import time

import numpy as np
import openturns as ot

import h2vtol

example, study = sys.argv[1:3]
sys.argv = [example, study]
start = time.perf_counter()
g = runpy.run_path(example, run_name="__main__")
seconds = time.perf_counter() - start
result, p = g["result"], g["p"]
n1 = result.getOuterSampling() * result.getBlockSize()
assert 0 < p < 0.5 and result.getCoefficientOfVariation() <= 0.05, (p, result.getCoefficientOfVariation())

# 2. The wrapped function is the module's limit state.
distribution = ot.ComposedDistribution(list(g["uncertain"].values()))
ot.RandomGenerator.SetSeed(7)
few = distribution.getSample(5)
x = np.tile(g["base"], (5, 1))
x[:, g["columns"]] = np.asarray(few)
direct = h2vtol.evaluate(study, x)["limit_state"]
assert np.array_equal(np.asarray(g["g"](few)).ravel(), direct), (np.asarray(g["g"](few)).ravel(), direct)

# 3. An independent estimate.
n2 = 200000
sample = np.asarray(distribution.getSample(n2))
x = np.tile(g["base"], (n2, 1))
x[:, g["columns"]] = sample
p2 = float(np.mean(h2vtol.evaluate(study, x)["limit_state"] < 0))
sigma = math.sqrt(p * (1 - p) / n1 + p2 * (1 - p2) / n2)
assert abs(p - p2) < 4 * sigma, (p, p2, sigma)
print(f"OpenTURNS example: P = {p:.4g} in {seconds:.2f} s ({n1} flights); direct evaluate of "
      f"{n2} points: {p2:.4g} (difference {abs(p - p2) / sigma:.2f} sigma)")
