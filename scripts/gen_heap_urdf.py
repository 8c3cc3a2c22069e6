#!/usr/bin/env python3
"""Writes assets/heap/heap.urdf from the geometry table below and the limits in machine.yaml.

Why a generator: the right legs mirror the left ones, every inertia must follow from its link's
collision shape, and the joint limits must equal machine.yaml's. Writing 30 links by hand gets
one of those wrong. The URDF is committed; rerun this after changing either source:

    python3 scripts/gen_heap_urdf.py [--out FILE]   # needs python3-yaml

Kinematics (joint origins, axes, ranges, masses) are the machine notes' HEAP figures. Link shapes
are our own plausible boxes and cylinders; each link's inertia is its shape's solid-body inertia
about the shape's centre, and the shape's centre is the link's centre of mass.
"""
import math
import pathlib
import sys

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
WHEEL_RADIUS = 0.6296
WHEEL_WIDTH = 0.6


def box_inertia(m, sx, sy, sz):
    return (m * (sy**2 + sz**2) / 12, m * (sx**2 + sz**2) / 12, m * (sx**2 + sy**2) / 12)


def cylinder_y_inertia(m, r, length):
    """Solid cylinder whose axis is the link's y axis."""
    transverse = m * (3 * r**2 + length**2) / 12
    return (transverse, m * r**2 / 2, transverse)


def fmt(v):
    return " ".join(f"{x:.6g}" if abs(x) > 1e-12 else "0" for x in v)


class Urdf:
    def __init__(self, limits):
        self.limits = limits
        self.parts = []

    def link(self, name, mass=None, shape=None, xyz=(0, 0, 0)):
        """shape: ('box', sx, sy, sz) or ('wheel',). Centre of mass = shape centre = xyz."""
        if mass is None:
            self.parts.append(f'  <link name="{name}"/>')
            return
        if shape[0] == "box":
            ixx, iyy, izz = box_inertia(mass, *shape[1:])
            geom = f'<box size="{fmt(shape[1:])}"/>'
            rpy = (0, 0, 0)
        else:
            ixx, iyy, izz = cylinder_y_inertia(mass, WHEEL_RADIUS, WHEEL_WIDTH)
            geom = f'<cylinder radius="{WHEEL_RADIUS}" length="{WHEEL_WIDTH}"/>'
            rpy = (math.pi / 2, 0, 0)  # URDF cylinders run along z; the wheel axis is y
        origin = f'<origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/>'
        self.parts.append(
            f'  <link name="{name}">\n'
            f"    <inertial>\n"
            f'      <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>\n'
            f'      <mass value="{mass:.6g}"/>\n'
            f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>\n'
            f"    </inertial>\n"
            f"    <visual>\n      {origin}\n      <geometry>{geom}</geometry>\n    </visual>\n"
            f"    <collision>\n      {origin}\n      <geometry>{geom}</geometry>\n    </collision>\n"
            f"  </link>"
        )

    def joint(self, name, jtype, parent, child, xyz, axis=None, limit_of=None, mimic=None):
        lines = [f'  <joint name="{name}" type="{jtype}">',
                 f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
                 f'    <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>']
        if axis is not None:
            lines.append(f'    <axis xyz="{fmt(axis)}"/>')
        if jtype != "fixed":
            lim = self.limits[limit_of or name]
            lower, upper = lim.get("lower"), lim.get("upper")
            if mimic is not None:  # a mimic's range is its master's mapped through multiplier
                lower, upper = sorted((mimic[1] * lower, mimic[1] * upper))
            pos = f'lower="{lower}" upper="{upper}" ' if jtype != "continuous" else ""
            lines.append(f'    <limit {pos}velocity="{lim["velocity"]}" effort="{lim["effort"]}"/>')
        if mimic is not None:
            lines.append(f'    <mimic joint="{mimic[0]}" multiplier="{mimic[1]}" offset="0"/>')
        lines.append("  </joint>")
        self.parts.append("\n".join(lines))


def mirror(v, side):
    return (v[0], v[1] * side, v[2])


def front_leg(u, p, side):
    """p = 'LF' or 'RF'; side = +1 left, -1 right. Leg mass 1040 kg split over its links."""
    u.joint(f"{p}_HAA", "revolute", "BASE", f"{p}_HAA_LINK", mirror((0.55, 0.85, 0.1335), side), (0, 0, 1))
    u.link(f"{p}_HAA_LINK", 200, ("box", 0.40, 0.30, 0.30), mirror((0.14, 0, -0.045), side))
    u.joint(f"{p}_HFE", "revolute", f"{p}_HAA_LINK", f"{p}_HFE_LINK", mirror((0.28, 0.0011, -0.0895), side), (0, 1, 0))
    u.link(f"{p}_HFE_LINK", 420, ("box", 1.20, 0.30, 0.35), (0.6, 0, 0))  # the 1.2 m leg beam
    # Parallelogram: rotates back by the HFE angle so the steering axis stays vertical.
    u.joint(f"{p}_PARALLEL", "revolute", f"{p}_HFE_LINK", f"{p}_PARALLEL_LINK", (1.2, 0, 0), (0, 1, 0),
            limit_of=f"{p}_HFE", mimic=(f"{p}_HFE", -1.0))
    u.link(f"{p}_PARALLEL_LINK", 70, ("box", 0.30, 0.40, 0.30), mirror((0.12, 0.15, 0), side))
    u.joint(f"{p}_STEER", "revolute", f"{p}_PARALLEL_LINK", f"{p}_STEER_LINK", mirror((0.235, 0.298, -0.003), side), (0, 0, 1))
    u.link(f"{p}_STEER_LINK", 150, ("box", 0.30, 0.30, 0.40), mirror((0.135, 0.2355, 0), side))
    hub = mirror((0.27, 0.471, 0.003), side)
    u.joint(f"{p}_WHEEL", "continuous", f"{p}_STEER_LINK", f"{p}_WHEEL_LINK", hub, (0, 1, 0))
    u.link(f"{p}_WHEEL_LINK", 200, ("wheel",))
    # Wheel-centre frame on the steering link: it does not spin with the wheel (frame W).
    u.joint(f"{p}_WHEEL_CENTER_JOINT", "fixed", f"{p}_STEER_LINK", f"{p}_WHEEL_CENTER", hub)
    u.link(f"{p}_WHEEL_CENTER")


def hind_leg(u, p, side):
    """Hind legs: HFE before HAA, no parallelogram. Leg mass 1155 kg."""
    u.joint(f"{p}_HFE", "revolute", "BASE", f"{p}_HFE_LINK", mirror((-0.64, 0.755, 0.06), side), (0, 1, 0))
    u.link(f"{p}_HFE_LINK", 250, ("box", 0.40, 0.30, 0.30), mirror((-0.10, 0.05, 0.06), side))
    u.joint(f"{p}_HAA", "revolute", f"{p}_HFE_LINK", f"{p}_HAA_LINK", mirror((-0.205, 0.102, 0.12), side), (0, 0, 1))
    u.link(f"{p}_HAA_LINK", 480, ("box", 1.00, 0.30, 0.35), (-0.49, 0, -0.02))  # leg beam
    u.joint(f"{p}_STEER", "revolute", f"{p}_HAA_LINK", f"{p}_STEER_LINK", (-0.975, 0, -0.045), (0, 0, 1))
    u.link(f"{p}_STEER_LINK", 175, ("box", 0.40, 0.30, 0.40), mirror((-0.25, 0.20, 0.015), side))
    hub = mirror((-0.5, 0.398, 0.0305), side)
    u.joint(f"{p}_WHEEL", "continuous", f"{p}_STEER_LINK", f"{p}_WHEEL_LINK", hub, (0, 1, 0))
    u.link(f"{p}_WHEEL_LINK", 250, ("wheel",))
    u.joint(f"{p}_WHEEL_CENTER_JOINT", "fixed", f"{p}_STEER_LINK", f"{p}_WHEEL_CENTER", hub)
    u.link(f"{p}_WHEEL_CENTER")


def arm(u):
    """Cabin 4400 kg (with engine and counterweight behind the slew ring), boom 1400, dipper 1222,
    telescope 526, rototilt 513 (pitch bracket 150, roll 200, yaw 163), shovel 480."""
    u.joint("TURN", "continuous", "BASE", "CABIN", (0, 0, 0.516), (0, 0, 1))
    u.link("CABIN", 4400, ("box", 3.00, 2.20, 1.30), (-0.60, 0, 0.65))
    u.joint("BOOM", "revolute", "CABIN", "BOOM_LINK", (0.703, -0.292, 0.5494), (0, 1, 0))
    u.link("BOOM_LINK", 1400, ("box", 2.84, 0.40, 0.50), (1.42, 0, 0))
    u.joint("DIPPER", "revolute", "BOOM_LINK", "DIPPER_LINK", (2.84, 0, 0), (0, 1, 0))
    u.link("DIPPER_LINK", 1222, ("box", 2.20, 0.35, 0.40), (1.10, 0, 0.20))
    u.joint("TELE", "prismatic", "DIPPER_LINK", "TELE_LINK", (0, 0, 0.369), (1, 0, 0))
    u.link("TELE_LINK", 526, ("box", 2.00, 0.25, 0.30), (1.00, 0, 0))
    u.joint("EE_PITCH", "revolute", "TELE_LINK", "EE_PITCH_LINK", (2.0266, 0, 0), (0, 1, 0))
    u.link("EE_PITCH_LINK", 150, ("box", 0.35, 0.30, 0.40), (0.15, 0, 0.17))
    u.joint("EE_ROLL", "revolute", "EE_PITCH_LINK", "EE_ROLL_LINK", (0.263, 0, 0.342), (0, 0, 1))
    u.link("EE_ROLL_LINK", 200, ("box", 0.20, 0.30, 0.20), (0.07, 0, 0))
    u.joint("EE_YAW", "continuous", "EE_ROLL_LINK", "EE_YAW_LINK", (0.147, 0, 0), (1, 0, 0))
    u.link("EE_YAW_LINK", 163, ("box", 0.20, 0.30, 0.30), (0.07, 0, -0.07))
    u.joint("SHOVEL_JOINT", "fixed", "EE_YAW_LINK", "SHOVEL", (0.148, 0, -0.149))
    u.link("SHOVEL", 480, ("box", 0.60, 1.00, 0.50), (0.25, 0, -0.15))  # frame A at the link origin


def main():
    machine = yaml.safe_load((ROOT / "assets/heap/machine.yaml").read_text())
    limits = {name: j["limits"] for name, j in machine["joints"].items()}
    u = Urdf(limits)
    # Chassis with the slew ring; the box is centred on BASE so its CoM is the frame origin.
    u.link("BASE", 1700, ("box", 2.00, 1.40, 0.60), (0, 0, 0))
    front_leg(u, "LF", +1)
    front_leg(u, "RF", -1)
    hind_leg(u, "LH", +1)
    hind_leg(u, "RH", -1)
    arm(u)
    header = ("<?xml version=\"1.0\"?>\n"
              "<!-- HEAP-class walking excavator. GENERATED by scripts/gen_heap_urdf.py from its\n"
              "     geometry table and assets/heap/machine.yaml (limits): edit those, not this. -->\n"
              '<robot name="heap">\n')
    out = pathlib.Path(sys.argv[2]) if len(sys.argv) == 3 and sys.argv[1] == "--out" \
        else ROOT / "assets/heap/heap.urdf"
    out.write_text(header + "\n".join(u.parts) + "\n</robot>\n")
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
