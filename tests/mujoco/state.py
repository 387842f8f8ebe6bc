"""What forward.py and trajectory.py share: a state given by coordinate names set into MuJoCo."""

import mujoco


def set_state(model, data, coordinates, q, qd):
    """Sets qpos and qvel of the hinge or slide joints named `coordinates` (their addresses
    looked up by name, so the map is explicit) to q and qd, then runs mj_forward. Returns the
    joints' qpos and dof addresses, in the coordinates' order."""
    joints = [model.joint(name) for name in coordinates]
    qpos = [int(j.qposadr[0]) for j in joints]
    dof = [int(j.dofadr[0]) for j in joints]
    if sorted(dof) != list(range(model.nv)) or model.nq != model.nv:
        raise SystemExit("the coordinates must be the model's joints, each once")
    data.qpos[qpos] = q
    data.qvel[dof] = qd
    mujoco.mj_forward(model, data)
    return qpos, dof
