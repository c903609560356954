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

/// Over the last 20 % of a Z21 Case 1 run in the 0.3 m/s cross current:
/// mean y_e, z_e (m), RMS of sqrt(y_e² + z_e²) (m), mean flow angles β, α of
/// SPEC §8 from the state (rad) and the final estimates.
struct Steady {
    ye: f64,
    ze: f64,
    rms: f64,
    beta: f64,
    alpha: f64,
    est: [f64; 2],
    /// Mean u_r − u_d (the water-relative surge error) and u − u_d (over ground), m/s.
    u_err_water: f64,
    u_err_ground: f64,
}

fn case1_in_a_cross_current(cfg: Los3Config) -> Steady {
    let plant = DoPanPlant::new(
        DoPan::do_pan(),
        Disturbance::Current {
            velocity: [0.0, 0.3, 0.0],
        },
    )
    .unwrap();
    let path: Path3 = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into();
    let mut c = Los3::new(DoPan::do_pan(), path, cfg, 10.0).unwrap();
    let sim = SimConfig::new(0.05, 300.0, 1).unwrap();
    let x0 = State3::from([10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0]);
    let (mut n, mut s) = (0usize, [0.0f64; 7]);
    let mut est = [0.0; 2];
    let out = run(&plant, &mut c, &x0, &sim, |k| {
        if k.t >= 240.0 {
            let g = &k.diagnostics.signals;
            let (ye, ze) = (g.d_e[1], g.d_e[2]);
            n += 1;
            s[0] += ye;
            s[1] += ze;
            s[2] += ye * ye + ze * ze;
            s[3] += g.beta;
            s[4] += g.alpha;
            let nu_r = plant.water_velocity(k.t, k.state).unwrap();
            s[5] += nu_r[0] - cfg.u_d;
            s[6] += k.state[5] - cfg.u_d;
            est = k.diagnostics.estimates;
        }
    });
    assert!(out.failure.is_none(), "{:?}", out.failure);
    let n = n as f64;
    Steady {
        ye: s[0] / n,
        ze: s[1] / n,
        rms: (s[2] / n).sqrt(),
        beta: s[3] / n,
        alpha: s[4] / n,
        est,
        u_err_water: s[5] / n,
        u_err_ground: s[6] / n,
    }
}

/// Issue 9's 3-D number with its negative controls. On the Z21 Case 1 line in
/// a 0.3 m/s current across it, ALOS holds the line (steady cross-track
/// ≤ 5 cm) with β̂_c within 5 % of the horizontal crab angle β and α̂_c within
/// 0.01 rad of the vertical one α (SPEC §8's flow angles of the
/// ground-referenced state: ψ_p − ψ and θ − θ_p once on the line). Without
/// adaptation (γ → 0) the current leaves the offset Δ_h tan β that the LOS
/// angle must then supply; with the projection bound below the crab angle the
/// estimate stops between M and M̂ and an offset Δ_h tan(β − β̂_c) remains.
#[test]
fn alos_3d_cross_current_number_and_negative_controls() {
    let d = Los3Config::DEFAULT;
    let ok = case1_in_a_cross_current(d);
    eprintln!(
        "3-D ALOS, Z21 Case 1, 0.3 m/s across, 240-300 s: mean y_e {:.2e} m, mean z_e {:.2e} m, RMS cross-track {:.2e} m; beta_hat {:.5} vs beta {:.5} ({:+.2e} rel.), alpha_hat {:.2e} vs alpha {:.2e} rad",
        ok.ye, ok.ze, ok.rms, ok.est[0], ok.beta, ok.est[0] / ok.beta - 1.0, ok.est[1], ok.alpha
    );
    assert!(ok.rms <= 0.05 && ok.ye.abs() <= 0.05 && ok.ze.abs() <= 0.05);
    assert!((ok.est[0] / ok.beta - 1.0).abs() <= 0.05);
    assert!((ok.est[1] - ok.alpha).abs() <= 0.01);
    // The current is felt: the crab angle is asin(0.3/4) within 1 % (the surge
    // speed over ground along the line is then ≈ u_d).
    assert!(
        (ok.beta / (0.3f64 / 4.0).asin() - 1.0).abs() <= 0.01,
        "{}",
        ok.beta
    );

    // The surge autopilot regulates the speed through the water (SPEC §13:
    // the kinetic layer on ν_r, where the plant's kinetics act): u_r → u_d,
    // while the ground surge differs by the current's body-x component
    // u_c = V⊥ sin ψ = −0.3 sin β ≈ −0.022 m/s (the vehicle heads ψ = −β,
    // into the current).
    eprintln!(
        "  surge: mean u_r - u_d {:.2e} m/s, mean u - u_d {:.4} m/s (-0.3 sin beta = {:.4})",
        ok.u_err_water,
        ok.u_err_ground,
        -0.3 * ok.beta.sin()
    );
    assert!(ok.u_err_water.abs() <= 1e-3, "{}", ok.u_err_water);
    assert!(
        (ok.u_err_ground / (-0.3 * ok.beta.sin()) - 1.0).abs() <= 0.05,
        "{}",
        ok.u_err_ground
    );

    // γ → 0: β̂_c stays ≈ 0 and the steady offset is Δ_h tan β (within 5 %).
    let frozen = case1_in_a_cross_current(Los3Config {
        gamma_h: 1e-12,
        gamma_v: 1e-12,
        ..d
    });
    let want = d.lookahead_h * frozen.beta.tan();
    eprintln!(
        "  gamma -> 0: mean y_e {:.4} m (Delta_h tan beta = {want:.4} m), beta_hat {:.1e}",
        frozen.ye, frozen.est[0]
    );
    assert!(frozen.est[0].abs() < 1e-6);
    assert!(
        (frozen.ye / want - 1.0).abs() <= 0.05,
        "{} vs {want}",
        frozen.ye
    );
    assert!(
        frozen.rms > 1.0,
        "the 5 cm bound must fail without adaptation"
    );

    // M = 0.02 rad < β ≈ 0.075 rad: β̂_c stops in (M, M + ε], the offset is
    // Δ_h tan(β − β̂_c) and the 5 % criterion fails.
    let bound = case1_in_a_cross_current(Los3Config {
        projection_bound: 0.02,
        ..d
    });
    let want = d.lookahead_h * (bound.beta - bound.est[0]).tan();
    eprintln!(
        "  M = 0.02 rad: beta_hat {:.5} (M + eps = {:.5}), mean y_e {:.4} m (Delta_h tan(beta - beta_hat) = {want:.4} m)",
        bound.est[0],
        0.02 + d.projection_margin,
        bound.ye
    );
    assert!(bound.est[0] > 0.02 && bound.est[0] <= 0.02 + d.projection_margin);
    assert!(
        (bound.ye / want - 1.0).abs() <= 0.05,
        "{} vs {want}",
        bound.ye
    );
    assert!(bound.rms > 0.05 && (bound.est[0] / bound.beta - 1.0).abs() > 0.05);
}

/// Without a current the plant hands no water velocity and the controller
/// steps on the state's own ν: `step_with_water_velocity(x, ν)` is `step(x)`,
/// bit for bit; a non-finite ν_r is a typed status.
#[test]
fn water_velocity_step_is_the_plain_step_in_still_water() {
    let plant = DoPanPlant::new(DoPan::do_pan(), Disturbance::None).unwrap();
    let path: Path3 = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into();
    let mut x = State3::from([10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(plant.water_velocity(0.0, &x), None);
    let (mut a, mut b) = (
        los3(Los3Guidance::Alos, path.clone()),
        los3(Los3Guidance::Alos, path.clone()),
    );
    for k in 0..400 {
        let nu = [x[5], x[6], x[7]];
        let one = a.step(&x, 0.05).unwrap();
        assert_eq!(one, b.step_with_water_velocity(&x, &nu, 0.05).unwrap());
        x = plant.step(k as f64 * 0.05, &x, &one.0, 0.05, 1);
    }
    let e =
        los3(Los3Guidance::Ilos, path).step_with_water_velocity(&x, &[f64::NAN, 0.0, 0.0], 0.05);
    assert_eq!(e.unwrap_err(), auv_core::RunError::NonFiniteState);
}

/// `reset` restores the initial state: after 200 ticks in a current, with a
/// water velocity observed and not yet used, the reset controller's ticks
/// are a fresh controller's, bit for bit (ϖ, estimates, integrals, filters
/// and the pending ν_r all cleared).
#[test]
fn reset_restores_the_initial_state() {
    let plant = DoPanPlant::new(
        DoPan::do_pan(),
        Disturbance::Current {
            velocity: [0.0, 0.3, 0.0],
        },
    )
    .unwrap();
    let path: Path3 = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into();
    let x0 = State3::from([10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0]);
    let mut used = los3(Los3Guidance::Alos, path.clone());
    let mut x = x0;
    for k in 0..200 {
        let t = k as f64 * 0.05;
        used.observe_water_velocity(&plant.water_velocity(t, &x).unwrap());
        let (cmd, _) = used.step(&x, 0.05).unwrap();
        x = plant.step(t, &x, &cmd, 0.05, 1);
    }
    assert_ne!(used.varpi(), 0.0);
    assert_ne!(used.estimates(), [0.0; 2]);
    used.observe_water_velocity(&[9.0, 9.0, 9.0]);
    used.reset();
    let mut fresh = los3(Los3Guidance::Alos, path);
    let mut x = x0;
    for _ in 0..5 {
        let a = used.step(&x, 0.05).unwrap();
        assert_eq!(a, fresh.step(&x, 0.05).unwrap());
        x = plant.step(0.0, &x, &a.0, 0.05, 1);
    }
}
