"""The peer figure beside `quadsim bench`'s "bare rapier step, force left untouched": MuJoCo's
own C loop (``mujoco.rollout``) stepping the paper's vehicle as a free rigid body (2 kg,
J = diag(0.16, 0.16, 0.32) kg m², a cylinder that collides with nothing) at 1 ms, no gravity
(the bare step holds its body up with a constant force: neither moves). A benchmark, not a
test; needs ``pip install mujoco``.

    python benches/mujoco_peer.py
"""

import time

import mujoco
import numpy as np
from mujoco import rollout

XML = """<mujoco><option timestep="0.001" gravity="0 0 0"/>
<worldbody><body name="quad" pos="0 0 1"><freejoint/>
<inertial pos="0 0 0" mass="2" diaginertia="0.16 0.16 0.32"/>
<geom type="cylinder" size="0.25 0.05" contype="0" conaffinity="0" mass="0"/>
</body></worldbody></mujoco>"""

STEPS = 20_000
REPEAT = 15


def main():
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.zeros((1, mujoco.mj_stateSize(model, spec)))
    mujoco.mj_getState(model, data, state0[0], spec)
    best = float("inf")
    for _ in range(REPEAT):
        start = time.perf_counter()
        rollout.rollout(model, data, state0, nstep=STEPS)
        best = min(best, (time.perf_counter() - start) / STEPS * 1e6)
    print(f"mujoco {mujoco.__version__}, rollout of a free body at 1 ms: {best:.3f} us/step "
          f"(fastest of {REPEAT} x {STEPS} steps)")


if __name__ == "__main__":
    main()
