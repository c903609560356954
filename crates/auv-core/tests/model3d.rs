//! Physics and property tests of the 5-DOF plant of SPEC §7 and its
//! disturbances: what the undamped model conserves (and what Z21's printed
//! signs break), saturation, the Z21 disturbance, the ocean current, the
//! time-series disturbance, RK4 order on the plant, and bad parameters.
//!
//! Measured values are printed (`cargo test --test model3d -- --nocapture`).

use auv_core::integrate::rk4;
use auv_core::model::disturbance::{current_body, Z21_SUDDEN_WINDOW};
use auv_core::model::do_pan::rotation;
use auv_core::model::{
    Disturbance, DoPan, DoPanParams, DoPanPlant, Forces3, Plant, Series, State3,
};
use auv_core::Error;
use nalgebra::Vector3;

const EPS: f64 = f64::EPSILON;

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|e| format!("{e:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn plant(params: DoPanParams, disturbance: Disturbance) -> DoPanPlant {
    DoPanPlant::new(DoPan::new(params).unwrap(), disturbance).unwrap()
}

fn state(eta: [f64; 5], nu: [f64; 5]) -> State3 {
    State3::from([
        eta[0], eta[1], eta[2], eta[3], eta[4], nu[0], nu[1], nu[2], nu[3], nu[4],
    ])
}

/// The Do & Pan vehicle with every damping term, the restoring moment
/// (GM_L = 0) and nothing else changed.
fn undamped() -> DoPanParams {
    DoPanParams {
        d11: 0.0,
        d22: 0.0,
        d33: 0.0,
        d55: 0.0,
        d66: 0.0,
        d_u2: 0.0,
        d_v2: 0.0,
        d_v3: 0.0,
        d_w2: 0.0,
        d_w3: 0.0,
        GM_L: 0.0,
        ..DoPanParams::DO_PAN
    }
}

/// ½(m11 u² + m22 v² + m33 w² + m55 q² + m66 r²).
fn kinetic_energy(p: &DoPanParams, x: &State3) -> f64 {
    let m = [p.m11, p.m22, p.m33, p.m55, p.m66];
    0.5 * (0..5).map(|i| m[i] * x[5 + i] * x[5 + i]).sum::<f64>()
}

/// Largest relative deviation of the kinetic energy from its initial value
/// along `n` RK4 steps of size `h` of `f`.
fn energy_drift(
    p: &DoPanParams,
    f: impl Fn(f64, &State3) -> State3,
    x0: &State3,
    h: f64,
    n: usize,
) -> f64 {
    let e0 = kinetic_energy(p, x0);
    let mut x = *x0;
    let mut worst: f64 = 0.0;
    for i in 0..n {
        x = rk4(&f, i as f64 * h, &x, h);
        worst = worst.max((kinetic_energy(p, &x) - e0).abs() / e0);
    }
    worst
}

/// The kinetics of SPEC §7, written out again here (not read from the
/// library), with the three rows Z21's text prints differently switchable
/// to the printed form: `typo[0]`: +m33 w q in u̇; `typo[1]`: +m11 u r in v̇;
/// `typo[2]`: (m11 + m22) u v in ṙ.
fn spec_kinetics(p: &DoPanParams, x: &State3, tau: &Forces3, typo: [bool; 3]) -> [f64; 5] {
    let (theta, u, v, w, q, r) = (x[3], x[5], x[6], x[7], x[8], x[9]);
    let s = |flip: bool| if flip { -1.0 } else { 1.0 };
    [
        (p.m22 * v * r - s(typo[0]) * p.m33 * w * q - p.d11 * u - p.d_u2 * u.abs() * u + tau.tau_u)
            / p.m11,
        (-s(typo[1]) * p.m11 * u * r - p.d22 * v - p.d_v2 * v.abs() * v - p.d_v3 * v.powi(3))
            / p.m22,
        (p.m11 * u * q - p.d33 * w - p.d_w2 * w.abs() * w - p.d_w3 * w.powi(3)) / p.m33,
        ((p.m33 - p.m11) * u * w - p.d55 * q - p.W * p.GM_L * theta.sin() + tau.tau_q) / p.m55,
        ((p.m11 - s(typo[2]) * p.m22) * u * v - p.d66 * r + tau.tau_r) / p.m66,
    ]
}

/// A state with all five velocities non-zero and moderate pitch.
fn moving_state() -> State3 {
    state([5.0, -3.0, 40.0, 0.3, 0.7], [1.5, 0.4, -0.3, 0.08, -0.12])
}

// ---------------------------------------------------------------------------
// 1. Energy
// ---------------------------------------------------------------------------

/// SPEC §7: the Coriolis/Munk terms do no work,
/// u(m22 v r − m33 w q) + v(−m11 u r) + w(m11 u q) + q(m33 − m11) u w +
/// r(m11 − m22) u v = 0, so with damping, restoring, inputs and
/// disturbances off the kinetic energy T is constant.
///
/// RK4 does not conserve T exactly (it is not symplectic), but its error is
/// the O(h⁴) global truncation error: per step ~ (λh)⁵/5! relative, λ the
/// rate of the velocity dynamics. That rate is set by the velocities over
/// the mass ratios, λ ~ (m11/m22) u, √(m11 |m11 − m22| u²/(m22 m66)) ≲ 1 1/s
/// for |u| = 1.5 m/s, so λh ≲ 0.01 and 5000 steps give ≲ 5000·1e-10/120 ≈
/// 4e-9 as an upper estimate (measured 5e-12). Halving h must divide the
/// drift by ≈ 2⁴ — this shows the drift is RK4 truncation, not a model term.
/// The same check with any one of Z21's printed signs gives an O(1) drift.
#[test]
fn undamped_unforced_model_conserves_kinetic_energy() {
    let p = undamped();
    let pl = plant(p, Disturbance::None);
    let zero = Forces3::default();
    let x0 = moving_state();
    let f = |t: f64, x: &State3| pl.derivative(t, x, &zero);
    let drift = energy_drift(&p, f, &x0, 0.01, 5000);
    let drift_half = energy_drift(&p, f, &x0, 0.005, 10000);
    let drift2 = energy_drift(&p, f, &x0, 0.02, 2500);
    let drift4 = energy_drift(&p, f, &x0, 0.04, 1250);
    let ratios = [drift4 / drift2, drift2 / drift, drift / drift_half];
    eprintln!(
        "kinetic energy over 50 s: max relative drift {drift4:.2e}, {drift2:.2e}, {drift:.2e}, {drift_half:.2e} for h = 0.04, 0.02, 0.01, 0.005; ratios {ratios:.1?}"
    );
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
    // A drift of the model would not depend on h (ratio ≈ 1); RK4's shrinks
    // as h⁴: the ratios approach 16 from above as h → 0 (measured 26, 21,
    // 16: at the larger steps the h⁵, h⁶ terms still count).
    for r in ratios {
        assert!(r > 12.0, "drift does not shrink as h^4: ratios {ratios:?}");
    }
    // The motion is not trivial: energy moves between the modes (u even
    // changes sign; the motion is close to periodic, period ≈ 25 s).
    let mut x = x0;
    let mut change: f64 = 0.0;
    for i in 0..5000 {
        x = rk4(f, i as f64 * 0.01, &x, 0.01);
        change = change.max((x.fixed_rows::<5>(5) - x0.fixed_rows::<5>(5)).norm());
    }
    eprintln!("  max |nu(t) - nu(0)| = {change:.3}");
    assert!(change > 1.0, "velocities barely moved: {change}");

    // The library's kinetics are the SPEC equations written out above.
    let full = plant(DoPanParams::DO_PAN, Disturbance::None);
    let tau = Forces3 {
        tau_u: 1200.0,
        tau_q: -300.0,
        tau_r: 450.0,
    };
    for k in 0..20 {
        let a = k as f64;
        let xs = state(
            [0.0, 0.0, 0.0, 0.6 * (0.7 * a).sin(), a],
            [
                2.0 * (1.3 * a).cos(),
                0.5 * (0.9 * a).sin(),
                -0.4 * (1.7 * a).cos(),
                0.1 * (2.1 * a).sin(),
                -0.2 * (0.4 * a).cos(),
            ],
        );
        let lib = full.derivative(0.0, &xs, &tau);
        let spec = spec_kinetics(&DoPanParams::DO_PAN, &xs, &tau, [false; 3]);
        for i in 0..5 {
            assert!(
                (lib[5 + i] - spec[i]).abs() <= 1e-14 * (1.0 + spec[i].abs()),
                "row {i}: library {} vs SPEC {}",
                lib[5 + i],
                spec[i]
            );
        }
    }

    // Any one of Z21's printed signs breaks the conservation by far more
    // than the RK4 drift: the test can tell the corrected model from them.
    for (label, typo) in [
        ("u-dot: +m33 w q", [true, false, false]),
        ("v-dot: +m11 u r", [false, true, false]),
        ("r-dot: (m11 + m22) u v", [false, false, true]),
    ] {
        let g = |t: f64, x: &State3| {
            let mut d = pl.derivative(t, x, &zero);
            let k = spec_kinetics(&p, x, &zero, typo);
            for i in 0..5 {
                d[5 + i] = k[i];
            }
            d
        };
        let bad = energy_drift(&p, g, &x0, 0.01, 5000);
        eprintln!("  Z21 printed {label}: relative drift {bad:.2e}");
        assert!(bad > 1e-2, "{label}: drift {bad:e}");
    }
}

// ---------------------------------------------------------------------------
// 2. Saturation
// ---------------------------------------------------------------------------

/// Z21 eq. 41: |τ_u| ≤ 2·10⁴ N, |τ_q|, |τ_r| ≤ 1.5·10⁴ N m, plant-side.
#[test]
fn saturation_is_respected_and_used_by_the_plant() {
    let pl = plant(DoPanParams::DO_PAN, Disturbance::None);
    let lim = [2.0e4, 1.5e4, 1.5e4];
    let mut cmds = vec![f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300];
    for k in -100..=100 {
        cmds.push(500.0 * k as f64);
    }
    for &a in &cmds {
        for &b in cmds.iter().step_by(7) {
            let cmd = Forces3 {
                tau_u: a,
                tau_q: b,
                tau_r: -a,
            };
            let ap = pl.applied(&cmd);
            for (i, (c, v)) in [(a, ap.tau_u), (b, ap.tau_q), (-a, ap.tau_r)]
                .into_iter()
                .enumerate()
            {
                assert!(v.abs() <= lim[i], "component {i}: {c} -> {v}");
                if c.abs() >= lim[i] {
                    assert_eq!(v, lim[i].copysign(c), "component {i}: {c} -> {v}");
                } else {
                    assert_eq!(v, c, "component {i}: within the limit {c} -> {v}");
                }
            }
        }
    }
    assert_eq!(pl.applied(&cmds_exact(lim)), cmds_exact(lim));

    // The derivative uses the applied forces: a command beyond the limits
    // gives exactly the derivative of the limits.
    let x = moving_state();
    let big = Forces3 {
        tau_u: 5e4,
        tau_q: -3e4,
        tau_r: 2e5,
    };
    let at_limit = Forces3 {
        tau_u: 2e4,
        tau_q: -1.5e4,
        tau_r: 1.5e4,
    };
    assert_eq!(
        pl.derivative(3.0, &x, &big),
        pl.derivative(3.0, &x, &at_limit)
    );
    let d0 = pl.derivative(3.0, &x, &Forces3::default());
    let d1 = pl.derivative(3.0, &x, &big);
    let p = DoPanParams::DO_PAN;
    let expect = [2e4 / p.m11, 0.0, 0.0, -1.5e4 / p.m55, 1.5e4 / p.m66];
    for i in 0..5 {
        assert!(
            (d1[5 + i] - d0[5 + i] - expect[i]).abs() < 1e-12,
            "row {i}: {} vs {}",
            d1[5 + i] - d0[5 + i],
            expect[i]
        );
    }
    // The kinematic rows do not depend on the input.
    assert_eq!(d1.fixed_rows::<5>(0), d0.fixed_rows::<5>(0));
}

fn cmds_exact(lim: [f64; 3]) -> Forces3 {
    Forces3 {
        tau_u: -lim[0],
        tau_q: lim[1],
        tau_r: -lim[2],
    }
}

// ---------------------------------------------------------------------------
// 3. Z21 disturbance
// ---------------------------------------------------------------------------

/// Z21 eq. 42 and the sudden part of Case 2 (SPEC §7), against the formulas
/// written out here.
#[test]
fn z21_disturbance_matches_the_formulas() {
    let veh = DoPan::do_pan();
    let p = DoPanParams::DO_PAN;
    let d = |t: f64| 1.0 + 0.1 * (0.2 * t).sin();
    let ds = |t: f64| 5.0 + 0.5 * (0.2 * t).sin();
    let expect = |dt: f64| {
        [
            -0.2 * p.m11 * dt,
            0.1 * p.m22 * dt,
            -0.1 * p.m33 * dt,
            0.1 * p.m55 * dt,
            -0.2 * p.m66 * dt,
        ]
    };
    assert_eq!(Z21_SUDDEN_WINDOW, (100.0, 105.0));
    for t in [
        0.0, 7.3, 31.4, 99.99, 100.0, 102.5, 105.0, 105.01, 150.0, 200.0,
    ] {
        let inside = (100.0..=105.0).contains(&t);
        for sudden in [false, true] {
            let got = Disturbance::Z21 { sudden }.forces(t, &veh);
            let dt = if sudden && inside { d(t) + ds(t) } else { d(t) };
            let want = expect(dt);
            for i in 0..5 {
                assert!(
                    (got[i] - want[i]).abs() <= 4.0 * EPS * want[i].abs(),
                    "t = {t}, sudden = {sudden}, row {i}: {} vs {}",
                    got[i],
                    want[i]
                );
            }
        }
    }
    // Values at t = 0 (d = 1), from Z21 Table 3's masses by hand.
    let at0 = Disturbance::Z21 { sudden: false }.forces(0.0, &veh);
    for (got, want) in at0.iter().zip([-223.2, 213.3, -213.3, 406.1, -812.2]) {
        assert!((got - want).abs() < 1e-12, "{at0:?}");
    }
    // At t = 102.5 the sudden part multiplies the nominal force by ≈ 6.
    let a = Disturbance::Z21 { sudden: true }.forces(102.5, &veh);
    let b = Disturbance::Z21 { sudden: false }.forces(102.5, &veh);
    eprintln!("Z21 at t = 102.5: nominal {b:.2?}, with sudden {a:.2?}");
    // None and Current apply no generalized force.
    assert_eq!(Disturbance::None.forces(3.0, &veh), [0.0; 5]);
    let cur = Disturbance::Current {
        velocity: [0.5, 0.0, 0.0],
    };
    assert_eq!(cur.forces(3.0, &veh), [0.0; 5]);

    // The plant adds the forces divided by the masses.
    let x = moving_state();
    let zero = Forces3::default();
    let with = plant(DoPanParams::DO_PAN, Disturbance::Z21 { sudden: true });
    let without = plant(DoPanParams::DO_PAN, Disturbance::None);
    let m = [p.m11, p.m22, p.m33, p.m55, p.m66];
    for t in [50.0, 101.0] {
        let f = Disturbance::Z21 { sudden: true }.forces(t, &veh);
        let (a, b) = (
            with.derivative(t, &x, &zero),
            without.derivative(t, &x, &zero),
        );
        for i in 0..5 {
            assert!(
                (a[5 + i] - b[5 + i] - f[i] / m[i]).abs() < 1e-13,
                "t = {t}, row {i}"
            );
        }
        assert_eq!(a.fixed_rows::<5>(0), b.fixed_rows::<5>(0));
    }
}

// ---------------------------------------------------------------------------
// 4. Ocean current
// ---------------------------------------------------------------------------

/// The current in body axes is R_IBᵀ V_c.
#[test]
fn current_in_body_axes_is_the_rotated_current() {
    let vc = [0.4, -0.3, 0.05];
    for (th, ps) in [(0.0, 0.0), (0.3, 1.0), (-0.7, -2.5), (1.2, 3.0)] {
        let a = current_body(&vc, th, ps);
        let b = rotation(th, ps).transpose() * Vector3::from(vc);
        assert!((a - b).norm() < 1e-15, "{a} vs {b}");
    }
}

/// ν_r = 0 is invariant (every translational hydrodynamic term vanishes at
/// ν_r = 0, whatever q, r, θ), so a vehicle at rest in the water moves with
/// it: inertial velocity R_IB ν = V_c and position p0 + V_c t. The test
/// pitches and turns the vehicle (torques on, restoring on) so that ν_c
/// changes in body axes; only the RK4 error of tracking ν = R_IBᵀ(θ, ψ) V_c
/// remains (O(h⁴), here ~1e-13). With ν̇_c = −(0, q, r) × ν_c (the roll-free
/// body rate) instead of the rate ω_e = (−r tanθ, q, r) of the attitude
/// kinematics, the vehicle would leave the water's motion: shown at the end.
#[test]
fn vehicle_at_rest_in_the_water_drifts_with_the_current() {
    let vc = [0.4, -0.3, 0.05];
    let vcv = Vector3::from(vc);
    let (h, n) = (0.01, 6000);
    // Undamped: no torque (r stays constant, θ oscillates on the restoring
    // moment). Damped: small constant torques that keep it turning.
    let torques = [(0.0, 0.0), (30.0, -40.0)];
    for ((label, params), (tq, tr)) in [
        ("undamped", undamped()),
        ("Do & Pan (damped)", DoPanParams::DO_PAN),
    ]
    .into_iter()
    .zip(torques)
    {
        let cmd = Forces3 {
            tau_u: 0.0,
            tau_q: tq,
            tau_r: tr,
        };
        let pl = plant(
            DoPanParams {
                GM_L: 0.1,
                ..params
            },
            Disturbance::Current { velocity: vc },
        );
        let (th0, ps0) = (0.25, 1.0);
        let nu_c = current_body(&vc, th0, ps0);
        let x0 = state(
            [10.0, 20.0, 30.0, th0, ps0],
            [nu_c[0], nu_c[1], nu_c[2], 0.05, 0.08],
        );
        let mut x = x0;
        let (mut worst_v, mut worst_p): (f64, f64) = (0.0, 0.0);
        let (mut th_rng, mut ps_rng) = ((x0[3], x0[3]), (x0[4], x0[4]));
        for i in 0..n {
            x = pl.step(i as f64 * h, &x, &cmd, h, 1);
            let t = (i + 1) as f64 * h;
            let v_i = pl.vehicle.inertial_velocity(&x);
            worst_v = worst_v.max((v_i - vcv).norm());
            let p = Vector3::new(x[0], x[1], x[2]);
            let p_exact = Vector3::new(x0[0], x0[1], x0[2]) + vcv * t;
            worst_p = worst_p.max((p - p_exact).norm());
            th_rng = (th_rng.0.min(x[3]), th_rng.1.max(x[3]));
            ps_rng = (ps_rng.0.min(x[4]), ps_rng.1.max(x[4]));
        }
        eprintln!(
            "current, {label}: over {} s, theta in [{:.2}, {:.2}], psi in [{:.2}, {:.2}]; max |v_I - V_c| = {worst_v:.2e} m/s, max |p - (p0 + V_c t)| = {worst_p:.2e} m",
            n as f64 * h,
            th_rng.0,
            th_rng.1,
            ps_rng.0,
            ps_rng.1
        );
        assert!(
            ps_rng.1 - ps_rng.0 > 1.0 && th_rng.1 - th_rng.0 > 0.2,
            "{label}: the vehicle must turn and pitch for the test to mean anything"
        );
        assert!(worst_v < 1e-11, "{label}: |v_I - V_c| = {worst_v:e}");
        assert!(worst_p < 1e-9, "{label}: position error {worst_p:e}");
    }

    // The same run with ν̇_c = −(0, q, r) × ν_c: the spurious forcing
    // r tanθ (0, −w_c, v_c) makes the vehicle leave the water's motion.
    let pl = plant(undamped(), Disturbance::Current { velocity: vc });
    let veh = pl.vehicle;
    let naive = |_t: f64, x: &State3| {
        let (th, ps, q, r) = (x[3], x[4], x[8], x[9]);
        let nu_c = current_body(&vc, th, ps);
        let rel = state(
            [x[0], x[1], x[2], th, ps],
            [x[5] - nu_c[0], x[6] - nu_c[1], x[7] - nu_c[2], q, r],
        );
        let a = veh.kinetics(&rel, &Forces3::default(), &[0.0; 5]);
        let c = -Vector3::new(0.0, q, r).cross(&nu_c);
        let v = veh.inertial_velocity(x);
        State3::from([
            v[0],
            v[1],
            v[2],
            q,
            r / th.cos(),
            a[0] + c[0],
            a[1] + c[1],
            a[2] + c[2],
            a[3],
            a[4],
        ])
    };
    let nu_c = current_body(&vc, 0.25, 1.0);
    let mut x = state(
        [10.0, 20.0, 30.0, 0.25, 1.0],
        [nu_c[0], nu_c[1], nu_c[2], 0.05, 0.08],
    );
    let mut worst: f64 = 0.0;
    for i in 0..n {
        x = rk4(naive, i as f64 * h, &x, h);
        worst = worst.max((veh.inertial_velocity(&x) - vcv).norm());
    }
    eprintln!(
        "  with (0, q, r) instead of (-r tan(theta), q, r): max |v_I - V_c| = {worst:.2e} m/s"
    );
    assert!(worst > 1e-3, "the naive rate should fail: {worst:e}");
}

/// With damping and no thrust, a vehicle starting at rest relative to the
/// ground (ν_r = −ν_c) is carried along: ν_r → 0 and v_I → V_c. The slowest
/// mode is surge, linear damping only (d_u2 = 0): time constant
/// m11/d11 = 43.8 s, so after 800 s |u_r| ≲ 0.5·e^(−18) ≈ 1e-8.
#[test]
fn damped_vehicle_is_carried_along_by_the_current() {
    let vc = [0.4, -0.3, 0.05];
    let vcv = Vector3::from(vc);
    let pl = plant(DoPanParams::DO_PAN, Disturbance::Current { velocity: vc });
    let zero = Forces3::default();
    let x0 = state([0.0, 0.0, 50.0, 0.0, 0.3], [0.0; 5]);
    let (h, n) = (0.05, 16000);
    let mut x = x0;
    let mut report = Vec::new();
    for i in 0..n {
        x = pl.step(i as f64 * h, &x, &zero, h, 1);
        if (i + 1) % 4000 == 0 {
            let nu_c = current_body(&vc, x[3], x[4]);
            let nu_r = Vector3::new(x[5], x[6], x[7]) - nu_c;
            report.push(((i + 1) as f64 * h, nu_r.norm(), x[3], x[8], x[9]));
        }
    }
    for (t, nr, th, q, r) in &report {
        eprintln!("current, damped, from rest: t = {t:.0} s: |nu_r| = {nr:.2e} m/s, theta = {th:.3}, q = {q:.1e}, r = {r:.1e}");
    }
    let (_, nr, th, q, r) = *report.last().unwrap();
    let v_i = pl.vehicle.inertial_velocity(&x);
    eprintln!("  final |v_I - V_c| = {:.2e} m/s", (v_i - vcv).norm());
    assert!(nr < 1e-6, "|nu_r| = {nr:e}");
    assert!((v_i - vcv).norm() < 1e-6);
    assert!(q.abs() < 1e-6 && r.abs() < 1e-6, "q {q:e}, r {r:e}");
    // In equilibrium the pitch restoring moment is balanced by nothing: θ → 0.
    assert!(th.abs() < 1e-5, "theta {th:e}");
    // |ν_r| decreases over the run.
    assert!(report.windows(2).all(|w| w[1].1 < w[0].1));
}

// ---------------------------------------------------------------------------
// 5. Time series
// ---------------------------------------------------------------------------

#[test]
fn series_interpolates_and_holds() {
    let t = [0.0, 10.0, 15.0];
    let v = [
        [0.0, 1.0, 2.0, 3.0, 4.0],
        [10.0, -1.0, 2.0, 0.0, 4.0],
        [0.0, 0.0, 0.0, 0.0, 1.0],
    ];
    let s = Series::new(&t, &v).unwrap();
    let lerp = |a: &[f64; 5], b: &[f64; 5], w: f64| -> [f64; 5] {
        core::array::from_fn(|k| a[k] + w * (b[k] - a[k]))
    };
    assert_eq!(s.eval(-5.0), v[0]);
    assert_eq!(s.eval(0.0), v[0]);
    assert_eq!(s.eval(10.0), v[1]);
    assert_eq!(s.eval(15.0), v[2]);
    assert_eq!(s.eval(1e9), v[2]);
    for (tt, want) in [
        (2.5, lerp(&v[0], &v[1], 0.25)),
        (7.5, lerp(&v[0], &v[1], 0.75)),
        (12.0, lerp(&v[1], &v[2], 0.4)),
    ] {
        let got = s.eval(tt);
        for k in 0..5 {
            assert!(
                (got[k] - want[k]).abs() < 1e-14,
                "t = {tt}: {got:?} vs {want:?}"
            );
        }
    }
    // Through the Disturbance and the plant.
    let veh = DoPan::do_pan();
    let d = Disturbance::Series(s.clone());
    assert_eq!(d.forces(12.0, &veh), s.eval(12.0));
    // A single sample is a constant.
    let one = Series::new(&[3.0], &[[1.0, 2.0, 3.0, 4.0, 5.0]]).unwrap();
    for tt in [-1.0, 3.0, 10.0] {
        assert_eq!(one.eval(tt), [1.0, 2.0, 3.0, 4.0, 5.0]);
    }

    // Bad input.
    let row = [0.0; 5];
    assert_eq!(
        Series::<f64>::new(&[], &[]).unwrap_err(),
        Error::BadLength {
            field: "disturbance.t",
            len: 0,
            allowed: "at least 1 sample"
        }
    );
    assert_eq!(
        Series::new(&[0.0, 1.0], &[row]).unwrap_err().field(),
        "disturbance.values"
    );
    assert_eq!(
        Series::new(&[0.0, f64::NAN], &[row, row]).unwrap_err(),
        Error::NotFinite {
            field: "disturbance.t"
        }
    );
    assert!(matches!(
        Series::new(&[0.0, 1.0, 1.0], &[row; 3]).unwrap_err(),
        Error::OutOfRange {
            field: "disturbance.t",
            value,
            ..
        } if value == 1.0
    ));
    assert_eq!(
        Series::new(&[2.0, 1.0], &[row; 2]).unwrap_err().field(),
        "disturbance.t"
    );
    let mut bad = [row; 2];
    bad[1][3] = f64::INFINITY;
    assert_eq!(
        Series::new(&[0.0, 1.0], &bad).unwrap_err(),
        Error::NotFinite {
            field: "disturbance.values"
        }
    );
}

// ---------------------------------------------------------------------------
// 6. RK4 order on the 5-DOF plant
// ---------------------------------------------------------------------------

/// SPEC §0: RK4 global error O(h⁴) on the 5-DOF plant with constant inputs
/// and the (smooth, time-varying) Z21 disturbance. |v|v and |w|w are only C¹
/// at v = 0, w = 0, so the start is chosen where v, w, u keep their signs
/// (asserted along the reference).
#[test]
fn rk4_is_fourth_order_on_the_5dof_plant() {
    let pl = plant(DoPanParams::DO_PAN, Disturbance::Z21 { sudden: false });
    let cmd = Forces3 {
        tau_u: 500.0,
        tau_q: 200.0,
        tau_r: 500.0,
    };
    let x0 = state([0.0, 0.0, 50.0, 0.0, 0.3], [2.0, -0.4, -0.4, 0.05, 0.05]);
    // The open-loop vehicle is unstable (Munk moments, no fins): from here v
    // and w stay negative for ≈ 10 s.
    let t_end = 8.0;
    let run = |n: usize, check: bool| {
        let h = t_end / n as f64;
        let mut x = x0;
        for i in 0..n {
            x = pl.step(i as f64 * h, &x, &cmd, h, 1);
            if check {
                assert!(
                    x[5] > 0.1 && x[6] < -0.05 && x[7] < -0.05 && x[3].abs() < 1.0,
                    "precondition: signs kept (t = {}, x = {x:?})",
                    (i + 1) as f64 * h
                );
            }
        }
        x
    };
    // Reference with h 64 times smaller than the finest tested step.
    let reference = run(400 * 64, true);
    let ns = [50, 100, 200, 400];
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| (run(n, false) - reference).norm())
        .collect();
    let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!(
        "5-DOF plant, T = {t_end}: reference {:?}\n  errors (h = 0.16 ... 0.02) {}, ratios {ratios:.2?}",
        reference.as_slice(),
        sci(&errs)
    );
    // Round-off bound n ε |x| ≈ 400·2.2e-16·51 ≈ 4.5e-12: the finest error
    // must be far above it for the ratio to mean anything.
    assert!(errs[3] > 1e2 * 400.0 * EPS * reference.norm(), "{errs:?}");
    for r in &ratios {
        assert!(
            (14.0..=18.0).contains(r),
            "ratios {ratios:?}, errors {errs:?}"
        );
    }
}

// ---------------------------------------------------------------------------
// 7. Bad parameters
// ---------------------------------------------------------------------------

#[test]
fn bad_parameters_are_rejected_with_their_name() {
    let base = DoPanParams::DO_PAN;
    let err = |p: DoPanParams| DoPan::new(p).unwrap_err();
    assert_eq!(
        err(DoPanParams { m22: -5.0, ..base }),
        Error::OutOfRange {
            field: "m22",
            value: -5.0,
            allowed: "(0, inf)"
        }
    );
    assert_eq!(err(DoPanParams { m55: 0.0, ..base }).field(), "m55");
    assert_eq!(err(DoPanParams { d_v3: -1.0, ..base }).field(), "d_v3");
    assert_eq!(
        err(DoPanParams {
            d66: f64::NAN,
            ..base
        }),
        Error::NotFinite { field: "d66" }
    );
    assert_eq!(err(DoPanParams { W: 0.0, ..base }).field(), "W");
    assert_eq!(
        err(DoPanParams {
            GM_L: f64::INFINITY,
            ..base
        })
        .field(),
        "GM_L"
    );
    for (name, p) in [
        (
            "tau_u_max",
            DoPanParams {
                tau_u_max: 0.0,
                ..base
            },
        ),
        (
            "tau_q_max",
            DoPanParams {
                tau_q_max: -1.0,
                ..base
            },
        ),
        (
            "tau_r_max",
            DoPanParams {
                tau_r_max: 0.0,
                ..base
            },
        ),
    ] {
        assert!(
            matches!(err(p), Error::OutOfRange { field, .. } if field == name),
            "{name}: {:?}",
            err(p)
        );
    }
    // Zero damping and any finite GM_L are valid.
    assert!(DoPan::new(undamped()).is_ok());
    assert!(DoPan::new(DoPanParams { GM_L: -0.2, ..base }).is_ok());
    // A non-finite current.
    assert_eq!(
        DoPanPlant::new(
            DoPan::do_pan(),
            Disturbance::Current {
                velocity: [0.0, f64::NAN, 0.0]
            }
        )
        .unwrap_err(),
        Error::NotFinite {
            field: "disturbance.velocity"
        }
    );
}
