//! The 3-D LOS controller (SPEC §12): the references' rates, the projection,
//! and the Z21 Case 1 cross-current numbers of issue 9.

use auv_core::control::{Controller, Los3, Los3Config, Los3Guidance};
use auv_core::math::wrap_angle;
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Plant, State3};
use auv_core::path::{Helix, Line3, Path, Path3};
use auv_core::sim::{run, SimConfig};

fn los3(guidance: Los3Guidance, path: Path3) -> Los3<Path3> {
    let cfg = Los3Config {
        guidance,
        ..Los3Config::DEFAULT
    };
    Los3::new(DoPan::do_pan(), path, cfg, 0.0).unwrap()
}

/// ψ̇_d and θ̇_d (analytic, with the exact ḋ_e) against central differences
/// of ψ_d, θ_d along the closed-loop flow on the Z21 Case 2 helix.
#[test]
fn reference_rates_are_time_derivatives() {
    let plant = DoPanPlant::new(DoPan::do_pan(), Disturbance::None).unwrap();
    for guidance in [Los3Guidance::Alos, Los3Guidance::Ilos] {
        let path: Path3 = Helix::new([0.0, 0.0], 80.0, 0.2618, 50.0, 0.5)
            .unwrap()
            .into();
        let mut c = los3(guidance, path);
        let mut x = State3::from([90.0, -5.0, 45.0, -0.2, 1.7, 3.0, 0.0, 0.0, 0.0, 0.0]);
        let dt = 0.05;
        let (mut worst, mut checked) = (0.0f64, 0);
        for k in 0..2000 {
            let (varpi, est) = (c.varpi(), c.estimates());
            let (cmd, _) = c.step(&x, dt).unwrap();
            if k % 150 == 20 {
                let g = c.guidance(&x, varpi, est).unwrap();
                let xdot = plant.derivative(k as f64 * dt, &x, &cmd);
                let vdot = g.sdot / c.path().speed(varpi);
                let h = 1e-5;
                let at = |s: f64| {
                    let e = [est[0] + g.rates[0] * s, est[1] + g.rates[1] * s];
                    let o = c.guidance(&(x + xdot * s), varpi + vdot * s, e).unwrap();
                    (o.psi_d, o.theta_d)
                };
                let (p, m) = (at(h), at(-h));
                let fd = (wrap_angle(p.0 - m.0) / (2.0 * h), (p.1 - m.1) / (2.0 * h));
                worst = worst.max((g.psi_d_dot - fd.0).abs() / fd.0.abs().max(1e-3));
                worst = worst.max((g.theta_d_dot - fd.1).abs() / fd.1.abs().max(1e-3));
                checked += 1;
            }
            x = plant.step(k as f64 * dt, &x, &cmd, dt, 1);
        }
        eprintln!("3-D {guidance:?}: psi_d', theta_d' vs finite differences at {checked} states: worst relative error {worst:.1e}");
        assert!(worst <= 1e-6, "{guidance:?}: {worst:e}");
    }
}

/// Proj(θ̂, τ) of SPEC §12: τ inside the bound or when pushing inwards; scaled
/// by 1 − c between M and M̂ when pushing outwards; 0 from M̂ on.
#[test]
fn projection_stops_the_estimate_between_m_and_m_hat() {
    let c = Los3Config::DEFAULT;
    let (m, eps) = (c.projection_bound, c.projection_margin);
    assert_eq!(c.projection(0.5 * m, 2.0), 2.0);
    assert_eq!(c.projection(m + 0.5 * eps, -2.0), -2.0);
    assert_eq!(c.projection(-(m + 0.5 * eps), 2.0), 2.0);
    let th = m + 0.5 * eps;
    let cc = (th * th - m * m) / ((m + eps) * (m + eps) - m * m);
    assert!((c.projection(th, 2.0) - (1.0 - cc) * 2.0).abs() < 1e-15);
    assert!(c.projection(th, 2.0) > 0.0 && c.projection(th, 2.0) < 2.0);
    assert_eq!(c.projection(m + 2.0 * eps, 2.0), 0.0);
    assert_eq!(c.projection(-(m + 2.0 * eps), -2.0), 0.0);
}

/// Z21 Case 1 (line y = 5 m, z = 50 m along x, u_d = 4 m/s, η0 = [10, 10, 55,
/// 0, 0], ν0 = [3, 0, 0, 0, 0]) with a 0.3 m/s current across the line, 300 s
/// at dt = 0.05 s, last 20 %: the cross-track error, and the ALOS estimates
/// against the flow angles of SPEC §8 computed from the state.
#[test]
fn alos_3d_rejects_a_cross_current_on_z21_case_1() {
    let plant = DoPanPlant::new(
        DoPan::do_pan(),
        Disturbance::Current {
            velocity: [0.0, 0.3, 0.0],
        },
    )
    .unwrap();
    for guidance in [Los3Guidance::Alos, Los3Guidance::Ilos] {
        let path: Path3 = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
            .unwrap()
            .into();
        let mut c = los3(guidance, path);
        let cfg = SimConfig::new(0.05, 300.0, 1).unwrap();
        let x0 = State3::from([10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0]);
        let (mut n, mut ye2, mut ze2, mut beta, mut alpha, mut est) =
            (0usize, 0.0, 0.0, 0.0, 0.0, [0.0; 2]);
        let mut saturated = 0usize;
        let out = run(&plant, &mut c, &x0, &cfg, |s| {
            let d = s.diagnostics;
            let lim = plant.vehicle.params();
            if s.command.tau_q.abs() > lim.tau_q_max || s.command.tau_r.abs() > lim.tau_r_max {
                saturated += 1;
            }
            if s.t >= 240.0 {
                n += 1;
                ye2 += d.signals.d_e[1] * d.signals.d_e[1];
                ze2 += d.signals.d_e[2] * d.signals.d_e[2];
                beta += d.signals.beta;
                alpha += d.signals.alpha;
                est = d.estimates;
            }
        });
        assert!(out.failure.is_none(), "{guidance:?}: {:?}", out.failure);
        let n = n as f64;
        let (ye, ze) = ((ye2 / n).sqrt(), (ze2 / n).sqrt());
        let (beta, alpha) = (beta / n, alpha / n);
        eprintln!(
            "3-D {guidance:?}, Z21 Case 1, 0.3 m/s cross current: RMS y_e {ye:.2e} m, RMS z_e {ze:.2e} m (240-300 s); estimates {est:?}; flow angles beta {beta:.5}, alpha {alpha:.5} rad; {saturated} saturated ticks"
        );
        assert!(ye <= 0.05 && ze <= 0.05, "{guidance:?}: {ye} {ze}");
        if guidance == Los3Guidance::Alos {
            assert!(
                (est[0] / beta - 1.0).abs() <= 0.05,
                "beta_hat {} vs {beta}",
                est[0]
            );
            assert!(
                (est[1] - alpha).abs() <= 0.01,
                "alpha_hat {} vs {alpha}",
                est[1]
            );
        }
    }
}

#[test]
fn bad_3d_gains_name_their_key() {
    let path: Path3 = Line3::new([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]).unwrap().into();
    let d = Los3Config::DEFAULT;
    let bad = |cfg: Los3Config| {
        Los3::new(DoPan::do_pan(), path.clone(), cfg, 0.0)
            .unwrap_err()
            .field()
    };
    assert_eq!(
        bad(Los3Config {
            lookahead_h: 0.0,
            ..d
        }),
        "lookahead_h"
    );
    assert_eq!(
        bad(Los3Config {
            lookahead_v: -1.0,
            ..d
        }),
        "lookahead_v"
    );
    assert_eq!(bad(Los3Config { gamma_v: 0.0, ..d }), "gamma_v");
    assert_eq!(bad(Los3Config { kappa_h: 0.0, ..d }), "kappa_h");
    assert_eq!(
        bad(Los3Config {
            projection_bound: 2.0,
            ..d
        }),
        "projection_bound"
    );
    assert_eq!(
        bad(Los3Config {
            k_i_theta: -1.0,
            ..d
        }),
        "k_i_theta"
    );
    assert_eq!(
        Los3::new(DoPan::do_pan(), path, d, f64::NAN)
            .unwrap_err()
            .field(),
        "varpi0"
    );
}

/// Anti-windup: an integral does not advance in a tick whose commanded
/// torque exceeds its limit, and does when it does not.
#[test]
fn integrals_hold_while_their_torque_saturates() {
    let path: Path3 = Line3::new([0.0, 0.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into();
    let mut c = los3(Los3Guidance::Alos, path);
    let lim = *DoPan::do_pan().params();
    // Heading 90° off, 20 m above the path and pitched up: both torques saturate.
    let far = State3::from([0.0, 0.0, 30.0, 0.5, 1.57, 4.0, 0.0, 0.0, 0.0, 0.0]);
    let (cmd, _) = c.step(&far, 0.05).unwrap();
    assert!(
        cmd.tau_r.abs() > lim.tau_r_max && cmd.tau_q.abs() > lim.tau_q_max,
        "{cmd:?}"
    );
    assert_eq!(c.integrals(), [0.0, 0.0]);
    // Close to the path: small torques, the integrals move.
    c.reset();
    let near = State3::from([0.0, 0.1, 50.1, 0.0, 0.01, 4.0, 0.0, 0.0, 0.0, 0.0]);
    let (cmd, _) = c.step(&near, 0.05).unwrap();
    assert!(
        cmd.tau_r.abs() < lim.tau_r_max && cmd.tau_q.abs() < lim.tau_q_max,
        "{cmd:?}"
    );
    let i = c.integrals();
    assert!(i[0] != 0.0 && i[1] != 0.0, "{i:?}");
}
