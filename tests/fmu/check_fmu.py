#!/usr/bin/env python3
"""Runs an FMU of a generated model in FMPy and measures it against the project's own results.

Usage: check_fmu.py FMU CASES_JSON

CASES_JSON (written by tests/fmu_cli.rs) holds the cases to simulate, each with the inputs as
a table held from one sample to the next and the runtime's reference trajectory, and one point of the state space with a seed for the directional and the adjoint
derivative and the values the runtime's Jacobians give for them. This script only measures:
it prints one JSON object of differences on stdout, and the Rust test decides what passes.
It exits non-zero only when FMPy cannot load or run the FMU.
"""

import json
import sys
import time
import zipfile

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model
from fmpy.sundials import CVodeSolver
from fmpy.validation import validate_fmu


def instantiate(fmu, model_description, name):
    """An FMU3Model in Continuous-Time Mode with its start values."""
    instance = FMU3Model(
        guid=model_description.guid,
        unzipDirectory=extract(fmu),
        modelIdentifier=model_description.modelExchange.modelIdentifier,
        instanceName=name,
    )
    instance.instantiate()
    instance.enterInitializationMode()
    instance.exitInitializationMode()
    instance.updateDiscreteStates()
    instance.enterContinuousTimeMode()
    return instance


def compare(result, reference):
    """The largest difference of each variable from the reference, and its largest magnitude."""
    times = np.asarray(reference["time"])
    if len(result["time"]) != len(times) or np.max(np.abs(result["time"] - times)) > 1e-9:
        raise SystemExit(
            f"{len(result['time'])} samples at other times than the reference's {len(times)}"
        )
    variables = {}
    for name, expected in reference["variables"].items():
        expected = np.asarray(expected)
        variables[name] = {
            "max_abs_error": float(np.max(np.abs(result[name] - expected))),
            "max_abs_value": float(np.max(np.abs(expected))),
        }
    return variables


def simulate_held(fmu, model_description, case, relative_tolerance):
    """FMPy's CVode on the FMU with the inputs held between the table's samples exactly: at each
    sample the inputs are set and CVode restarts (simulate_fmu applies inputs only between its
    solver calls, in which CVode steps past the next output point, so a changing input acts
    late by up to a step)."""
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    instance = instantiate(fmu, model_description, "held")
    table = case["inputs"]
    times = np.asarray(table["time"])
    inputs = [name for name in table if name != "time"]
    names = list(case["reference"]["variables"])
    solver = CVodeSolver(
        nx=model_description.numberOfContinuousStates,
        nz=0,
        get_x=instance.getContinuousStates,
        set_x=instance.setContinuousStates,
        get_dx=instance.getContinuousStateDerivatives,
        get_z=instance.getEventIndicators,
        get_nominals=instance.getNominalsOfContinuousStates,
        set_time=instance.setTime,
        input=None,
        startTime=times[0],
        maxStep=(times[-1] - times[0]) / 50.0,
        relativeTolerance=relative_tolerance,
    )
    result = {"time": times, **{name: np.zeros(len(times)) for name in names}}
    for k, t in enumerate(times):
        instance.setFloat64([vr[name] for name in inputs], [table[name][k] for name in inputs])
        for name, value in zip(names, instance.getFloat64([vr[name] for name in names])):
            result[name][k] = value
        if k + 1 < len(times):
            solver.reset(t)
            _, _, reached = solver.step(t, times[k + 1])
            instance.setTime(reached)
    instance.terminate()
    instance.freeInstance()
    return result


def simulate(fmu, model_description, case, relative_tolerance, cosimulation_tolerance):
    """One case in FMPy against its reference: by simulate_fmu through the FMU's Model Exchange
    interface (CVode) and its Co-Simulation interface, and for a case with inputs also by
    simulate_held."""
    signals = None
    if case["inputs"] is not None:
        table = case["inputs"]
        columns = ["time"] + [name for name in table if name != "time"]
        signals = np.array(
            list(zip(*(table[name] for name in columns))),
            dtype=[(name, np.float64) for name in columns],
        )
    start = time.perf_counter()
    result = simulate_fmu(
        fmu,
        fmi_type="ModelExchange",
        stop_time=case["stop_time"],
        output_interval=case["output_interval"],
        relative_tolerance=relative_tolerance,
        input=signals,
        output=list(case["reference"]["variables"]),
        validate=True,
    )
    report = {
        "seconds": time.perf_counter() - start,
        "samples": len(result),
        "model_exchange": compare(result, case["reference"]),
    }
    # Co-Simulation: the FMU's own Rosenbrock method over each 1 ms communication step, with
    # the inputs held over the step, as FMPy sets them at each communication point.
    start = time.perf_counter()
    cosimulated = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=case["stop_time"],
        output_interval=case["output_interval"],
        relative_tolerance=cosimulation_tolerance,
        input=signals,
        output=list(case["reference"]["variables"]),
        validate=True,
    )
    report["cosimulation_seconds"] = time.perf_counter() - start
    report["cosimulation"] = compare(cosimulated, case["reference"])
    if signals is not None:
        start = time.perf_counter()
        held = simulate_held(fmu, model_description, case, relative_tolerance)
        report["held_seconds"] = time.perf_counter() - start
        report["held"] = compare(held, case["reference"])
    return report


def derivatives(fmu, model_description, point):
    """The directional and adjoint derivatives at the point, and central differences of the
    unknowns along the seed as a second opinion."""
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    instance = instantiate(fmu, model_description, "jacobian")

    knowns = [vr[name] for name in point["knowns"]]
    unknowns = [vr[name] for name in point["unknowns"]]
    at = np.asarray(point["values"])
    seed = np.asarray(point["seed"])
    instance.setFloat64(knowns, list(at))
    directional = np.asarray(instance.getDirectionalDerivative(unknowns, knowns, list(seed)))
    adjoint = np.asarray(
        instance.getAdjointDerivative(
            unknowns, knowns, point["adjoint_seed"], nSensitivity=len(knowns)
        )
    )

    def unknowns_at(shift):
        instance.setFloat64(knowns, list(at + shift * seed))
        return np.asarray(instance.getFloat64(unknowns))

    h = point["difference_step"]
    difference = (unknowns_at(h) - unknowns_at(-h)) / (2.0 * h)
    instance.terminate()
    instance.freeInstance()

    def difference_of(measured, expected):
        expected = np.asarray(expected)
        return {
            "max_abs_error": float(np.max(np.abs(measured - expected))),
            "max_abs_value": float(np.max(np.abs(expected))),
        }

    return {
        "directional": difference_of(directional, point["expected_directional"]),
        "adjoint": difference_of(adjoint, point["expected_adjoint"]),
        "central_difference": difference_of(directional, difference),
    }


def main():
    fmu, cases_path = sys.argv[1], sys.argv[2]
    with open(cases_path) as f:
        cases = json.load(f)
    with zipfile.ZipFile(fmu) as archive:
        # The name of the first entry whose CRC or header is wrong, or None.
        archive_problem = archive.testzip()
        entries = archive.namelist()
    problems = validate_fmu(fmu)
    model_description = read_model_description(fmu, validate=True)
    report = {
        "archive_problem": archive_problem,
        "archive_entries": entries,
        "validation_problems": problems,
        "descriptions": {
            v.name: v.description
            for v in model_description.modelVariables
            if v.causality in ("input", "output")
        },
        "cases": {
            case["name"]: simulate(
                fmu,
                model_description,
                case,
                cases["relative_tolerance"],
                cases["cosimulation_tolerance"],
            )
            for case in cases["cases"]
        },
        "derivatives": derivatives(fmu, model_description, cases["point"]),
    }
    json.dump(report, sys.stdout)


if __name__ == "__main__":
    main()
