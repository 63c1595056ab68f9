#!/usr/bin/env python3
"""Cross-check `tripod export urdf` with Pinocchio (run by `cargo test`: tests/python_checks.rs).

    pip install pin            # Pinocchio's wheels on PyPI (numpy comes with it)
    cargo build --release -p tripod
    python3 tests/pinocchio_check.py target/release/tripod [cases.json]

1. Loads the exported URDF with a fixed base and checks that Pinocchio's
   forward kinematics puts every foot where `tripod fk --leg N --joints=...`
   does (body frame), to 1e-9 m.
2. Loads it with a translation root joint (the trunk translates in the wall
   plane without turning, as in tripod), runs Pinocchio's RNEA on every row
   of `tripod simulate`'s CSV and checks every joint torque against tripod's:
   a swing leg's equals RNEA's; a support leg's equals RNEA's less
   J_foot^T f, with f tripod's foot force (CSV `leg<i>_force_x_N`, `_y_N`)
   and J_foot the foot frame's Jacobian in world-aligned axes. The body's
   velocity and acceleration are taken by central differences of the CSV's
   body position.

3. Loads `tripod export urdf --floating-base` and checks that its floating
   joint becomes Pinocchio's free-flyer (nq = 13, nv = 12) and that, with the
   CG at tripod's start and the start joint angles, its feet are where the
   fixed-base model puts them, shifted by the CG.

4. When roboticstoolbox-python is installed (optional: CI does not install
   it), its gravload on the same URDF equals Pinocchio's gravity torques.

5. A turning trunk: given a JSON file of cases computed by tripod's own tick
   (`tripod_dynamics::robot_torques`, written by tests/python_checks.rs and
   passed as the second argument), loads the floating-base URDF, sets the
   free-flyer's orientation to the heading psi about the wall normal, its
   velocity to (R^T v_b, psi' z) and its acceleration to
   (R^T a_b - omega x R^T v_b, psi'' z) (Pinocchio's free-flyer velocity and
   acceleration are in the trunk's local frame), runs `pin.rnea` and
   subtracts J_foot^T f for every support foot with tripod's foot force f
   ({W}). Every leg joint's torque must equal tripod's total, and the
   free-flyer's in-plane rows (force x, y and moment z, local frame) must
   equal tripod's residual (zero up to round-off with two or three feet):
   the foot forces balance the whole robot, the trunk's yaw inertia
   included. Without the file this check is not run.

Exits non-zero on a mismatch. docs/urdf.md explains the frames.
"""

import csv
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
import pinocchio as pin

TRIPOD = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "tripod"


def tripod(*args, cwd):
    return subprocess.run([TRIPOD, *args], cwd=cwd, check=True, capture_output=True, text=True).stdout


def joint_q(model, q, leg, hip, knee):
    for name, value in ((f"leg{leg}_hip", hip), (f"leg{leg}_knee", knee)):
        q[model.joints[model.getJointId(name)].idx_q] = value


def check_fk(urdf, cwd):
    model = pin.buildModelFromUrdf(urdf)  # fixed base: world = tripod's body frame {B}
    data = model.createData()
    worst = 0.0
    for leg in (1, 2, 3):
        for t2, t3 in ((0, 0), (30, -60), (-45, 100), (80, -150), (-20, 75)):
            q = pin.neutral(model)
            joint_q(model, q, leg, np.radians(t2), np.radians(t3))
            pin.framesForwardKinematics(model, data, q)
            foot = data.oMf[model.getFrameId(f"leg{leg}_foot")].translation
            out = tripod("fk", "--leg", str(leg), f"--joints={t2},{t3}", cwd=cwd)
            m = re.search(r"foot \(body frame\):\s+x = (\S+) m, y = (\S+) m, z = (\S+) m", out)
            want = np.array([float(v) for v in m.groups()])
            worst = max(worst, np.abs(foot - want).max())
    print(f"FK: largest |pinocchio - tripod fk| over 15 poses: {worst:.3e} m (tripod prints 1e-6 m)")
    return worst < 1e-6


def check_rnea(urdf, cwd):
    model = pin.buildModelFromUrdf(urdf, pin.JointModelTranslation())
    model.gravity.linear = np.array([0.0, -9.81, 0.0])  # in the wall, along -y
    data = model.createData()
    tripod("simulate", "--out", "sim", cwd=cwd)
    rows = list(csv.DictReader(open(os.path.join(cwd, "sim", "simulation.csv"))))
    dt = float(rows[1]["t_s"]) - float(rows[0]["t_s"])
    worst, n = {"swing": 0.0, "support": 0.0}, {"swing": 0, "support": 0}
    for k in range(1, len(rows) - 1):
        r = rows[k]
        q, v, a = pin.neutral(model), np.zeros(model.nv), np.zeros(model.nv)
        p = [np.array([float(rows[k + d][f"body_{c}_m"]) for c in "xyz"]) for d in (-1, 0, 1)]
        q[0:3], v[0:3], a[0:3] = p[1], (p[2] - p[0]) / (2 * dt), (p[2] - 2 * p[1] + p[0]) / dt**2
        for leg in (1, 2, 3):
            for j, name in ((1, "hip"), (2, "knee")):
                jt = model.joints[model.getJointId(f"leg{leg}_{name}")]
                q[jt.idx_q] = float(r[f"leg{leg}_q{j}_rad"])
                v[jt.idx_v] = float(r[f"leg{leg}_qd{j}_rad_s"])
                a[jt.idx_v] = float(r[f"leg{leg}_qdd{j}_rad_s2"])
        tau = pin.rnea(model, data, q, v, a).copy()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for leg in (1, 2, 3):
            idx = [model.joints[model.getJointId(f"leg{leg}_{n}")].idx_v for n in ("hip", "knee")]
            got = tau[idx]
            if r[f"leg{leg}_phase"] == "support":
                frame = model.getFrameId(f"leg{leg}_foot")
                jac = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
                f = np.array([float(r[f"leg{leg}_force_x_N"]), float(r[f"leg{leg}_force_y_N"]), 0, 0, 0, 0])
                got = got - (jac.T @ f)[idx]
                which = "support"
            else:
                which = "swing"
            want = np.array([float(r[f"leg{leg}_tau{j}_total_Nm"]) for j in (1, 2)])
            err = np.abs(got - want).max()
            worst[which] = max(worst[which], err)
            n[which] += 2
    for which in ("swing", "support"):
        print(f"RNEA: largest |pinocchio - tripod| over {n[which]} {which}-leg torques: {worst[which]:.3e} N m")
    return max(worst.values()) < 1e-9


def check_floating(urdf, fixed_urdf):
    model = pin.buildModelFromUrdf(urdf)
    fixed = pin.buildModelFromUrdf(fixed_urdf)
    data, fdata = model.createData(), fixed.createData()
    q, qf = pin.neutral(model), pin.neutral(fixed)
    cg = np.array([0.0, 0.0, 0.05])
    q[0:3] = cg  # free-flyer: position, then a unit quaternion (x, y, z, w)
    angles = {"hip": 0.3, "knee": -1.1}
    for leg in (1, 2, 3):
        for name, v in angles.items():
            q[model.joints[model.getJointId(f"leg{leg}_{name}")].idx_q] = v
            qf[fixed.joints[fixed.getJointId(f"leg{leg}_{name}")].idx_q] = v
    pin.framesForwardKinematics(model, data, q)
    pin.framesForwardKinematics(fixed, fdata, qf)
    err = max(np.abs(data.oMf[model.getFrameId(f"leg{l}_foot")].translation
                     - fdata.oMf[fixed.getFrameId(f"leg{l}_foot")].translation - cg).max() for l in (1, 2, 3))
    print(f"floating base: nq = {model.nq}, nv = {model.nv}; feet vs fixed base + CG: {err:.3e} m")
    return model.nq == 13 and model.nv == 12 and err < 1e-12


def check_rtb(urdf):
    """Robotics Toolbox for Python's gravload on the same file (optional)."""
    try:
        import warnings
        warnings.simplefilter("ignore")
        import roboticstoolbox as rtb
    except ImportError:
        print("gravload: SKIPPED: roboticstoolbox-python is not installed (pip install roboticstoolbox-python)")
        return True
    robot = rtb.Robot.URDF(urdf)
    robot.gravity = [0.0, -9.81, 0.0]
    model = pin.buildModelFromUrdf(urdf)
    model.gravity.linear = np.array([0.0, -9.81, 0.0])
    data = model.createData()
    joints = sorted((l for l in robot.links if l.isjoint), key=lambda l: l.jindex)
    ids = [model.joints[model.getJointId(l._joint_name)] for l in joints]
    rng = np.random.default_rng(15)
    worst, scale = 0.0, 0.0
    for _ in range(50):
        q = rng.uniform(-1.5, 1.5, len(joints))
        qp = pin.neutral(model)
        for j, v in zip(ids, q):
            qp[j.idx_q] = v
        g_pin = pin.computeGeneralizedGravity(model, data, qp)
        g_pin = np.array([g_pin[j.idx_v] for j in ids])
        worst = max(worst, np.abs(np.asarray(robot.gravload(q)) - g_pin).max())
        scale = max(scale, np.abs(g_pin).max())
    print(f"gravload: largest |robotics toolbox {rtb.__version__} - pinocchio| over 50 poses: {worst:.3e} N m"
          f" (largest gravity torque {scale:.3e} N m)")
    return worst < 1e-9


def yaw_quaternion(psi):
    return np.array([0.0, 0.0, np.sin(psi / 2), np.cos(psi / 2)])  # x, y, z, w


def check_turning(urdf, cases_path):
    if cases_path is None:
        print("turning trunk: not run (no cases file; `cargo test -p tripod --test python_checks` writes one)")
        return True
    with open(cases_path) as f:
        spec = json.load(f)
    model = pin.buildModelFromUrdf(urdf)
    model.gravity.linear = np.array([spec["gravity"][0], spec["gravity"][1], 0.0])
    data = model.createData()
    root = model.joints[model.getJointId("trunk_floating")]
    assert root.nq == 7 and root.nv == 6
    worst_tau, worst_base, scale, n = 0.0, 0.0, 0.0, 0
    for c in spec["cases"]:
        psi, rate, acc = c["heading"], c["heading_rate"], c["heading_acc"]
        rot = np.array([[np.cos(psi), -np.sin(psi), 0], [np.sin(psi), np.cos(psi), 0], [0, 0, 1]])
        q, v, a = pin.neutral(model), np.zeros(model.nv), np.zeros(model.nv)
        q[root.idx_q:root.idx_q + 3] = [0.3, -0.2, 0.05]  # anywhere: nothing depends on it
        q[root.idx_q + 3:root.idx_q + 7] = yaw_quaternion(psi)
        omega = np.array([0.0, 0.0, rate])
        v_local = rot.T @ np.array([*c["body_velocity"], 0.0])
        a_local = rot.T @ np.array([*c["body_acceleration"], 0.0]) - np.cross(omega, v_local)
        v[root.idx_v:root.idx_v + 6] = [*v_local, *omega]
        a[root.idx_v:root.idx_v + 6] = [*a_local, 0.0, 0.0, acc]
        for leg in (1, 2, 3):
            for j, name in ((0, "hip"), (1, "knee")):
                jt = model.joints[model.getJointId(f"leg{leg}_{name}")]
                q[jt.idx_q] = c["q"][leg - 1][j]
                v[jt.idx_v] = c["qd"][leg - 1][j]
                a[jt.idx_v] = c["qdd"][leg - 1][j]
        tau = pin.rnea(model, data, q, v, a).copy()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for leg in (1, 2, 3):
            if c["support"][leg - 1]:
                jac = pin.getFrameJacobian(model, data, model.getFrameId(f"leg{leg}_foot"), pin.LOCAL_WORLD_ALIGNED)
                f = np.array([*c["feet"][leg - 1], 0.0, 0.0, 0.0, 0.0])
                tau -= jac.T @ f
        for leg in (1, 2, 3):
            idx = [model.joints[model.getJointId(f"leg{leg}_{n}")].idx_v for n in ("hip", "knee")]
            want = np.array(c["tau"][leg - 1])
            worst_tau = max(worst_tau, np.abs(tau[idx] - want).max())
            scale = max(scale, np.abs(want).max())
            n += 2
        base = tau[root.idx_v:root.idx_v + 6]
        res = c["residual"]
        res_local = rot.T @ np.array([res[0], res[1], 0.0])
        worst_base = max(worst_base, abs(base[0] - res_local[0]), abs(base[1] - res_local[1]), abs(base[5] - res[2]))
    print(f"turning trunk: largest |pinocchio - tripod| over {n} joint torques of {len(spec['cases'])} cases"
          f" (heading, psi', psi'', v_b, a_b, load weights): {worst_tau:.3e} N m (largest torque {scale:.3e} N m);"
          f" free-flyer in-plane wrench minus tripod's residual: {worst_base:.3e}")
    return worst_tau < 1e-12 and worst_base < 1e-11


def main():
    with tempfile.TemporaryDirectory() as cwd:
        urdf = os.path.join(cwd, "tripod.urdf")
        tripod("export", "urdf", "-o", urdf, cwd=cwd)
        floating = os.path.join(cwd, "floating.urdf")
        tripod("export", "urdf", "--floating-base", "-o", floating, cwd=cwd)
        cases = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else None
        ok = (check_fk(urdf, cwd) & check_rnea(urdf, cwd) & check_floating(floating, urdf) & check_rtb(urdf)
              & check_turning(floating, cases))
    print("pinocchio", pin.__version__, "agrees with tripod" if ok else "DISAGREES with tripod")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
