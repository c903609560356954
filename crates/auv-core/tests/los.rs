//! The 2-D LOS controller (SPEC §12): the law's derivatives, the update
//! directions of its estimates, and the cross-current numbers of issue 9.

use auv_core::control::{Controller, Los, LosConfig, LosGuidance};
use auv_core::math::wrap_angle;
use auv_core::model::{Current2, InCurrent, Infante, Plant};
use auv_core::path::{Line, Path, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;

const ALL: [LosGuidance; 4] = [
    LosGuidance::PlosHeading,
    LosGuidance::PlosCourse,
    LosGuidance::Ilos,
    LosGuidance::Alos,
];

fn los(guidance: LosGuidance, path: Path2, u_d: f64) -> Los<Path2> {
    let cfg = LosConfig {
        guidance,
        u_d,
        ..LosConfig::DEFAULT
    };
    Los::new(Infante::infante(), path, cfg, 0.0).unwrap()
}

/// r_d = ψ̇_d: the analytic rate against a central difference of ψ_d along
/// the closed-loop flow (ẋ of the plant under the command, μ̇ = ṡ/|P′(μ)|,
/// the estimate's own rate), at states of a run on the curved Table I path.
/// The course form's β̇ uses the model's v̇ and the commanded u̇, which the
/// exact plant reproduces.
#[test]
fn r_d_is_the_time_derivative_of_psi_d() {
    let plant = Infante::infante();
    for guidance in ALL {
        let mut c = los(guidance, Polynomial::table_i().into(), 1.0);
        let mut x = Vector6::new(-3.0, 6.0, -0.4, 1.0, 0.1, 0.0);
        let dt = 0.05;
        let mut worst: f64 = 0.0;
        // Negative control: r_d without the path's turn rate c_c ṡ.
        let mut worst_control: f64 = 0.0;
        let mut checked = 0;
        for k in 0..2400 {
            let (mu, est) = (c.mu(), c.estimate());
            let (cmd, _) = c.step(&x, dt).unwrap();
            if k % 150 == 17 {
                let g = c.guidance(&x, mu, est).unwrap();
                let xdot = plant.derivative(0.0, &x, &cmd);
                let mudot = g.l1.sdot / c.path().speed(mu);
                let h = 1e-5;
                let at = |s: f64| {
                    c.guidance(&(x + xdot * s), mu + mudot * s, est + g.estimate_rate * s)
                        .unwrap()
                        .psi_d
                };
                let fd = wrap_angle(at(h) - at(-h)) / (2.0 * h);
                let rel = (g.r_d - fd).abs() / g.r_d.abs().max(1e-3);
                worst = worst.max(rel);
                let wrong = g.r_d - g.l1.cc * g.l1.sdot;
                worst_control = worst_control.max((wrong - fd).abs() / fd.abs().max(1e-3));
                checked += 1;
            }
            x = plant.step(k as f64 * dt, &x, &cmd, dt, 1);
        }
        eprintln!("{guidance:?}: r_d vs finite differences at {checked} states: worst relative error {worst:.1e} (without c_c sdot: {worst_control:.1e})");
        assert!(worst <= 1e-6, "{guidance:?}: {worst:e}");
        assert!(worst_control > 1e-2, "the check must see a missing term");
    }
}

/// The update directions: y_int and β̂ grow with y1 > 0 and shrink with
/// y1 < 0; ILOS's rate is self-limiting (|ẏ_int| ≤ ½); ALOS's projection
/// stops β̂ on its bound only when the law pushes outwards.
#[test]
fn estimate_updates_point_the_right_way() {
    let path: Path2 = Line::new([0.0, 0.0], 0.0).unwrap().into();
    let ilos = los(LosGuidance::Ilos, path.clone(), 1.5);
    let alos = los(LosGuidance::Alos, path.clone(), 1.5);
    let plos = los(LosGuidance::PlosHeading, path, 1.5);
    let m = LosConfig::DEFAULT.beta_max;
    for y1 in [-50.0, -2.0, -1e-3, 1e-3, 0.5, 30.0] {
        for est in [-20.0, 0.0, 7.0] {
            let ri = ilos.estimate_rate(y1, 1.5, est);
            assert!(ri * y1 > 0.0 && ri.abs() <= 0.5, "ILOS y1 = {y1}: {ri}");
        }
        let ra = alos.estimate_rate(y1, 1.5, 0.0);
        assert!(ra * y1 > 0.0, "ALOS y1 = {y1}: {ra}");
        let out = alos.estimate_rate(y1, 1.5, y1.signum() * m);
        let back = alos.estimate_rate(-y1, 1.5, y1.signum() * m);
        assert_eq!(out, 0.0);
        assert!(back * y1 < 0.0);
        assert_eq!(plos.estimate_rate(y1, 1.5, 0.0), 0.0);
    }
    // ALOS rate γ v_t Δ y1/√(Δ² + y1²) at one point.
    let (g, d) = (LosConfig::DEFAULT.gamma, LosConfig::DEFAULT.lookahead);
    let want = g * 1.5 * d * 3.0 / (d * d + 9.0f64).sqrt();
    assert!((alos.estimate_rate(3.0, 1.5, 0.0) - want).abs() < 1e-15);
}

struct Run {
    y1_mean: f64,
    u_mean: f64,
    psi_mean: f64,
    estimate: f64,
    settle: f64,
}

/// Straight line along x, u_d = 1.5 m/s, a 0.3 m/s current across it (+y,
/// to the left), start 20 m to the right of the line, 400 s at dt = 0.05 s;
/// means over the last 20 %.
fn cross_current(guidance: LosGuidance) -> Run {
    let plant = InCurrent {
        plant: Infante::infante(),
        current: Current2::constant([0.0, 0.3]).unwrap(),
    };
    let mut c = los(guidance, Line::new([0.0, 0.0], 0.0).unwrap().into(), 1.5);
    let cfg = SimConfig::new(0.05, 400.0, 1).unwrap();
    let x0 = Vector6::new(0.0, -20.0, 0.0, 1.5, 0.0, 0.0);
    let (mut n, mut y1s, mut us, mut psis, mut est) = (0usize, 0.0, 0.0, 0.0, 0.0);
    let mut last_big = 0.0;
    let out = run(&plant, &mut c, &x0, &cfg, |s| {
        let y1 = s.diagnostics.common.y1;
        if s.t >= 320.0 {
            n += 1;
            y1s += y1;
            us += s.state[3];
            psis += s.state[2];
            est = s.diagnostics.estimate;
        }
        if (y1 - 0.0).abs() > 0.5 && guidance != LosGuidance::PlosHeading {
            last_big = s.t;
        }
    });
    assert!(out.failure.is_none(), "{guidance:?}: {:?}", out.failure);
    let n = n as f64;
    Run {
        y1_mean: y1s / n,
        u_mean: us / n,
        psi_mean: psis / n,
        estimate: est,
        settle: last_big,
    }
}

#[test]
fn plos_heading_keeps_the_crab_offset() {
    let r = cross_current(LosGuidance::PlosHeading);
    let d = LosConfig::DEFAULT.lookahead;
    let want = d * (0.3f64 / r.u_mean).asin().tan();
    eprintln!(
        "PLOS (heading), cross current 0.3 m/s: steady y1 = {:.4} m, Δ tan(asin(V/u)) = {want:.4} m (u = {:.4} m/s), ratio {:.5}",
        r.y1_mean,
        r.u_mean,
        r.y1_mean / want
    );
    assert!((r.y1_mean / want - 1.0).abs() <= 0.05);
}

#[test]
fn ilos_and_alos_reject_the_cross_current() {
    for guidance in [LosGuidance::Ilos, LosGuidance::Alos] {
        let r = cross_current(guidance);
        let crab = (0.3f64 / r.u_mean).asin();
        eprintln!(
            "{guidance:?}, cross current 0.3 m/s: mean y1 (320-400 s) = {:.2e} m, |y1| < 0.5 m after {:.1} s, estimate {:.5}, crab asin(V/u) = {crab:.5} rad, psi_F - psi_B = {:.5} rad",
            r.y1_mean, r.settle, r.estimate, -r.psi_mean
        );
        assert!(r.y1_mean.abs() <= 0.01, "{guidance:?}: {}", r.y1_mean);
        if guidance == LosGuidance::Alos {
            assert!(
                (r.estimate / crab - 1.0).abs() <= 0.05,
                "β̂ = {} vs {crab}",
                r.estimate
            );
        } else {
            // ILOS equilibrium: y_int = Δ tan β_c / κ.
            let c = LosConfig::DEFAULT;
            let want = c.lookahead * crab.tan() / c.kappa;
            assert!(
                (r.estimate / want - 1.0).abs() <= 0.05,
                "y_int = {} vs {want}",
                r.estimate
            );
        }
    }
}

/// No current, the curved Table I path (u_d = 1 m/s, from 5 m off the
/// path): every variant settles; curvature leaves the PLOS forms a small
/// offset (the LOS angle must turn the vehicle at c_c u).
#[test]
fn every_variant_settles_on_the_table_i_path() {
    let plant = Infante::infante();
    for guidance in ALL {
        let mut c = los(guidance, Polynomial::table_i().into(), 1.0);
        let cfg = SimConfig::new(0.05, 200.0, 1).unwrap();
        let x0 = Vector6::new(0.0, 5.0, 0.0, 1.0, 0.0, 0.0);
        let (mut worst, mut sum, mut n) = (0.0f64, 0.0, 0);
        let out = run(&plant, &mut c, &x0, &cfg, |s| {
            if s.t >= 150.0 {
                let y1 = s.diagnostics.common.y1;
                worst = worst.max(y1.abs());
                sum += y1;
                n += 1;
            }
        });
        assert!(out.failure.is_none(), "{guidance:?}: {:?}", out.failure);
        eprintln!(
            "{guidance:?}, Table I path, no current: steady cross-track (150-200 s) mean {:.3e} m, max |y1| {worst:.3e} m",
            sum / n as f64
        );
        // The bounds docs/controllers/los.md states.
        let bound = match guidance {
            LosGuidance::PlosCourse => 1e-5,
            LosGuidance::Alos => 0.25,
            _ => 0.1,
        };
        assert!(worst < bound, "{guidance:?}: {worst}");
    }
}

#[test]
fn bad_gains_name_their_key() {
    let path: Path2 = Line::new([0.0, 0.0], 0.0).unwrap().into();
    let bad = |cfg: LosConfig| {
        Los::new(Infante::infante(), path.clone(), cfg, 0.0)
            .unwrap_err()
            .field()
    };
    let d = LosConfig::DEFAULT;
    assert_eq!(
        bad(LosConfig {
            lookahead: 0.0,
            ..d
        }),
        "lookahead"
    );
    assert_eq!(bad(LosConfig { kappa: -1.0, ..d }), "kappa");
    assert_eq!(
        bad(LosConfig {
            gamma: f64::NAN,
            ..d
        }),
        "gamma"
    );
    assert_eq!(bad(LosConfig { beta_max: 2.0, ..d }), "beta_max");
    assert_eq!(bad(LosConfig { k_psi: 0.0, ..d }), "k_psi");
    assert_eq!(bad(LosConfig { k_r: 0.0, ..d }), "k_r");
    assert_eq!(bad(LosConfig { k_i: -0.1, ..d }), "k_i");
    assert_eq!(
        bad(LosConfig {
            rate_filter: -0.1,
            ..d
        }),
        "rate_filter"
    );
    assert_eq!(bad(LosConfig { u_d: 0.0, ..d }), "u_d");
    assert_eq!(bad(LosConfig { k4: 0.0, ..d }), "k4");
    assert_eq!(bad(LosConfig { k2: 0.0, ..d }), "k2");
    assert_eq!(
        Los::new(Infante::infante(), path, d, f64::NAN)
            .unwrap_err()
            .field(),
        "mu0"
    );
}

/// reset restores the initial state: a second run is bit-identical.
#[test]
fn reset_restores_the_initial_state() {
    let mut c = los(LosGuidance::Alos, Polynomial::table_i().into(), 1.0);
    let x = Vector6::new(1.0, 3.0, 0.2, 1.0, 0.0, 0.0);
    let first: Vec<_> = (0..50).map(|_| c.step(&x, 0.05).unwrap()).collect();
    c.reset();
    let second: Vec<_> = (0..50).map(|_| c.step(&x, 0.05).unwrap()).collect();
    assert_eq!(first, second);
    let _ = Path::<2>::speed(c.path(), 0.0);
}

/// After a measurement gap (`recover`): the target is re-initialised at the
/// foot of the normal (s1 = 0 at the next tick, where the stale target gave
/// |s1| of metres), ∫ψ̃ and the ṙ_d filter restart (ṙ_d = 0 at the next
/// tick, as at the first), the estimate β̂ is kept.
#[test]
fn recover_reinitialises_the_target_and_the_yaw_integral() {
    let mut c = los(LosGuidance::Alos, Polynomial::table_i().into(), 1.0);
    let x = Vector6::new(1.0, 3.0, 0.2, 1.0, 0.0, 0.0);
    for _ in 0..200 {
        c.step(&x, 0.05).unwrap();
    }
    let (beta_hat, integral) = (c.estimate(), c.yaw_integral());
    assert!(
        beta_hat.abs() > 1e-4 && integral.abs() > 1e-3,
        "{beta_hat} {integral}"
    );
    // The vehicle reappears 30 m further on (the target stayed behind).
    let far = Vector6::new(25.0, 12.0, 0.2, 1.0, 0.0, 0.0);
    let mut stale = c.clone();
    let (_, d_stale) = stale.step(&far, 0.05).unwrap();
    assert!(
        d_stale.common.s1.abs() > 1.0,
        "negative control: {}",
        d_stale.common.s1
    );
    assert!(d_stale.rdot_d != 0.0);
    c.recover(&far).unwrap();
    assert_eq!(c.estimate(), beta_hat);
    assert_eq!(c.yaw_integral(), 0.0);
    let (_, d) = c.step(&far, 0.05).unwrap();
    assert!(d.common.s1.abs() < 1e-9, "s1 = {}", d.common.s1);
    assert_eq!(d.rdot_d, 0.0);
    assert_eq!(d.estimate, beta_hat);
}
