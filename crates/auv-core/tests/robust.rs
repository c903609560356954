//! Tests of the robust hybrid adaptive/switching controller (SPEC §6):
//! the rate coefficients R0, R_v̇ against directional finite differences,
//! the relation ε = (1 − q3 g3) ε̃ with the backstepping law, the Lyapunov
//! bookkeeping of both f1 variants, the switching rule's sign property,
//! dwell time and hysteresis, projection, and bad configurations.

#![allow(clippy::needless_range_loop)] // parallel arrays indexed together read clearer

use auv_core::control::{
    Backstepping, Controller, Gains2, Projection, Q3Rule, Robust, RobustConfig, Variant,
};
use auv_core::integrate::rk4;
use auv_core::model::{Infante, InfanteParams, Plant};
use auv_core::path::{Path, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::{SVector, Vector6};

/// LJ08's switching bounds (SPEC §6).
const Q_BOUNDS: [[f64; 2]; 3] = [[-0.1051, -0.0526], [-0.2534, -0.0676], [0.5, 0.7]];

fn gains() -> Gains2 {
    Gains2 {
        u_d: 2.0,
        ..Gains2::LS07
    }
}

fn table_i() -> Path2 {
    Polynomial::table_i().into()
}

/// Every Infante parameter misestimated by 30–50 % (the same factors as the
/// bundled LJ08 Fig. 7–14 scenarios).
fn misestimated() -> Infante {
    let e = [
        0.3, -0.4, 0.5, -0.3, 0.4, -0.5, 0.35, 0.45, -0.35, 0.5, -0.4, 0.3, -0.45,
    ];
    let a = InfanteParams::INFANTE.to_array();
    Infante::new(InfanteParams::from_array(core::array::from_fn(|i| {
        a[i] * (1.0 + e[i])
    })))
    .unwrap()
}

fn fixed_config(switching: bool, lambda: f64) -> RobustConfig {
    let mut c = RobustConfig::new(gains(), Q_BOUNDS, [lambda; 7], [lambda; 3]);
    c.switching = switching;
    c
}

/// The continuous closed loop of a robust controller with its estimates
/// held: z = [x, y, ψ_B, u, v, r, μ].
fn closed_loop(plant: &Infante, c: &Robust<Path2>, z: &SVector<f64, 7>) -> SVector<f64, 7> {
    let x = Vector6::from_iterator(z.iter().take(6).copied());
    let (cmd, rf, _) = c.evaluate(&x, z[6]).unwrap();
    let xd = plant.derivative(0.0, &x, &cmd);
    let mut zd = SVector::<f64, 7>::zeros();
    zd.fixed_rows_mut::<6>(0).copy_from(&xd);
    zd[6] = rf.sdot / c.path().speed(z[6]);
    zd
}

fn start() -> SVector<f64, 7> {
    SVector::<f64, 7>::from([-20.0, 30.0, 0.0, 0.5, 0.0, 0.0, 0.0])
}

/// ṙ̃_d = R0 + R_v̇ v̇ (q̂ held): at states along a trajectory, the directional
/// derivative of r̃_d along ż with an *assumed* sway acceleration a, by a
/// central difference in state space, equals R0 + R_v̇ a for a = 0, 1 and the
/// true v̇. r̃_d does not depend on r, so the r-component of the direction is
/// set to an arbitrary value (a dependence would show as a mismatch).
/// Truncation error of the central difference: τ² |d³r̃_d/dσ³|/6 with τ = 1e-5
/// → ~1e-10 relative; round-off ~ε|r̃_d|/τ ~ 1e-11. Tolerance 1e-6 relative.
#[test]
fn reference_rate_coefficients_match_directional_finite_differences() {
    let plant = Infante::infante();
    for (model, q_hat_from) in [(plant, "true q"), (misestimated(), "misestimated q")] {
        let c = Robust::new(model, table_i(), fixed_config(false, 0.0), 0.0).unwrap();
        let q_hat = c.q_hat();
        let mut z = start();
        let h = 1e-3;
        let mut checked = 0;
        for k in 0..40_000 {
            if k % 2000 == 1000 {
                let x = Vector6::from_iterator(z.iter().take(6).copied());
                let mu = z[6];
                let rf = c.reference(&x, mu, q_hat).unwrap();
                let zd = closed_loop(&plant, &c, &z);
                for a in [0.0, 1.0, zd[4]] {
                    let mut dir = zd;
                    dir[4] = a;
                    dir[5] = 0.37; // arbitrary: r̃_d must not depend on r
                                   // u̇ along the direction is the commanded one (what R0 assumes).
                    dir[3] = -gains().k4 * (x[3] - gains().u_d);
                    let tau = 1e-5;
                    let at = |s: f64| {
                        let zz = z + dir * s;
                        let xx = Vector6::from_iterator(zz.iter().take(6).copied());
                        c.reference(&xx, zz[6], q_hat).unwrap().r_tilde_d
                    };
                    let fd = (at(tau) - at(-tau)) / (2.0 * tau);
                    let an = rf.r0 + rf.r_vdot * a;
                    let scale = rf.r0.abs() + rf.r_vdot.abs() * a.abs().max(1e-3) + 1e-6;
                    assert!(
                        (fd - an).abs() <= 1e-6 * scale,
                        "{q_hat_from}, t = {:.1}, v̇ = {a}: finite difference {fd:e} vs R0 + R_v̇ v̇ = {an:e}",
                        k as f64 * h
                    );
                    checked += 1;
                }
            }
            z = rk4(|_, zz| closed_loop(&plant, &c, zz), 0.0, &z, h);
        }
        assert_eq!(checked, 60);
    }
}

/// With the exact model and q̂ = q the two laws differ only in their error
/// variable: ε (backstepping, SPEC §5) = (1 − q3 g3) ε̃ (robust, SPEC §6),
/// at every state. Checked along a simulated trajectory.
#[test]
fn backstepping_error_is_scaled_robust_error() {
    let plant = Infante::infante();
    let path = table_i();
    let mut bs = Backstepping::new(plant, path.clone(), gains(), 0.0).unwrap();
    let rb = Robust::new(plant, path, fixed_config(false, 0.0), 0.0).unwrap();
    let cfg = SimConfig::new(0.01, 60.0, 1).unwrap();
    let mut worst: f64 = 0.0;
    let mut n = 0;
    let q3 = plant.q3();
    run(
        &plant,
        &mut bs.clone(),
        &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
        &cfg,
        |s| {
            if s.k % 10 == 0 {
                let mu = s.diagnostics.mu;
                let (_, sig) = bs.law(s.state, mu).unwrap();
                let (_, rf, eps_tilde) = rb.evaluate(s.state, mu).unwrap();
                let lhs = sig.eps;
                let rhs = (1.0 - q3 * rf.g[2]) * eps_tilde;
                worst = worst.max((lhs - rhs).abs() / (lhs.abs() + 1e-9));
                n += 1;
            }
        },
    );
    bs.reset();
    assert!(n > 500);
    assert!(worst < 1e-9, "worst relative mismatch {worst:e}");
}

/// Settling time to |y1|, |s1| < 0.1 m (last time either exceeds it).
fn settling(ys: &[(f64, f64, f64)]) -> f64 {
    ys.iter()
        .rposition(|r| r.1.abs() >= 0.1 || r.2.abs() >= 0.1)
        .map(|i| ys[i + 1].0)
        .unwrap_or(0.0)
}

/// With the exact model, q̂ fixed at the true q and no adaptation, the robust
/// controller converges like the dynamic controller: settling times within
/// 5 %, errors → 0 (issue 3).
#[test]
fn exact_robust_converges_like_dynamic() {
    let plant = Infante::infante();
    let cfg = SimConfig::new(0.01, 100.0, 1).unwrap();
    let x0 = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
    let mut a = vec![];
    let mut bs = Backstepping::new(plant, table_i(), gains(), 0.0).unwrap();
    assert!(run(&plant, &mut bs, &x0, &cfg, |s| a.push((
        s.t,
        s.diagnostics.y1,
        s.diagnostics.s1
    )))
    .failure
    .is_none());
    let mut b = vec![];
    let mut rb = Robust::new(plant, table_i(), fixed_config(false, 0.0), 0.0).unwrap();
    assert!(run(&plant, &mut rb, &x0, &cfg, |s| b.push((
        s.t,
        s.diagnostics.y1,
        s.diagnostics.s1
    )))
    .failure
    .is_none());
    let (ta, tb) = (settling(&a), settling(&b));
    eprintln!("settling: dynamic {ta:.2} s, robust {tb:.2} s");
    assert!(
        (ta - tb).abs() <= 0.05 * ta,
        "dynamic {ta} s vs robust {tb} s"
    );
    let last = b.last().unwrap();
    assert!(last.1.abs() < 1e-5 && last.2.abs() < 1e-5, "{last:?}");
}

/// Lyapunov bookkeeping (SPEC §6) with the exact model, q̂ = q held and the
/// law evaluated continuously: for V = ½k5(ψ−δ)² + ½ε̃² + ½(u−u_d)²,
///   "lyapunov" variant: V̇ = −k1k5(ψ−δ)² − k3ε̃² − k4(u−u_d)²
///   "paper" variant:    the same − k5 q̂3 g3 (ψ−δ) ε̃   (the cross term LJ08 drops).
/// V̇ by a central difference along the trajectory (h = 1e-3, V sampled every
/// step: truncation h²|V‴|/6 ≲ 1e-7 |V̇|); tolerance 1e-4 relative + 1e-12.
#[test]
fn lyapunov_bookkeeping_of_both_variants() {
    let plant = Infante::infante();
    for variant in [Variant::Lyapunov, Variant::Paper] {
        let mut cfg = fixed_config(false, 0.0);
        cfg.variant = variant;
        let c = Robust::new(plant, table_i(), cfg, 0.0).unwrap();
        let g = gains();
        let h = 1e-3;
        let lyap = |z: &SVector<f64, 7>| {
            let x = Vector6::from_iterator(z.iter().take(6).copied());
            let (_, rf, et) = c.evaluate(&x, z[6]).unwrap();
            let ue = x[3] - g.u_d;
            let v = 0.5 * g.k5 * rf.e * rf.e + 0.5 * et * et + 0.5 * ue * ue;
            let mut rate = -g.k1 * g.k5 * rf.e * rf.e - g.k3 * et * et - g.k4 * ue * ue;
            if variant == Variant::Paper {
                rate -= g.k5 * plant.q3() * rf.g[2] * rf.e * et;
            }
            (v, rate)
        };
        let mut zs = vec![start()];
        for _ in 0..30_000 {
            let z = *zs.last().unwrap();
            zs.push(rk4(|_, zz| closed_loop(&plant, &c, zz), 0.0, &z, h));
        }
        let mut cross_seen: f64 = 0.0;
        for k in (1000..29_000).step_by(500) {
            let fd = (lyap(&zs[k + 1]).0 - lyap(&zs[k - 1]).0) / (2.0 * h);
            let (_, an) = lyap(&zs[k]);
            assert!(
                (fd - an).abs() <= 1e-4 * an.abs() + 1e-12,
                "{variant:?} t = {}: V̇ {fd:e} vs {an:e}",
                k as f64 * h
            );
            let x = Vector6::from_iterator(zs[k].iter().take(6).copied());
            let (_, rf, et) = c.evaluate(&x, zs[k][6]).unwrap();
            cross_seen = cross_seen
                .max((g.k5 * plant.q3() * rf.g[2] * rf.e * et).abs() / an.abs().max(1e-300));
        }
        // The cross term is not negligible on this run, so the test tells the variants apart.
        assert!(
            cross_seen > 1e-3,
            "cross term never significant ({cross_seen:e})"
        );
    }
}

/// The derived q̂ rule makes the cross term (ψ−δ)(Δq1 g1 + Δq2 g2 − Δq3 g3 r)
/// ≤ 0 at every tick when the true q lies within the bounds; LJ08's printed
/// q3 rule does not. q̂ always sits on a bound.
#[test]
fn switching_rule_makes_the_cross_term_non_positive() {
    let plant = Infante::infante();
    let q = [plant.q1(), plant.q2(), plant.q3()];
    for rule in [Q3Rule::Derived, Q3Rule::Lj08Printed] {
        let mut cfg = fixed_config(true, 0.0);
        cfg.q3_rule = rule;
        let mut c = Robust::new(misestimated(), table_i(), cfg, 0.0).unwrap();
        let sim = SimConfig::new(0.01, 60.0, 1).unwrap();
        let mut positive = 0usize;
        let mut ticks = 0usize;
        run(
            &plant,
            &mut c,
            &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
            &sim,
            |s| {
                let qh = s.controller.q_hat();
                for i in 0..3 {
                    assert!(
                        qh[i] == Q_BOUNDS[i][0] || qh[i] == Q_BOUNDS[i][1],
                        "q̂{} = {} not on a bound",
                        i + 1,
                        qh[i]
                    );
                }
                let x = s.state;
                let vt2 = x[3] * x[3] + x[4] * x[4];
                let g = [
                    x[3] * x[3] * x[4] / vt2,
                    x[3] * x[4] * x[4].abs() / vt2,
                    x[3] * x[3] / vt2,
                ];
                let e = s.diagnostics.psi_e - s.diagnostics.delta;
                let cross = e
                    * ((q[0] - qh[0]) * g[0] + (q[1] - qh[1]) * g[1]
                        - (q[2] - qh[2]) * g[2] * x[5]);
                if cross > 1e-15 {
                    positive += 1;
                }
                ticks += 1;
            },
        );
        eprintln!(
            "{rule:?}: cross term > 0 at {positive} of {ticks} ticks, switches {:?}",
            c.switches()
        );
        match rule {
            Q3Rule::Derived => assert_eq!(positive, 0),
            Q3Rule::Lj08Printed => assert!(positive > 0),
        }
    }
}

/// A dwell time spaces each q̂ᵢ's switches by at least the dwell time, and a
/// hysteresis band cuts the switch count.
#[test]
fn dwell_time_and_hysteresis_limit_switching() {
    let plant = Infante::infante();
    let sim = SimConfig::new(0.01, 100.0, 1).unwrap();
    let x0 = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
    let count = |cfg: RobustConfig| {
        let mut c = Robust::new(misestimated(), table_i(), cfg, 0.0).unwrap();
        let mut times: Vec<Vec<f64>> = vec![vec![]; 3];
        let mut last = [0u64; 3];
        let out = run(&plant, &mut c, &x0, &sim, |s| {
            let sw = s.controller.switches();
            for ((t, l), &n) in times.iter_mut().zip(last.iter_mut()).zip(sw.iter()) {
                if n != *l {
                    t.push(s.t);
                    *l = n;
                }
            }
        });
        assert!(out.failure.is_none());
        (c.switches().iter().sum::<u64>(), times)
    };
    let base = fixed_config(true, 0.0);
    let (n0, _) = count(base);
    let mut dwell = base;
    dwell.dwell_time = 0.5;
    let (n1, times) = count(dwell);
    for t in &times {
        for w in t.windows(2) {
            assert!(
                w[1] - w[0] >= 0.5 - 1e-9,
                "switches {} s apart",
                w[1] - w[0]
            );
        }
    }
    let mut hyst = base;
    hyst.hysteresis = [1e-6; 3];
    let (n2, _) = count(hyst);
    eprintln!("switches: none {n0}, dwell 0.5 s {n1}, hysteresis 1e-6 {n2}");
    assert!(n0 > 100);
    // Without adaptation (λ = 0) the reduction is ~10×; the 10×
    // with the default gains is checked on the bundled scenario (pytest).
    assert!(n1 < n0 && n2 * 5 <= n0);
}

/// Projection keeps every estimate within its interval; an interval not
/// containing the initial estimate is rejected.
#[test]
fn projection_bounds_the_estimates() {
    let plant = Infante::infante();
    let model = misestimated();
    let p0 = Robust::<Path2>::p_of(&model);
    let d0 = Robust::<Path2>::d_of(&model);
    let mut cfg = fixed_config(true, 0.0);
    cfg.lambda_p = [1000.0; 7];
    cfg.lambda_d = [1000.0; 3];
    let widen = |x: f64| {
        let (a, b) = (0.9 * x, 1.1 * x);
        [a.min(b), a.max(b)]
    };
    let proj = Projection {
        p: core::array::from_fn(|i| widen(p0[i])),
        d: core::array::from_fn(|i| widen(d0[i])),
    };
    cfg.projection = Some(proj);
    let mut c = Robust::new(model, table_i(), cfg, 0.0).unwrap();
    let sim = SimConfig::new(0.01, 60.0, 1).unwrap();
    let mut touched = 0;
    run(
        &plant,
        &mut c,
        &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
        &sim,
        |s| {
            let (p, d) = (s.controller.p_hat(), s.controller.d_hat());
            for i in 0..7 {
                assert!(proj.p[i][0] <= p[i] && p[i] <= proj.p[i][1]);
                touched += (p[i] == proj.p[i][0] || p[i] == proj.p[i][1]) as usize;
            }
            for i in 0..3 {
                assert!(proj.d[i][0] <= d[i] && d[i] <= proj.d[i][1]);
            }
        },
    );
    assert!(
        touched > 0,
        "the projection was never active: the test would not see a bug"
    );
    let mut bad = fixed_config(true, 1.0);
    let mut p = proj;
    p.p[0] = [p0[0] + 1.0, p0[0] + 2.0];
    bad.projection = Some(p);
    assert_eq!(
        Robust::new(model, table_i(), bad, 0.0).unwrap_err().field(),
        "p_bounds"
    );
}

#[test]
fn rejects_bad_configurations() {
    let m = Infante::infante();
    let mut c = fixed_config(true, 1.0);
    c.q_bounds[0] = [-0.05, -0.1];
    assert_eq!(Robust::new(m, table_i(), c, 0.0).unwrap_err().field(), "q1");
    let mut c = fixed_config(true, 1.0);
    c.q_bounds[2] = [0.5, 1.0];
    assert_eq!(Robust::new(m, table_i(), c, 0.0).unwrap_err().field(), "q3");
    let mut c = fixed_config(true, 1.0);
    c.lambda_p[3] = -1.0;
    assert_eq!(
        Robust::new(m, table_i(), c, 0.0).unwrap_err().field(),
        "lambda_p"
    );
    let mut c = fixed_config(true, 1.0);
    c.lambda_d[0] = f64::NAN;
    assert_eq!(
        Robust::new(m, table_i(), c, 0.0).unwrap_err().field(),
        "lambda_d"
    );
    let mut c = fixed_config(true, 1.0);
    c.dwell_time = -0.1;
    assert_eq!(
        Robust::new(m, table_i(), c, 0.0).unwrap_err().field(),
        "dwell_time"
    );
}

/// An estimate that goes non-finite stops the run with a status, not a NaN.
#[test]
fn non_finite_estimate_stops_the_run() {
    let plant = Infante::infante();
    let mut cfg = fixed_config(true, 0.0);
    cfg.lambda_p = [f64::MAX; 7];
    let mut c = Robust::new(misestimated(), table_i(), cfg, 0.0).unwrap();
    let sim = SimConfig::new(0.01, 10.0, 1).unwrap();
    let mut samples = 0;
    let out = run(
        &plant,
        &mut c,
        &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
        &sim,
        |s| {
            assert!(s.command.f.is_finite() && s.command.gamma.is_finite());
            samples += 1;
        },
    );
    let f = out.failure.expect("the run must fail");
    assert_eq!(samples, out.samples);
    assert_eq!(f.error, auv_core::RunError::NonFiniteEstimate);
    eprintln!("failed at step {} (t = {}): {}", f.step, f.t, f.error);
    // The failed tick committed nothing: the estimates are still finite, and
    // a further tick fails the same way instead of producing a command.
    assert!(c
        .p_hat()
        .iter()
        .chain(c.d_hat().iter())
        .all(|v| v.is_finite()));
    let (p, d) = (c.p_hat(), c.d_hat());
    assert_eq!(
        c.step(&Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0), 0.01),
        Err(auv_core::RunError::NonFiniteEstimate)
    );
    assert_eq!((c.p_hat(), c.d_hat()), (p, d));
}

// ---------------------------------------------------------------------------
// The adaptive and switching laws on prepared states (SPEC §6), one tick at a
// time and independent of any closed-loop outcome: the update's direction and
// size against the law as SPEC writes it, and the Lyapunov bookkeeping (each
// estimate's term in V̇ cancels the cross term its error leaves).
// ---------------------------------------------------------------------------

/// Distinct adaptation gains per entry, so that an index mix-up shows.
const LAMBDA_P: [f64; 7] = [11.0, 13.0, 17.0, 19.0, 23.0, 29.0, 31.0];
const LAMBDA_D: [f64; 3] = [37.0, 41.0, 43.0];

/// A controller on the straight line y = 0 (ψ_F = 0, c_c = 0: ψ − δ is then
/// ψ_B + β − δ(y), easy to prepare), the given model, distinct λ.
fn on_line(model: Infante, switching: bool, variant: Variant) -> Robust<Path2> {
    let mut cfg = RobustConfig::new(gains(), Q_BOUNDS, LAMBDA_P, LAMBDA_D);
    cfg.switching = switching;
    cfg.variant = variant;
    let line: Path2 = auv_core::path::Line::new([0.0, 0.0], 0.0).unwrap().into();
    Robust::new(model, line, cfg, 0.0).unwrap()
}

/// Prepared states [x, y, ψ_B, u, v, r] off the path, with every regressor
/// entry non-zero (u, v, r ≠ 0) and both signs of v, r and ψ − δ.
fn prepared_states() -> Vec<Vector6<f64>> {
    let mut out = vec![];
    for (y, psi_b) in [(1.5, 0.2), (-0.8, -0.6), (3.0, -1.1), (-2.5, 1.3)] {
        for (v, r) in [(0.15, 0.08), (-0.2, 0.05), (0.1, -0.12), (-0.05, -0.3)] {
            out.push(Vector6::new(4.0, y, psi_b, 1.4, v, r));
        }
    }
    out
}

/// The regressors of SPEC §6 written out from the reference (f) and the
/// state (l): f = [R0 − k3 ε̃ − k5 c (ψ−δ), −R_v̇ u r, R_v̇ u v, R_v̇ v|v|, −u v,
/// −v|v|, −u r] with c = 1 (paper) or 1 − q̂3 g3 (lyapunov);
/// l = [u̇_d − k4(u − u_d), −u², −v²].
fn spec_regressors(
    x: &Vector6<f64>,
    rf: &auv_core::control::robust::Reference,
    variant: Variant,
) -> ([f64; 7], [f64; 3], f64) {
    let g = gains();
    let (u, v, r) = (x[3], x[4], x[5]);
    let eps = r - rf.r_tilde_d;
    let c = match variant {
        Variant::Paper => 1.0,
        Variant::Lyapunov => rf.denominator,
    };
    let f = [
        rf.r0 - g.k3 * eps - g.k5 * c * rf.e,
        -rf.r_vdot * u * r,
        rf.r_vdot * u * v,
        rf.r_vdot * v * v.abs(),
        -u * v,
        -v * v.abs(),
        -u * r,
    ];
    let l = [-g.k4 * (u - g.u_d), -u * u, -v * v];
    (f, l, eps)
}

fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// SPEC §6 adaptation, one tick from each prepared state with a misestimated
/// model (so p̂, d̂ are not the true values): the command is Γ = p̂ᵀf, F = d̂ᵀl
/// with the estimates before the tick, and the tick moves them by forward
/// Euler, Δp̂ = −λ_p ⊙ ε̃ f dt, Δd̂ = −λ_d ⊙ (u − u_d) l dt — every entry with
/// the sign −sign(ε̃ fᵢ) (resp. −sign((u − u_d) lᵢ)) and this size. f, l and
/// ε̃ are written out here from the reference at the tick's q̂ (the R0, R_v̇
/// of which are checked against finite differences above). Both variants.
///
/// Tolerance: the library forms the same products in another order, and
/// Δp̂ is read as the difference of two estimates of size |p̂| (up to 2e4):
/// 8ε(|p̂| + |Δp̂|) per entry. dt = 0.05 and the λ above make |Δp̂| ≫ that.
#[test]
fn adaptation_moves_each_estimate_by_the_spec_law() {
    let dt = 0.05;
    for variant in [Variant::Paper, Variant::Lyapunov] {
        let mut moved_p = [0usize; 7];
        for x in prepared_states() {
            let mut c = on_line(misestimated(), true, variant);
            let (p0, d0) = (c.p_hat(), c.d_hat());
            let (cmd, _) = c.step(&x, dt).unwrap();
            // The reference the tick used: at μ0 = 0 with the q̂ it switched to.
            let rf = c.reference(&x, 0.0, c.q_hat()).unwrap();
            let (f, l, eps) = spec_regressors(&x, &rf, variant);
            let ue = x[3] - gains().u_d;
            let tol = |a: f64, b: f64| 8.0 * f64::EPSILON * (a.abs() + b.abs()) + 1e-300;
            assert!(
                (cmd.gamma - dot(&p0, &f)).abs()
                    <= 1e-12 * dot(&p0.map(f64::abs), &f.map(f64::abs)),
                "{variant:?} {x:?}: Γ {} vs p̂ᵀf {}",
                cmd.gamma,
                dot(&p0, &f)
            );
            assert!(
                (cmd.f - dot(&d0, &l)).abs() <= 1e-12 * dot(&d0.map(f64::abs), &l.map(f64::abs)),
                "{variant:?} {x:?}: F {} vs d̂ᵀl {}",
                cmd.f,
                dot(&d0, &l)
            );
            let (p1, d1) = (c.p_hat(), c.d_hat());
            for i in 0..7 {
                let want = -LAMBDA_P[i] * eps * f[i] * dt;
                let got = p1[i] - p0[i];
                assert!(
                    (got - want).abs() <= tol(p0[i], want),
                    "{variant:?} {x:?}: Δp̂{i} {got:e} vs −λ ε̃ f dt = {want:e}"
                );
                assert!(want != 0.0 && got.signum() == want.signum());
                assert!(
                    want.abs() > 1e3 * tol(p0[i], want),
                    "{variant:?} {x:?}: Δp̂{i} = {want:e} too small to tell a frozen estimate"
                );
                moved_p[i] += 1;
            }
            for i in 0..3 {
                let want = -LAMBDA_D[i] * ue * l[i] * dt;
                let got = d1[i] - d0[i];
                assert!(
                    (got - want).abs() <= tol(d0[i], want),
                    "{variant:?} {x:?}: Δd̂{i} {got:e} vs −λ (u − u_d) l dt = {want:e}"
                );
                assert!(want != 0.0 && got.signum() == want.signum());
                assert!(want.abs() > 1e3 * tol(d0[i], want));
            }
        }
        assert!(moved_p.iter().all(|&n| n == prepared_states().len()));
    }
}

/// SPEC §6 Lyapunov bookkeeping of the yaw adaptation, on prepared states:
/// with p̃ = p̂ − p, the plant gives m_r dε̃/dt = p̃ᵀf − m_r(k3 ε̃ + k5 c (ψ−δ)),
/// so W = ½ m_r ε̃² + ½ Σ p̃ᵢ²/λᵢ has the cross term ε̃ p̃ᵀf, which the
/// adaptation's term Σ p̃ᵢ p̂̇ᵢ/λᵢ cancels exactly when p̂̇ = −λ ⊙ ε̃ f.
///
/// The cross term is taken from the *plant*: dε̃/dt = ṙ − (R0 + R_v̇ v̇) with ṙ,
/// v̇ the true plant's derivative under the command of the tick (the surge
/// parameters of the model are exact, so the plant's u̇ is the commanded one
/// that R0 assumes); p̂̇ is the tick's Δp̂/dt. A flipped sign doubles the sum, a
/// frozen estimate leaves the cross term. Tolerance: the sum is formed from
/// terms of size |cross| with O(ε) relative errors, and Δp̂, read as a
/// difference of two estimates, carries ε|p̂|/|Δp̂| relative; measured worst
/// 5.8e-13 |cross| (printed); asserted 1e-10 |cross|.
#[test]
fn yaw_adaptation_cancels_its_cross_term_in_v_dot() {
    let plant = Infante::infante();
    // Yaw and sway parameters misestimated, surge (m, X_udot, X_uu, X_vv) exact.
    let e = [
        0.0, -0.4, 0.0, -0.3, 0.4, 0.0, 0.0, 0.45, -0.35, 0.5, -0.4, 0.3, -0.45,
    ];
    let a = InfanteParams::INFANTE.to_array();
    let model = Infante::new(InfanteParams::from_array(core::array::from_fn(|i| {
        a[i] * (1.0 + e[i])
    })))
    .unwrap();
    assert_eq!(Robust::<Path2>::d_of(&model), Robust::<Path2>::d_of(&plant));
    let p_true = Robust::<Path2>::p_of(&plant);
    let g = gains();
    let dt = 0.05;
    let mut worst: f64 = 0.0;
    for variant in [Variant::Paper, Variant::Lyapunov] {
        for switching in [false, true] {
            for x in prepared_states() {
                let mut c = on_line(model, switching, variant);
                let p0 = c.p_hat();
                let (cmd, _) = c.step(&x, dt).unwrap();
                let rf = c.reference(&x, 0.0, c.q_hat()).unwrap();
                let eps = x[5] - rf.r_tilde_d;
                let xd = plant.derivative(0.0, &x, &cmd);
                assert!(
                    (xd[3] - rf.udot).abs() <= 1e-12 * (1.0 + rf.udot.abs()),
                    "exact surge: u̇ is the commanded one"
                );
                let eps_dot = xd[5] - (rf.r0 + rf.r_vdot * xd[4]);
                let coupling = match variant {
                    Variant::Paper => 1.0,
                    Variant::Lyapunov => rf.denominator,
                };
                let m_r = p_true[0];
                let cross = eps * m_r * (eps_dot + g.k3 * eps + g.k5 * coupling * rf.e);
                let p1 = c.p_hat();
                let adapt: f64 = (0..7)
                    .map(|i| (p0[i] - p_true[i]) * (p1[i] - p0[i]) / dt / LAMBDA_P[i])
                    .sum();
                assert!(
                    cross.abs() > 1e-3,
                    "{variant:?} {x:?}: cross term {cross:e} too small to test"
                );
                assert!(
                    (cross + adapt).abs() <= 1e-10 * cross.abs(),
                    "{variant:?} switching {switching} {x:?}: cross term {cross:e} + adaptation term {adapt:e} = {:e}",
                    cross + adapt
                );
                worst = worst.max((cross + adapt).abs() / cross.abs());
            }
        }
    }
    eprintln!("yaw: worst |cross + adaptation term| / |cross| = {worst:.1e}");
}

/// The surge counterpart: m_u d(u − u_d)/dt = d̃ᵀl − m_u k4 (u − u_d) on the
/// plant, so W = ½ m_u (u − u_d)² + ½ Σ d̃ᵢ²/λᵢ has the cross term
/// (u − u_d) d̃ᵀl, cancelled by Σ d̃ᵢ d̂̇ᵢ/λᵢ when d̂̇ = −λ ⊙ (u − u_d) l. The
/// cross term from the plant's u̇ under the tick's F (every surge parameter
/// misestimated). Measured worst 2.7e-13 |cross|; asserted 1e-10 |cross|.
#[test]
fn surge_adaptation_cancels_its_cross_term_in_v_dot() {
    let plant = Infante::infante();
    let d_true = Robust::<Path2>::d_of(&plant);
    let (m_u, g) = (d_true[0], gains());
    let dt = 0.05;
    let mut worst: f64 = 0.0;
    for x in prepared_states() {
        let mut c = on_line(misestimated(), true, Variant::Paper);
        let d0 = c.d_hat();
        assert!((0..3).all(|i| d0[i] != d_true[i]));
        let (cmd, _) = c.step(&x, dt).unwrap();
        let ue = x[3] - g.u_d;
        let udot = plant.derivative(0.0, &x, &cmd)[3];
        let cross = ue * m_u * (udot + g.k4 * ue);
        let d1 = c.d_hat();
        let adapt: f64 = (0..3)
            .map(|i| (d0[i] - d_true[i]) * (d1[i] - d0[i]) / dt / LAMBDA_D[i])
            .sum();
        assert!(cross.abs() > 1e-3, "{x:?}: cross term {cross:e}");
        assert!(
            (cross + adapt).abs() <= 1e-10 * cross.abs(),
            "{x:?}: cross term {cross:e} + adaptation term {adapt:e}"
        );
        worst = worst.max((cross + adapt).abs() / cross.abs());
    }
    eprintln!("surge: worst |cross + adaptation term| / |cross| = {worst:.1e}");
}

/// SPEC §6 switching (LJ08 eq. 28, q3 rule derived), on prepared states,
/// first tick: q̂1 = q1_hi iff (ψ−δ) g1 > 0, q̂2 = q2_hi iff (ψ−δ) g2 > 0,
/// q̂3 = q3_lo iff (ψ−δ) r > 0 (LJ08 as printed: the opposite); and the
/// resulting cross term (ψ−δ)(Δq1 g1 + Δq2 g2 − Δq3 g3 r), Δq = q − q̂, is
/// ≤ 0 for every true q in the box of the bounds (its corners, where a
/// linear function is extreme). Every sign pattern of (ψ−δ, v, r) occurs.
#[test]
fn switching_picks_the_bound_that_makes_each_cross_term_non_positive() {
    let mut patterns = std::collections::HashSet::new();
    for rule in [Q3Rule::Derived, Q3Rule::Lj08Printed] {
        for x in prepared_states() {
            let mut c = on_line(misestimated(), true, Variant::Paper);
            let mut cfg = *c.config();
            cfg.q3_rule = rule;
            c = Robust::new(*c.model(), c.path().clone(), cfg, 0.0).unwrap();
            let before = c.q_hat();
            c.step(&x, 0.01).unwrap();
            let q = c.q_hat();
            let rf = c.reference(&x, 0.0, q).unwrap();
            let (e, g, r) = (rf.e, rf.g, x[5]);
            assert!(e != 0.0 && g[0] != 0.0 && r != 0.0);
            patterns.insert((e > 0.0, x[4] > 0.0, r > 0.0));
            let hi = |i: usize, yes: bool| Q_BOUNDS[i][yes as usize];
            assert_eq!(q[0], hi(0, e * g[0] > 0.0), "q̂1 at {x:?}");
            assert_eq!(q[1], hi(1, e * g[1] > 0.0), "q̂2 at {x:?}");
            let q3_hi = match rule {
                Q3Rule::Derived => e * r < 0.0,
                Q3Rule::Lj08Printed => e * r > 0.0,
            };
            assert_eq!(q[2], hi(2, q3_hi), "{rule:?}: q̂3 at {x:?}");
            assert_ne!(q, before, "the first tick leaves the model's q");
            assert_eq!(c.switches(), [0; 3], "the first choice is not a switch");
            let mut worst = f64::NEG_INFINITY;
            for corner in 0..8 {
                let qt: [f64; 3] = core::array::from_fn(|i| Q_BOUNDS[i][(corner >> i) & 1]);
                let cross =
                    e * ((qt[0] - q[0]) * g[0] + (qt[1] - q[1]) * g[1] - (qt[2] - q[2]) * g[2] * r);
                worst = worst.max(cross);
            }
            match rule {
                Q3Rule::Derived => assert!(worst <= 0.0, "cross term {worst:e} at {x:?}"),
                // The printed rule leaves the q3 part positive at some corner.
                Q3Rule::Lj08Printed => assert!(worst > 0.0, "{x:?}"),
            }
        }
    }
    assert_eq!(patterns.len(), 8, "every sign pattern of (ψ−δ, v, r)");
}

/// Switching off: q̂ stays at the controller model's q whatever the state.
#[test]
fn without_switching_q_hat_is_the_model_q() {
    let model = misestimated();
    for x in prepared_states() {
        let mut c = on_line(model, false, Variant::Paper);
        c.step(&x, 0.01).unwrap();
        assert_eq!(c.q_hat(), [model.q1(), model.q2(), model.q3()]);
        assert_eq!(c.switches(), [0; 3]);
    }
}

/// Hysteresis and dwell time of the switching, on a prepared sequence of
/// states whose σ1 = (ψ−δ) g1 is set exactly: ψ_B = −β + e on the line at
/// y = 0 (δ = 0), so ψ − δ = e. After the first choice (σ1 > 0: q1_hi), a
/// state with −h < σ1 < 0 keeps the bound; σ1 < −h switches (count 1), and a
/// switch back within the dwell time is refused, after it allowed.
#[test]
fn hysteresis_band_and_dwell_time_on_a_prepared_sequence() {
    let (u, v): (f64, f64) = (1.4, 0.2);
    let g1 = u * u * v / (u * u + v * v);
    let state = |e: f64| Vector6::new(3.0, 0.0, e - v.atan2(u), u, v, 0.07);
    let h = 1e-3;
    let mut cfg = RobustConfig::new(gains(), Q_BOUNDS, [0.0; 7], [0.0; 3]);
    cfg.hysteresis = [h; 3];
    cfg.dwell_time = 0.25;
    let line: Path2 = auv_core::path::Line::new([0.0, 0.0], 0.0).unwrap().into();
    let mut c = Robust::new(misestimated(), line, cfg, 0.0).unwrap();
    let dt = 0.1;
    let tick = |c: &mut Robust<Path2>, sigma: f64| {
        let x = state(sigma / g1);
        let rf = c.reference(&x, c.mu(), c.q_hat()).unwrap();
        assert!((rf.e * rf.g[0] - sigma).abs() <= 1e-12, "prepared σ1");
        c.step(&x, dt).unwrap();
        (c.q_hat()[0], c.switches()[0])
    };
    let (lo, hi) = (Q_BOUNDS[0][0], Q_BOUNDS[0][1]);
    assert_eq!(
        tick(&mut c, 0.5 * h),
        (hi, 0),
        "first tick: the sign decides"
    );
    assert_eq!(tick(&mut c, -0.5 * h), (hi, 0), "inside the band: kept");
    // t = 0.2 s: beyond the band, and the first switch is not held back by the dwell time.
    assert_eq!(tick(&mut c, -2.0 * h), (lo, 1), "beyond the band: switched");
    assert_eq!(
        tick(&mut c, 2.0 * h),
        (lo, 1),
        "0.1 s later: within the dwell time"
    );
    assert_eq!(
        tick(&mut c, 2.0 * h),
        (lo, 1),
        "0.2 s later: still within it"
    );
    assert_eq!(tick(&mut c, 2.0 * h), (hi, 2), "0.3 s later: switched back");
    // Without hysteresis the smallest opposite σ switches (after the dwell).
    cfg.hysteresis = [0.0; 3];
    cfg.dwell_time = 0.0;
    let line: Path2 = auv_core::path::Line::new([0.0, 0.0], 0.0).unwrap().into();
    let mut c = Robust::new(misestimated(), line, cfg, 0.0).unwrap();
    assert_eq!(tick(&mut c, 0.5 * h), (hi, 0));
    assert_eq!(tick(&mut c, -0.5 * h), (lo, 1));
    assert_eq!(tick(&mut c, 0.5 * h), (hi, 2));
}

/// The switching with hysteresis and dwell time as a state machine written
/// out here (SPEC §6 with the options of the robust configuration): per
/// channel i, σ = ((ψ−δ)g1, (ψ−δ)g2, (ψ−δ)r) from the prepared state,
/// c_i = σ_i (q1, q2) or −σ_i (q3, derived rule); the first tick takes the
/// upper bound iff c_i > 0; later the estimate moves to the upper bound when
/// c_i > h_i, to the lower when c_i < −h_i, and only if the dwell time has
/// passed since its last switch. A sequence of prepared states whose σ_i
/// cross the bands of all three channels by different margins (the bands
/// differ per channel) must give the machine's q̂ and switch counts at every
/// tick — so the sizes of σ_i count, not only their signs.
#[test]
fn switching_follows_the_hysteresis_and_dwell_state_machine() {
    let h = [2e-3, 4e-4, 1.5e-3];
    for dwell in [0.0, 0.25] {
        let mut cfg = RobustConfig::new(gains(), Q_BOUNDS, [0.0; 7], [0.0; 3]);
        cfg.hysteresis = h;
        cfg.dwell_time = dwell;
        let line: Path2 = auv_core::path::Line::new([0.0, 0.0], 0.0).unwrap().into();
        let mut c = Robust::new(misestimated(), line, cfg, 0.0).unwrap();
        let dt = 0.1;
        let (mut hi, mut last, mut count): ([Option<bool>; 3], [f64; 3], [u64; 3]) =
            ([None; 3], [f64::NEG_INFINITY; 3], [0; 3]);
        let mut moved = [0u64; 3];
        let mut kept_in_band = [0u64; 3];
        for k in 0..60 {
            let t = k as f64 * dt;
            // ψ − δ sweeping both signs with varying size; v and r alternate
            // sign so that σ1, σ2 and σ3 do not move together.
            let e = 0.03 * (0.7 * k as f64).sin() * (1.0 + (0.31 * k as f64).cos());
            let (u, v) = (1.4, if k % 7 < 4 { 0.15 } else { -0.09 });
            let r = if k % 5 < 3 { 0.11 } else { -0.06 };
            let x = Vector6::new(3.0, 0.0, e - f64::atan2(v, u), u, v, r);
            let vt2 = u * u + v * v;
            let ee = c.reference(&x, c.mu(), c.q_hat()).unwrap().e;
            let sigma = [ee * u * u * v / vt2, ee * u * v * v.abs() / vt2, ee * r];
            for i in 0..3 {
                let ci = if i == 2 { -sigma[i] } else { sigma[i] };
                let want = match hi[i] {
                    None => Some(ci > 0.0),
                    Some(true) if ci < -h[i] => Some(false),
                    Some(false) if ci > h[i] => Some(true),
                    Some(_) => {
                        if ci.abs() <= h[i] && ci != 0.0 {
                            kept_in_band[i] += 1;
                        }
                        None
                    }
                };
                if let Some(w) = want {
                    if hi[i].is_none() {
                        hi[i] = Some(w);
                    } else if t - last[i] >= dwell - 1e-12 {
                        hi[i] = Some(w);
                        last[i] = t;
                        count[i] += 1;
                        moved[i] += 1;
                    }
                }
            }
            c.step(&x, dt).unwrap();
            let expect: [f64; 3] = core::array::from_fn(|i| Q_BOUNDS[i][hi[i].unwrap() as usize]);
            assert_eq!(c.q_hat(), expect, "dwell {dwell}, tick {k}: σ {sigma:?}");
            assert_eq!(c.switches(), count, "dwell {dwell}, tick {k}");
        }
        // The sequence exercises every branch in every channel.
        assert!(moved.iter().all(|&n| n >= 2), "switches {moved:?}");
        assert!(
            kept_in_band.iter().all(|&n| n >= 1),
            "in-band ticks {kept_in_band:?}"
        );
    }
}

/// Exact ties of the switching functions. At σ = 0 (ψ − δ = 0 exactly: on
/// the line at y = 0 with ψ_B = −β) the first choice is the lower bound of
/// every q̂ ("c > 0 calls for the upper bound", c = σ1, σ2, −σ3; the cross
/// term vanishes, so either bound is admissible — SPEC's wording of the q3
/// rule would pick q3_hi at this tie). At c_i = ±h_i exactly the estimate
/// keeps its bound: the band is closed.
#[test]
fn switching_ties_at_zero_and_at_the_band_edge() {
    let (u, v, r): (f64, f64, f64) = (1.4, 0.2, 0.07);
    let line = || -> Path2 { auv_core::path::Line::new([0.0, 0.0], 0.0).unwrap().into() };
    let at = |e: f64| Vector6::new(3.0, 0.0, e - v.atan2(u), u, v, r);
    let mut c = Robust::new(misestimated(), line(), fixed_config(true, 0.0), 0.0).unwrap();
    let rf = c.reference(&at(0.0), 0.0, c.q_hat()).unwrap();
    assert_eq!(rf.e, 0.0, "prepared: ψ − δ = 0 exactly");
    c.step(&at(0.0), 0.01).unwrap();
    assert_eq!(c.q_hat(), [Q_BOUNDS[0][0], Q_BOUNDS[1][0], Q_BOUNDS[2][0]]);
    // The band's edge: h set to the σ1 of a prepared state, bit for bit.
    let probe = Robust::new(misestimated(), line(), fixed_config(true, 0.0), 0.0).unwrap();
    let rf = probe.reference(&at(0.01), 0.0, probe.q_hat()).unwrap();
    let s1 = rf.e * rf.g[0];
    assert!(s1 > 0.0);
    let mut cfg = fixed_config(true, 0.0);
    cfg.hysteresis = [s1, 1.0, 1.0];
    let mut c = Robust::new(misestimated(), line(), cfg, 0.0).unwrap();
    c.step(&at(-0.01), 0.01).unwrap(); // first tick: σ1 < 0, lower bound
    assert_eq!(c.q_hat()[0], Q_BOUNDS[0][0]);
    c.step(&at(0.01), 0.01).unwrap(); // σ1 = h: kept
    assert_eq!((c.q_hat()[0], c.switches()[0]), (Q_BOUNDS[0][0], 0));
    let mut cfg = fixed_config(true, 0.0);
    cfg.hysteresis = [s1, 1.0, 1.0];
    let mut c = Robust::new(misestimated(), line(), cfg, 0.0).unwrap();
    c.step(&at(0.01), 0.01).unwrap(); // first tick: σ1 > 0, upper bound
    assert_eq!(c.q_hat()[0], Q_BOUNDS[0][1]);
    let rf = c.reference(&at(-0.01), c.mu(), c.q_hat()).unwrap();
    assert_eq!(rf.e * rf.g[0], -s1, "the mirrored state has σ1 = −h");
    c.step(&at(-0.01), 0.01).unwrap(); // σ1 = −h: kept
    assert_eq!((c.q_hat()[0], c.switches()[0]), (Q_BOUNDS[0][1], 0));
}

/// A command that is not finite in one channel only is reported as such
/// (NonFiniteCommand), before any estimate is advanced: a yaw rate of
/// 1e306 rad/s makes Γ overflow while F (which does not involve r) stays
/// finite.
#[test]
fn a_non_finite_yaw_command_alone_stops_the_tick() {
    let mut c = on_line(misestimated(), true, Variant::Paper);
    let x = Vector6::new(4.0, 1.0, 0.2, 1.4, 0.1, 1e306);
    let (p, d) = (c.p_hat(), c.d_hat());
    assert_eq!(c.step(&x, 0.01), Err(auv_core::RunError::NonFiniteCommand));
    assert_eq!((c.p_hat(), c.d_hat(), c.mu()), (p, d, 0.0));
    let l = [
        -gains().k4 * (x[3] - gains().u_d),
        -x[3] * x[3],
        -x[4] * x[4],
    ];
    assert!(dot(&d, &l).is_finite(), "F alone would be finite");
}

/// The diagnostics of a tick, on prepared states with non-unit gains: the
/// errors and rates of the reference the tick used, ε = ε̃ = r − r̃_d, and the
/// Lyapunov value V = ½k5(ψ−δ)² + ½ε̃² + ½(u − u_d)² of SPEC §6.
#[test]
fn diagnostics_report_the_tick() {
    let g = Gains2 {
        u_d: 1.7,
        k1: 0.7,
        k2: 1.3,
        k3: 1.6,
        k4: 0.9,
        k5: 1.4,
        k_delta: 0.6,
        psi_a: 0.9,
    };
    let cfg = RobustConfig::new(g, Q_BOUNDS, LAMBDA_P, LAMBDA_D);
    for x in prepared_states() {
        let mut c = Robust::new(misestimated(), table_i(), cfg, 2.0).unwrap();
        let (_, d) = c.step(&x, 0.01).unwrap();
        let rf = c.reference(&x, 2.0, c.q_hat()).unwrap();
        let eps = x[5] - rf.r_tilde_d;
        let ue = x[3] - g.u_d;
        assert_eq!(d.mu, 2.0);
        assert_eq!(
            (d.s1, d.y1, d.psi_e, d.delta, d.sdot, d.vt, d.denominator),
            (
                rf.s1,
                rf.y1,
                rf.psi,
                rf.delta,
                rf.sdot,
                rf.vt,
                rf.denominator
            )
        );
        assert_eq!(d.eps, eps);
        let v = 0.5 * g.k5 * rf.e * rf.e + 0.5 * eps * eps + 0.5 * ue * ue;
        assert!(
            (d.lyapunov - v).abs() <= 4.0 * f64::EPSILON * v,
            "{x:?}: V {} vs {v}",
            d.lyapunov
        );
        assert!(ue != 0.0 && rf.e != 0.0 && eps != 0.0);
    }
}

/// reset() restores the constructed state (μ0, q̂ = the model's q, p̂, d̂ from
/// the model, no switches, the clock of the dwell time): after a run, reset
/// and the same ticks again give the same commands and estimates, bit for
/// bit, as a fresh controller.
#[test]
fn reset_restores_the_initial_state() {
    let mut cfg = RobustConfig::new(gains(), Q_BOUNDS, LAMBDA_P, LAMBDA_D);
    cfg.dwell_time = 0.05;
    let fresh = Robust::new(misestimated(), table_i(), cfg, 1.5).unwrap();
    let mut c = fresh.clone();
    type Tick = (f64, f64, [f64; 7], [f64; 3], [f64; 3]);
    let ticks = |c: &mut Robust<Path2>| -> Vec<Tick> {
        prepared_states()
            .iter()
            .map(|x| {
                let (cmd, _) = c.step(x, 0.02).unwrap();
                (cmd.f, cmd.gamma, c.p_hat(), c.d_hat(), c.q_hat())
            })
            .collect()
    };
    let first = ticks(&mut c);
    assert!(c.switches().iter().sum::<u64>() > 0 && c.mu() != 1.5);
    c.reset();
    assert_eq!(c, fresh);
    assert_eq!(ticks(&mut c), first);
}
