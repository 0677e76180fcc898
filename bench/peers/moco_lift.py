"""OpenSim Moco on the same lift as a liftsim plan, with as much of liftsim's problem as Moco
expresses.

Usage: python moco_lift.py PLAN.json MODEL.osim OUT.json [--mesh N] [--without FAMILY,...]

--without leaves out some of liftsim's rows below (acceleration, balance, floor, end), to
measure what each costs.

PLAN.json is a liftsim plan made with `--constant-strength`; MODEL.osim is the .osim export of
its task. The problem:
- the export, torque-driven (its coordinate actuators, optimal force = the joint's constant
  strength S), objective MocoControlGoal: the integral of sum_j (tau_j / S_j)^2, which is
  liftsim's objective under --constant-strength;
- the plan's start and end postures at rest (zero speeds) and its duration;
- bounds: the range of motion on the coordinates, the velocity bounds on the speeds, |tau/S| <= 1
  on the controls (liftsim's strength rows);
- path constraints (MocoOutputBoundConstraint): balance, the centre of pressure within the
  plan's own limits (heel..toe less liftsim's margins, see `add_sole`); the container's floor
  clearance (the container body's height: its bottom at least the clearance above the floor,
  except in the resting window); each joint's acceleration bounds (the coordinate's
  `acceleration` output). Moco enforces path constraints at the mesh points, not at the
  Hermite-Simpson midpoints;
- endpoint constraints (MocoFinalOutputGoal in endpoint-constraint mode): zero acceleration of
  every joint at the end, liftsim's boundary condition.
The limits are read from the plan's `constraints` report (its resolved limits); only the floor
clearance's margins and window, settings of liftsim's problem that the report does not carry,
are liftsim's defaults. Moco has no counterpart for liftsim's jerk bounds (its controls need not
be smooth) nor for the distances between the box and the body's capsules and spheres or the
table tops (MocoFrameDistanceConstraint bounds distances between frame origins, not between a
box and a capsule or a slab).

Writes OUT.json: Moco's status, objective, iterations and solve time, and checks of its
solution computed by OpenSim at the solution's times: the centre of pressure's range, the
largest |acceleration| / bound, the container bottom's least margin over its floor bound and
the largest |end acceleration|.
"""
import json
import sys
import time

import opensim as osim

JOINTS = ["ankle", "knee", "hip", "shoulder", "elbow"]
# A SpatialVec output's index 2: the moment about z, normal to the sagittal plane.
MOMENT_Z = 2
# liftsim's ProblemSettings defaults (src/plan/problem.rs), as in casadi_lift.py: settings of
# the problem, which the plan's report does not carry.
CLEARANCE_M = 0.02
CONTACT_WINDOW_FRACTION = 0.1
RESTING_CONTACT_TOLERANCE_M = 0.001


def limits(plan):
    """The plan's resolved limit of every constraint family: name -> limit (SI)."""
    return {c["name"]: c["limit"] for c in plan["constraints"]}


def add_sole(model, heel, toe):
    """Weld the foot to the ground through a massless `sole` body, so that two weld reactions
    give the ground reaction's moment about the floor points x = heel and x = toe [m].

    The export welds the foot to the ground at the origin (the floor point under the ankle).
    Here the ground holds the sole at (heel, 0) and the sole holds the foot at (toe, 0); the
    sole has no mass, so both welds carry the whole ground reaction, and each joint's
    `reaction_on_child` is that reaction's wrench about its child frame's origin, in ground.
    For a vertical force F_y > 0 at the centre of pressure x_p on the floor, the moment about
    (a, 0) is M_z = (x_p - a) F_y, so x_p >= heel  <=>  M_z(heel) >= 0 and
    x_p <= toe  <=>  M_z(toe) <= 0: liftsim's balance rows as two linear path constraints."""
    joints = model.updJointSet()
    joints.remove(joints.getIndex("ground_foot"))
    sole = osim.Body("sole", 0.0, osim.Vec3(0), osim.Inertia(0))
    model.addBody(sole)
    foot = model.getBodySet().get("foot")
    zero = osim.Vec3(0)
    model.addJoint(osim.WeldJoint("ground_sole", model.getGround(), osim.Vec3(heel, 0, 0), zero,
                                  sole, zero, zero))
    model.addJoint(osim.WeldJoint("sole_foot", sole, osim.Vec3(toe - heel, 0, 0), zero,
                                  foot, osim.Vec3(toe, 0, 0), zero))
    model.finalizeConnections()


def bound(name, output, lower=None, upper=None, index=None):
    """A MocoOutputBoundConstraint on `output` between the functions lower and upper."""
    c = osim.MocoOutputBoundConstraint()
    c.setName(name)
    c.setOutputPath(output)
    if index is not None:
        c.setOutputIndex(index)
    if lower is not None:
        c.setLowerBound(lower)
    if upper is not None:
        c.setUpperBound(upper)
    return c


def main(plan_path, osim_path, out_path, mesh, without):
    plan = json.load(open(plan_path))
    lim = limits(plan)
    T = plan["frames"][-1]["t"]
    q0 = plan["frames"][0]["q"]
    q1 = plan["frames"][-1]["q"]
    heel = lim["balance.centre_of_pressure.heel"]
    toe = lim["balance.centre_of_pressure.toe"]
    model = osim.Model(osim_path)
    add_sole(model, heel, toe)
    study = osim.MocoStudy()
    study.setName("liftsim_lift")
    problem = study.updProblem()
    problem.setModel(model)
    problem.setTimeBounds(0.0, T)
    for k, j in enumerate(JOINTS):
        path = f"/jointset/{j}_joint/{j}"
        rom = [lim[f"range_of_motion.{j}.min"], lim[f"range_of_motion.{j}.max"]]
        v = lim[f"velocity.{j}.max"]
        problem.setStateInfo(f"{path}/value", rom, q0[k], q1[k])
        problem.setStateInfo(f"{path}/speed", [-v, v], 0.0, 0.0)
        problem.setControlInfo(f"/forceset/{j}_torque", [-1.0, 1.0])
        # Acceleration bounds along the path, zero acceleration at the end.
        if "acceleration" not in without:
            problem.addPathConstraint(bound(
                f"acceleration_{j}", f"{path}|acceleration",
                osim.Constant(lim[f"acceleration.{j}.min"]),
                osim.Constant(lim[f"acceleration.{j}.max"])))
        if "end" not in without:
            end = osim.MocoFinalOutputGoal(f"end_acceleration_{j}")
            end.setOutputPath(f"{path}|acceleration")
            end.setMode("endpoint_constraint")
            end.setEndpointConstraintBounds(osim.StdVectorMocoBounds([osim.MocoBounds(0.0, 0.0)]))
            problem.addGoal(end)
    # Balance: the centre of pressure within heel..toe (the plan's limits, margins included).
    if "balance" not in without:
        problem.addPathConstraint(bound("balance_heel", "/jointset/ground_sole|reaction_on_child",
                                        lower=osim.Constant(0.0), index=MOMENT_Z))
        problem.addPathConstraint(bound("balance_toe", "/jointset/sole_foot|reaction_on_child",
                                        upper=osim.Constant(0.0), index=MOMENT_Z))
    floor = floor_window(plan, T)
    if floor is not None and "floor" not in without:
        problem.addPathConstraint(bound("clearance_floor", "/bodyset/container|position",
                                        lower=floor, index=1))
    problem.addGoal(osim.MocoControlGoal("effort", 1.0))
    solver = study.initCasADiSolver()
    solver.set_num_mesh_intervals(mesh)
    solver.set_optim_convergence_tolerance(1e-6)
    solver.set_optim_constraint_tolerance(1e-6)
    solver.set_verbosity(0)
    solver.set_optim_hessian_approximation("limited-memory")
    # The balance and end-acceleration rows are acceleration-level outputs, differentiated by
    # finite differences at every mesh point: one-sided differences and a detected sparsity
    # pattern keep the solve time down.
    solver.set_optim_finite_difference_scheme("forward")
    solver.set_optim_sparsity_detection("random")
    # Start from the minimum-jerk blend between the postures.
    guess = solver.createGuess("bounds")
    times = guess.getTime()
    n = times.size()
    for k, j in enumerate(JOINTS):
        col = osim.Vector(n, 0.0)
        for i in range(n):
            s = times.get(i) / T
            col.set(i, q0[k] + (q1[k] - q0[k]) * (10 * s**3 - 15 * s**4 + 6 * s**5))
        guess.setState(f"/jointset/{j}_joint/{j}/value", col)
    solver.setGuess(guess)
    t0 = time.perf_counter()
    sol = study.solve()
    wall = time.perf_counter() - t0
    out = {
        "status": sol.getStatus(),
        "success": bool(sol.success()),
        "objective": sol.getObjective() if sol.success() else None,
        "solve_s": wall,
        "iterations": sol.getNumIterations(),
        "mesh_intervals": mesh,
        "without": sorted(without),
        "opensim": osim.GetVersion(),
        "balance_limits_m": [heel, toe],
        "balance_rows_error_at_plan_m": check_balance_rows(model, plan, heel),
    }
    if sol.success():
        out.update(check(model, sol, lim, heel, floor))
        sol.write(out_path.replace(".json", "_solution.sto"))
    json.dump(out, open(out_path, "w"), indent=1)
    print(json.dumps(out))


def floor_window(plan, T):
    """liftsim's clearance.floor rows for a level box as a lower bound on the container
    centre's height [m] (a function of time), or None when the box rests on no floor. The box's
    bottom is its centre less half its height; inside the contact window at the resting end
    the bound is the resting tolerance below the floor, elsewhere the clearance above it."""
    task = plan["task"]

    def on_floor(station):
        return not station["held"] and station["surface_height_m"] <= 0.0

    at_start = on_floor(task["origin"])
    if not (at_start or on_floor(task["destination"])):
        return None
    half = 0.5 * task["container"]["height_m"]
    window = CONTACT_WINDOW_FRACTION * T
    # Piecewise linear, with a step of 1 us at the window's edge.
    if at_start:
        pts = [(0.0, -RESTING_CONTACT_TOLERANCE_M), (window, -RESTING_CONTACT_TOLERANCE_M),
               (window + 1e-6, CLEARANCE_M), (T, CLEARANCE_M)]
    else:
        pts = [(0.0, CLEARANCE_M), (T - window - 1e-6, CLEARANCE_M),
               (T - window, -RESTING_CONTACT_TOLERANCE_M), (T, -RESTING_CONTACT_TOLERANCE_M)]
    f = osim.PiecewiseLinearFunction()
    for t, c in pts:
        f.addPoint(t, half + c)
    return f


class Evaluator:
    """OpenSim's own kinematics and dynamics of the model at given q, qd [rad, rad/s] and
    controls u = tau / S: joint accelerations, the centre of pressure, the container's height."""

    def __init__(self, model, heel):
        self.model, self.heel = model, heel
        self.state = model.initSystem()
        self.coords = [model.getCoordinateSet().get(j) for j in JOINTS]

    def at(self, t, q, qd, u):
        m, state = self.model, self.state
        state.setTime(t)
        for c, qk, qdk in zip(self.coords, q, qd):
            c.setValue(state, qk, False)
            c.setSpeedValue(state, qdk)
        m.realizeVelocity(state)
        controls = osim.Vector(len(JOINTS), 0.0)
        for k, uk in enumerate(u):  # the actuators are in joint order
            controls.set(k, uk)
        m.setControls(state, controls)
        m.realizeAcceleration(state)
        w = m.getJointSet().get("ground_sole").calcReactionOnChildExpressedInGround(state)
        # x_p = heel + M_z(heel) / F_y (see add_sole); w = (moment, force), y is up.
        cop = self.heel + w.get(0).get(2) / w.get(1).get(1)
        height = m.getBodySet().get("container").getPositionInGround(state).get(1)
        return [c.getAccelerationValue(state) for c in self.coords], cop, height


def check_balance_rows(model, plan, heel):
    """The balance rows' model, checked on liftsim's own plan: the largest |difference| [m]
    between the centre of pressure from the weld reactions and plan.json's `cop_x`, at the
    plan's frames (q, qd and tau / S)."""
    ev = Evaluator(model, heel)
    return max(abs(ev.at(f["t"], f["q"], f["qd"], [tk / sk for tk, sk in zip(f["tau"], f["strength"])])[1]
                   - f["cop_x"]) for f in plan["frames"])


def check(model, sol, lim, heel, floor):
    """liftsim's rows that Moco was given, evaluated on Moco's solution by OpenSim at each of
    its times: the centre of pressure's range [m], the largest |joint acceleration| / the
    joint's bound, the container bottom's least margin over its floor bound [m] (negative:
    violated) and the largest |end acceleration| [rad/s^2]."""
    ev = Evaluator(model, heel)
    names, cnames = list(sol.getStateNames()), list(sol.getControlNames())
    states, controls, times = sol.getStatesTrajectory(), sol.getControlsTrajectory(), sol.getTime()
    column = {n: names.index(n) for n in names}
    bound = [max(-lim[f"acceleration.{j}.min"], lim[f"acceleration.{j}.max"]) for j in JOINTS]
    cop, margin, over = [], [], 0.0
    for i in range(sol.getNumTimes()):
        t = times.get(i)
        q = [states.get(i, column[f"/jointset/{j}_joint/{j}/value"]) for j in JOINTS]
        qd = [states.get(i, column[f"/jointset/{j}_joint/{j}/speed"]) for j in JOINTS]
        u = [controls.get(i, cnames.index(f"/forceset/{j}_torque")) for j in JOINTS]
        qdd, x, height = ev.at(t, q, qd, u)
        over = max([over] + [abs(a) / b for a, b in zip(qdd, bound)])
        cop.append(x)
        if floor is not None:
            margin.append(height - floor.calcValue(osim.Vector(1, t)))
    out = {"cop_range_m": [min(cop), max(cop)], "acceleration_over_limit": over,
           "end_acceleration_rad_s2": max(abs(a) for a in qdd)}
    if margin:
        out["floor_margin_m"] = min(margin)
    return out


if __name__ == "__main__":
    args = sys.argv[1:]
    mesh = 50
    if "--mesh" in args:
        i = args.index("--mesh")
        mesh = int(args[i + 1])
        del args[i : i + 2]
    without = set()
    if "--without" in args:
        i = args.index("--without")
        without = set(args[i + 1].split(","))
        del args[i : i + 2]
    main(args[0], args[1], args[2], mesh, without)
