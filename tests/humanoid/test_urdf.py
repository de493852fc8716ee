import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from humanoid import KHR3HV, Kinematics, joint_names, urdf_path
from humanoid.urdf import urdf_xml


def test_the_robot_has_the_papers_joints():
    names = joint_names()
    assert len(names) == 18
    assert sum(n.startswith(("l_", "r_")) and "shoulder" not in n and "elbow" not in n for n in names) == 10
    assert sum("shoulder" in n or "elbow" in n for n in names) == 6
    assert {"neck_pan", "neck_tilt"} <= set(names)
    revolute = [j.get("name") for j in ET.fromstring(urdf_xml()).iter("joint") if j.get("type") == "revolute"]
    assert sorted(revolute) == sorted(names)


def test_mass_and_height_are_near_the_kit_figures():
    kin = Kinematics(urdf_path())
    assert kin.mass_kg == pytest.approx(1.5, abs=0.1)
    q = kin.configuration()
    top = kin.frame_pose(q, "head")[0][2] + KHR3HV.head_size_m[2] - 0.01
    bottom = kin.frame_pose(q, "l_sole")[0][2]
    assert top - bottom == pytest.approx(0.40, abs=0.03)
    torso_and_servos = kin.model.inertias[1].mass + 18 * 0.04
    assert torso_and_servos > 0.75 * kin.mass_kg


def test_every_link_inertia_is_its_boxs():
    root = ET.fromstring(urdf_xml())
    for link in root.iter("link"):
        box = link.find("collision/geometry/box")
        if box is None:
            continue
        sx, sy, sz = (float(v) for v in box.get("size").split())
        m = float(link.find("inertial/mass").get("value"))
        inertia = link.find("inertial/inertia")
        assert float(inertia.get("ixx")) == pytest.approx(m * (sy**2 + sz**2) / 12, rel=1e-4)
        assert float(inertia.get("iyy")) == pytest.approx(m * (sx**2 + sz**2) / 12, rel=1e-4)
        assert float(inertia.get("izz")) == pytest.approx(m * (sx**2 + sy**2) / 12, rel=1e-4)


def test_cameras_are_105mm_apart_looking_forward():
    kin = Kinematics(urdf_path())
    q = kin.configuration()
    left, q_left = kin.frame_pose(q, "camera_left")
    right, q_right = kin.frame_pose(q, "camera_right")
    assert np.linalg.norm(left - right) == pytest.approx(0.105, abs=1e-9)
    assert left[1] > right[1]
    np.testing.assert_allclose(q_left, [1, 0, 0, 0], atol=1e-12)


def test_bad_parameters_are_refused_by_name():
    with pytest.raises(ValueError, match="thigh_length_m"):
        urdf_xml(dataclasses.replace(KHR3HV, thigh_length_m=0.0))
    with pytest.raises(ValueError, match="foot_size_m"):
        urdf_xml(dataclasses.replace(KHR3HV, foot_size_m=(0.1, -0.05, 0.01)))
    with pytest.raises(TypeError):
        urdf_xml({"thigh_length_m": 0.07})


def test_write_urdf_writes_a_file_both_simulators_load(tmp_path):
    import pybullet as p

    from humanoid import write_urdf

    path = write_urdf(tmp_path / "robot.urdf")
    assert Kinematics(path).mass_kg == pytest.approx(Kinematics(urdf_path()).mass_kg)
    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(path), physicsClientId=client)
        assert p.getNumJoints(body, physicsClientId=client) == 22  # 18 servos and 4 fixed frames
    finally:
        p.disconnect(client)
    assert [f.name for f in tmp_path.iterdir()] == ["robot.urdf"]
