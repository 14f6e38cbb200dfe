#!/usr/bin/env python3
"""Writes resources/robots/*.urdf from published parameters (each file's comment cites every number).

Run from the repository root: python3 scripts/make_robot_urdfs.py. The files are checked in; this script is how
they were made, so that a changed number is changed here and the files regenerated. Needs numpy.

Standard DH (Corke's convention, eq. (3.12) of the thesis with E8): link i's URDF frame is DH frame i-1 turned by
joint i (on joint i's axis), so joint i's origin is Tx(a_{i-1}) Rx(alpha_{i-1}) Rz(theta0_i) Tz(d_i) and the link's
inertia, given in DH frame i, moves by Tx(a_i) Rx(alpha_i). Modified DH (Craig; Franka): link i's frame is the
modified-DH frame i, joint origin Rx(alpha_{i-1}) Tx(a_{i-1}) Tz(d_i), inertia given in that frame.
"""
import math
import os

import numpy as np

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "resources", "robots")


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rpy(r):
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    if math.hypot(r[0, 0], r[1, 0]) > 1e-12:
        return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])
    return 0.0, pitch, math.atan2(-r[0, 1], r[1, 1])


def num(x):
    x = float(x)
    if abs(x) < 1e-15:
        x = 0.0
    return repr(round(x, 15))


def vec(v):
    return " ".join(num(x) for x in v)


def cylinder_between(p, radius):
    """A cylinder from the frame's origin to p: (origin xyz, rpy, length)."""
    p = np.asarray(p, dtype=float)
    length = float(np.linalg.norm(p))
    if length < 1e-9:
        return None
    z = p / length
    x = np.cross([0, 0, 1], z) if abs(z[2]) < 0.99 else np.array([1.0, 0, 0])
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    return p / 2, rpy(np.column_stack([x, y, z])), length


def solid_cylinder(mass, radius, length):
    """Uniform solid cylinder along z about its centre: (ixx, iyy, izz)."""
    side = mass * (3 * radius ** 2 + length ** 2) / 12
    return side, side, mass * radius ** 2 / 2


class Writer:
    def __init__(self, name, comment, drake=False):
        namespace = ' xmlns:drake="http://drake.mit.edu"' if drake else ""
        self.lines = ['<?xml version="1.0"?>', "<!--", comment.strip("\n"), "-->", f'<robot name="{name}"{namespace}>']
        self.materials = set()
        self.transmissions = []

    def transmission(self, joint, rotor_inertia, gear_ratio):
        """A motor on `joint` (Drake's URDF extension): the joint sees rotor_inertia * gear_ratio^2 more inertia."""
        self.transmissions.append(
            f'  <transmission name="{joint}_transmission"><type>transmission_interface/SimpleTransmission</type>'
            f'<joint name="{joint}"/>\n    <actuator name="{joint}_motor"><mechanicalReduction>{num(gear_ratio)}'
            f'</mechanicalReduction><drake:rotor_inertia value="{num(rotor_inertia)}"/>'
            f'<drake:gear_ratio value="{num(gear_ratio)}"/></actuator></transmission>')

    def material(self, name, rgba):
        if name not in self.materials:
            self.lines.append(f'  <material name="{name}"><color rgba="{rgba}"/></material>')
            self.materials.add(name)

    def link(self, name, mass=None, com=None, tensor=None, visuals=()):
        self.lines.append(f'  <link name="{name}">')
        if mass is not None:
            t = np.asarray(tensor)
            self.lines.append(
                f'    <inertial><origin xyz="{vec(com)}" rpy="0 0 0"/><mass value="{num(mass)}"/>'
                f'<inertia ixx="{num(t[0, 0])}" ixy="{num(t[0, 1])}" ixz="{num(t[0, 2])}" iyy="{num(t[1, 1])}" '
                f'iyz="{num(t[1, 2])}" izz="{num(t[2, 2])}"/></inertial>')
        for geometry, xyz, angles, material in visuals:
            self.lines.append(
                f'    <visual><origin xyz="{vec(xyz)}" rpy="{vec(angles)}"/><geometry>{geometry}</geometry>'
                f'<material name="{material}"/></visual>')
        self.lines.append("  </link>")

    def joint(self, name, kind, parent, child, xyz, angles, lower=None, upper=None, effort=0, velocity=0,
              damping=0.0, friction=0.0):
        self.lines.append(f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                          f'<origin xyz="{vec(xyz)}" rpy="{vec(angles)}"/>')
        if kind != "fixed":
            self.lines.append('    <axis xyz="0 0 1"/>')
            if kind != "continuous":
                self.lines.append(f'    <limit lower="{num(lower)}" upper="{num(upper)}" effort="{num(effort)}" '
                                  f'velocity="{num(velocity)}"/>')
            if damping or friction:
                self.lines.append(f'    <dynamics damping="{num(damping)}" friction="{num(friction)}"/>')
        self.lines.append("  </joint>")

    def save(self, file_name):
        self.lines += self.transmissions
        self.lines.append("</robot>")
        with open(os.path.join(OUT, file_name), "w") as out:
            out.write("\n".join(self.lines) + "\n")


def link_visuals(next_origin, radius, material, joint_kind="revolute", joint_length=None):
    """A drum on the joint axis (z) and a cylinder to the next joint's origin."""
    visuals = []
    if joint_kind == "revolute":
        length = joint_length or 2.4 * radius
        visuals.append((f'<cylinder radius="{num(radius * 1.1)}" length="{num(length)}"/>', (0, 0, 0), (0, 0, 0),
                        "joint"))
    else:
        visuals.append((f'<box size="{num(radius * 2)} {num(radius * 2)} {num(radius * 2)}"/>', (0, 0, 0), (0, 0, 0),
                        "joint"))
    segment = cylinder_between(next_origin, radius)
    if segment:
        centre, angles, length = segment
        visuals.append((f'<cylinder radius="{num(radius)}" length="{num(length)}"/>', centre, angles, material))
    return visuals


def standard_dh_robot(writer, rows, links, radii, material, tool_name="tool"):
    """rows: (kind, theta0, d, a, alpha, lower, upper, effort, velocity, damping, friction); links: (m, com, I) in
    DH frame i (standard DH)."""
    n = len(rows)
    base = [(f'<cylinder radius="{num(radii[0] * 1.4)}" length="0.04"/>', (0, 0, -0.02), (0, 0, 0), "base")]
    column = cylinder_between((0, 0, rows[0][2]), radii[0])  # up to joint 1's origin
    if column:
        base.append((f'<cylinder radius="{num(radii[0])}" length="{num(column[2])}"/>', column[0], column[1], "base"))
    writer.link("base_link", visuals=base)
    for i, row in enumerate(rows):
        kind, theta0, d, a, alpha = row[:5]
        after = (np.array([a, 0, 0]), rx(alpha))  # Tx(a_i) Rx(alpha_i): link frame -> DH frame i
        mass, com, tensor = links[i]
        r_after = after[1]
        com_link = after[0] + r_after @ np.asarray(com, dtype=float)
        tensor_link = r_after @ np.asarray(tensor, dtype=float) @ r_after.T
        if i + 1 < n:
            _, theta_next, d_next = rows[i + 1][:3]
            next_origin = after[0] + r_after @ np.array([0, 0, d_next])
        else:
            next_origin = after[0]
        writer.link(f"link{i + 1}", mass, com_link, tensor_link,
                    link_visuals(next_origin, radii[i], material, "revolute" if kind != "prismatic" else "prismatic"))
        if i == 0:
            xyz, rot = np.array([0.0, 0, 0]), np.eye(3)
        else:
            pa, palpha = rows[i - 1][3], rows[i - 1][4]
            xyz, rot = np.array([pa, 0.0, 0]), rx(palpha)
        origin_rot = rot @ rz(theta0)
        origin_xyz = xyz + rot @ np.array([0, 0, d])
        lower, upper, effort, velocity, damping, friction = row[5:]
        writer.joint(f"joint{i + 1}", kind, "base_link" if i == 0 else f"link{i}", f"link{i + 1}", origin_xyz,
                     rpy(origin_rot), lower, upper, effort, velocity, damping, friction)
    last = rows[-1]
    writer.link(tool_name)
    writer.joint(f"{tool_name}_fixed", "fixed", f"link{n}", tool_name, (last[3], 0, 0), rpy(rx(last[4])))


def puma560():
    deg = math.pi / 180
    # Corke's standard DH table of makePuma560() (core/armlab/kinematics/models.cpp).
    dh = [(0, 0, math.pi / 2, -160, 160), (0, 0.4318, 0, -45, 225), (0.15005, 0.0203, -math.pi / 2, -225, 45),
          (0.4318, 0, math.pi / 2, -110, 170), (0, 0, -math.pi / 2, -100, 100), (0, 0, 0, -266, 266)]
    # Corke & Armstrong-Helouvry 1994 as in mdl_puma560 (core/armlab/model/robot_library.cpp): mass, centre of
    # mass in DH frame i, principal inertias about it, motor inertia, gear ratio, motor viscous, Coulomb +/-.
    table = [(0.0, (0, 0, 0), (0, 0.35, 0), 200e-6, -62.6111, 1.48e-3, 0.395, -0.435),
             (17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539), 200e-6, 107.815, 0.817e-3, 0.126, -0.071),
             (4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.0125), 200e-6, -53.7063, 1.38e-3, 0.132, -0.105),
             (0.82, (0, 0.019, 0), (1.8e-3, 1.3e-3, 1.8e-3), 33e-6, 76.0364, 71.2e-6, 11.2e-3, -16.9e-3),
             (0.34, (0, 0, 0), (0.3e-3, 0.4e-3, 0.3e-3), 33e-6, 71.923, 82.6e-6, 9.26e-3, -14.5e-3),
             (0.09, (0, 0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3), 33e-6, 76.686, 36.7e-6, 3.96e-3, -10.5e-3)]
    rows, links = [], []
    for (d, a, alpha, lo, hi), (m, c, inertia, jm, gear, b, tcp, tcn) in zip(dh, table):
        viscous = b * gear ** 2
        coulomb = abs(gear) * 0.5 * (abs(tcp) + abs(tcn))
        rows.append(("revolute", 0.0, d, a, alpha, lo * deg, hi * deg, 0, 0, viscous, coulomb))
        links.append((m, c, np.diag(inertia)))
    w = Writer("puma560", """
PUMA 560, written for ArmLab by scripts/make_robot_urdfs.py.
Kinematics: the standard DH table of P. Corke's Robotics Toolbox (mdl_puma560), with its joint limits (degrees:
q1 +/-160, q2 -45..225, q3 -225..45, q4 -110..170, q5 +/-100, q6 +/-266).
Inertial parameters: P. Corke and B. Armstrong-Helouvry, "A search for consensus among model parameters reported
for the PUMA 560 robot", ICRA 1994, as in mdl_puma560 (masses 0, 17.4, 4.8, 0.82, 0.34, 0.09 kg; centres of mass and
principal inertias in the DH link frames). Link 1 has no mass and only I_yy = 0.35 kg m^2 (Armstrong's inertia about
the joint axis); link 3's principal moments violate the triangle inequality (0.066 + 0.0125 < 0.086): kept as
published, the importer lists it as a warning.
Friction (<dynamics>): joint-side values of the same source, viscous B G^2 and Coulomb |G| (|Tc+| + |Tc-|)/2 (the
toolbox's Coulomb friction is asymmetric; ArmLab's (thesis C2) is symmetric, so this is the mean).
Motors (<transmission>, Drake's URDF extension, read by ArmLab's importer): rotor inertia J_m = 200e-6 (joints 1-3)
and 33e-6 kg m^2 (4-6) with gear ratios G = -62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686, so each joint
sees J_m G^2 = 0.784, 2.325, 0.577, 0.191, 0.171, 0.194 kg m^2 more inertia, as the DH-coded robot 'puma560'.
Tools that ignore transmissions (KDL's parser, DART, MuJoCo) read the rigid links only: without the rotors the wrist
moves 4e-5 kg m^2 against a motor friction referred to the joint of 0.22 N m s, stiffer than RK4 at 1 ms.
Effort and velocity limits: not published there (0). Visual geometry: cylinders along the DH segments, sizes ours.
""", drake=True)
    w.material("base", "0.25 0.25 0.28 1")
    w.material("joint", "0.3 0.3 0.33 1")
    w.material("link", "0.78 0.78 0.8 1")
    standard_dh_robot(w, rows, links, [0.09, 0.07, 0.055, 0.04, 0.035, 0.03], "link")
    for j, row in enumerate(table):
        w.transmission(f"joint{j + 1}", row[3], row[4])
    w.save("puma560.urdf")


def scara():
    pi = math.pi
    # Table 3.2 geometry (makeScara(): a1 = 1, d1 = 0.1, a2 = 1, d4 = 1, alpha3 = pi, stroke 0..15 m) and the
    # uniform bodies of makeScaraDynamics() (docs/serial_chains.md): masses 10, 6, 0, 3 kg.
    rows = [("revolute", 0.0, 0.1, 1.0, 0.0, -pi, pi, 0, 0, 1.0, 1.0),
            ("revolute", 0.0, 0.0, 1.0, 0.0, -pi, pi, 0, 0, 1.0, 1.0),
            ("prismatic", 0.0, 0.0, 0.0, pi, 0.0, 15.0, 0, 0, 1.0, 1.0),
            ("revolute", 0.0, 1.0, 0.0, 0.0, -pi, pi, 0, 0, 1.0, 1.0)]
    bar = lambda m: np.diag([m * (0.1 ** 2 + 0.1 ** 2) / 12, m * (1 + 0.1 ** 2) / 12, m * (1 + 0.1 ** 2) / 12])
    links = [(10.0, (-0.5, 0, 0), bar(10.0)), (6.0, (-0.5, 0, 0), bar(6.0)), (0.0, (0, 0, 0), np.zeros((3, 3)))]
    # Link 4: a 2 kg quill (r = 0.02 m, 1 m, from frame 4 up to frame 3) and a 1 kg tool (r = 0.05 m, 0.1 m below
    # the flange); combined about the common centre (0, 0, -0.3167) in frame 4, whose z points down.
    quill_c, tool_c = np.array([0, 0, -0.5]), np.array([0, 0, 0.05])
    centre = (2 * quill_c + 1 * tool_c) / 3
    def shifted(m, c, radius, length):
        ixx, iyy, izz = solid_cylinder(m, radius, length)
        d = c - centre
        return np.diag([ixx, iyy, izz]) + m * (d @ d * np.eye(3) - np.outer(d, d))
    links.append((3.0, centre, shifted(2.0, quill_c, 0.02, 1.0) + shifted(1.0, tool_c, 0.05, 0.1)))
    w = Writer("scara", """
The 4-DOF SCARA of the thesis (Table 3.2, section 3.3.5), written for ArmLab by scripts/make_robot_urdfs.py.
Kinematics: Table 3.2 (a1 = 1 m, d1 = 0.1 m, a2 = 1 m, alpha3 = pi with the stroke d3 in 0..15 m, d4 = 1 m); the
thesis gives no revolute limits, +/-pi here as in makeScara().
Inertial parameters: the thesis gives none; these are the uniform bodies of ArmLab's 'scara' model
(docs/serial_chains.md): link 1 a 10 kg solid bar 1 x 0.1 x 0.1 m, link 2 the same bar at 6 kg, link 3 massless (the
quill belongs to link 4), link 4 a 2 kg quill (solid cylinder r = 0.02 m, 1 m) plus a 1 kg tool (r = 0.05 m, 0.1 m):
3 kg about (0, 0, -0.3167) m in DH frame 4.
Friction: v = p = 1 per joint (Table 2.2's values; N s/m and N for d3). Gravity (not part of URDF): 9.8 m/s^2 along
-z in ArmLab's model, 9.81 when this file is imported with the default gravity.
Visual geometry: ours.
""")
    w.material("base", "0.25 0.25 0.28 1")
    w.material("joint", "0.3 0.3 0.33 1")
    w.material("link", "0.2 0.45 0.8 1")
    standard_dh_robot(w, rows, links, [0.06, 0.05, 0.03, 0.025], "link")
    w.save("scara.urdf")


def ur5e():
    pi = math.pi
    # Universal Robots, "DH parameters for calculations of kinematics and dynamics" (support article, UR5e row).
    d = [0.1625, 0, 0, 0.1333, 0.0997, 0.0996]
    a = [0, -0.425, -0.3922, 0, 0, 0]
    alpha = [pi / 2, 0, 0, pi / 2, -pi / 2, 0]
    mass = [3.761, 8.058, 2.846, 1.37, 1.3, 0.365]
    com = [(0, -0.02561, 0.00193), (0.2125, 0, 0.11336), (0.15, 0.0, 0.0265), (0, -0.0018, 0.01634),
           (0, 0.0018, 0.01634), (0, 0, -0.001159)]
    # UR5e data sheet: joint ranges +/-360 deg, speeds 180 deg/s, rated torques 150, 150, 150, 28, 28, 28 N m.
    effort = [150, 150, 150, 28, 28, 28]
    # Inertia tensors: UR's table has none. Ours: uniform solid cylinders about the centre of mass, axis along the
    # DH frame's z, radius and length below (the upper arm and forearm along x instead: their long dimension).
    shapes = [(0.06, 0.15, "z"), (0.054, 0.425, "x"), (0.045, 0.392, "x"), (0.045, 0.12, "z"), (0.045, 0.12, "z"),
              (0.038, 0.04, "z")]
    links = []
    for m, c, (radius, length, axis) in zip(mass, com, shapes):
        ixx, iyy, izz = solid_cylinder(m, radius, length)
        tensor = np.diag([ixx, iyy, izz]) if axis == "z" else np.diag([izz, ixx, iyy])
        links.append((m, c, tensor))
    rows = [("revolute", 0.0, d[i], a[i], alpha[i], -2 * pi, 2 * pi, effort[i], pi, 0.0, 0.0) for i in range(6)]
    w = Writer("ur5e", """
A UR5e-like 6-joint arm, written for ArmLab by scripts/make_robot_urdfs.py from Universal Robots' published numbers.
Kinematics, masses and centres of mass: Universal Robots, "DH parameters for calculations of kinematics and dynamics"
(UR5e): d = 0.1625, 0, 0, 0.1333, 0.0997, 0.0996 m; a = 0, -0.425, -0.3922, 0, 0, 0 m; alpha = pi/2, 0, 0, pi/2,
-pi/2, 0; masses 3.761, 8.058, 2.846, 1.37, 1.3, 0.365 kg; centres of mass in the DH link frames (0, -0.02561,
0.00193), (0.2125, 0, 0.11336), (0.15, 0, 0.0265), (0, -0.0018, 0.01634), (0, 0.0018, 0.01634), (0, 0, -0.001159) m.
Limits: UR5e data sheet (joint ranges +/-360 deg, 180 deg/s, rated torques 150, 150, 150, 28, 28, 28 N m).
Inertia tensors: not in UR's table; ours: uniform solid cylinders about each centre of mass (radius, length in m:
shoulder 0.06, 0.15 along z; upper arm 0.054, 0.425 and forearm 0.045, 0.392 along x; wrists 0.045, 0.12 and
0.038, 0.04 along z). No friction (UR publishes none). Visual geometry: ours. Not a UR product file.
""")
    w.material("base", "0.25 0.25 0.28 1")
    w.material("joint", "0.2 0.5 0.75 1")
    w.material("link", "0.82 0.83 0.85 1")
    standard_dh_robot(w, rows, links, [0.06, 0.054, 0.045, 0.045, 0.045, 0.038], "link", tool_name="flange")
    w.save("ur5e.urdf")


def panda_like():
    pi = math.pi
    # Franka Emika, robot and interface specifications: modified (Craig) DH parameters, flange d = 0.107 m.
    a = [0, 0, 0, 0.0825, -0.0825, 0, 0.088]
    d = [0.333, 0, 0.316, 0, 0.384, 0, 0]
    alpha = [0, -pi / 2, pi / 2, pi / 2, -pi / 2, pi / 2, pi / 2]
    lower = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    upper = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
    effort = [87, 87, 87, 87, 12, 12, 12]
    velocity = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
    # Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, "Dynamic identification of the Franka Emika Panda robot with
    # retrieval of feasible parameters using penalty-based optimization", IEEE RA-L 4(4), 2019: masses and centres
    # of mass in the modified-DH link frames.
    mass = [4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522]
    com = [(3.875e-03, 2.081e-03, -0.1750), (-3.141e-03, -2.872e-02, 3.495e-03),
           (2.7518e-02, 3.9252e-02, -6.6502e-02), (-5.317e-02, 1.04419e-01, 2.7454e-02),
           (-1.1953e-02, 4.1065e-02, -3.8437e-02), (6.0149e-02, -1.4117e-02, -1.0517e-02),
           (1.0517e-02, -4.252e-03, 6.1597e-02)]
    shapes = [(0.06, 0.28), (0.06, 0.12), (0.055, 0.2), (0.055, 0.12), (0.05, 0.25), (0.045, 0.1), (0.04, 0.08)]
    w = Writer("panda_like", """
A Franka-Panda-like 7-joint arm, written for ArmLab by scripts/make_robot_urdfs.py.
Kinematics and limits: Franka Emika's published modified (Craig) DH parameters (a = 0, 0, 0, 0.0825, -0.0825, 0,
0.088 m; d = 0.333, 0, 0.316, 0, 0.384, 0, 0 m; alpha = 0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2; flange 0.107 m along
z7), joint ranges (rad) -2.8973..2.8973, -1.7628..1.7628, -2.8973..2.8973, -3.0718..-0.0698, -2.8973..2.8973,
-0.0175..3.7525, -2.8973..2.8973, torques 87 (joints 1-4) and 12 N m, speeds 2.175 and 2.61 rad/s.
Masses and centres of mass (link frames): C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic
identification of the Franka Emika Panda robot with retrieval of feasible parameters using penalty-based
optimization", IEEE RA-L 4(4):4147-4154, 2019: 4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555,
0.735522 kg.
Inertia tensors: ours, uniform solid cylinders about each centre of mass with their axis along the link frame's z
(radius, length in m: 0.06 0.28, 0.06 0.12, 0.055 0.2, 0.055 0.12, 0.05 0.25, 0.045 0.1, 0.04 0.08). The tensors that
circulate with these masses in URDF descriptions are not positive semi-definite about the centre of mass for links
3, 4 and 6 (ArmLab's importer rejects such a file), so they are not used. No friction (the paper's friction model is
a sigmoid, not ArmLab's (C2)). Visual geometry: ours. Not a Franka product file.
""")
    w.material("base", "0.9 0.9 0.92 1")
    w.material("joint", "0.15 0.15 0.17 1")
    w.material("link", "0.93 0.93 0.95 1")
    w.link("link0", visuals=[('<cylinder radius="0.08" length="0.14"/>', (0, 0, 0.07), (0, 0, 0), "base"),
                             ('<cylinder radius="0.06" length="0.333"/>', (0, 0, 0.1665), (0, 0, 0), "base")])
    for i in range(7):
        ixx, iyy, izz = solid_cylinder(mass[i], *shapes[i])
        if i + 1 < 7:
            next_origin = (a[i + 1], -d[i + 1] * math.sin(alpha[i + 1]), d[i + 1] * math.cos(alpha[i + 1]))
        else:
            next_origin = (0, 0, 0.107)
        w.link(f"link{i + 1}", mass[i], com[i], np.diag([ixx, iyy, izz]),
               link_visuals(next_origin, shapes[i][0], "link"))
        origin = (a[i], -d[i] * math.sin(alpha[i]), d[i] * math.cos(alpha[i]))
        w.joint(f"joint{i + 1}", "revolute", f"link{i}", f"link{i + 1}", origin, (alpha[i], 0, 0), lower[i], upper[i],
                effort[i], velocity[i])
    w.link("flange")
    w.joint("flange_fixed", "fixed", "link7", "flange", (0, 0, 0.107), (0, 0, 0))
    w.save("panda_like.urdf")


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    puma560()
    scara()
    ur5e()
    panda_like()
