"""MuJoCo's motion of a model from a state, for tests/mujoco_cli.rs.

Usage: trajectory.py MODEL.xml RUN.json. RUN.json is {"coordinates": [names], "q": [...],
"qd": [...], "step": h, "times": [...]}: each coordinate is the hinge or slide joint of the same
name, as in forward.py. MuJoCo integrates with its fourth-order Runge-Kutta method (mjINT_RK4)
at the fixed step h from t = 0; every time must be a whole number of steps. Prints JSON:
MuJoCo's version and q at each time, in the run's coordinate order.
"""

import json
import sys

import mujoco
from state import set_state


def main():
    model = mujoco.MjModel.from_xml_path(sys.argv[1])
    with open(sys.argv[2]) as f:
        run = json.load(f)
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.timestep = run["step"]
    data = mujoco.MjData(model)
    qpos, _ = set_state(model, data, run["coordinates"], run["q"], run["qd"])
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
    print(json.dumps({"mujoco": mujoco.__version__, "q": positions}))


if __name__ == "__main__":
    main()
