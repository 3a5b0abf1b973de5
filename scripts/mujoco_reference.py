#!/usr/bin/env python3
"""MuJoCo reference data for symdyn's MJCF reader (tests/mjcf_mujoco.rs).

Two steps, both writing into tests/data/mjcf/:

  strip MENAGERIE   copy the checked-in models out of a MuJoCo Menagerie
                    checkout, mesh-free (mesh assets, mesh geoms and texture
                    files dropped), with each robot's LICENSE; checks that the
                    compiled bodies, inertias and joints are unchanged.
  fixtures          (the default) MuJoCo's rigid-body dynamics of each
                    checked-in model at random states with a fixed seed, one
                    JSON file per model (reference.json beside the model).

Needs the MuJoCo Python bindings:

  python3 -m venv .venv && .venv/bin/pip install mujoco
  .venv/bin/python scripts/mujoco_reference.py            # fixtures
  .venv/bin/python scripts/mujoco_reference.py strip ../mujoco_menagerie

The fixtures hold MuJoCo's terms with every constraint (contacts, limits,
equalities, friction loss), passive force (springs, dampers, gravity
compensation, fluid) and actuator disabled, gravity kept, and the joints'
armature kept (MuJoCo adds it to M's diagonal); the same quantities with the
armature zeroed are given where they differ (see FIELDS below).
"""

import json
import os
import re
import shutil
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data", "mjcf")

# (Menagerie directory, model file, states drawn)
MODELS = [
    ("universal_robots_ur5e", "ur5e.xml", 30),
    ("anybotics_anymal_c", "anymal_c.xml", 24),
    ("unitree_h1", "h1.xml", 20),
    ("agility_cassie", "cassie.xml", 16),
]

SEED = 20261222

FIELDS = """\
Each state: qpos (nq), qvel, qacc, tau (= qfrc_applied), all in MuJoCo's
coordinates (free joint: qpos [x y z qw qx qy qz], qvel [v_world, omega_body];
ball joint: qpos [qw qx qy qz], qvel omega in the child frame), and
  M              mj_fullM, armature included (row-major, nv x nv)
  qfrc_bias      C(q, qvel) qvel + g(q) (MuJoCo's RNE at qacc = 0)
  qfrc_inverse   mj_inverse at qacc: M qacc + qfrc_bias
  qacc_forward   mj_forward's acceleration under tau: M^-1 (tau - qfrc_bias)
  qfrc_inverse_armature0, qacc_forward_armature0: the same with every
                 dof_armature zeroed (M without armature is M - diag(armature);
                 qfrc_bias does not depend on it)
  xpos, xquat    every body's world position and orientation [w x y z], by name
"""


def mujoco():
    import mujoco as mj  # noqa: PLC0415 (only the steps that need it import it)

    return mj


# ----------------------------------------------------------------------------
# strip


ELEMENT = re.compile(r"[ \t]*<(geom|mesh|texture)\b([^<>]*?)(/?)>[ \t]*\n?", re.S)
TEXTURE_ATTR = re.compile(r'\s+texture="[^"]*"')


def strip_meshes(text):
    """Drop mesh assets, mesh geoms and file textures from an MJCF text.

    Edits the text (every other line stays as written upstream): removes each
    `<mesh>` asset, each `<geom>` naming a `mesh` (a `<default>` geom never
    does in these files, so the defaults stay), each `<texture>` read from a
    file, and the `texture` attribute of materials. Returns the text and the
    counts of what was dropped.
    """
    dropped = {"mesh assets": 0, "mesh geoms": 0, "texture files": 0}

    def drop(match):
        tag, attrs, closed = match.group(1), match.group(2), match.group(3)
        if tag == "mesh":
            kind = "mesh assets"
        elif tag == "geom" and re.search(r"\bmesh=", attrs):
            kind = "mesh geoms"
        elif tag == "texture" and re.search(r"\bfile=", attrs):
            kind = "texture files"
        else:
            return match.group(0)
        if not closed:
            raise SystemExit(f"<{tag}{attrs}> is not self-closing: not handled")
        dropped[kind] += 1
        return ""

    text = ELEMENT.sub(drop, text)
    text = re.sub(r"<material\b[^<>]*?/?>", lambda m: TEXTURE_ATTR.sub("", m.group(0)), text)
    return text, dropped


def _structure(m):
    """What the dynamics depend on, from a compiled model."""
    return {
        k: np.array(getattr(m, k)).copy()
        for k in [
            "body_parentid", "body_pos", "body_quat", "body_mass", "body_inertia",
            "body_ipos", "body_iquat", "jnt_type", "jnt_bodyid", "jnt_pos",
            "jnt_axis", "jnt_range", "qpos0", "dof_armature", "dof_damping",
        ]
    } | {"nq": m.nq, "nv": m.nv, "nbody": m.nbody}


def strip(menagerie):
    mj = mujoco()
    os.makedirs(DATA, exist_ok=True)
    for directory, name, _ in MODELS:
        src = os.path.join(menagerie, directory, name)
        out_dir = os.path.join(DATA, directory)
        os.makedirs(out_dir, exist_ok=True)
        shutil.copyfile(os.path.join(menagerie, directory, "LICENSE"), os.path.join(out_dir, "LICENSE"))
        with open(src) as f:
            text, dropped = strip_meshes(f.read())
        dst = os.path.join(out_dir, name)
        with open(dst, "w") as f:
            f.write(text)
        stripped = mj.MjModel.from_xml_path(dst)
        try:
            original = mj.MjModel.from_xml_path(src)
        except ValueError as e:  # meshes missing from the checkout
            print(f"{directory}: original not compiled ({e}); inertias not compared")
            original = None
        if original is not None:
            a, b = _structure(original), _structure(stripped)
            for k in a:
                if not np.array_equal(a[k], b[k]):
                    raise SystemExit(f"{directory}: stripping changed {k}")
        checked = "compiled bodies, inertias and joints unchanged" if original is not None else "not compared"
        print(f"{directory}/{name}: dropped {dropped}; nq {stripped.nq} nv {stripped.nv}, "
              f"{stripped.nbody - 1} bodies; {checked}")


# ----------------------------------------------------------------------------
# fixtures


def rigid_body_only(m):
    mj = mujoco()
    d = mj.mjtDisableBit
    m.opt.disableflags |= (
        d.mjDSBL_CONSTRAINT | d.mjDSBL_CONTACT | d.mjDSBL_LIMIT | d.mjDSBL_EQUALITY
        | d.mjDSBL_FRICTIONLOSS | d.mjDSBL_SPRING | d.mjDSBL_DAMPER | d.mjDSBL_ACTUATION
    )
    m.opt.integrator = mj.mjtIntegrator.mjINT_EULER
    m.opt.density = 0.0
    m.opt.viscosity = 0.0
    m.dof_damping[:] = 0
    m.dof_frictionloss[:] = 0
    m.jnt_stiffness[:] = 0
    m.body_gravcomp[:] = 0


def random_unit_quaternion(rng):
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def random_state(m, rng):
    mj = mujoco()
    qpos = np.zeros(m.nq)
    for j in range(m.njnt):
        a = m.jnt_qposadr[j]
        t = int(m.jnt_type[j])
        if t == mj.mjtJoint.mjJNT_FREE:
            qpos[a:a + 3] = rng.uniform(-1.0, 1.0, 3)
            qpos[a + 3:a + 7] = random_unit_quaternion(rng)
        elif t == mj.mjtJoint.mjJNT_BALL:
            qpos[a:a + 4] = random_unit_quaternion(rng)
        else:
            lo, hi = m.jnt_range[j] if m.jnt_limited[j] else (-np.pi, np.pi)
            qpos[a] = rng.uniform(lo, hi)
    qvel = rng.uniform(-2.0, 2.0, m.nv)
    qacc = rng.uniform(-2.0, 2.0, m.nv)
    tau = rng.uniform(-5.0, 5.0, m.nv)
    return qpos, qvel, qacc, tau


def evaluate(m, qpos, qvel, qacc, tau):
    mj = mujoco()
    d = mj.MjData(m)
    d.qpos[:] = qpos
    d.qvel[:] = qvel
    d.qfrc_applied[:] = tau
    mj.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mj.mj_fullM(m, d, M)
    out = {
        "M": M,
        "qfrc_bias": d.qfrc_bias.copy(),
        "qacc_forward": d.qacc.copy(),
        "xpos": d.xpos.copy(),
        "xquat": d.xquat.copy(),
    }
    d.qacc[:] = qacc
    mj.mj_inverse(m, d)
    out["qfrc_inverse"] = d.qfrc_inverse.copy()
    # Self-checks: the terms are what the fixture says they are.
    scale = 1.0 + np.abs(out["qfrc_inverse"]).max() + np.abs(tau).max()
    assert np.abs(M @ out["qacc_forward"] + out["qfrc_bias"] - tau).max() < 1e-10 * scale
    assert np.abs(M @ qacc + out["qfrc_bias"] - out["qfrc_inverse"]).max() < 1e-10 * scale
    assert np.allclose(M, M.T, rtol=0, atol=1e-15 * np.abs(M).max())
    return out


def joint_table(m):
    mj = mujoco()
    kinds = {
        int(mj.mjtJoint.mjJNT_FREE): "free",
        int(mj.mjtJoint.mjJNT_BALL): "ball",
        int(mj.mjtJoint.mjJNT_SLIDE): "slide",
        int(mj.mjtJoint.mjJNT_HINGE): "hinge",
    }
    return [
        {
            "name": mj.mj_id2name(m, mj.mjtObj.mjOBJ_JOINT, j) or "",
            "type": kinds[int(m.jnt_type[j])],
            "body": mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, m.jnt_bodyid[j]) or "",
            "qposadr": int(m.jnt_qposadr[j]),
            "dofadr": int(m.jnt_dofadr[j]),
            # qpos0, MuJoCo's `ref`: the value at which the body sits as modelled
            "ref": [float(x) for x in m.qpos0[m.jnt_qposadr[j]:m.jnt_qposadr[j] + 1]]
            if kinds[int(m.jnt_type[j])] in ("slide", "hinge") else [],
        }
        for j in range(m.njnt)
    ]


def r(x, digits=None):
    """Floats for JSON: inputs exactly (repr), outputs to 13 significant digits."""
    a = np.asarray(x, dtype=float)
    if digits is None:
        return a.tolist()
    return [float(f"{v:.{digits}g}") for v in a.ravel()]


def fixtures():
    mj = mujoco()
    total = 0
    for directory, name, count in MODELS:
        path = os.path.join(DATA, directory, name)
        m = mj.MjModel.from_xml_path(path)
        rigid_body_only(m)
        m0 = mj.MjModel.from_xml_path(path)
        rigid_body_only(m0)
        m0.dof_armature[:] = 0
        armature = m.dof_armature.copy()
        rng = np.random.default_rng(SEED)
        bodies = [mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, b) or "world" for b in range(m.nbody)]
        states = []
        for _ in range(count):
            qpos, qvel, qacc, tau = random_state(m, rng)
            a = evaluate(m, qpos, qvel, qacc, tau)
            b = evaluate(m0, qpos, qvel, qacc, tau)
            # Armature enters M's diagonal only.
            assert np.abs(a["M"] - b["M"] - np.diag(armature)).max() < 1e-14 * (1 + np.abs(a["M"]).max())
            assert np.abs(a["qfrc_bias"] - b["qfrc_bias"]).max() < 1e-12 * (1 + np.abs(a["qfrc_bias"]).max())
            states.append({
                "qpos": r(qpos), "qvel": r(qvel), "qacc": r(qacc), "tau": r(tau),
                "M": r(a["M"], 13),
                "qfrc_bias": r(a["qfrc_bias"], 13),
                "qfrc_inverse": r(a["qfrc_inverse"], 13),
                "qacc_forward": r(a["qacc_forward"], 13),
                "qfrc_inverse_armature0": r(b["qfrc_inverse"], 13),
                "qacc_forward_armature0": r(b["qacc_forward"], 13),
                "xpos": {n: r(a["xpos"][i], 13) for i, n in enumerate(bodies)},
                "xquat": {n: r(a["xquat"][i], 13) for i, n in enumerate(bodies)},
            })
        doc = {
            "model": f"{directory}/{name}",
            "generator": f"scripts/mujoco_reference.py, mujoco {mj.mj_versionString()}, seed {SEED}",
            "fields": FIELDS,
            "disabled": "constraint contact limit equality frictionloss spring damper actuation; "
                        "dof_damping, dof_frictionloss, jnt_stiffness, body_gravcomp, fluid zeroed; "
                        "armature kept",
            "nq": int(m.nq),
            "nv": int(m.nv),
            "gravity": r(m.opt.gravity),
            "dof_armature": r(armature),
            "joints": joint_table(m),
            "bodies": bodies,
            "states": states,
        }
        out = os.path.join(DATA, directory, "reference.json")
        with open(out, "w") as f:
            json.dump(doc, f, separators=(",", ":"))
            f.write("\n")
        size = os.path.getsize(out)
        total += size
        print(f"{out}: {count} states, nq {m.nq} nv {m.nv}, {size} bytes")
    print(f"total {total} bytes")


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "strip":
        if len(sys.argv) != 3:
            raise SystemExit("usage: mujoco_reference.py strip MENAGERIE_DIR")
        strip(sys.argv[2])
    elif len(sys.argv) == 1 or sys.argv[1:] == ["fixtures"]:
        fixtures()
    else:
        raise SystemExit(__doc__)
