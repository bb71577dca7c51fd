"""The generated URDF: every moving link carries a positive inertial; the feet and the trunk collide
as in the MJCF; the cylinders carry transmissions and the hydraulic force range."""

import numpy as np
import pytest
from helpers import REPO, assert_close

from leg_pin.model._numbers import num
from leg_pin.model.description import ACTUATED_JOINTS, cylinder_force_range_n
from leg_pin.model.params import default_parameters

#: The packaged leg's cylinder force range [N], which the committed files carry.
PULL_FORCE_N, PUSH_FORCE_N = cylinder_force_range_n(default_parameters())

MJCF_SCENES = {
    "hybrid_leg.urdf": REPO / "mjcf" / "scene_hybrid_leg.xml",
    "quadruped.urdf": REPO / "mjcf" / "scene_quadruped.xml",
}
COLLIDING = ["trunk"] + [f"{leg}_foot" for leg in ("lf", "rf", "lh", "rh")]


def test_every_moving_link_has_positive_inertial(leg):
    model = leg.model
    for joint_id in range(1, model.njoints):
        inertia = model.inertias[joint_id]
        assert inertia.mass > 0, model.names[joint_id]
        assert np.linalg.eigvalsh(inertia.inertia).min() > 0, model.names[joint_id]


def _urdf(name: str):
    import xml.etree.ElementTree as ET

    return ET.parse(REPO / "urdf" / name).getroot()


@pytest.mark.parametrize(
    ("name", "colliding"), [("hybrid_leg.urdf", ["foot"]), ("quadruped.urdf", COLLIDING)]
)
def test_collisions_are_the_mjcf_contact_geometry(name, colliding):
    import mujoco

    root = _urdf(name)
    links = {link.get("name"): link for link in root.findall("link")}
    assert sorted(n for n, link in links.items() if link.find("collision") is not None) == sorted(
        colliding
    )
    scene = mujoco.MjModel.from_xml_path(str(MJCF_SCENES[name]))
    for link_name in colliding:
        (geometry,) = links[link_name].find("collision").find("geometry")
        origin = links[link_name].find("collision").find("origin").get("xyz")
        geom = scene.geom(f"{link_name}_contact")
        assert geom.bodyid[0] == scene.body(link_name).id
        assert_close(
            [float(x) for x in origin.split()],
            geom.pos,
            atol=1e-15,
            what=f"{link_name} contact position",
        )
        if geometry.tag == "sphere":
            assert_close(
                float(geometry.get("radius")),
                geom.size[0],
                atol=0.0,
                what=f"{link_name} radius [m]",
            )
        else:
            size = [0.5 * float(x) for x in geometry.get("size").split()]
            assert_close(size, geom.size, atol=1e-15, what=f"{link_name} half sizes [m]")


@pytest.mark.parametrize(("name", "cylinders"), [("hybrid_leg.urdf", 3), ("quadruped.urdf", 12)])
def test_cylinders_carry_transmissions_and_the_hydraulic_limits(name, cylinders):
    root = _urdf(name)
    joints = {j.get("name"): j for j in root.findall("joint")}
    actuated = [t.find("joint").get("name") for t in root.findall("transmission")]
    assert len(actuated) == cylinders and all(n.endswith(ACTUATED_JOINTS) for n in actuated)
    for transmission in root.findall("transmission"):
        assert transmission.find("type").text == "transmission_interface/SimpleTransmission"
        assert transmission.find("actuator/mechanicalReduction").text == "1"
    for joint_name, joint in joints.items():
        if joint.get("type") == "fixed":
            continue
        effort = float(joint.find("limit").get("effort"))
        assert effort == (float(num(PUSH_FORCE_N)) if joint_name in actuated else 0.0), joint_name
    ros2 = root.find("ros2_control")
    assert [j.get("name") for j in ros2.findall("joint")] == actuated
    for joint in ros2.findall("joint"):
        params = {
            p.get("name"): float(p.text) for p in joint.find("command_interface").findall("param")
        }
        assert params == {"min": float(num(-PULL_FORCE_N)), "max": float(num(PUSH_FORCE_N))}
