import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

from hfa.world import Motion
from humanoid import Kinematics, urdf_path
from humanoid.errors import KinematicsError
from humanoid.gait import Gait
from humanoid.leg_ik import LegIK
from humanoid.params import KHR3HV
from humanoid.quat import rotation_matrix
from humanoid.urdf import LEG_JOINTS

KIN = Kinematics(urdf_path())
ANGLE = st.floats(-0.5, 0.5)


@settings(max_examples=60, deadline=None)
@given(side=st.sampled_from("lr"), yaw=ANGLE, hip=st.floats(-0.9, 0.2), knee=st.floats(0.05, 1.5), ankle=ANGLE, roll=ANGLE)
def test_leg_ik_recovers_the_angles_of_any_sole_pose_the_leg_can_take(side, yaw, hip, knee, ankle, roll):
    assume(abs(hip + knee + ankle) < 1.5)  # Z-Y-X angles are unique for a sole pitched less than 90 degrees
    angles = [yaw, hip, knee, ankle, roll]
    q = KIN.configuration(dict(zip((f"{side}_{j}" for j in LEG_JOINTS), angles)))
    position, quat = KIN.frame_pose(q, f"{side}_sole")
    np.testing.assert_allclose(LegIK(KIN, side).solve(position, rotation_matrix(quat)), angles, atol=1e-9)


def test_leg_ik_agrees_with_the_iterative_ik_on_the_gaits_poses():
    gait = Gait(KIN, (0.0, 0.0, KHR3HV.hip_z_m - KHR3HV.hip_yaw_to_pitch_m), KHR3HV.hip_spacing_y_m)
    legs = {s: LegIK(KIN, s) for s in "lr"}
    worst = 0.0
    for motion in (Motion.FORWARD, Motion.LEFT, Motion.RIGHT, Motion.STOP):
        gait.command(motion)
        for _ in range(60):
            gait.tick(0.02)
            poses = gait._targets()
            targets = {f"{s}_sole": (np.array(pos), np.array(rot)) for s, (pos, rot) in poses.items()}
            joints = [f"{s}_{j}" for s in "lr" for j in LEG_JOINTS]
            iterative = KIN.solve_ik(gait._q, targets, joints, max_iterations=50, tolerance=1e-12)
            for s, leg in legs.items():
                worst = max(worst, float(np.abs(np.array(leg.solve(*poses[s])) - iterative[leg.q_index]).max()))
    assert 0.0 < worst < 1e-3  # the iterative solver trades the ~1 mm sideways residual it cannot reach


def test_leg_ik_refuses_a_leg_that_is_not_in_line():
    from tests.humanoid.test_kinematics import _example_robot

    talos = Kinematics(_example_robot("talos_data/robots/talos_reduced.urdf"))
    with pytest.raises(KinematicsError, match="'l' leg"):
        LegIK(talos, "l")
