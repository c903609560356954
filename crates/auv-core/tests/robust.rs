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

fn start(u_d: f64) -> SVector<f64, 7> {
    let _ = u_d;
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
        let mut z = start(2.0);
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
        let mut zs = vec![start(2.0)];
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
    let _ = c.step(&Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0), 0.01);
}
