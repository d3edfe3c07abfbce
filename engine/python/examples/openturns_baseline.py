"""OpenTURNS drives h2vtol: P(limit_state < 0) of the baseline study by Monte Carlo (README "Python").

The wind, the fuel-cell efficiency and the payload are uncertain, with the distributions
studies/baseline.toml gives them; the study's other sampled fields are held at fixed values.
One OpenTURNS function evaluates whole samples at once (func_sample -> h2vtol.evaluate).

usage: PYTHONPATH=build/engine/python /usr/bin/python3 engine/python/examples/openturns_baseline.py [STUDY]
"""
import sys

import numpy as np
import openturns as ot

import h2vtol

study = sys.argv[1] if len(sys.argv) > 1 else "studies/baseline.toml"
model = h2vtol.Model(study)  # loaded and sized once; model.fields: the input columns

uncertain = {  # field: its distribution in OpenTURNS terms (as in studies/baseline.toml)
    "wind.speed_m_s": ot.WeibullMin(4.0, 2.0),                        # scale 4, shape 2
    "fuel_cell.efficiency": ot.TruncatedNormal(0.55, 0.02, 0.48, 0.60),
    "payload.mass_kg": ot.Triangular(1.8, 2.0, 2.4),
}
fixed = {"airframe.mass_kg": 5.15, "rotor.figure_of_merit": 0.74, "rotor.motor_efficiency": 0.85,
         "storage.gravimetric_density": 0.04, "wing.zero_lift_drag_coefficient": 0.025}
columns = [model.fields.index(f) for f in uncertain]
base = np.array([fixed.get(f, np.nan) for f in model.fields])


def limit_state(sample):  # an OpenTURNS Sample (n x 3) -> limit states (n x 1)
    x = np.tile(base, (len(sample), 1))
    x[:, columns] = np.asarray(sample)
    return model.evaluate(x, threads=2)["limit_state"].reshape(-1, 1)


g = ot.PythonFunction(len(uncertain), 1, func_sample=limit_state)
inputs = ot.RandomVector(ot.ComposedDistribution(list(uncertain.values())))
event = ot.ThresholdEvent(ot.CompositeRandomVector(g, inputs), ot.Less(), 0.0)

ot.RandomGenerator.SetSeed(1)
algo = ot.ProbabilitySimulationAlgorithm(event, ot.MonteCarloExperiment())
algo.setBlockSize(10000)              # one h2vtol.evaluate call per 10 000 points
algo.setMaximumOuterSampling(40)      # at most 400 000 flights
algo.setMaximumCoefficientOfVariation(0.05)
algo.run()
result = algo.getResult()
p = result.getProbabilityEstimate()
half = result.getConfidenceLength(0.95) / 2
print(f"P(limit_state < 0) = {p:.4g} +- {half:.2g} (95 %), "
      f"{result.getOuterSampling() * result.getBlockSize()} flights, "
      f"coefficient of variation {result.getCoefficientOfVariation():.3f}")
