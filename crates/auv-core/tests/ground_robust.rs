//! Ground velocity in the robust controller (LJ08, SPEC §6; issue 9 item 4):
//! the reference rate ṙ̃_d = R0 + R_v̇ v̇, the kinematic-layer identity
//! ψ̇ − δ̇ = −k1(ψ−δ) + (h − q̂3 g3) ε̃ and the Lyapunov bookkeeping of both
//! f1 variants hold along the continuous closed loop in a current with the
//! ground velocity (the water-relative reference misses the current:
//! negative controls), and the cross-current line converges.

use auv_core::control::{Controller, Gains2, Robust, RobustConfig, Variant, VelocityRef};
use auv_core::guidance::{errors2, ApproachAngle};
use auv_core::integrate::rk4;
use auv_core::model::{ground_velocity_body, Current2, InCurrent, Infante, Plant};
use auv_core::path::{Frame2, Line, Path, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::{SVector, Vector6};

const VC: [f64; 2] = [0.25, -0.35];
const Q_BOUNDS: [[f64; 2]; 3] = [[-0.1051, -0.0526], [-0.2534, -0.0676], [0.5, 0.7]];

fn gains() -> Gains2 {
    Gains2 {
        u_d: 2.0,
        ..Gains2::LS07
    }
}

fn plant() -> InCurrent<Infante> {
    InCurrent {
        plant: Infante::infante(),
        current: Current2::constant(VC).unwrap(),
    }
}

/// ν_c = R(ψ_B)ᵀ V_c at state `x`.
fn nc(x: &Vector6<f64>) -> [f64; 2] {
    let (ug, vg) = ground_velocity_body(x[2], x[3], x[4], VC);
    [ug - x[3], vg - x[4]]
}

/// The exact model, q̂ = q held, no adaptation.
fn exact(variant: Variant) -> Robust<Path2> {
    let mut cfg = RobustConfig::new(gains(), Q_BOUNDS, [0.0; 7], [0.0; 3]);
    cfg.switching = false;
    cfg.variant = variant;
    Robust::new(Infante::infante(), Polynomial::table_i().into(), cfg, 0.0)
        .unwrap()
        .with_velocity(VelocityRef::Ground)
}

fn split(z: &SVector<f64, 7>) -> Vector6<f64> {
    Vector6::from_iterator(z.iter().take(6).copied())
}

/// The continuous closed loop in the current, z = [x, y, ψ_B, u, v, r, μ],
/// the law evaluated with the ground velocity at each state.
fn closed_loop(c: &Robust<Path2>, z: &SVector<f64, 7>) -> SVector<f64, 7> {
    let x = split(z);
    let (cmd, rf, _) = c.evaluate_in_current(&x, z[6], nc(&x)).unwrap();
    let xd = plant().derivative(0.0, &x, &cmd);
    let mut zd = SVector::<f64, 7>::zeros();
    zd.fixed_rows_mut::<6>(0).copy_from(&xd);
    zd[6] = rf.sdot / c.path().speed(z[6]);
    zd
}

fn trajectory(c: &Robust<Path2>, n: usize, h: f64) -> Vec<SVector<f64, 7>> {
    let mut zs = vec![SVector::<f64, 7>::from([
        -20.0, 30.0, 0.0, 0.5, 0.0, 0.0, 0.0,
    ])];
    for _ in 0..n {
        let z = *zs.last().unwrap();
        zs.push(rk4(|_, zz| closed_loop(c, zz), 0.0, &z, h));
    }
    zs
}

/// ṙ̃_d = R0 + R_v̇ v̇ with the ground velocity: the directional derivative of
/// r̃_d along the closed-loop flow in the current (central difference, τ =
/// 1e-5, the current in body axes re-evaluated at each perturbed state)
/// equals R0 + R_v̇ v̇ (v̇ the plant's water-relative sway acceleration) to
/// 1e-6 relative; the water-relative reference's R0 + R_v̇ v̇ misses the
/// current's contribution to its own r̃_d's rate (negative control).
#[test]
fn robust_reference_rate_with_the_ground_velocity() {
    let c = exact(Variant::Paper);
    let q = c.q_hat();
    let zs = trajectory(&c, 30_000, 1e-3);
    let (mut worst, mut water_off) = (0.0f64, 0.0f64);
    for k in (1000..30_000).step_by(1000) {
        let z = zs[k];
        let x = split(&z);
        let zd = closed_loop(&c, &z);
        let rf = c.reference_in_current(&x, z[6], q, nc(&x)).unwrap();
        let tau = 1e-5;
        let at = |s: f64| {
            let zz = z + zd * s;
            let xx = split(&zz);
            c.reference_in_current(&xx, zz[6], q, nc(&xx))
                .unwrap()
                .r_tilde_d
        };
        let fd = (at(tau) - at(-tau)) / (2.0 * tau);
        let an = rf.r0 + rf.r_vdot * zd[4];
        worst = worst.max((fd - an).abs() / (rf.r0.abs() + (rf.r_vdot * zd[4]).abs() + 1e-6));
        // The water-relative reference along the same flow.
        let rw = c.reference(&x, z[6], q).unwrap();
        let atw = |s: f64| {
            let zz = z + zd * s;
            c.reference(&split(&zz), zz[6], q).unwrap().r_tilde_d
        };
        let fdw = (atw(tau) - atw(-tau)) / (2.0 * tau);
        water_off = water_off.max((fdw - (rw.r0 + rw.r_vdot * zd[4])).abs());
    }
    eprintln!("robust, ground velocity: r~_d' vs R0 + R_vdot v', worst relative error {worst:.1e}; water reference off by up to {water_off:.2e} rad/s^2");
    assert!(worst < 1e-6, "{worst:e}");
    assert!(water_off > 1e-3, "{water_off:e}");
}

/// SPEC §3 with the ground velocity under the robust law: central
/// differences of the geometric errors (s1, y1, ψ, β of ν_g) along the flow
/// equal the layer's ṡ1, ẏ1, ψ̇ = r + β̇ − c_c ṡ; and ψ̇ − δ̇ = −k1(ψ−δ) +
/// (h − q̂3 g3) ε̃ with q̂ = q (the kinematic-layer bookkeeping).
#[test]
fn robust_kinematic_layer_identity_with_the_ground_velocity() {
    let c = exact(Variant::Lyapunov);
    let g = gains();
    let approach = ApproachAngle::new(g.psi_a, g.k_delta).unwrap();
    let path = c.path().clone();
    let zs = trajectory(&c, 20_000, 1e-3);
    let geo = |z: &SVector<f64, 7>| {
        let x = split(z);
        let f = Frame2::from_point(&path.point(z[6])).unwrap();
        let (ug, vg) = ground_velocity_body(x[2], x[3], x[4], VC);
        let e = errors2(x[0], x[1], x[2], ug, vg, &f);
        (e.s1, e.y1, e.psi, e.psi - approach.eval(e.y1).0)
    };
    let (mut worst, mut worst_e) = (0.0f64, 0.0f64);
    for k in (500..20_000).step_by(500) {
        let z = zs[k];
        let x = split(&z);
        let zd = closed_loop(&c, &z);
        let (_, rf, et) = c.evaluate_in_current(&x, z[6], nc(&x)).unwrap();
        let tau = 1e-5;
        let (p, m) = (geo(&(z + zd * tau)), geo(&(z - zd * tau)));
        let fd_y1 = (p.1 - m.1) / (2.0 * tau);
        let fd_e = (p.3 - m.3) / (2.0 * tau);
        // ẏ1 = −c_c ṡ s1 + v_t sin ψ with the ground v_t, ψ.
        let f = Frame2::from_point(&path.point(z[6])).unwrap();
        let y1dot = -f.cc * rf.sdot * rf.s1 + rf.vt * rf.psi.sin();
        worst = worst.max((fd_y1 - y1dot).abs() / fd_y1.abs().max(1e-2));
        let want = -g.k1 * rf.e + rf.denominator * et;
        // Rounding of the central difference: ~ε |ψ|/τ ≈ 1e-10 rad/s.
        assert!(
            (fd_e - want).abs() <= 1e-6 * want.abs() + 1e-9,
            "t = {}: (psi - delta)' {fd_e:e} vs {want:e}",
            k as f64 * 1e-3
        );
        if want.abs() > 1e-3 {
            worst_e = worst_e.max((fd_e - want).abs() / want.abs());
        }
    }
    eprintln!("robust, ground velocity: y1' worst relative error {worst:.1e}; (psi - delta)' vs -k1 e + (h - q3 g3) eps~ where |rate| > 1e-3: {worst_e:.1e}");
    assert!(worst < 1e-6, "{worst:e}");
}

/// Lyapunov bookkeeping (SPEC §6) with the ground velocity in the current:
/// V = ½k5(ψ−δ)² + ½ε̃² + ½(u−u_d)²; "lyapunov": V̇ = −k1k5(ψ−δ)² − k3ε̃² −
/// k4(u−u_d)²; "paper": the same + k5 (h − q̂3 g3 − 1)(ψ−δ) ε̃ (the still-water
/// −k5 q̂3 g3 (ψ−δ) ε̃ plus the current's −k5 c (ψ−δ) ε̃). Central difference
/// along the trajectory, h = 1e-3; 1e-4 relative + 1e-12 as in tests/robust.rs.
#[test]
fn robust_lyapunov_bookkeeping_with_the_ground_velocity() {
    let g = gains();
    for variant in [Variant::Lyapunov, Variant::Paper] {
        let c = exact(variant);
        let h = 1e-3;
        let lyap = |z: &SVector<f64, 7>| {
            let x = split(z);
            let (_, rf, et) = c.evaluate_in_current(&x, z[6], nc(&x)).unwrap();
            let ue = x[3] - g.u_d;
            let v = 0.5 * g.k5 * rf.e * rf.e + 0.5 * et * et + 0.5 * ue * ue;
            let mut rate = -g.k1 * g.k5 * rf.e * rf.e - g.k3 * et * et - g.k4 * ue * ue;
            if variant == Variant::Paper {
                rate += g.k5 * (rf.denominator - 1.0) * rf.e * et;
            }
            (v, rate)
        };
        let zs = trajectory(&c, 30_000, h);
        let (mut worst, mut current_term) = (0.0f64, 0.0f64);
        for k in (1000..29_000).step_by(500) {
            // The current's part of the paper variant's cross term,
            // −k5 c (ψ−δ) ε̃ with c = 1 − h = 1 − (den + q̂3 g3).
            let x = split(&zs[k]);
            let (_, rf, et) = c.evaluate_in_current(&x, zs[k][6], nc(&x)).unwrap();
            let cc = 1.0 - rf.denominator - c.q_hat()[2] * rf.g[2];
            current_term = current_term.max((g.k5 * cc * rf.e * et).abs() / lyap(&zs[k]).1.abs());
            let fd = (lyap(&zs[k + 1]).0 - lyap(&zs[k - 1]).0) / (2.0 * h);
            let (_, an) = lyap(&zs[k]);
            assert!(
                (fd - an).abs() <= 1e-4 * an.abs() + 1e-12,
                "{variant:?} t = {}: V' {fd:e} vs {an:e}",
                k as f64 * h
            );
            if an.abs() > 1e-6 {
                worst = worst.max((fd - an).abs() / an.abs());
            }
        }
        eprintln!("robust {variant:?}, ground velocity: V' worst relative error where |V'| > 1e-6: {worst:.1e}; the current's cross term up to {current_term:.2} |V'|");
        // Not negligible: the still-water cross term would fail the paper variant.
        assert!(current_term > 1e-2, "{current_term:e}");
    }
}

/// The straight line (u_d = 1.5 m/s, 0.3 m/s across, 20 m off, 400
/// s, dt = 0.05 s), the robust controller on the exact model with its
/// default switching and adaptation: with the ground velocity the mean y1
/// over the last 20 % is ≤ 1 cm; with the water velocity it keeps an offset
/// (> 0.1 m, the dynamic controller's is 0.565 m).
#[test]
fn robust_controller_in_a_cross_current() {
    let plant = InCurrent {
        plant: Infante::infante(),
        current: Current2::constant([0.0, 0.3]).unwrap(),
    };
    let path: Path2 = Line::new([0.0, 0.0], 0.0).unwrap().into();
    let g = Gains2 {
        u_d: 1.5,
        ..Gains2::LS07
    };
    let mut out = Vec::new();
    for mode in [VelocityRef::Water, VelocityRef::Ground] {
        let cfg = RobustConfig::new(
            g,
            Q_BOUNDS,
            auv_core::control::robust::DEFAULT_LAMBDA_P,
            auv_core::control::robust::DEFAULT_LAMBDA_D,
        );
        let mut c = Robust::new(Infante::infante(), path.clone(), cfg, 0.0)
            .unwrap()
            .with_velocity(mode);
        assert_eq!(c.uses_rates(), mode == VelocityRef::Ground);
        let sim = SimConfig::new(0.05, 400.0, 1).unwrap();
        let x0 = Vector6::new(0.0, -20.0, 0.0, 1.5, 0.0, 0.0);
        let (mut sum, mut n) = (0.0, 0);
        let o = run(&plant, &mut c, &x0, &sim, |s| {
            if s.t >= 320.0 {
                sum += s.diagnostics.y1;
                n += 1;
            }
        });
        assert!(o.failure.is_none(), "{mode:?}: {:?}", o.failure);
        out.push(sum / n as f64);
    }
    eprintln!(
        "robust, cross current 0.3 m/s: steady y1 with the water velocity {:.4} m, with the ground velocity {:.2e} m",
        out[0], out[1]
    );
    assert!(out[0].abs() > 0.1, "{}", out[0]);
    assert!(out[1].abs() <= 0.01, "{}", out[1]);
}
