"""The pybullet world of a trial: fixed engine settings, objects resting on the table with
their KB mass and friction, clients closed after use."""

import numpy as np
import pybullet as p
import pytest

from graspkit.sim.objects import make_object
from graspkit.sim.scene import PhysicsParams, Scene


@pytest.mark.parametrize("feats", [
    {"a_cm": 10, "b_cm": 6, "c_cm": 2, "mass_g": 120, "material": "wood"},
    {"a_cm": 20, "b_cm": 7, "c_cm": 7, "mass_g": 660, "name": "water bottle", "material": "metal"},
    {"a_cm": 6.4, "b_cm": 6.4, "c_cm": 6.4, "mass_g": 56, "shape": "radial", "material": "fabric"},
])
def test_objects_rest_on_the_table(feats):
    obj = make_object(feats)
    with Scene() as scene:
        body = scene.add_object(obj, (0.01, -0.02), (0, 0, 0, 1))
        cid = scene.client
        params = p.getPhysicsEngineParameters(physicsClientId=cid)
        assert params["fixedTimeStep"] == pytest.approx(1 / 240) and params["numSolverIterations"] == 100
        assert p.getDynamicsInfo(body, -1, physicsClientId=cid)[0] == pytest.approx(obj.mass_kg)
        assert p.getDynamicsInfo(body, -1, physicsClientId=cid)[1] == pytest.approx(obj.lateral_friction)
        scene.step(120)
        pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=cid)
        assert pos[2] == pytest.approx(obj.dims_cm[2] / 200, abs=1e-3)  # resting, not sinking or bouncing
        assert np.linalg.norm(scene.object_velocity()[0]) < 1e-3
        assert scene.sim_time_s == pytest.approx(0.5)
    assert scene.client == -1


def test_custom_physics():
    with Scene(PhysicsParams(solver_iterations=20, gravity_m_s2=0.0)) as scene:
        params = p.getPhysicsEngineParameters(physicsClientId=scene.client)
        assert params["numSolverIterations"] == 20 and params["gravityAccelerationZ"] == 0.0


def test_a_failed_set_up_closes_its_client(monkeypatch):
    before = _connections()

    def broken(self):
        raise RuntimeError("no table")

    monkeypatch.setattr(Scene, "_make_table", broken)
    with pytest.raises(RuntimeError, match="no table"):
        Scene()
    assert _connections() == before


def _connections() -> int:
    return sum(p.getConnectionInfo(i)["isConnected"] for i in range(16))
