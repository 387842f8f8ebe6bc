"""MuJoCo's forward dynamics of a model at given states, for tests/mujoco_cli.rs.

Usage: forward.py MODEL.xml STATES.json SITE. STATES.json is a list of {"coordinates": [names],
"q": [...], "qd": [...]}: each coordinate is the hinge or slide joint of the same name (its qpos and qvel
address looked up by name, so the map is explicit). Prints JSON: MuJoCo's version and, per
state, the joint-space mass matrix M (mj_fullM, rows and columns in the state's coordinate
order), the accelerations qdd (qacc, no controls, no passive forces) and the site's world
position.
"""

import json
import sys

import mujoco
import numpy as np
from state import set_state


def main():
    model = mujoco.MjModel.from_xml_path(sys.argv[1])
    with open(sys.argv[2]) as f:
        states = json.load(f)
    site = sys.argv[3]
    data = mujoco.MjData(model)
    results = []
    for state in states:
        _, dof = set_state(model, data, state["coordinates"], state["q"], state["qd"])
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        results.append(
            {
                "M": full[np.ix_(dof, dof)].tolist(),
                "qdd": data.qacc[dof].tolist(),
                "site": data.site(site).xpos.tolist(),
            }
        )
    print(json.dumps({"mujoco": mujoco.__version__, "states": results}))


if __name__ == "__main__":
    main()
