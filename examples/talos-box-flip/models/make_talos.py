#!/usr/bin/env python3
"""Writes talos.urdf: the agimus Talos model with primitive collision shapes.

Kinematics (joint origins, axes, limits) and inertias take the published figures of PAL
Robotics' Talos (talos_reduced, 32 revolute joints; the file is read from the path given on
the command line). Every mesh is replaced by primitive shapes chosen here, per link, so the
example needs no mesh files. Usage: make_talos.py REFERENCE_URDF > talos.urdf
"""
import sys
import xml.etree.ElementTree as ET

# link -> list of (shape, params, xyz, rpy); shapes in the link frame, metres.
HALF_PI = 1.5707963267948966
SHAPES = {
    "base_link": [("box", "0.20 0.26 0.20", "-0.03 0 -0.10", "0 0 0")],
    "torso_2_link": [("box", "0.22 0.26 0.28", "-0.05 0 0.15", "0 0 0")],
    "head_2_link": [("sphere", "0.11", "0.01 0 0.11", "0 0 0")],
    "arm_left_1_link": [("cylinder", "0.055 0.08", "0 0.06 0.04", f"{HALF_PI} 0 0")],
    "arm_right_1_link": [("cylinder", "0.055 0.08", "0 -0.06 0.04", f"{HALF_PI} 0 0")],
    "arm_left_2_link": [("sphere", "0.06", "0 0 0", "0 0 0")],
    "arm_right_2_link": [("sphere", "0.06", "0 0 0", "0 0 0")],
    "arm_left_3_link": [("cylinder", "0.05 0.17", "0.01 0 -0.15", "0 0 0")],
    "arm_right_3_link": [("cylinder", "0.05 0.17", "0.01 0 -0.15", "0 0 0")],
    "arm_left_4_link": [("cylinder", "0.045 0.17", "-0.01 0 -0.13", "0 0 0")],
    "arm_right_4_link": [("cylinder", "0.045 0.17", "-0.01 0 -0.13", "0 0 0")],
    "arm_left_7_link": [("cylinder", "0.045 0.06", "0 0 -0.03", "0 0 0")],
    "arm_right_7_link": [("cylinder", "0.045 0.06", "0 0 -0.03", "0 0 0")],
    # Gripper: a palm block; the fingers close 10 to 12 cm below the gripper base.
    "gripper_left_base_link": [("box", "0.07 0.09 0.07", "0 0 -0.045", "0 0 0")],
    "gripper_right_base_link": [("box", "0.07 0.09 0.07", "0 0 -0.045", "0 0 0")],
    "gripper_left_motor_double_link": [("box", "0.05 0.02 0.05", "0 0.01 -0.04", "0 0 0")],
    "gripper_right_motor_double_link": [("box", "0.05 0.02 0.05", "0 0.01 -0.04", "0 0 0")],
    "leg_left_1_link": [("sphere", "0.07", "0 0 0", "0 0 0")],
    "leg_right_1_link": [("sphere", "0.07", "0 0 0", "0 0 0")],
    "leg_left_3_link": [("cylinder", "0.065 0.26", "0 0 -0.19", "0 0 0")],
    "leg_right_3_link": [("cylinder", "0.065 0.26", "0 0 -0.19", "0 0 0")],
    "leg_left_4_link": [("cylinder", "0.055 0.22", "0 0 -0.16", "0 0 0")],
    "leg_right_4_link": [("cylinder", "0.055 0.22", "0 0 -0.16", "0 0 0")],
    "leg_left_6_link": [("box", "0.21 0.13 0.03", "0.02 0 -0.09", "0 0 0")],
    "leg_right_6_link": [("box", "0.21 0.13 0.03", "0.02 0 -0.09", "0 0 0")],
}

KEEP_FIXED_LINKS = {
    "left_sole_link", "right_sole_link", "wrist_left_ft_link", "wrist_left_ft_tool_link",
    "wrist_right_ft_link", "wrist_right_ft_tool_link", "gripper_left_base_link",
    "gripper_right_base_link", "imu_link", "rgbd_link",
}


def geometry(kind, params):
    if kind == "box":
        return f'<box size="{params}"/>'
    if kind == "sphere":
        return f'<sphere radius="{params}"/>'
    radius, length = params.split()
    return f'<cylinder radius="{radius}" length="{length}"/>'


def main(path):
    root = ET.parse(path).getroot()
    joints = [j for j in root.findall("joint")]
    used_links = {"base_link"}
    kept = []
    for j in joints:
        child = j.find("child").get("link")
        if j.get("type") == "fixed" and child not in KEEP_FIXED_LINKS:
            continue
        kept.append(j)
        used_links.add(child)
    out = ['<?xml version="1.0"?>',
           "<!-- Talos humanoid for the agimus examples (written by make_talos.py).",
           "     Kinematics and inertias: the published Talos figures (32 revolute joints);",
           "     geometry: primitive shapes chosen for agimus. Units: m, rad, kg. -->",
           '<robot name="talos">']
    for link in root.findall("link"):
        name = link.get("name")
        if name not in used_links:
            continue
        out.append(f'  <link name="{name}">')
        inertial = link.find("inertial")
        if inertial is not None:
            o = inertial.find("origin")
            m = inertial.find("mass").get("value")
            i = inertial.find("inertia").attrib
            out.append("    <inertial>")
            out.append(f'      <origin xyz="{o.get("xyz", "0 0 0") if o is not None else "0 0 0"}" rpy="{o.get("rpy", "0 0 0") if o is not None else "0 0 0"}"/>')
            out.append(f'      <mass value="{m}"/>')
            out.append('      <inertia ' + " ".join(f'{k}="{i[k]}"' for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")) + "/>")
            out.append("    </inertial>")
        for kind, params, xyz, rpy in SHAPES.get(name, []):
            for tag in ("visual", "collision"):
                out.append(f"    <{tag}>")
                out.append(f'      <origin xyz="{xyz}" rpy="{rpy}"/>')
                out.append(f"      <geometry>{geometry(kind, params)}</geometry>")
                out.append(f"    </{tag}>")
        out.append("  </link>")
    for j in kept:
        out.append(f'  <joint name="{j.get("name")}" type="{j.get("type")}">')
        out.append(f'    <parent link="{j.find("parent").get("link")}"/>')
        out.append(f'    <child link="{j.find("child").get("link")}"/>')
        o = j.find("origin")
        out.append(f'    <origin xyz="{" ".join(o.get("xyz").split())}" rpy="{" ".join(o.get("rpy", "0 0 0").split())}"/>')
        a = j.find("axis")
        if a is not None and j.get("type") != "fixed":
            out.append(f'    <axis xyz="{a.get("xyz")}"/>')
        lim = j.find("limit")
        if lim is not None and j.get("type") != "fixed":
            out.append(f'    <limit effort="{lim.get("effort")}" lower="{lim.get("lower")}" upper="{lim.get("upper")}" velocity="{lim.get("velocity")}"/>')
        out.append("  </joint>")
    out.append("</robot>")
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1])
