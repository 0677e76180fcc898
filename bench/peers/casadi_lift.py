"""liftsim's lifting problem rebuilt in CasADi and solved with IPOPT.

Usage: python casadi_lift.py PLAN.json MODEL_DIR OUT.json [--evaluate-only] [--repeats N]

PLAN.json is a liftsim plan made with `--constant-strength` (its `strength_model` is
`constant`); MODEL_DIR holds `liftsim.urdf` and `liftsim.xml` exported for the plan's task
(`liftsim model --task task.json --format all`). The formulation is liftsim's
(src/plan/problem.rs) with its default settings, rebuilt from those files alone:
- body: segment masses, centres of mass, inertias about y, joint origins and axis signs, the
  container's mass and grip point (the origin of its levelling hinge, or of its weld, in the forearm), each joint's strength (the `effort` limit, liftsim's
  constant strength), the range of motion (`lower`/`upper`) and the collision shapes (heel and
  toe spheres, the segment cylinders standing for liftsim's capsules, the head sphere), all
  from the URDF; the table and shelf tops from the MJCF's `*_surface` geoms;
- derivative bounds: data/body/derivative_bounds.csv, overridden by the task's `[limits]`;
- task: duration, frame count, start and end postures, container size and grip, which surface
  the box rests on, from the plan's resolved `task`.
The box is held level, as liftsim holds it (dynamics/kinematics.rs `container_pose`,
`container_acceleration`): it translates with the grip point of the forearm, its centre at the
grip plus (-grip_offset_m, height/2 - grip_height_m) in world (x, z), and its weight and
inertial force m (a_grip - g) act at that centre (so, off the grip, the hands carry their
couple too); it adds no angular momentum. The URDF's weld is not used for that (it turns the
offset with the forearm); its container link's centre of mass is checked against the task's.
Motion: per joint an 8th-order polynomial theta(s) = sum a_i s^i, s = t/T, its nine monomial
coefficients the NLP variables and the boundary conditions (theta(0), theta(T), zero velocity
at both ends, zero acceleration at T) linear equalities: the same feasible set as liftsim's
Jacobi basis. Objective: trapezoidal sum over the frames of sum_j (tau_j / S_j)^2 [s].
Constraints: every family of liftsim's, each row scaled as liftsim scales it (value <= 0 holds),
at the frames and at the times between them where liftsim held its limits too (plan.json's
`between_frames.held_at_s`).
IPOPT is solved from two starts: the plan's `start_coefficients`, the guess liftsim's SQP began
its winning solve from (same formulation, same start: the fair comparison, `ipopt` in OUT.json),
and the minimum-degree blend theta_I + (theta_F - theta_I)(6s^2 - 8s^3 + 3s^4), a straight path
between the postures that ignores the tables (`ipopt_blend`), to show how much the start matters.

Writes OUT.json: the objective and largest scaled violation of IPOPT's solutions and, evaluated
by the same CasADi functions, of liftsim's own coefficients and of its start; IPOPT's status and
its median wall time over the repeats, per start. With --evaluate-only, no solve: only the
evaluations at liftsim's plan and start.
"""
import json
import statistics
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import casadi as ca
import numpy as np

JOINTS = ["ankle", "knee", "hip", "shoulder", "elbow"]
SEGMENTS = ["foot", "shank", "thigh", "trunk_head_neck", "upper_arm", "forearm_hand"]
G = 9.81  # m/s^2, liftsim's GRAVITY_M_S2
DEGREE = 8
# liftsim's ProblemSettings defaults and constants of src/plan/problem.rs and collision.rs.
CLEARANCE_M = 0.02
CONTACT_WINDOW_FRACTION = 0.1
BALANCE_MARGIN_M = 0.025
# liftsim's RANGE_INSIDE_RAD (src/plan/problem.rs): the motion keeps this far inside each range.
RANGE_INSIDE_RAD = 1e-6
RESTING_CONTACT_TOLERANCE_M = 0.001
RESTING_FOOT_CLEARANCE_M = 0.01
LENGTH_SCALE_M = 0.01
GAP_SMOOTHING_M = 0.002
IPOPT_OPTIONS = {"ipopt.mu_strategy": "adaptive"}
# Body points kept clear of the tables: fractions along each segment (collision.rs).
BODY_POINT_FRACTIONS = [
    ("trunk_head_neck", [0.25, 0.5, 0.75, 1.0]),
    ("upper_arm", [0.5, 1.0]),
    ("forearm_hand", [0.5]),
    ("thigh", [0.0, 0.5, 1.0]),
    ("shank", [0.5]),
]


def floats(s):
    return [float(v) for v in s.split()]


def read_urdf(path):
    """Segments, joints, container and collision shapes, planar (x, z), SI units."""
    root = ET.parse(path).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    joints = {j.get("name"): j for j in root.findall("joint")}
    seg = []
    for name in SEGMENTS:
        inertial = links[name].find("inertial")
        x, _, z = floats(inertial.find("origin").get("xyz"))
        shapes = {}
        for c in links[name].findall("collision"):
            cx, _, cz = floats(c.find("origin").get("xyz"))
            geom = c.find("geometry")[0]
            shapes[c.get("name")] = dict(
                kind=geom.tag,
                centre=(cx, cz),
                radius=float(geom.get("radius")),
                length=float(geom.get("length") or 0.0),
            )
        seg.append(
            dict(
                mass=float(inertial.find("mass").get("value")),
                com=(x, z),
                iyy=float(inertial.find("inertia").get("iyy")),
                shapes=shapes,
            )
        )
    jnt = []
    for name in JOINTS:
        j = joints[name]
        x, _, z = floats(j.find("origin").get("xyz"))
        lim = j.find("limit")
        jnt.append(
            dict(
                origin=(x, z),
                sign=floats(j.find("axis").get("xyz"))[1],
                strength=float(lim.get("effort")),
                lower=float(lim.get("lower")),
                upper=float(lim.get("upper")),
            )
        )
    # The container's joint at the grip: its levelling hinge (a box held level), else its weld.
    grip = joints["container_hinge"] if "container_hinge" in joints else joints["container_weld"]
    x, _, z = floats(grip.find("origin").get("xyz"))
    box = links["container"].find("inertial")
    cx, _, cz = floats(box.find("origin").get("xyz"))
    container_mass = float(box.find("mass").get("value"))
    # The link's centre of mass is the box's centre from the grip in the box's frame.
    return seg, jnt, dict(mass=container_mass, grip=(x, z), urdf_centre_from_grip=(cx, cz))


def centre_from_grip(container):
    """The box's centre relative to the grip, level box, (x forward, z up) [m], from the task's
    explicit grip (src/task.rs Container::centre_from_grip_m)."""
    return (-container["grip_offset_m"], 0.5 * container["height_m"] - container["grip_height_m"])


def read_slabs(path):
    """Table and shelf tops of the MJCF: name -> (x_front, x_back, top, bottom) [m]."""
    out = {}
    for g in ET.parse(path).getroot().iter("geom"):
        name = g.get("name") or ""
        if name in ("origin_surface", "destination_surface"):
            px, _, pz = floats(g.get("pos"))
            sx, _, sz = floats(g.get("size"))
            out[name] = (px - sx, px + sx, pz + sz, pz - sz)
    return out


def derivative_bounds(task):
    """Per joint (velocity, acceleration, jerk) bounds [rad/s, /s^2, /s^3]."""
    csv = Path(__file__).resolve().parents[2] / "data/body/derivative_bounds.csv"
    rows = [l.strip() for l in csv.read_text().splitlines()]
    rows = [l for l in rows if l and not l.startswith("#")][1:]
    table = {c[0]: [np.radians(float(v)) for v in c[1:4]] for c in (r.split(",") for r in rows)}
    out = []
    for name in JOINTS:
        b = list(table[name])
        o = task.get("limits", {}).get(name, {})
        for i, key in enumerate(["velocity_deg_s", "acceleration_deg_s2", "jerk_deg_s3"]):
            if o.get(key) is not None:
                b[i] = np.radians(o[key])
        out.append(b)
    return out


def range_of_motion(task, jnt):
    out = []
    for name, j in zip(JOINTS, jnt):
        o = task.get("limits", {}).get(name, {})
        lo = np.radians(o["min_deg"]) if o.get("min_deg") is not None else j["lower"]
        hi = np.radians(o["max_deg"]) if o.get("max_deg") is not None else j["upper"]
        out.append((lo, hi))
    return out


# --- planar vectors (x, z) over CasADi expressions, as liftsim's V2 ----------------------------


def rot(v, a):
    s, c = ca.sin(a), ca.cos(a)
    return (c * v[0] + s * v[1], c * v[1] - s * v[0])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def mul(a, k):
    return (a[0] * k, a[1] * k)


def cross(r, w):  # omega_y x r
    return (w * r[1], -(w * r[0]))


def moment(r, f):  # y-component of r x f
    return r[1] * f[0] - r[0] * f[1]


class Chain:
    """Kinematics of liftsim's chain (dynamics/kinematics.rs): foot fixed, origin at the ankle's
    floor point."""

    def __init__(self, jnt, q, qd, qdd):
        self.angle, self.omega, self.alpha = [0.0], [0.0], [0.0]
        self.origin, self.vel, self.acc = [(0.0, 0.0)], [(0.0, 0.0)], [(0.0, 0.0)]
        for j, jt in enumerate(jnt):
            r = rot(jt["origin"], self.angle[j])
            w, a = self.omega[j], self.alpha[j]
            self.origin.append(add(self.origin[j], r))
            self.vel.append(add(self.vel[j], cross(r, w)))
            self.acc.append(sub(add(self.acc[j], cross(r, a)), mul(r, w * w)))
            self.angle.append(self.angle[j] + jt["sign"] * q[j])
            self.omega.append(w + jt["sign"] * qd[j])
            self.alpha.append(a + jt["sign"] * qdd[j])

    def point(self, i, local):
        return add(self.origin[i], rot(local, self.angle[i]))

    def box_centre(self, load):
        """The level box's centre: the grip plus its fixed world offset."""
        return add(self.point(5, load["grip"]), load["centre_from_grip"])

    def point_acc(self, i, local):
        r = rot(local, self.angle[i])
        w = self.omega[i]
        return sub(add(self.acc[i], cross(r, self.alpha[i])), mul(r, w * w))


def dynamics(seg, jnt, load, chain):
    """Joint torques [N m] and centre of pressure x [m] (dynamics/inverse.rs, box held level)."""
    com, force, spin = [], [], []
    for i, s in enumerate(seg):
        com.append(chain.point(i, s["com"]))
        force.append(mul(add(chain.point_acc(i, s["com"]), (0.0, G)), s["mass"]))
        spin.append(chain.alpha[i] * s["iyy"])
    # The level box translates with the grip; its force acts at its centre.
    com.append(chain.box_centre(load))
    force.append(mul(add(chain.point_acc(5, load["grip"]), (0.0, G)), load["mass"]))
    spin.append(0.0)  # a box kept level adds no angular momentum
    tau = []
    for j in range(len(jnt)):
        p = chain.origin[j + 1]
        m = 0.0
        for i in range(j + 1, 7):
            m = m + moment(sub(com[i], p), force[i]) + spin[i]
        tau.append(m * jnt[j]["sign"])
    fz, m0 = 0.0, 0.0
    for i in range(7):
        fz = fz + force[i][1]
        m0 = m0 + moment(com[i], force[i]) + spin[i]
    return tau, -(m0 / fz)


# --- collision.rs, for a level box ---------------------------------------------------------------


def outline(c, hw, hh):
    local = [(-1, -1), (0, -1), (1, -1), (1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0)]
    return [add(c, (a * hw, b * hh)) for a, b in local]


def box_distance(p, c, hw, hh):
    d = sub(p, c)
    qx, qz = ca.fabs(d[0]) - hw, ca.fabs(d[1]) - hh
    ox, oz = ca.fmax(qx, 0.0), ca.fmax(qz, 0.0)
    out_sq = ox * ox + oz * oz
    outside = out_sq > 0
    # The sqrt's argument is 1 where the branch is not taken: no infinite slope at 0.
    return ca.if_else(outside, ca.sqrt(ca.if_else(outside, out_sq, 1.0)), ca.fmax(qx, qz))


def slab_distance(p, slab):
    xf, xb, top, bottom = slab
    c = (0.5 * (xf + xb), 0.5 * (top + bottom))
    return box_distance(p, c, 0.5 * (xb - xf), 0.5 * (top - bottom))


def level_gap(c, hw, hh, slab):
    xf, xb, top, bottom = slab
    gaps = [(xf - hw) - c[0], c[0] - (xb + hw), c[1] - (top + hh), (bottom - hh) - c[1]]
    m = gaps[0]
    for g in gaps[1:]:
        m = ca.fmax(m, g)
    s = 0.0
    for g in gaps:
        s = s + ca.exp((g - m) / GAP_SMOOTHING_M)
    return m + GAP_SMOOTHING_M * ca.log(s)


def segment_distance(p, a, b):
    ab, ap = sub(b, a), sub(p, a)
    len_sq = ab[0] * ab[0] + ab[1] * ab[1]  # a capsule's axis has a non-zero length
    along = ca.fmin(ca.fmax((ap[0] * ab[0] + ap[1] * ab[1]) / len_sq, 0.0), 1.0)
    d = sub(ap, mul(ab, along))
    return ca.sqrt(d[0] * d[0] + d[1] * d[1])


class Formulation:
    def __init__(self, plan, model_dir):
        task = plan["task"]
        if plan.get("strength_model") != "constant":
            raise SystemExit("casadi_lift: the plan must be made with --constant-strength")
        for weight in ("discomfort_weight", "box_jerk_weight"):
            if plan.get(weight, 0.0) != 0.0:
                raise SystemExit(f"casadi_lift: the plan's {weight} is {plan[weight]}: make it with "
                                 "--discomfort-weight 0 --box-jerk-weight 0 (the paper's objective)")
        self.seg, self.jnt, self.load = read_urdf(f"{model_dir}/liftsim.urdf")
        self.load["centre_from_grip"] = centre_from_grip(task["container"])
        off = max(abs(a - b) for a, b in zip(self.load["centre_from_grip"],
                                             self.load["urdf_centre_from_grip"]))
        if off > 1e-12:
            raise SystemExit(f"casadi_lift: the URDF's box centre is {off} m off the task's grip")
        slabs = read_slabs(f"{model_dir}/liftsim.xml")
        self.bounds = derivative_bounds(task)
        self.rom = range_of_motion(task, self.jnt)
        self.T = float(task["duration_s"])
        self.n = len(plan["frames"])
        self.q0 = [np.radians(task["posture"]["initial_deg"][j]) for j in JOINTS]
        self.qT = [np.radians(task["posture"]["final_deg"][j]) for j in JOINTS]
        c = task["container"]
        self.hw, self.hh = 0.5 * c["width_m"], 0.5 * c["height_m"]
        floor_rest = None
        if _is_floor(task["origin"]):
            floor_rest = True
        elif _is_floor(task["destination"]):
            floor_rest = False
        self.surfaces = [("floor", None, floor_rest)]
        for name, start in [("origin_surface", True), ("destination_surface", False)]:
            if name in slabs:
                self.surfaces.append((name, slabs[name], start))
        self.shapes = self._obstacles()
        self.foot_clearance = [self._resting_foot_clearance(self.q0),
                               self._resting_foot_clearance(self.qT)]
        self.body_points = self._body_points()
        last = self.n - 1
        self.times = [self.T if i == last else self.T * i / last for i in range(self.n)]
        self.held_at_s = list((plan.get("between_frames") or {}).get("held_at_s") or [])
        dt = self.T / last
        self.weights = [0.5 * dt if k in (0, last) else dt for k in range(self.n)]

    def _capsule(self, name):
        """liftsim's capsule of a segment: the URDF cylinder's axis, which lies on the segment's
        axis through the segment origin and ends at its distal end (the shank's starts one
        radius up from the ankle)."""
        i = SEGMENTS.index(name)
        cyl = self.seg[i]["shapes"][name]
        c, half = cyl["centre"], 0.5 * cyl["length"]
        norm = (c[0] ** 2 + c[1] ** 2) ** 0.5
        u = (c[0] / norm, c[1] / norm)
        a = (c[0] - half * u[0], c[1] - half * u[1])
        b = (c[0] + half * u[0], c[1] + half * u[1])
        return i, a, b, cyl["radius"]

    def _obstacles(self):
        out = []
        for name in ["heel", "toe"]:
            s = self.seg[0]["shapes"][name]
            out.append((name, 0, s["centre"], s["centre"], s["radius"]))
        for name in ["shank", "thigh", "trunk_head_neck"]:
            i, a, b, r = self._capsule(name)
            out.append((name, i, a, b, r))
        head = self.seg[3]["shapes"]["head"]
        out.append(("head", 3, head["centre"], head["centre"], head["radius"]))
        return out

    def _body_points(self):
        head = self.seg[3]["shapes"]["head"]
        out = [(3, head["centre"], head["radius"], "head")]
        for name, fracs in BODY_POINT_FRACTIONS:
            i, _, distal, r = self._capsule(name)
            label = {"trunk_head_neck": "trunk", "forearm_hand": "forearm"}.get(name, name)
            out += [(i, mul(distal, f), r, label) for f in fracs]
        return out

    def _resting_foot_clearance(self, q):
        """liftsim's heel and toe clearance in a resting window: RESTING_FOOT_CLEARANCE_M, or
        the box's gap from heel and toe at the resting posture q less 1 mm (never below 0)."""
        chain = Chain(self.jnt, list(q), [0.0] * 5, [0.0] * 5)
        centre = chain.box_centre(self.load)
        c = RESTING_FOOT_CLEARANCE_M
        for _, i, fa, _, radius in self.shapes:
            if i == 0:
                gap = float(box_distance(fa, centre, self.hw, self.hh)) - radius
                c = min(c, gap - 0.001)
        return max(c, 0.0)

    def foot(self):
        heel, toe = self.seg[0]["shapes"]["heel"], self.seg[0]["shapes"]["toe"]
        return heel["centre"][0] - heel["radius"], toe["centre"][0] + toe["radius"]

    def frame(self, t, a):
        """Rate sum_j (tau_j/S_j)^2 and the scaled rows (<= 0 holds) at time t [s] for the
        monomial coefficients a[j][i] (rad)."""
        s = t / self.T
        q, qd, qdd, qddd = [], [], [], []
        for j in range(5):
            d = [sum(a[j][i] * _falling(i, m) * s ** (i - m) for i in range(m, DEGREE + 1))
                 for m in range(4)]
            q.append(d[0])
            qd.append(d[1] / self.T)
            qdd.append(d[2] / self.T**2)
            qddd.append(d[3] / self.T**3)
        rows, meta = [], []

        def upper(v, lim, scale, family):
            rows.append((v - lim) / scale)
            meta.append((family, lim, True, scale))

        def lower(v, lim, scale, family):
            rows.append((lim - v) / scale)
            meta.append((family, lim, False, scale))

        for j, name in enumerate(JOINTS):
            upper(q[j], self.rom[j][1] - RANGE_INSIDE_RAD, 1.0, f"range_of_motion.{name}.max")
            lower(q[j], self.rom[j][0] + RANGE_INSIDE_RAD, 1.0, f"range_of_motion.{name}.min")
            for fam, v, b in zip(["velocity", "acceleration", "jerk"], [qd[j], qdd[j], qddd[j]],
                                 self.bounds[j]):
                upper(v, b, b, f"{fam}.{name}.max")
                lower(v, -b, b, f"{fam}.{name}.min")
        chain = Chain(self.jnt, q, qd, qdd)
        tau, cop = dynamics(self.seg, self.jnt, self.load, chain)
        rate = 0.0
        for j in range(5):
            r = tau[j] / self.jnt[j]["strength"]
            rate = rate + r * r
            upper(r, 1.0, 1.0, f"strength.{JOINTS[j]}.flexion")
            lower(r, -1.0, 1.0, f"strength.{JOINTS[j]}.extension")
        heel, toe = self.foot()
        upper(cop, toe - BALANCE_MARGIN_M, toe - heel, "balance.centre_of_pressure.toe")
        lower(cop, heel + BALANCE_MARGIN_M, toe - heel, "balance.centre_of_pressure.heel")
        centre = chain.box_centre(self.load)
        window = CONTACT_WINDOW_FRACTION * self.T
        for sname, slab, rests_at_start in self.surfaces:
            resting = (rests_at_start is True and t <= window) or (
                rests_at_start is False and t >= self.T - window
            )
            clearance = -RESTING_CONTACT_TOLERANCE_M if resting else CLEARANCE_M
            if slab is None:
                for p in outline(centre, self.hw, self.hh):
                    lower(p[1], clearance, LENGTH_SCALE_M, f"clearance.{sname}")
            else:
                gap = level_gap(centre, self.hw, self.hh, slab)
                lower(gap, clearance, LENGTH_SCALE_M, f"clearance.{sname}")
        for sname, slab, _ in self.surfaces:
            if slab is None:
                continue
            for i, local, radius, label in self.body_points:
                d = slab_distance(chain.point(i, local), slab)
                lower(d, radius + CLEARANCE_M, LENGTH_SCALE_M, f"clearance.body.{label}.{sname}")
        near_rest = t <= window or t >= self.T - window
        for sname, i, fa, fb, radius in self.shapes:
            a_, b_ = chain.point(i, fa), chain.point(i, fb)
            if not near_rest:
                clearance = CLEARANCE_M
            elif i != 0:
                clearance = 0.5 * CLEARANCE_M
            else:
                clearance = self.foot_clearance[0 if t <= window else 1]
            for d in self._obstacle_distances(fa == fb, a_, b_, centre):
                lower(d, radius + clearance, LENGTH_SCALE_M, f"clearance.{sname}")
        return rate, rows, meta, tau

    def _obstacle_distances(self, sphere, a, b, c):
        if sphere:
            return [box_distance(a, c, self.hw, self.hh)]
        corners = outline(c, self.hw, self.hh)
        out = [segment_distance(corners[i], a, b) for i in [0, 2, 4, 6]]
        out += [box_distance(add(a, mul(sub(b, a), f)), c, self.hw, self.hh) for f in [0, 0.5, 1]]
        return out

    def build(self):
        """CasADi functions of the 45 coefficients: objective, rows, boundary equalities,
        torques at the frames."""
        x = ca.SX.sym("a", 5 * (DEGREE + 1))
        a = [[x[j * (DEGREE + 1) + i] for i in range(DEGREE + 1)] for j in range(5)]
        objective, rows, taus, self.meta = 0.0, [], [], []
        for t, w in zip(self.times, self.weights):
            rate, r, meta, tau = self.frame(t, a)
            objective = objective + w * rate
            rows += r
            self.meta += meta
            taus += tau
        # The times between the frames at which liftsim held its limits too (plan.json's
        # between_frames.held_at_s): their rows, and nothing in the objective.
        for t in self.held_at_s:
            _, r, meta, _ = self.frame(t, a)
            rows += r
            self.meta += meta
        eq = []
        for j in range(5):
            c = a[j]
            eq += [c[0] - self.q0[j], sum(c) - self.qT[j], c[1],
                   sum(i * c[i] for i in range(DEGREE + 1)),
                   sum(i * (i - 1) * c[i] for i in range(DEGREE + 1))]
        self.x = x
        self.f = ca.Function("f", [x], [objective])
        self.g = ca.Function("g", [x], [ca.vertcat(*rows)])
        self.h = ca.Function("h", [x], [ca.vertcat(*eq)])
        self.tau = ca.Function("tau", [x], [ca.vertcat(*taus)])
        self.nlp = {"x": x, "f": objective, "g": ca.vertcat(ca.vertcat(*eq), ca.vertcat(*rows))}
        self.n_eq, self.n_rows = len(eq), len(rows)

    def evaluate(self, x):
        x = np.asarray(x, dtype=float)
        rows = np.array(self.g(x)).ravel()
        eq = np.array(self.h(x)).ravel()
        return dict(
            objective_s=float(self.f(x)),
            largest_violation=float(max(rows.max(), 0.0)),
            boundary_residual_rad=float(np.abs(eq).max()),
            rows=len(rows),
        )

    def worst_by_family(self, x):
        """Each family's worst value and its limit, as liftsim's plan.json `constraints`
        report them: the row nearest (or furthest past) its own limit, by the scaled value."""
        rows = np.array(self.g(np.asarray(x, dtype=float))).ravel()
        out = {}
        nearest = {}
        for c, (family, lim, is_upper, scale) in zip(rows, self.meta):
            if family not in nearest or c > nearest[family]:
                nearest[family] = c
                v = lim + c * scale if is_upper else lim - c * scale
                out[family] = (v, lim)
        return out

    def blend(self):
        """The minimum-degree blend q0 + (qT - q0)(6 s^2 - 8 s^3 + 3 s^4)."""
        x = np.zeros(5 * (DEGREE + 1))
        for j in range(5):
            d = self.qT[j] - self.q0[j]
            x[j * (DEGREE + 1): j * (DEGREE + 1) + 5] = [self.q0[j], 0.0, 6 * d, -8 * d, 3 * d]
        return x

    def solve(self, x0):
        """IPOPT from the coefficients x0: (solution, status, iterations, wall time [s])."""
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.tol": 1e-8,
                "ipopt.max_iter": 3000, **IPOPT_OPTIONS}
        solver = ca.nlpsol("ipopt", "ipopt", self.nlp, opts)
        lbg = np.concatenate([np.zeros(self.n_eq), -np.inf * np.ones(self.n_rows)])
        ubg = np.zeros(self.n_eq + self.n_rows)
        t0 = time.perf_counter()
        sol = solver(x0=x0, lbg=lbg, ubg=ubg)
        wall = time.perf_counter() - t0
        stats = solver.stats()
        return np.array(sol["x"]).ravel(), stats["return_status"], stats["iter_count"], wall


def _is_floor(station):
    return not station["held"] and station["surface_height_m"] <= 0.0


def _falling(i, m):
    """i (i-1) ... (i-m+1): the m-th derivative factor of s^i."""
    out = 1
    for k in range(m):
        out *= i - k
    return out


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    evaluate_only = "--evaluate-only" in argv
    repeats = int(argv[argv.index("--repeats") + 1]) if "--repeats" in argv else 3
    if "--repeats" in argv:
        args.remove(str(repeats))
    plan_path, model_dir, out_path = args
    plan = json.load(open(plan_path))
    form = Formulation(plan, model_dir)
    form.build()
    liftsim_x = np.array(plan["coefficients"], dtype=float).ravel()
    at_liftsim = form.evaluate(liftsim_x)
    tau_plan = np.array([f["tau"] for f in plan["frames"]]).ravel()
    at_liftsim["tau_difference_nm"] = float(np.abs(np.array(form.tau(liftsim_x)).ravel() - tau_plan).max())
    worst = form.worst_by_family(liftsim_x)
    reported = {c["name"]: c for c in plan["constraints"]}
    at_liftsim["families"] = len(worst)
    at_liftsim["families_missing"] = sorted(set(reported) ^ set(worst))
    at_liftsim["worst_difference"] = max(
        abs(worst[n][0] - reported[n]["worst"]) + abs(worst[n][1] - reported[n]["limit"])
        for n in worst if n in reported
    )
    out = dict(
        liftsim_objective_s=plan["objective"],
        liftsim_solve_time_s=plan["solve_time_s"],
        at_liftsim=at_liftsim,
        objective_relative_difference=abs(at_liftsim["objective_s"] - plan["objective"]) / abs(plan["objective"]),
    )
    # The two starts: liftsim's own (plan.json's start_coefficients, the same layout as its
    # coefficients), and the straight blend between the postures.
    if "start_coefficients" not in plan:
        raise SystemExit("casadi_lift: the plan has no start_coefficients (made by an older liftsim)")
    starts = {
        "ipopt": ("liftsim's start_coefficients",
                  np.array(plan["start_coefficients"], dtype=float).ravel()),
        "ipopt_blend": ("minimum-degree blend between the postures", form.blend()),
    }
    for key, (label, x0) in starts.items():
        out[f"{key}_start"] = dict(label=label, **form.evaluate(x0))
    if not evaluate_only:
        for key, (label, x0) in starts.items():
            times = []
            for _ in range(repeats):
                x, status, iters, wall = form.solve(x0)
                times.append(wall)
            out[key] = dict(start=label, status=status, iterations=iters,
                            median_time_s=statistics.median(times), times_s=times, **form.evaluate(x))
    json.dump(out, open(out_path, "w"), indent=1)
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1:])
