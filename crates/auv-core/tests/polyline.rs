//! Straight legs between 3-D waypoints (`path::Polyline3`) and MSS's ALOS
//! waypoint mission (SIMremus100: its waypoints, a 0.5 m/s current at 30°
//! plus 0.1 m/s downwards, Δ_h = Δ_v = 20 m, γ = 0.001, R_switch = 5 m) with
//! the 3-D LOS controller on the Do & Pan plant (issue 12, item 7).

use auv_core::control::{Los3, Los3Config, Los3Guidance};
use auv_core::error::Error;
use auv_core::guidance::three::errors3;
use auv_core::math::wrap_angle;
use auv_core::model::{Disturbance, DoPan, DoPanPlant, State3};
use auv_core::path::{Frame3, Helix, Line3, Path, Path3, Polyline3};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector3;

/// MSS SIMremus100's waypoints (NED, m).
const MSS_WAYPOINTS: [[f64; 3]; 7] = [
    [0.0, 0.0, 0.0],
    [-20.0, 200.0, 10.0],
    [-100.0, 600.0, 100.0],
    [0.0, 950.0, 100.0],
    [200.0, 1300.0, 50.0],
    [200.0, 1800.0, 50.0],
    [400.0, 2200.0, 50.0],
];
/// MSS's switching radius, m.
const R_SWITCH: f64 = 5.0;

fn d_e(path: &Polyline3, varpi: f64, p: [f64; 3]) -> Vector3<f64> {
    let f = Frame3::from_point(&path.point(varpi)).unwrap();
    errors3(
        &Vector3::from(p),
        0.0,
        0.0,
        &Vector3::new(1.0, 0.0, 0.0),
        &f,
    )
    .d_e
}

/// Two legs worked by hand: (0,0,0) → (30,40,0) (L = 50, t = (0.6, 0.8, 0))
/// and (30,40,0) → (30,100,80) (L = 100, t = (0, 0.6, 0.8), descending:
/// θ_p = atan(−0.8/0.6)). SPEC §8's frame: e2 = (−sin ψ_p, cos ψ_p, 0),
/// e3 = (cos ψ_p sin θ_p, sin ψ_p sin θ_p, cos θ_p).
#[test]
fn errors_on_a_polyline_match_hand_geometry() {
    let path = Polyline3::new(
        &[[0.0, 0.0, 0.0], [30.0, 40.0, 0.0], [30.0, 100.0, 80.0]],
        5.0,
    )
    .unwrap();
    assert_eq!(path.knots(), &[0.0, 50.0, 150.0]);
    // Leg 0 at ϖ = 20: P = (12, 16, 0); p − P = (8, −6, 5) → (0, −10, 5).
    let e = d_e(&path, 20.0, [20.0, 10.0, 5.0]);
    assert!((e - Vector3::new(0.0, -10.0, 5.0)).norm() < 1e-12, "{e}");
    // Leg 1 at ϖ = 60: P = (30, 46, 8), e2 = (−1, 0, 0), e3 = (0, −0.8, 0.6);
    // p = P + 3 t + 4 e2 + 2 e3 = (26, 46.2, 11.6) → (3, 4, 2).
    let e = d_e(&path, 60.0, [26.0, 46.2, 11.6]);
    assert!((e - Vector3::new(3.0, 4.0, 2.0)).norm() < 1e-12, "{e}");
    let f = Frame3::from_point(&path.point(60.0)).unwrap();
    assert!((f.psi_p - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((f.theta_p - (-0.8f64 / 0.6).atan()).abs() < 1e-15);
    assert_eq!((f.c1, f.c2, f.speed), (0.0, 0.0, 1.0));
    // Continuous in P at the waypoint, the tangent switches there; the ends
    // extend the first and last legs.
    assert_eq!(path.point(50.0).p, Vector3::new(30.0, 40.0, 0.0));
    assert!((path.point(50.0 - 1e-9).p - Vector3::new(30.0, 40.0, 0.0)).norm() < 1e-8);
    assert_eq!(path.point(50.0).d1, Vector3::new(0.0, 0.6, 0.8));
    assert_eq!(path.point(50.0 - 1e-9).d1, Vector3::new(0.6, 0.8, 0.0));
    assert_eq!(path.point(-10.0).p, Vector3::new(-6.0, -8.0, 0.0));
    assert!((path.point(160.0).p - Vector3::new(30.0, 106.0, 88.0)).norm() < 1e-12);
    assert_eq!(
        (
            path.leg(-1.0),
            path.leg(49.9),
            path.leg(50.0),
            path.leg(1e6)
        ),
        (0, 0, 1, 1)
    );
}

/// MSS's switch: the target jumps to S_{k+1} when the vehicle is strictly
/// inside R_switch of w_{k+1}; not just outside it, not at the last
/// waypoint, never with R_switch = 0, never on a smooth path.
#[test]
fn legs_switch_inside_the_radius_only() {
    let wps = [
        [0.0, 0.0, 0.0],
        [100.0, 0.0, 0.0],
        [100.0, 100.0, 0.0],
        [200.0, 100.0, 10.0],
    ];
    let path = Polyline3::new(&wps, 5.0).unwrap();
    let at = |p: [f64; 3]| Vector3::from(p);
    assert_eq!(path.switch_leg(90.0, &at([96.0, 0.0, 0.0])), Some(100.0));
    assert_eq!(path.switch_leg(10.0, &at([100.0, 4.99, 0.0])), Some(100.0));
    assert_eq!(
        path.switch_leg(90.0, &at([95.0, 0.0, 0.0])),
        None,
        "on the circle: strict"
    );
    assert_eq!(path.switch_leg(90.0, &at([94.99, 0.0, 0.0])), None);
    assert_eq!(path.switch_leg(150.0, &at([100.0, 97.0, 0.0])), Some(200.0));
    // The last waypoint: the path goes on along the last leg.
    let last = *path.knots().last().unwrap();
    assert_eq!(path.switch_leg(last - 1.0, &at([200.0, 100.0, 10.0])), None);
    let off = Polyline3::new(&wps, 0.0).unwrap();
    assert_eq!(off.switch_leg(99.9, &at([100.0, 0.0, 0.0])), None);
    let smooth: [Path3; 2] = [
        Line3::new([0.0; 3], [1.0, 0.0, 0.0]).unwrap().into(),
        Helix::z21_case2().into(),
    ];
    for p in &smooth {
        assert_eq!(p.switch_leg(0.0, &at(p.point(0.0).p.into())), None);
    }
    let through: Path3 = path.into();
    assert_eq!(through.switch_leg(90.0, &at([96.0, 0.0, 0.0])), Some(100.0));
}

#[test]
fn bad_waypoints_name_the_key() {
    let err = |p: &[[f64; 3]], r| Polyline3::new(p, r).unwrap_err();
    assert!(matches!(
        err(&[[0.0; 3]], 0.0),
        Error::BadLength {
            field: "points",
            len: 1,
            ..
        }
    ));
    assert!(matches!(
        err(&[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], 0.0),
        Error::DegeneratePath {
            field: "points",
            index: Some(2),
            ..
        }
    ));
    assert!(matches!(
        err(&[[0.0; 3], [0.0, 0.0, 10.0]], 0.0),
        Error::DegeneratePath {
            field: "points",
            index: Some(1),
            ..
        }
    ));
    assert_eq!(
        err(&[[0.0; 3], [f64::NAN, 0.0, 0.0]], 0.0),
        Error::NotFinite { field: "points" }
    );
    let two = [[0.0; 3], [10.0, 0.0, 0.0], [10.0, 3.0, 0.0]];
    assert_eq!(
        err(&two, f64::INFINITY),
        Error::NotFinite {
            field: "switch_radius"
        }
    );
    for r in [-1.0, 3.0, 4.0] {
        assert!(
            matches!(
                err(&two, r),
                Error::OutOfRange {
                    field: "switch_radius",
                    ..
                }
            ),
            "{r}"
        );
    }
    assert!(Polyline3::new(&two, 2.99).is_ok());
}

/// What a mission run is measured by.
struct Mission {
    /// Closest approach to each waypoint, m, and its time, s.
    closest: [(f64, f64); 7],
    /// Per switch (to leg 1 … 5): time, and the vehicle's distance to the
    /// waypoint at the switching tick and at the tick before, m.
    switches: Vec<(f64, f64, f64)>,
    /// Per leg: max |y_e|, max |z_e| over its second half (ϖ from the
    /// leg's midpoint to its end; the last leg: from its midpoint on).
    straight: [(f64, f64); 6],
    /// Last leg, last 100 s: mean β̂_c, α̂_c, mean u, ψ, θ.
    est: [f64; 2],
    u: f64,
    /// Last leg, last 100 s: mean y_e.
    ye: f64,
}

fn mission(cfg: Los3Config) -> Mission {
    let (vc, dir) = (0.5f64, 30f64.to_radians());
    let current = [vc * dir.cos(), vc * dir.sin(), 0.1];
    let plant =
        DoPanPlant::new(DoPan::do_pan(), Disturbance::Current { velocity: current }).unwrap();
    let poly = Polyline3::new(&MSS_WAYPOINTS, R_SWITCH).unwrap();
    let path: Path3 = poly.clone().into();
    let mut c = Los3::new(DoPan::do_pan(), path, cfg, 0.0).unwrap();
    let sim = SimConfig::new(0.05, 1400.0, 1).unwrap();
    // MSS: at the first waypoint, heading for the second, U = 1 m/s.
    let psi0 = (200.0f64).atan2(-20.0);
    let x0 = State3::from([0.0, 0.0, 0.0, 0.0, psi0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    let mut m = Mission {
        closest: [(f64::INFINITY, 0.0); 7],
        switches: Vec::new(),
        straight: [(0.0, 0.0); 6],
        est: [0.0; 2],
        u: 0.0,
        ye: 0.0,
    };
    let knots = poly.knots().to_vec();
    let (mut leg, mut prev_dist) = (0usize, 0.0f64);
    let (mut n, mut s) = (0.0f64, [0.0f64; 4]);
    let out = run(&plant, &mut c, &x0, &sim, |k| {
        let p = Vector3::new(k.state[0], k.state[1], k.state[2]);
        let dist = |i: usize| (p - Vector3::from(MSS_WAYPOINTS[i])).norm();
        for i in 0..7 {
            if dist(i) < m.closest[i].0 {
                m.closest[i] = (dist(i), k.t);
            }
        }
        let d = k.diagnostics;
        let l = poly.leg(d.varpi);
        if l != leg {
            m.switches.push((k.t, dist(l), prev_dist));
            leg = l;
        }
        prev_dist = dist((leg + 1).min(6));
        if d.varpi >= 0.5 * (knots[leg] + knots[leg + 1]) {
            let st = &mut m.straight[leg];
            st.0 = st.0.max(d.signals.d_e[1].abs());
            st.1 = st.1.max(d.signals.d_e[2].abs());
        }
        if k.t >= 1300.0 {
            n += 1.0;
            s[0] += d.estimates[0];
            s[1] += d.estimates[1];
            s[2] += k.state[5];
            s[3] += d.signals.d_e[1];
        }
    });
    assert!(out.failure.is_none(), "{:?}", out.failure);
    (m.est, m.u, m.ye) = ([s[0] / n, s[1] / n], s[2] / n, s[3] / n);
    m
}

/// The crab angles a constant current V_c forces on the leg with unit
/// tangent t when the surge speed through the water is u_r (the plant's ν is
/// over ground, its ν_r = ν − ν_c; in steady straight flight ν_r = (u_r, 0,
/// 0), and the surge autopilot holds u_r = u_d): the heading ψ and pitch θ
/// whose body axis d = (cos θ cos ψ, cos θ sin ψ, −sin θ) satisfies
/// u_r d + V_c ∥ t, i.e. d = (λ t − V_c)/u_r with |d| = 1,
/// λ = t·V_c + √((t·V_c)² − |V_c|² + u_r²) — as β_c = ψ_p − ψ and
/// α_c = θ − θ_p (Fossen's signs, those of ψ_d = ψ_p − β̂_c,
/// θ_d = θ_p + α̂_c); and the surge over ground that goes with them,
/// u = u_r + V_c·d.
fn crab_angles(t: Vector3<f64>, vc: Vector3<f64>, ur: f64) -> (f64, f64, f64) {
    let tv = t.dot(&vc);
    let lambda = tv + (tv * tv - vc.norm_squared() + ur * ur).sqrt();
    let d = (t * lambda - vc) / ur;
    let (psi, theta) = (d[1].atan2(d[0]), (-d[2]).asin());
    let (psi_p, theta_p) = (t[1].atan2(t[0]), (-t[2]).atan2(t[0].hypot(t[1])));
    (wrap_angle(psi_p - psi), theta - theta_p, ur + vc.dot(&d))
}

fn mss_config() -> Los3Config {
    Los3Config {
        guidance: Los3Guidance::Alos,
        lookahead_h: 20.0,
        lookahead_v: 20.0,
        gamma_h: 0.001,
        gamma_v: 0.001,
        u_d: 2.0,
        ..Los3Config::DEFAULT
    }
}

/// The MSS mission with 3-D ALOS (Δ_h = Δ_v = 20 m, γ_h = γ_v = 0.001,
/// M = 20°, R_switch = 5 m; u_d = 2 m/s, close to the REMUS 100 at MSS's
/// 1300 rpm) on the Do & Pan plant: every waypoint is reached within
/// R_switch, in order; each switch happens at the first tick inside the
/// circle; on the second half of each leg after the first the errors stay
/// below 0.15 m (leg 0, started at 1 m/s with zero estimates, below 4 m);
/// β̂_c, α̂_c end at the crab angles the current forces on the last leg.
/// Without adaptation (γ → 0) the last leg keeps the offset Δ_h tan β_c
/// (within 1 %) and every leg stays more than 2.5 m off (the last leg's
/// Δ_h tan β_c is 2.79 m: the crab angles of a 2 m/s speed through the water).
#[test]
fn mss_mission_alos_reaches_every_waypoint_and_learns_the_crab_angles() {
    let m = mission(mss_config());
    for (i, (d, t)) in m.closest.iter().enumerate() {
        eprintln!("waypoint {i}: closest {d:.3} m at t = {t:.1} s");
    }
    for (i, w) in m.closest.windows(2).enumerate().skip(1) {
        assert!(
            w[1].1 > w[0].1,
            "waypoint {} reached before waypoint {i}",
            i + 1
        );
    }
    assert!(
        m.closest.iter().all(|(d, _)| *d < R_SWITCH),
        "{:?}",
        m.closest
    );
    assert_eq!(m.switches.len(), 5, "{:?}", m.switches);
    for (t, inside, before) in &m.switches {
        eprintln!(
            "switch at t = {t:.2} s: {inside:.3} m from the waypoint, {before:.3} m a tick before"
        );
        assert!(*inside < R_SWITCH && *before >= R_SWITCH);
    }
    for (leg, (ye, ze)) in m.straight.iter().enumerate() {
        eprintln!("leg {leg}, second half: max |y_e| {ye:.4} m, max |z_e| {ze:.4} m");
    }
    // Leg 0 starts at 1 m/s with zero estimates: β̂_c is still adapting there.
    let later = &m.straight[1..];
    assert!(
        later.iter().all(|(ye, ze)| *ye < 0.15 && *ze < 0.15),
        "{:?}",
        m.straight
    );
    assert!(
        m.straight[0].0 < 4.0 && m.straight[0].1 < 4.0,
        "{:?}",
        m.straight
    );
    let n = MSS_WAYPOINTS.len();
    let t = (Vector3::from(MSS_WAYPOINTS[n - 1]) - Vector3::from(MSS_WAYPOINTS[n - 2])).normalize();
    let vc = Vector3::new(
        0.5 * 30f64.to_radians().cos(),
        0.5 * 30f64.to_radians().sin(),
        0.1,
    );
    let (beta_c, alpha_c, u_ground) = crab_angles(t, vc, mss_config().u_d);
    eprintln!(
        "last leg, 1300-1400 s: beta_hat {:.5} vs beta_c {beta_c:.5} rad, alpha_hat {:.5} vs alpha_c {alpha_c:.5} rad (mean u over ground {:.4} m/s, predicted {u_ground:.4}), mean y_e {:.2e} m",
        m.est[0], m.est[1], m.u, m.ye
    );
    assert!((m.est[0] - beta_c).abs() < 1e-4 && (m.est[1] - alpha_c).abs() < 1e-4);
    // The surge autopilot holds the speed through the water: the ground surge
    // is the one its crab angles imply.
    assert!((m.u - u_ground).abs() < 1e-3, "{} vs {u_ground}", m.u);
    assert!(
        beta_c.abs() > 0.1 && alpha_c.abs() > 0.03,
        "the current is felt"
    );
    // The values docs/mss-mission.md prints.
    assert_eq!(
        ((beta_c * 1e4).round(), (alpha_c * 1e4).round()),
        (-1384.0, 500.0)
    );

    let frozen = mission(Los3Config {
        gamma_h: 1e-12,
        gamma_v: 1e-12,
        ..mss_config()
    });
    let want = 20.0 * beta_c.tan();
    eprintln!(
        "gamma -> 0: last leg mean y_e {:.4} m (Delta_h tan beta_c = {want:.4} m)",
        frozen.ye
    );
    assert!(
        (frozen.ye / want - 1.0).abs() < 0.01,
        "{} vs {want}",
        frozen.ye
    );
    assert!(
        frozen.straight.iter().all(|(ye, _)| *ye > 2.5),
        "the 0.15 m bound must fail on every leg without adaptation: {:?}",
        frozen.straight
    );
}
