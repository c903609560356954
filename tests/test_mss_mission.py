"""MSS's ALOS waypoint mission (SIMremus100; issue 12, item 7): the bundled
``remus100_mss_alos`` (3-D ALOS on straight legs, ``path.kind = "polyline3d"``)
and ``remus100_mss_fuzzy`` (the practical fuzzy controller on the spline through
the same waypoints), on the REMUS 100 (full 6-DOF, through the 3-D allocation),
and the polyline's keys. The same mission on the Do & Pan plant:
crates/auv-core/tests/polyline.rs."""

from __future__ import annotations

import copy
import tomllib
from functools import cache

import auvpath
import numpy as np
import pytest
from auvpath import _core
from auvpath.scenario import scenario_path

R_SWITCH = 5.0


def _toml(name: str) -> dict:
    with open(scenario_path(name), "rb") as f:
        return tomllib.load(f)


@cache
def _run(name: str, **overrides: float) -> auvpath.Result:
    result = auvpath.simulate(auvpath.load_scenario(name, **overrides))
    assert result.ok, result.message
    return result


def _waypoints(name: str) -> np.ndarray:
    return np.array(_toml(name)["path"]["points"], dtype=float)


def _crab_angles(t: np.ndarray, vc: np.ndarray, u: float) -> tuple[float, float]:
    """The crab angles (beta_c, alpha_c), Fossen's signs, that the current vc forces on a
    leg of unit tangent t at surge speed u over ground (the plant's nu is over ground,
    nu_r = nu - nu_c = (u_r, 0, 0) in steady straight flight): the body axis d with
    u_r d + vc parallel to t and u = u_r + vc . d, by fixed point on u_r."""
    tv = float(t @ vc)
    ur, d = u, t
    for _ in range(100):
        lam = tv + np.sqrt(tv * tv - vc @ vc + ur * ur)
        d = (lam * t - vc) / ur
        ur = u - float(vc @ d)
    psi, theta = np.arctan2(d[1], d[0]), np.arcsin(-d[2])
    psi_p, theta_p = np.arctan2(t[1], t[0]), np.arctan2(-t[2], np.hypot(t[0], t[1]))
    return float(np.angle(np.exp(1j * (psi_p - psi)))), float(theta - theta_p)


def _closest(result: auvpath.Result, waypoints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    track = np.c_[result.x, result.y, result.z]
    d = np.linalg.norm(track[:, None, :] - waypoints[None, :, :], axis=2)
    return d.min(axis=0), result.t[d.argmin(axis=0)]


def test_alos_reaches_every_waypoint_within_r_switch_in_order():
    r = _run("remus100_mss_alos")
    wp = _waypoints("remus100_mss_alos")
    dist, when = _closest(r, wp)
    print("ALOS closest approach per waypoint [m]:", np.round(dist, 3), "at t [s]:", np.round(when, 1))
    assert (dist < R_SWITCH).all()
    assert (np.diff(when[1:]) > 0).all()
    # Each switch is at the first tick inside R_switch (the leg from varpi and the knots).
    knots = np.array(_core.Polyline3(wp.tolist(), R_SWITCH).knots)
    leg = np.clip(np.searchsorted(knots, r.varpi, side="right") - 1, 0, len(wp) - 2)
    ticks = np.flatnonzero(np.diff(leg)) + 1
    assert (leg[ticks] == np.arange(1, len(wp) - 1)).all()
    track = np.c_[r.x, r.y, r.z]
    inside = np.linalg.norm(track[ticks] - wp[leg[ticks]], axis=1)
    before = np.linalg.norm(track[ticks - 1] - wp[leg[ticks]], axis=1)
    print("switches at t [s]:", r.t[ticks], "distance [m]:", np.round(inside, 3), "a tick before:", np.round(before, 3))
    assert (inside < R_SWITCH).all() and (before >= R_SWITCH).all()


def _legs(r: auvpath.Result, name: str) -> list[tuple[float, float]]:
    """Per leg: max |y_e|, max |z_e| over its second half (varpi from the leg's midpoint to
    its end; the last leg: from its midpoint on), past the switch transient."""
    wp = _waypoints(name)
    knots = np.array(_core.Polyline3(wp.tolist(), R_SWITCH).knots)
    out = []
    for k in range(len(wp) - 1):
        end = knots[k + 1] if k < len(wp) - 2 else np.inf
        m = (r.varpi >= 0.5 * (knots[k] + knots[k + 1])) & (r.varpi < end)
        out.append((float(np.abs(r.ye[m]).max()), float(np.abs(r.ze[m]).max())))
    return out


def test_alos_errors_on_the_legs_after_each_switch_transient():
    r = _run("remus100_mss_alos")
    legs = _legs(r, "remus100_mss_alos")
    frozen = _legs(_run("remus100_mss_alos", **_FROZEN), "remus100_mss_alos")
    for k, ((ye, ze), (fy, fz)) in enumerate(zip(legs, frozen, strict=True)):
        print(f"leg {k}, second half: max |y_e| = {ye:.4f} m, max |z_e| = {ze:.4f} m (gamma -> 0: {fy:.4f}, {fz:.4f})")
    # Leg 0 starts at 1 m/s with zero estimates: beta_hat is still adapting on it.
    assert max(p[0] for p in legs[1:]) < 1.0 and max(p[1] for p in legs[1:]) < 0.25 and max(legs[0]) < 4.0
    # Negative control: without adaptation the current's offset stays on every leg.
    assert min(p[0] for p in frozen) > 2.5 and max(frozen[0]) > max(legs[0])
    peak = float(np.abs(np.c_[r.ye, r.ze]).max())
    print(f"peak |y_e|, |z_e| over the whole run (the start and the switch transients): {peak:.3f} m")


_FROZEN = {"controller.gamma_h": 1e-12, "controller.gamma_v": 1e-12}


def _last_leg(r: auvpath.Result) -> np.ndarray:
    return r.t >= r.t[-1] - 100.0


def test_alos_estimates_reach_the_crab_angles_and_without_adaptation_an_offset_remains():
    name = "remus100_mss_alos"
    r = _run(name)
    wp = _waypoints(name)
    t = (wp[-1] - wp[-2]) / np.linalg.norm(wp[-1] - wp[-2])
    vc = np.array(_toml(name)["vehicle"]["current"])
    m = _last_leg(r)
    beta_c, alpha_c = _crab_angles(t, vc, float(r.u[m].mean()))
    beta_hat, alpha_hat = float(r.beta_hat[m].mean()), float(r.alpha_hat[m].mean())
    # SPEC section 8's flow angles of the over-ground state (alpha with the opposite sign).
    beta, alpha = float(r.beta[m].mean()), -float(r.alpha[m].mean())
    print(
        f"last leg: beta_hat {beta_hat:.4f} vs beta_c {beta_c:.4f} rad (the state's {beta:.4f}); "
        f"alpha_hat {alpha_hat:.4f} vs the state's {alpha:.4f} rad (the current alone: {alpha_c:.4f})"
    )
    assert abs(beta_hat - beta_c) < 1e-3 and abs(beta_hat - beta) < 1e-3
    # The REMUS flies with a trim angle of attack: alpha_hat estimates the whole vertical flow
    # angle, more than the current's part alpha_c.
    assert abs(alpha_hat - alpha) < 3e-3 and alpha_hat - alpha_c > 1e-3
    assert abs(beta_c) > 0.1 and abs(alpha_c) > 0.03
    # The values docs/mss-mission.md prints.
    assert (round(beta_hat, 3), round(beta_c, 3)) == (-0.138, -0.138)
    assert (round(alpha_hat, 3), round(alpha, 3), round(alpha_c, 3)) == (0.053, 0.054, 0.050)
    # gamma -> 0: the estimates stay at 0 and the last leg keeps Delta_h tan(beta_c).
    frozen = _run(name, **_FROZEN)
    m = _last_leg(frozen)
    ye = float(frozen.ye[m].mean())
    want = 20.0 * np.tan(beta_c)
    print(f"gamma -> 0: last-leg mean y_e {ye:.4f} m, Delta_h tan(beta_c) = {want:.4f} m")
    assert abs(ye / want - 1.0) < 0.01 and round(ye, 2) == -2.79


def test_fuzzy_follows_the_spline_through_the_waypoints():
    r = _run("remus100_mss_fuzzy")
    wp = _waypoints("remus100_mss_fuzzy")
    dist, when = _closest(r, wp)
    print("fuzzy closest approach per waypoint [m]:", np.round(dist, 3), "at t [s]:", np.round(when, 1))
    assert (dist < 0.1).all() and (np.diff(when[1:]) > 0).all()
    late = r.t >= 100.0
    rms = float(np.sqrt(np.mean(r.ye[late] ** 2 + r.ze[late] ** 2)))
    print(f"fuzzy RMS cross-track from 100 s: {rms:.4f} m")
    assert rms < 0.06
    # docs/mss-mission.md: with the water velocity in its kinematic layer the target runs at
    # the speed through the water, and the waypoints are passed 0.7 to 1.2 m off.
    water, _ = _closest(_run("remus100_mss_fuzzy", **{"controller.velocity": "water"}), wp)
    print("fuzzy, water velocity: closest approach per waypoint [m]:", np.round(water, 3))
    assert (round(float(water[1:].min()), 1), round(float(water[1:].max()), 1)) == (0.7, 1.2)


def test_the_spline_through_the_waypoints_departs_from_the_legs_by_up_to_33_m():
    """docs/mss-mission.md: the fuzzy controller's smooth path leaves the legs by up to 33 m."""
    wp = _waypoints("remus100_mss_fuzzy")
    spline = _core.Waypoints3(wp.tolist())
    pts = spline.sample(np.linspace(0.0, spline.knots[-1], 20001))
    a, b = wp[:-1], wp[1:]
    ab = b - a
    s = np.clip(np.einsum("nkj,kj->nk", pts[:, None, :] - a[None], ab) / np.einsum("kj,kj->k", ab, ab), 0.0, 1.0)
    dist = np.linalg.norm(pts[:, None, :] - (a[None] + s[..., None] * ab[None]), axis=2).min(axis=1)
    print(f"spline vs legs: max distance {dist.max():.2f} m")
    assert 32.0 < dist.max() < 33.0
    # Its depth overshoots the 100 m of waypoints 2 and 3 to about 115 m between them.
    deepest = int(pts[:, 2].argmax())
    print(f"spline: deepest {pts[deepest, 2]:.2f} m")
    assert round(float(pts[deepest, 2])) == 115
    assert spline.knots[2] < deepest * spline.knots[-1] / 20000 < spline.knots[3]
    curv = max(abs(spline.frame(m)["c1"]) for m in np.linspace(0.0, spline.knots[-1], 2001))
    print(f"max |c1| {curv:.5f} 1/m")
    assert curv < 0.003


def _load(mod) -> None:
    d = copy.deepcopy(_toml("remus100_mss_alos"))
    mod(d)
    auvpath.load_scenario(d)


@pytest.mark.parametrize(
    ("mod", "key", "words"),
    [
        (lambda d: d["path"].update(points=[[0.0, 0.0, 0.0]]), "path.points", "at least 2"),
        (lambda d: d["path"].update(points=[[0, 0, 0], [10, 0, 0], [10, 0, 0]]), "path.points", "index 2"),
        (lambda d: d["path"].update(points=[[0, 0, 0], [0, 0, 10]]), "path.points", "vertical"),
        (lambda d: d["path"].update(points=[[0, 0, 0], [float("nan"), 0, 0]]), "path.points[1][0]", "finite"),
        (lambda d: d["path"].update(switch_radius=300.0), "path.switch_radius", "shortest leg"),
        (lambda d: d["path"].update(switch_radius=-1.0), "path.switch_radius", "shortest leg"),
    ],
)
def test_bad_polyline_names_the_key(mod, key, words):
    with pytest.raises(auvpath.ConfigError) as e:
        _load(mod)
    assert str(e.value).startswith(key) and words in str(e.value), str(e.value)


def test_polyline_needs_the_los_controller():
    def fuzzy(d: dict) -> None:
        d["controller"] = {"kind": "fuzzy", "config": "practical", "u_d": 2.0}

    def on_do_pan(d: dict) -> None:
        fuzzy(d)
        d["disturbance"] = {"kind": "current", "velocity": d["vehicle"].pop("current")}
        d["vehicle"] = {"model": "do_pan"}

    for mod in (fuzzy, on_do_pan):  # the steered REMUS 100 and the Do & Pan vehicle
        with pytest.raises(auvpath.ConfigError, match=r"^path\.kind = 'polyline3d'.*waypoints3d"):
            _load(mod)
    _load(lambda d: None)  # the bundled one loads
    d = copy.deepcopy(_toml("remus100_mss_alos"))
    on_do_pan(d)
    d["controller"] = _toml("remus100_mss_alos")["controller"]
    assert auvpath.load_scenario(d).dimension == 3  # the ALOS mission on the Do & Pan plant loads
