"""MuJoCo's accelerations with an ellipsoid's floor contact applied as an external force, for
tests/mujoco_cli.rs.

Usage: contact.py MODEL.xml STATES.json LAW.json. STATES.json as forward.py's; LAW.json gives
the body, its semi-axes [a, b, c] (m, along the body's axes), the floor's stiffness k (N/m), the
friction coefficient mu and its regularization velocity eps (m/s). The floor is z = 0, its free
side +z. At each state the law is evaluated here from MuJoCo's kinematics (floor_contact, which
trajectory.py's integration shares): the support point p = c - R D^2 m / h with m = R^T n,
h = sqrt(m . D^2 m), the depth d = h - c_z, the normal force N = k d (d > 0), and at p the
friction F_t = -mu N v_t / sqrt(v_t . v_t + eps^2) against the material point's velocity in the
floor's plane (mj_objectVelocity); N n + F_t is applied at p (mj_applyFT) and mj_forward solves
for qacc. Prints JSON: MuJoCo's version and per state the accelerations qdd (in the state's
coordinate order) and N.
"""

import json
import sys

import mujoco
import numpy as np

from state import set_state


def cross(a, b):
    """a x b: np.cross costs tens of microseconds on 3-vectors, which trajectory.py's tens of
    thousands of evaluations would feel."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def floor_contact(model, data, law):
    """The contact's force at data's state, whose kinematics and velocities mj_forward has
    computed: sets data.qfrc_applied to its generalized force (nothing else applied) and returns
    the normal force N and the slip v_t. A following mj_forward gives qacc with it."""
    body = model.body(law["body"]).id
    squares = np.array(law["semi_axes"]) ** 2
    n = np.array([0.0, 0.0, 1.0])
    rotation = data.xmat[body].reshape(3, 3)
    centre = data.xpos[body].copy()
    m = rotation.T @ n
    reach = np.sqrt(m @ (squares * m))
    support = centre - rotation @ (squares * m) / reach
    depth = reach - centre[2]
    normal = law["k"] * depth if depth > 0 else 0.0
    velocity = np.zeros(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, body, velocity, 0)
    omega, linear = velocity[:3], velocity[3:]
    v = linear + cross(omega, support - centre)
    slip = v - (n @ v) * n
    friction = -law["mu"] * normal * slip / np.sqrt(slip @ slip + law["eps"] ** 2)
    data.qfrc_applied[:] = 0.0
    mujoco.mj_applyFT(
        model, data, normal * n + friction, np.zeros(3), support, body, data.qfrc_applied
    )
    return normal, slip


def main():
    model = mujoco.MjModel.from_xml_path(sys.argv[1])
    with open(sys.argv[2]) as f:
        states = json.load(f)
    with open(sys.argv[3]) as f:
        law = json.load(f)
    data = mujoco.MjData(model)
    results = []
    for state in states:
        _, dof = set_state(model, data, state["coordinates"], state["q"], state["qd"])
        normal, _ = floor_contact(model, data, law)
        mujoco.mj_forward(model, data)
        results.append({"qdd": data.qacc[dof].tolist(), "normal": normal})
    print(json.dumps({"mujoco": mujoco.__version__, "states": results}))


if __name__ == "__main__":
    main()
