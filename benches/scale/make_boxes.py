#!/usr/bin/env python3
"""Writes a UR5 task with N boxes on the table (the scale test of `plan` and `run` memory).

    python3 benches/scale/make_boxes.py N OUT_DIR

OUT_DIR/task.yaml names the bundled UR5 example's models by absolute path. The boxes stand
on a grid 6 cm apart on the table; the goal moves box 0 to the free place at the grid's end
and leaves the others where they are. Used to measure peak memory, e.g.
`farm-bench -n 3 -- target/release/agimus plan OUT_DIR/task.yaml -o OUT_DIR/out -q`.
"""
import os
import sys

HANDLE = "{xyz: [0, 0, 0], quat_xyzw: [0, 0.7071067811865476, 0, 0.7071067811865476]}"
BOTTOM = "[[-0.02, -0.02, -0.02], [-0.02, 0.02, -0.02], [0.02, 0.02, -0.02], [0.02, -0.02, -0.02]]"
ARM = """      ur5/shoulder_pan_joint: 0.0
      ur5/shoulder_lift_joint: -1.5707963267948966
      ur5/elbow_joint: 1.5707963267948966
      ur5/wrist_1_joint: -1.5707963267948966
      ur5/wrist_2_joint: -1.5707963267948966
      ur5/wrist_3_joint: 0.0
"""


def grid(n):
    """N + 1 places on the table (x, y), row by row: the last one is the goal's."""
    places = []
    x = 0.29
    while len(places) < n + 1:
        y = -0.42
        while y <= 0.42 + 1e-9 and len(places) < n + 1:
            places.append((round(x, 3), round(y, 3)))
            y += 0.06
        x += 0.06
        if x > 0.80:
            sys.exit(f"{n} boxes do not fit on the table")
    return places


def main():
    n, out = int(sys.argv[1]), sys.argv[2]
    models = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                          "examples", "ur5-pick-place", "models")
    models = os.path.normpath(models)
    places = grid(n)
    lines = ["version: 1", f"name: ur5-{n}-boxes", "robots:", "  ur5:",
             f"    urdf: {models}/ur5.urdf", f"    srdf: {models}/ur5.srdf",
             "    root_joint: fixed", "objects:"]
    for i in range(n):
        lines += [f"  box{i}:", f"    urdf: {models}/box.urdf",
                  "    translation_bounds: [[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]]",
                  f"    handles: {{handle: {{link: base_link, pose: {HANDLE}, clearance: 0.05}}}}",
                  f"    contacts: {{bottom: {{link: base_link, polygon: {BOTTOM}}}}}"]
    lines += ["environment:", "  table:", f"    urdf: {models}/table.urdf",
              "    root_joint: fixed",
              "    contacts: {top: {link: base_link, polygon: "
              "[[0.25, -0.5, 0], [0.85, -0.5, 0], [0.85, 0.5, 0], [0.25, 0.5, 0]]}}",
              "problem:", "  initial:", "    joints:"]
    lines.append(ARM.rstrip("\n"))
    lines.append("    poses:")
    for i in range(n):
        x, y = places[i]
        lines.append(f"      box{i}: {{xyz: [{x}, {y}, 0.0201], quat_xyzw: [0, 0, 0, 1]}}")
    lines += ["  goal:", "    joints:", ARM.rstrip("\n"), "    poses:"]
    x, y = places[n]
    lines.append(f"      box0: {{xyz: [{x}, {y}, 0.0201], quat_xyzw: [0, 0, 0, 1]}}")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "task.yaml"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
