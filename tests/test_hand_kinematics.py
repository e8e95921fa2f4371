import numpy as np
import pybullet as p
import pytest

from graspkit.hand.kinematics import fingertips_mm, fk, hand_kinematics
from graspkit.hand.model import FINGERS, JOINT_NAMES, LOWER_RAD, UPPER_RAD, dip_angle
from graspkit.hand.urdf import FINGER_BASE_MM, URDF_PATH


@pytest.fixture(scope="module")
def bullet():
    cid = p.connect(p.DIRECT)
    body = p.loadURDF(str(URDF_PATH), useFixedBase=True, physicsClientId=cid)
    info = [p.getJointInfo(body, i, physicsClientId=cid) for i in range(p.getNumJoints(body, physicsClientId=cid))]
    yield cid, body, {i[1].decode(): i[0] for i in info}, {i[12].decode(): i[0] for i in info}
    p.disconnect(cid)


def test_fk_matches_pybullet(bullet):
    cid, body, joints, links = bullet
    hk = hand_kinematics()
    rng = np.random.default_rng(3)
    for q in rng.uniform(LOWER_RAD, UPPER_RAD, size=(8, 10)):
        for j, name in enumerate(JOINT_NAMES):
            p.resetJointState(body, joints[name], q[j], physicsClientId=cid)
        for f in ("little", "ring", "middle", "index"):
            p.resetJointState(body, joints[f"{f}_dip"], float(dip_angle(q[JOINT_NAMES.index(f"{f}_pip")])),
                              physicsClientId=cid)
        pose = hk.fk(q)
        for c in range(len(FINGERS)):
            for k, link in enumerate(hk.link_names[c]):
                st = p.getLinkState(body, links[link], computeForwardKinematics=True, physicsClientId=cid)
                assert np.allclose(np.array(st[4]) * 1000.0, pose.points_mm[c, k], atol=1e-3), (link, q)
                r = np.array(p.getMatrixFromQuaternion(st[5])).reshape(3, 3)
                assert np.allclose(r, pose.rotations[c, k], atol=1e-6)


def test_fingertips_at_the_facts_heights():
    # the URDF zero (outside the limits): the facts' tips at 223 / 233 / 243 / 238 mm, except that
    # the coupled DIP sits at 0.16 rad there
    tips = fingertips_mm(np.zeros(10))
    for c, f in enumerate(FINGERS[1:], start=1):
        x, z = FINGER_BASE_MM[f]
        assert tips[c] == pytest.approx([x, 20 * np.sin(0.16), z + 75.0 + 20 * np.cos(0.16)])
    # and the numbers themselves, from the reference facts (ar10_facts.md), not our constants:
    # finger centre-lines x and straight-finger tip heights z [mm]
    facts = {"little": (17.0, 223.0), "ring": (-4.0, 233.0), "middle": (-25.5, 243.0), "index": (-46.5, 238.0)}
    for c, f in enumerate(FINGERS[1:], start=1):
        x, z = facts[f]
        assert tips[c][0] == pytest.approx(x) and tips[c][2] == pytest.approx(z - 20 + 20 * np.cos(0.16), abs=0.5)


def test_batched_and_jacobian():
    rng = np.random.default_rng(4)
    q = rng.uniform(LOWER_RAD, UPPER_RAD, size=(4, 2, 10))
    assert fk(q).points_mm.shape == (4, 2, 5, 4, 3)
    assert np.allclose(fk(q).points_mm[1, 1], fk(q[1, 1]).points_mm)
    q0 = q[0, 0]
    pose = fk(q0)
    for chain in range(5):
        jac = pose.jacobian(chain, 3)
        num = np.zeros((3, 10))
        for j in range(10):
            dq = np.zeros(10)
            dq[j] = 1e-6
            num[:, j] = (fk(q0 + dq).tips_mm[chain] - fk(q0 - dq).tips_mm[chain]) / 2e-6
        assert np.allclose(jac, num, atol=1e-4)


def test_pip_drives_the_dip():
    q = (LOWER_RAD + UPPER_RAD) / 2
    bent = q.copy()
    bent[9] += 0.2  # index PIP
    pose0, pose1 = fk(q), fk(bent)
    r0, r1 = pose0.rotations[1, 2], pose1.rotations[1, 2]  # the distal phalanx frame
    # the distal phalanx turns by the PIP change plus the coupled DIP change: 0.2 * 1.49
    angle = np.arccos(np.clip((np.trace(r0.T @ r1) - 1) / 2, -1, 1))
    assert angle == pytest.approx(0.2 * 1.49, abs=1e-9)
