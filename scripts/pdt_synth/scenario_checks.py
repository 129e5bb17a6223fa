"""Checks that a scenario does what its name says: geometric (paths in free space, nobody
walks through the robot or another person) and visual (on rendered frames: the person is
torso-only, touches a wall, two people cross in the image, ...)."""

from __future__ import annotations

import numpy as np

from . import motion

PERSON_R = 0.15  # free-space clearance of a person's ground point, m
ROBOT_R = 0.25  # robot footprint radius, m
MIN_GAP = 0.45  # closest allowed approach of a person to the robot or another person, m


def path_problems(world, plan, stride: int = 5) -> list[str]:
    """Human-readable list of geometric violations (empty when the plan is sound)."""
    out = []
    for i, tr in enumerate(plan.tracks):
        for k in range(0, len(tr.x), stride):
            # sitting (and stepping into the seat) happens on the furniture by design
            if _near_seat(world, tr.x[k], tr.y[k]):
                continue
            if not world.is_free(tr.x[k], tr.y[k], PERSON_R):
                out.append(f"person {i} in an obstacle at t={k * motion.SIM_DT:.2f} s "
                           f"({tr.x[k]:.2f}, {tr.y[k]:.2f})")
                break
    r = plan.robot
    for k in range(0, len(r), stride):
        if not world.is_free(r[k, 0], r[k, 1], ROBOT_R):
            out.append(f"robot in an obstacle at t={k * motion.SIM_DT:.2f} s "
                       f"({r[k, 0]:.2f}, {r[k, 1]:.2f})")
            break
    n = len(r)
    for i, tr in enumerate(plan.tracks):
        d = np.hypot(tr.x[:n] - r[:len(tr.x), 0], tr.y[:n] - r[:len(tr.x), 1])
        if d.min() < MIN_GAP:
            out.append(f"person {i} within {d.min():.2f} m of the robot at "
                       f"t={np.argmin(d) * motion.SIM_DT:.2f} s")
        for j in range(i + 1, len(plan.tracks)):
            o = plan.tracks[j]
            m = min(len(tr.x), len(o.x))
            d = np.hypot(tr.x[:m] - o.x[:m], tr.y[:m] - o.y[:m])
            if d.min() < MIN_GAP:
                out.append(f"persons {i} and {j} within {d.min():.2f} m at "
                           f"t={np.argmin(d) * motion.SIM_DT:.2f} s")
    return out


def _near_seat(world, x, y, r: float = 0.75) -> bool:
    return any(np.hypot(x - sx, y - sy) < r for n, (sx, sy) in world.waypoints.items()
               if n in world.seat_headings)


# ----------------------------------------------------------------------------- visual
def _foot_row(state, t_world_cam, intr) -> float:
    """Image row where the person's ground point projects (may be outside the image)."""
    p = np.linalg.inv(t_world_cam) @ np.array([state.x, state.y, 0.0, 1.0])
    return intr.fy * p[1] / p[2] + intr.cy if p[2] > 0.1 else np.inf


def _total_light(light) -> float:
    return float(light.ambient + sum(lt[3] for lt in light.lights))


def _light_check(kind: str, ctx: dict) -> bool:
    if kind == "dim":  # the light reaching the scene, not the auto-exposed image
        return _total_light(ctx["light"]) < 0.5 * _total_light(ctx["normal_light"])
    return abs(_total_light(ctx["light"]) / ctx["first_light"] - 1.0) > 0.3


def holds(kind: str, ctx: dict) -> bool:
    """Does check `kind` hold in one frame? ctx: see _context (frame absent for the
    light-only checks)."""
    ppl, chk = ctx["people"], ctx["check"]
    if kind in ("dim", "light_change"):
        return _light_check(kind, ctx)
    f = ctx["frame"]
    views = f.people
    if kind == "nobody":
        return bool((f.labels < 0).all())
    if kind == "count3":
        return sum(v.in_view and v.visible_fraction > 0.15 for v in views) >= 3
    v = views[chk.person]
    if kind == "not_visible":
        return not v.in_view
    if kind == "visible":
        return v.in_view and v.visible_fraction > 0.6
    if kind == "sitting":
        return ppl[chk.person].posture == "sit" and v.in_view and v.visible_fraction > 0.4
    if kind == "following":
        d = np.hypot(ppl[chk.person].x - ctx["pose"][0], ppl[chk.person].y - ctx["pose"][1])
        return 0.9 < d < 1.7 and v.in_view
    if kind == "against_wall":
        s = ppl[chk.person]
        return (not ctx["world"].is_free(s.x, s.y, 0.25)) and v.in_view \
            and v.visible_fraction > 0.5
    if kind == "torso_only":
        if not v.in_view or v.bbox is None or not 0.1 < v.visible_fraction < 0.8:
            return False
        foot = _foot_row(ppl[chk.person], ctx["t_wc"], ctx["intr"])
        bottom = v.bbox[1] + v.bbox[3]
        # occluded, not cropped: the feet would be inside the image, well below the visible part
        return foot < ctx["intr"].height - 1 and foot - bottom > 0.3 * v.bbox[3]
    if kind == "close_upper_body":  # 0.6-1.2 m from the camera, feet below the image
        p = np.linalg.inv(ctx["t_wc"]) @ np.array([ppl[chk.person].x, ppl[chk.person].y, 0, 1])
        foot = _foot_row(ppl[chk.person], ctx["t_wc"], ctx["intr"])
        return v.in_view and 0.6 <= p[2] <= 1.2 and foot > ctx["intr"].height
    if kind == "partly_out":  # cut by the left or right image border
        return bool(v.in_view and v.bbox and 0.15 < v.visible_fraction < 0.8
                    and (v.bbox[0] == 0 or v.bbox[0] + v.bbox[2] >= ctx["intr"].width))
    if kind == "bending":
        return ppl[chk.person].posture in ("bend", "crouch") and v.in_view \
            and v.visible_fraction > 0.4
    if kind == "crossing":
        o, so, sp = views[chk.other], ppl[chk.other], ppl[chk.person]
        if not (v.in_view and o.in_view and v.bbox and o.bbox):
            return False
        overlap = min(v.bbox[0] + v.bbox[2], o.bbox[0] + o.bbox[2]) - max(v.bbox[0], o.bbox[0])
        apart = np.hypot(sp.x - so.x, sp.y - so.y) > 0.7
        return overlap > 0.5 * min(v.bbox[2], o.bbox[2]) and apart
    raise ValueError(f"unknown check {kind!r}")


def visual_failures(seq, max_step_s: float = 0.34) -> list[str]:
    """Render frames across each declared check's window (at most `max_step_s` apart, so
    short events like a crossing are not missed); report checks that never held."""
    plan = seq.plan
    scn = plan.scenario
    fails = []
    first_light = None
    for chk in scn.checks:
        t1 = min(chk.t1, scn.duration - 0.1)
        ts = np.arange(chk.t0, t1 + 1e-9, max_step_s)
        if chk.kind in ("dim", "light_change"):
            ts = np.linspace(chk.t0, t1, 25)  # light only: no need to render
        ok = False
        for t in ts:
            k = int(np.clip(round(t * seq.opt.rate), 0, len(plan.cam_times) - 1))
            ctx = _context(seq, k, chk, render=chk.kind not in ("dim", "light_change"))
            if first_light is None:
                first_light = _total_light(_context(seq, 0, chk, render=False)["light"])
            ctx["first_light"] = first_light
            if holds(chk.kind, ctx):
                ok = True
                break
        if not ok:
            fails.append(f"{scn.name}/{scn.split}: {chk.kind} never held "
                         f"in [{chk.t0}, {chk.t1}] s")
    return fails


def _context(seq, k: int, chk, render: bool = True) -> dict:
    from .generate import people_at

    plan = seq.plan
    t = float(plan.cam_times[k])
    pose = motion.sample_pose(plan.robot, t)
    xy = (pose[0], pose[1])
    ctx = dict(check=chk, pose=pose, world=seq.world, intr=seq.opt.intrinsics,
               light=seq._light(seq.world, t, plan.scenario.lighting, xy),
               normal_light=seq._light(seq.world, t, "normal", xy))
    if render:
        _, _, people, frame = seq.render(k)
        ctx.update(frame=frame, people=people,
                   t_wc=seq._cam_pose(tuple(pose), seq.plan.mount))
    else:
        ctx["people"] = people_at(plan, t)
    return ctx
