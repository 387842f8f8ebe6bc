#!/usr/bin/env python3
"""Validates FMUs with FMPy and reads each one's state derivatives at its start values.

Usage: validate_fmus.py FMU...

Prints one JSON object: for each FMU its path, FMPy's validation problems (validate_fmu and
read_model_description(validate=True)), and the continuous state derivatives in Continuous-Time
Mode at the start values, for tests/fmu_cli.rs to compare with the runtime.
"""

import json
import sys

from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Model
from fmpy.validation import validate_fmu


def derivatives(fmu, model_description):
    instance = FMU3Model(
        guid=model_description.guid,
        unzipDirectory=extract(fmu),
        modelIdentifier=model_description.modelExchange.modelIdentifier,
        instanceName="start",
    )
    instance.instantiate()
    instance.enterInitializationMode()
    instance.exitInitializationMode()
    instance.updateDiscreteStates()
    instance.enterContinuousTimeMode()
    names = [d.variable.name for d in model_description.derivatives]
    vrs = [d.variable.valueReference for d in model_description.derivatives]
    values = instance.getFloat64(vrs)
    instance.terminate()
    instance.freeInstance()
    return dict(zip(names, values))


def main():
    report = {}
    for fmu in sys.argv[1:]:
        problems = validate_fmu(fmu)
        model_description = read_model_description(fmu, validate=True)
        report[fmu] = {
            "problems": problems,
            "derivatives": derivatives(fmu, model_description),
        }
    json.dump(report, sys.stdout)


if __name__ == "__main__":
    main()
