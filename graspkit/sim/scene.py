"""A pybullet scene for one grasp trial: a DIRECT client, a table and the object.

Every trial gets its own DIRECT client (no GUI, no shared state between trials) with a fixed
time step, a fixed number of solver iterations and ``deterministicOverlappingPairs``, so that
the same inputs give bit-identical results in any process. The world frame has its origin on
the table top, z up.

Physical parameters (all SI unless the name says otherwise):

- time step 1/240 s, as the paper's lab ran the AR10 (hhelium/MagicHand_Env), and a fixed 100
  solver iterations (the lab used 150). In a development sweep (not re-run by a notebook), success
  over the 120 labelled KB objects that fit the hand (human most-frequent class, seed 0) with
  30 / 50 / 100 / 150 iterations was 0.125 / 0.25 / 0.29 / 0.30, so 100 is converged within one
  trial in a hundred and a third faster than 150. A 1/120 s step (100 iterations) ran notebook
  07's class census 1.4x faster but held 17.1 % of its trials against 21.0 % (development run),
  the lost ones mostly dropped during the lift. The solver is pybullet's default (sequential
  impulse): its MLCP projected Gauss-Seidel (``constraintSolverType``) ran one trial 17.9x real
  time against 12.0x but held 17.9 % of the census's trials against 21.0 % (development runs).
  Letting the solver stop early (``solverResidualThreshold`` 1e-4 instead of pybullet's 1e-7)
  ran one trial 1.2x faster but changed 1.0 % of the class census's outcomes and lowered its
  ceiling from 139 to 136 of 218 objects (development run; the same census re-run unchanged on
  another machine changed 0.2 %, see `graspkit.sim.trial` on determinism);
  gravity 9.81 m/s^2 (the lab used 10);
- table: a static 0.8 x 0.8 x 0.04 m slab, lateral friction 1.0 (Bullet multiplies
  coefficients, so the object-table pair gets the object's coefficient);
- object: a primitive from `graspkit.sim.objects` with its KB mass; pybullet computes a
  uniform-density inertia from the shape and mass, exact for boxes, spheres and disks; a rod
  (its cylinder turned onto the x axis by a collision-frame rotation, which pybullet treats as a
  compound shape) gets its bounding box's: its moment about its own axis is 4/3 of a solid
  cylinder's and the transverse ones up to 11 % larger (the shortest rods); restitution 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from .objects import SimObject

TABLE_HALF_EXTENTS_M = (0.4, 0.4, 0.02)


@dataclass(frozen=True)
class PhysicsParams:
    """Integrator settings shared by every trial (see module docstring)."""

    time_step_s: float = 1.0 / 240.0
    solver_iterations: int = 100
    gravity_m_s2: float = 9.81
    #: the solver stops early once its residual falls below this (None: pybullet's 1e-7)
    solver_residual_threshold: float | None = None


class Scene:
    """One DIRECT pybullet world; use as a context manager so the client is always closed."""

    def __init__(self, physics: PhysicsParams = PhysicsParams()):
        self.physics = physics
        self.client = p.connect(p.DIRECT)
        cid = self.client
        try:  # the caller's `with` is not entered yet: close the client here if set-up fails
            p.resetSimulation(physicsClientId=cid)
            p.setPhysicsEngineParameter(fixedTimeStep=physics.time_step_s, numSolverIterations=physics.solver_iterations,
                                        deterministicOverlappingPairs=1, numSubSteps=0, physicsClientId=cid)
            if physics.solver_residual_threshold is not None:
                p.setPhysicsEngineParameter(solverResidualThreshold=physics.solver_residual_threshold,
                                            physicsClientId=cid)
            p.setGravity(0, 0, -physics.gravity_m_s2, physicsClientId=cid)
            self.table_id = self._make_table()
        except BaseException:
            self.close()
            raise
        self.object_id: int | None = None
        self.sim_time_s = 0.0

    # -- construction -----------------------------------------------------------------------
    def _make_table(self) -> int:
        cid = self.client
        hx, hy, hz = TABLE_HALF_EXTENTS_M
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[hx, hy, hz], physicsClientId=cid)
        body = p.createMultiBody(0.0, col, -1, [0, 0, -hz], physicsClientId=cid)
        p.changeDynamics(body, -1, lateralFriction=1.0, spinningFriction=0.0, rollingFriction=0.0,
                         restitution=0.0, physicsClientId=cid)
        return body

    def add_object(self, obj: SimObject, position_xy_m: tuple[float, float], orientation_xyzw: tuple[float, ...]) -> int:
        """Create the object's primitive resting on the table (its lowest point 0.2 mm above it)."""
        cid = self.client
        hx, hy, hz = obj.half_extents_m
        if obj.kind == "box":
            col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[hx, hy, hz], physicsClientId=cid)
        elif obj.kind == "sphere":
            col = p.createCollisionShape(p.GEOM_SPHERE, radius=hx, physicsClientId=cid)
        elif obj.axis == "c":
            col = p.createCollisionShape(p.GEOM_CYLINDER, radius=hx, height=2 * hz, physicsClientId=cid)
        else:  # rod along the object-frame x axis: pybullet cylinders are along local z
            col = p.createCollisionShape(p.GEOM_CYLINDER, radius=hy, height=2 * hx,
                                         collisionFrameOrientation=p.getQuaternionFromEuler([0, np.pi / 2, 0]),
                                         physicsClientId=cid)
        body = p.createMultiBody(obj.mass_kg, col, -1, [0, 0, 1.0], list(orientation_xyzw), physicsClientId=cid)
        bottom = self.bottom_extent_m(obj, orientation_xyzw)  # exact, unlike the AABB (it adds margins)
        p.resetBasePositionAndOrientation(body, [position_xy_m[0], position_xy_m[1], bottom + 0.0002],
                                          list(orientation_xyzw), physicsClientId=cid)
        p.changeDynamics(body, -1, lateralFriction=obj.lateral_friction, spinningFriction=obj.spinning_friction,
                         rollingFriction=obj.rolling_friction, restitution=0.0, linearDamping=0.0,
                         angularDamping=0.0, physicsClientId=cid)
        self.object_id = body
        return body

    @staticmethod
    def bottom_extent_m(obj: SimObject, orientation_xyzw: tuple[float, ...]) -> float:
        """How far below its centre the object reaches when oriented so (exact for primitives)."""
        rot = np.array(p.getMatrixFromQuaternion(orientation_xyzw)).reshape(3, 3)
        h = np.array(obj.half_extents_m)
        if obj.kind == "sphere":
            return float(h[0])
        if obj.kind == "box":
            return float(np.abs(rot[2]) @ h)
        axis_i = 2 if obj.axis == "c" else 0
        radius = h[1] if axis_i == 0 else h[0]
        cos_axis = abs(rot[2, axis_i])
        return float(h[axis_i] * cos_axis + radius * np.sqrt(max(0.0, 1 - cos_axis**2)))

    # -- stepping and sensing -----------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        for _ in range(n):
            p.stepSimulation(physicsClientId=self.client)
        self.sim_time_s += n * self.physics.time_step_s

    def object_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        lin, ang = p.getBaseVelocity(self.object_id, physicsClientId=self.client)
        return np.array(lin), np.array(ang)

    def close(self) -> None:
        if self.client is not None and self.client >= 0:
            p.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> Scene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
