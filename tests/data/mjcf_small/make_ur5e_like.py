#!/usr/bin/env python3
"""Writes ur5e_like.xml, the MJCF twin of generated/robots/ur5e.urdf: one body
per URDF link (nested as the joints nest them), each joint's origin as the
body's pos and quat, its axis and range on a hinge, each <inertial> with its
origin as pos and quat and the tensor as fullinertia. Velocity and effort
limits have no MJCF joint attribute symdyn reads, so they are left out.

    python3 tests/data/mjcf_small/make_ur5e_like.py
"""
import math
import pathlib
import xml.etree.ElementTree as ET

here = pathlib.Path(__file__).resolve().parent
urdf = ET.parse(here.parents[2] / "generated/robots/ur5e.urdf").getroot()


def nums(s, n=3):
    v = [float(x) for x in (s or " ".join(["0"] * n)).split()]
    assert len(v) == n
    return v


def quat(rpy):
    """URDF rpy (R = Rz(y) Ry(p) Rx(r)) as a MuJoCo quaternion w x y z."""
    r, p, y = (a / 2 for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]


def fmt(v):
    return " ".join(repr(float(x)) for x in v)


links = {l.get("name"): l for l in urdf.findall("link")}
children = {}
for j in urdf.findall("joint"):
    children.setdefault(j.find("parent").get("link"), []).append(j)
child_links = {j.find("child").get("link") for j in urdf.findall("joint")}
(root,) = [n for n in links if n not in child_links]


def body(name, joint, depth):
    pad = "  " * depth
    attrs = f'name="{name}"'
    if joint is not None:
        o = joint.find("origin")
        xyz, rpy = nums(o.get("xyz")), nums(o.get("rpy"))
        attrs += f' pos="{fmt(xyz)}" quat="{fmt(quat(rpy))}"'
    out = [f"{pad}<body {attrs}>"]
    if joint is not None and joint.get("type") != "fixed":
        lim = joint.find("limit")
        axis = nums(joint.find("axis").get("xyz"))
        rng = f' range="{fmt([float(lim.get("lower")), float(lim.get("upper"))])}"'
        out.append(f'{pad}  <joint name="{joint.get("name")}" type="hinge" axis="{fmt(axis)}"{rng}/>')
    inertial = links[name].find("inertial")
    if inertial is not None:
        o = inertial.find("origin")
        xyz, rpy = nums(o.get("xyz")), nums(o.get("rpy"))
        i = inertial.find("inertia")
        full = [float(i.get(k)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
        mass = float(inertial.find("mass").get("value"))
        out.append(
            f'{pad}  <inertial pos="{fmt(xyz)}" quat="{fmt(quat(rpy))}" mass="{mass!r}" fullinertia="{fmt(full)}"/>'
        )
    for j in children.get(name, []):
        out += body(j.find("child").get("link"), j, depth + 1)
    out.append(f"{pad}</body>")
    return out


lines = [
    "<!-- The MJCF twin of generated/robots/ur5e.urdf, written by make_ur5e_like.py:",
    "     the same frames, inertias and position limits (velocity and effort limits",
    "     have no MJCF joint attribute symdyn reads). -->",
    f'<mujoco model="{urdf.get("name")}">',
    '  <compiler angle="radian" autolimits="true"/>',
    "  <worldbody>",
    *body(root, None, 2),
    "  </worldbody>",
    "</mujoco>",
]
(here / "ur5e_like.xml").write_text("\n".join(lines) + "\n")
