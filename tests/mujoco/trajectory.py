"""MuJoCo's motion of a model from a state, for tests/mujoco_cli.rs.

Usage: trajectory.py MODEL.xml RUN.json. RUN.json is {"coordinates": [names], "q": [...],
"qd": [...], "step": h, "times": [...]}: each coordinate is the hinge or slide joint of the same
name, as in forward.py. MuJoCo integrates with its fourth-order Runge-Kutta method (mjINT_RK4)
at the fixed step h from t = 0; every time must be a whole number of steps. With "law" (as
contact.py's LAW.json), the floor contact's force acts: it depends on the state, which MuJoCo's
RK4 would hold at the step's start, so the classical RK4 is taken here instead, each stage's
derivative MuJoCo's qacc (mj_forward) with the force that contact.py's floor_contact evaluates at
that stage's state, and each interval between two times split into the fewest equal steps no
longer than h (as `occupant simulate --method rk4` does). Prints JSON: MuJoCo's version and q at
each time, in the run's coordinate order; with "law" also the normal force N and the slip's
magnitude |v_t| there.
"""

import json
import math
import sys

import mujoco
import numpy as np

from contact import floor_contact
from state import set_state


def mujoco_rk4(model, data, run, qpos):
    """MuJoCo's own RK4 at the fixed step."""
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.timestep = run["step"]
    steps = 0
    positions = []
    for t in run["times"]:
        target = round(t / run["step"])
        if abs(target * run["step"] - t) > 1e-9 * max(1.0, t):
            raise SystemExit(f"time {t} is not a whole number of steps {run['step']}")
        while steps < target:
            mujoco.mj_step(model, data)
            steps += 1
        positions.append(data.qpos[qpos].tolist())
    return {"q": positions}


def contact_rk4(model, data, run, qpos):
    """The classical RK4 over mj_forward with the floor contact's force of each stage."""
    law = run["law"]

    def derivative(x):
        data.qpos[:] = x[: model.nq]
        data.qvel[:] = x[model.nq :]
        mujoco.mj_forward(model, data)
        normal, slip = floor_contact(model, data, law)
        mujoco.mj_forward(model, data)
        return np.concatenate([data.qvel, data.qacc]), normal, slip

    x = np.concatenate([data.qpos, data.qvel])
    positions, normals, slips = [], [], []
    previous = run["times"][0]
    if previous != 0.0:
        raise SystemExit("the times must start at 0")
    for t in run["times"]:
        span = t - previous
        # The tolerance keeps an interval that is a whole number of steps from gaining one.
        count = max(1, math.ceil(span / run["step"] * (1.0 - 1e-9))) if span > 0 else 0
        h = span / max(count, 1)
        for _ in range(count):
            k1, _, _ = derivative(x)
            k2, _, _ = derivative(x + 0.5 * h * k1)
            k3, _, _ = derivative(x + 0.5 * h * k2)
            k4, _, _ = derivative(x + h * k3)
            x = x + h / 6.0 * k1 + h / 3.0 * k2 + h / 3.0 * k3 + h / 6.0 * k4
        previous = t
        _, normal, slip = derivative(x)
        positions.append(x[qpos].tolist())
        normals.append(normal)
        slips.append(float(np.sqrt(slip @ slip)))
    return {"q": positions, "normal": normals, "slip": slips}


def main():
    model = mujoco.MjModel.from_xml_path(sys.argv[1])
    with open(sys.argv[2]) as f:
        run = json.load(f)
    data = mujoco.MjData(model)
    qpos, _ = set_state(model, data, run["coordinates"], run["q"], run["qd"])
    integrate = contact_rk4 if "law" in run else mujoco_rk4
    result = integrate(model, data, run, qpos)
    print(json.dumps({"mujoco": mujoco.__version__, **result}))


if __name__ == "__main__":
    main()
