#!/usr/bin/env python3
"""Runs the design FMU in FMPy as a crash starts and is driven: the settled start and the pulse.

Usage: crash_start.py FMU CASES_JSON

CASES_JSON (written by tests/fmu_cli.rs) holds:

- "settled": parameter values and the crash command's first CSV row (the settled state, its
  belt force u and the pulse w at the crash's start). The FMU is initialized with
  start_settled = true and those parameters, as Co-Simulation and as Model Exchange; then the
  belt force is set to the FMU's own settled one (u_settled) and the pulse to the row's w, and every state,
  state derivative and output is read.
- "at_rest": a run of simulate_fmu (Co-Simulation) from the settled start with the same
  parameters, u = u_settled and w = 0, whose largest speed says whether the settled state is at rest in the FMU too.
- "pulses": crash pulses (the w(t) the crash command drives the occupant with, as its CSV's
  `w` column: linear between the rows) with a fixed belt force, each with the project's own
  run as the reference. The FMU, from its settled start, takes communication steps of each
  size in "steps" with the force and the pulse held over each step at one of three values:
  w at the step's start, at its midpoint, or the pulse's mean over the step.

This script only measures: it prints one JSON object on stdout, and the Rust test decides what
passes. It exits non-zero only when FMPy cannot load or run the FMU.
"""

import json
import sys

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model, FMU3Slave


def open_instance(fmu, model_description, unzipped, interface, name):
    """An instance of the FMU for `interface` ("cs" or "me"), instantiated."""
    if interface == "cs":
        instance = FMU3Slave(
            guid=model_description.guid,
            unzipDirectory=unzipped,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
    else:
        instance = FMU3Model(
            guid=model_description.guid,
            unzipDirectory=unzipped,
            modelIdentifier=model_description.modelExchange.modelIdentifier,
            instanceName=name,
        )
    instance.instantiate()
    return instance


def initialize_settled(instance, vr, inputs, parameters, start_time, tolerance):
    """Sets start_settled = true and the parameters before initialization, initializes, and
    returns the settled belt force (N) and start_settled's default, read before it is set."""
    default = instance.getBoolean([vr["start_settled"]])[0]
    instance.setBoolean([vr["start_settled"]], [True])
    if parameters:
        instance.setFloat64([vr[n] for n in parameters], list(parameters.values()))
    instance.enterInitializationMode(tolerance=tolerance, startTime=start_time)
    instance.exitInitializationMode()
    return instance.getFloat64([vr[inputs["settled_belt"]]])[0], default


def settled_values(fmu, model_description, unzipped, vr, inputs, case, interface):
    """Every state, state derivative and output after initialization with start_settled, the
    belt force at the settled one and the pulse at the row's w."""
    instance = open_instance(fmu, model_description, unzipped, interface, f"settled_{interface}")
    belt, default = initialize_settled(instance, vr, inputs, case["parameters"], 0.0, None)
    instance.setFloat64([vr[inputs["belt"]], vr[inputs["pulse"]]], [belt, case["w"]])
    names = [
        v.name
        for v in model_description.modelVariables
        if v.type == "Float64" and v.causality in ("local", "output")
    ]
    values = instance.getFloat64([vr[n] for n in names])
    instance.terminate()
    instance.freeInstance()
    return {
        "start_settled_default": bool(default),
        "u_settled": belt,
        "variables": dict(zip(names, values)),
    }


def at_rest(fmu, inputs, case, parameters, belt):
    """simulate_fmu (Co-Simulation) from the settled start with `parameters`, the belt force at
    the settled one `belt` (N) and w = 0: the largest speed (m/s or rad/s) over the run."""
    states = case["velocities"]
    signals = np.array(
        [(0.0, belt, 0.0), (case["stop_time"], belt, 0.0)],
        dtype=[("time", np.float64), (inputs["belt"], np.float64), (inputs["pulse"], np.float64)],
    )
    result = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=case["stop_time"],
        output_interval=1e-3,
        relative_tolerance=1e-10,
        start_values={"start_settled": True, **parameters},
        input=signals,
        output=states,
        validate=True,
    )
    return {"max_speed": float(max(np.max(np.abs(result[n])) for n in states))}


def held_pulse(times, w, starts, h, hold):
    """The pulse value held over each step [t, t + h] for t in `starts`: at the step's start,
    at its midpoint, or its mean over the step (exact for the linear interpolation: the
    trapezoidal rule on the rows inside the step and the step's ends)."""
    if hold == "start":
        return np.interp(starts, times, w, left=0.0, right=0.0)
    if hold == "midpoint":
        return np.interp(starts + 0.5 * h, times, w, left=0.0, right=0.0)
    means = []
    for t in starts:
        inside = times[(times > t) & (times < t + h)]
        grid = np.concatenate(([t], inside, [t + h]))
        values = np.interp(grid, times, w, left=0.0, right=0.0)
        means.append(np.trapz(values, grid) / h)
    return np.asarray(means)


def pulse_run(fmu, model_description, unzipped, vr, inputs, case, h, hold, tolerance):
    """The FMU from its settled start over the case's reference times, communication step h
    (s), the belt force fixed and the pulse held as `hold` says: the differences of the states
    and outputs from the reference at the step ends (each on a reference sample)."""
    reference = case["reference"]
    ref_times = np.asarray(reference["time"])
    # Whole steps over the reference's samples; step k ends on sample (k + 1) * stride.
    stride = int(round(h / (ref_times[1] - ref_times[0])))
    t0, steps = ref_times[0], (len(ref_times) - 1) // stride
    starts = t0 + h * np.arange(steps)
    times, w = np.asarray(case["pulse_time"]), np.asarray(case["pulse"])
    held = held_pulse(times, w, starts, h, hold)
    names = list(reference["variables"])
    refs = [vr[n] for n in names]
    instance = open_instance(fmu, model_description, unzipped, "cs", f"{case['name']}_{hold}")
    initialize_settled(instance, vr, inputs, case["parameters"], t0, tolerance)
    rows, values = [], []
    for k, (t, wk) in enumerate(zip(starts, held)):
        instance.setFloat64(
            [vr[inputs["belt"]], vr[inputs["pulse"]]], [case["belt_force"], float(wk)]
        )
        instance.doStep(currentCommunicationPoint=float(t), communicationStepSize=h)
        rows.append((k + 1) * stride)
        values.append(instance.getFloat64(refs))
    instance.terminate()
    instance.freeInstance()
    values = np.asarray(values)
    differences = {}
    for j, name in enumerate(names):
        expected = np.asarray(reference["variables"][name])[rows]
        error = values[:, j] - expected
        differences[name] = {
            "max_abs_error": float(np.max(np.abs(error))),
            "rms_error": float(np.sqrt(np.mean(error**2))),
            "max_abs_value": float(np.max(np.abs(expected))),
        }
    return {"samples": len(rows), "variables": differences}


def main():
    fmu, cases_path = sys.argv[1], sys.argv[2]
    with open(cases_path) as f:
        cases = json.load(f)
    model_description = read_model_description(fmu, validate=True)
    unzipped = extract(fmu)
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    inputs = cases["inputs"]
    settled = {
        interface: settled_values(
            fmu, model_description, unzipped, vr, inputs, cases["settled"], interface
        )
        for interface in ("cs", "me")
    }
    report = {
        "settled": settled,
        "at_rest": at_rest(
            fmu,
            inputs,
            cases["at_rest"],
            cases["settled"]["parameters"],
            settled["cs"]["u_settled"],
        ),
        "pulses": {
            case["name"]: {
                repr(h): {
                    hold: pulse_run(
                        fmu,
                        model_description,
                        unzipped,
                        vr,
                        inputs,
                        case,
                        h,
                        hold,
                        cases["tolerance"],
                    )
                    for hold in ("start", "midpoint", "mean")
                }
                for h in case["steps"]
            }
            for case in cases["pulses"]
        },
    }
    json.dump(report, sys.stdout)


if __name__ == "__main__":
    main()
