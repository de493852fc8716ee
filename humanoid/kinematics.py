"""Kinematics of any URDF with pinocchio: frame poses, centre of mass, inverse kinematics.

The model has a free-flyer base. With the base at the identity, every pose is in the base link's
frame, which is how the gait asks for foot poses relative to the torso. Configurations are
pinocchio's (base position, base quaternion xyzw, joints); :meth:`Kinematics.configuration` builds
one from joint names, and poses come back with wxyz quaternions like the rest of the project.
"""

from __future__ import annotations

import os
from typing import Mapping, Sequence

import numpy as np

from humanoid.errors import DependencyNotInstalled, KinematicsError


def _pinocchio():
    try:
        import pinocchio
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise DependencyNotInstalled("humanoid.kinematics needs pinocchio: pip install pin") from exc
    return pinocchio


class Kinematics:
    """Forward and inverse kinematics of one robot, loaded from ``urdf_path``.

    Args:
        urdf_path: the robot's URDF (meshes are not loaded: only the kinematic tree and inertias).
    """

    def __init__(self, urdf_path: str | os.PathLike):
        pin = _pinocchio()
        self._pin = pin
        if not os.path.isfile(urdf_path):
            raise KinematicsError(f"no URDF file at {urdf_path}")
        self.model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        self._ik_cache: dict = {}
        self.joint_names = tuple(n for n in self.model.names[2:])
        """Joints after the free flyer, in pinocchio's order."""

    def _joint(self, name: str):
        if not self.model.existJointName(name) or name in ("universe", "root_joint"):
            raise KinematicsError(f"unknown joint {name!r}; joints: {list(self.joint_names)}")
        joint = self.model.joints[self.model.getJointId(name)]
        if joint.nq != 1:
            raise KinematicsError(f"joint {name!r} has {joint.nq} coordinates; only 1-DOF joints are supported")
        return joint

    def _frame_id(self, name: str) -> int:
        if not self.model.existFrame(name):
            raise KinematicsError(f"unknown frame {name!r}")
        return self.model.getFrameId(name)

    def joint_q_index(self, name: str) -> int:
        """Index of joint ``name`` in a configuration vector."""
        return self._joint(name).idx_q

    def configuration(self, joint_positions_rad: Mapping[str, float] | None = None,
                      base_position_m=(0.0, 0.0, 0.0), base_quat_wxyz=(1.0, 0.0, 0.0, 0.0)) -> np.ndarray:
        """A configuration vector: the base pose, the named joints set, the others at zero."""
        q = self._pin.neutral(self.model)
        q[:3] = base_position_m
        w, x, y, z = base_quat_wxyz
        q[3:7] = (x, y, z, w)
        for name, value in (joint_positions_rad or {}).items():
            q[self.joint_q_index(name)] = value
        return q

    def frame_pose(self, q: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
        """World position and wxyz quaternion of ``frame`` (a link, joint or fixed frame)."""
        pin = self._pin
        fid = self._frame_id(frame)
        pin.framesForwardKinematics(self.model, self.data, q)
        placement = self.data.oMf[fid]
        x, y, z, w = pin.Quaternion(placement.rotation).coeffs()
        return placement.translation.copy(), np.array([w, x, y, z])

    def centre_of_mass(self, q: np.ndarray) -> np.ndarray:
        """World position of the whole robot's centre of mass."""
        return self._pin.centerOfMass(self.model, self.data, q).copy()

    @property
    def mass_kg(self) -> float:
        """Total mass of the model."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    def _ik_problem(self, frames: tuple[str, ...], joints: tuple[str, ...], orientation_weight: float, damping: float):
        """Indices, limits, weights and damping of an IK problem, computed once per problem."""
        key = (frames, joints, orientation_weight, damping)
        if key not in self._ik_cache:
            q_index = np.array([self._joint(j).idx_q for j in joints])
            v_index = np.array([self._joint(j).idx_v for j in joints])
            weights = np.tile(np.r_[np.ones(3), np.full(3, orientation_weight)], len(frames))
            self._ik_cache[key] = ([self._frame_id(f) for f in frames], q_index, v_index,
                                   self.model.lowerPositionLimit[q_index], self.model.upperPositionLimit[q_index],
                                   weights, damping * np.eye(len(joints)))
        return self._ik_cache[key]

    def solve_ik(self, q0: np.ndarray, targets: Mapping[str, tuple[np.ndarray, np.ndarray]],
                 joints: Sequence[str], *, orientation_weight: float = 0.3, max_iterations: int = 30,
                 tolerance: float = 1e-7, damping: float = 1e-8) -> np.ndarray:
        """Move ``joints`` (the others stay as in ``q0``) so the frames reach their target poses.

        ``targets`` maps a frame to a world (position, 3x3 rotation). Damped least squares on the
        stacked 6-D errors, with orientation errors weighted by ``orientation_weight`` (metres per
        radian), so a chain with fewer than six joints gets the closest weighted pose. Joint limits
        are respected. Returns the new configuration. (The gait uses the closed-form
        :class:`humanoid.leg_ik.LegIK`, which agrees with this to 0.4 mrad on its poses.)
        """
        pin = self._pin
        frame_ids, q_index, v_index, low, high, weights, damping_eye = self._ik_problem(
            tuple(targets), tuple(joints), orientation_weight, damping)
        goals = list(targets.values())
        q = q0.copy()
        frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        error = np.empty(6 * len(frame_ids))
        jac = np.empty((6 * len(frame_ids), len(v_index)))
        for _ in range(max_iterations):
            pin.computeJointJacobians(self.model, self.data, q)
            pin.updateFramePlacements(self.model, self.data)
            for k, (fid, (position, rotation)) in enumerate(zip(frame_ids, goals)):
                placement = self.data.oMf[fid]
                error[6 * k : 6 * k + 3] = np.asarray(position) - placement.translation
                error[6 * k + 3 : 6 * k + 6] = pin.log3(np.asarray(rotation) @ placement.rotation.T)
                jac[6 * k : 6 * k + 6] = pin.getFrameJacobian(self.model, self.data, fid, frame)[:, v_index]
            weighted = error * weights
            if weighted @ weighted < tolerance * tolerance:
                break
            weighted_jac = jac * weights[:, None]
            step = np.linalg.solve(weighted_jac.T @ weighted_jac + damping_eye, weighted_jac.T @ weighted)
            q[q_index] = np.minimum(np.maximum(q[q_index] + step, low), high)
        return q
