"""MuJoCo's cost per call of forward dynamics and of its finite-difference state Jacobian on a
model, for benches/spatial.rs, which times the generated code on the same model in the same run.

Usage: mujoco_timing.py MODEL.xml CALLS. Prints JSON: MuJoCo's version, nq, and the median over
7 batches of CALLS calls of the seconds per call of mj_forward (positions, velocities and
accelerations: what forward_dynamics computes and more) and of mjd_transitionFD (forward
differences of one mj_step in qpos, qvel and ctrl: 2 nv + nu + 1 steps). Each call is made from
Python, so the times include the binding's call overhead, which `overhead` measures as a call of
mj_kinematics on a model without bodies.
"""

import json
import statistics
import sys
import time

import mujoco
import numpy as np


def per_call(function, calls):
    times = []
    for _ in range(7):
        start = time.perf_counter()
        for _ in range(calls):
            function()
        times.append((time.perf_counter() - start) / calls)
    return statistics.median(times)


def main():
    model = mujoco.MjModel.from_xml_path(sys.argv[1])
    calls = int(sys.argv[2])
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    data.qpos[:] = rng.uniform(-0.5, 0.5, model.nq)
    data.qvel[:] = rng.uniform(-1.0, 1.0, model.nv)
    mujoco.mj_forward(model, data)
    forward = per_call(lambda: mujoco.mj_forward(model, data), calls)
    n = 2 * model.nv + model.na
    a = np.zeros((n, n))
    b = np.zeros((n, model.nu))
    jacobian = per_call(
        lambda: mujoco.mjd_transitionFD(model, data, 1e-6, False, a, b, None, None),
        max(1, calls // 10),
    )
    empty = mujoco.MjModel.from_xml_string("<mujoco/>")
    empty_data = mujoco.MjData(empty)
    overhead = per_call(lambda: mujoco.mj_kinematics(empty, empty_data), calls)
    print(
        json.dumps(
            {
                "mujoco": mujoco.__version__,
                "nq": model.nq,
                "forward": forward,
                "jacobian": jacobian,
                "overhead": overhead,
            }
        )
    )


if __name__ == "__main__":
    main()
