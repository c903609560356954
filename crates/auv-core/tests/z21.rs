//! Physics and property tests of the 3-D guidance and kinematic layer
//! (SPEC §8; Z21 §3.1): the error-rate and flow-angle identities along
//! trajectories of the 5-DOF plant, the IMU and filtered flow rates, the
//! Lyapunov function of the kinematic layer on an ideally tracking vehicle,
//! f(a, b) = (sin a − sin b)/(a − b) near a = b, and bad input at run time.
//! The closed-loop acceptance numbers of the controllers are in
//! `tests/z21_acceptance.rs`.
//!
//! Rates are checked against central differences taken along the
//! trajectory itself: from a state z the states at t ± τ are one RK4 step of
//! ±τ each (local error O(τ⁵), negligible), the quantity is evaluated there
//! and D(τ) = (f(t+τ) − f(t−τ))/(2τ). Its truncation error τ²f‴/6 + O(τ⁴) is
//! estimated without the analytic value from D(2τ) − D(τ) = 3τ²f‴/6 + O(τ⁴);
//! the tolerance is twice that estimate plus a rounding floor 8ε·S/τ, S the
//! size of the coordinates the quantity is computed from (≈ 100 m), plus
//! 1e-10 (1 + |f′|) for the RK4 error of the ±τ steps and the evaluation of
//! f′. Independently of the estimate every error must stay ≤ 1e-7 (1 + |f′|).
//!
//! Measured values are printed (`cargo test --test z21 -- --nocapture`).

use auv_core::control::{AdaptiveFuzzy, FsmcConfig, FuzzyConfig, FuzzySmc};
use auv_core::control::{FlowRates, Kinematic3, Kinematic3Config, Kinematic3Out, RateFilter};
use auv_core::guidance::three::{errors3, errors3_rate, sin_difference_quotient, Errors3};
use auv_core::integrate::rk4;
use auv_core::math::wrap_angle;
use auv_core::model::disturbance::current_body;
use auv_core::model::do_pan::rotation;
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Forces3, Plant, State3};
use auv_core::path::{Frame3, Helix, Line3, Path, Spline3};
use auv_core::sim::{run, SimConfig};
use auv_core::RunError;
use nalgebra::{Matrix2, SVector, Vector2, Vector3};
use std::f64::consts::PI;

const EPS: f64 = f64::EPSILON;

/// Plant state and path parameter ϖ.
type Z = SVector<f64, 11>;

fn split(z: &Z) -> (State3, f64) {
    (State3::from_fn(|i, _| z[i]), z[10])
}

fn join(x: &State3, varpi: f64) -> Z {
    Z::from_fn(|i, _| if i < 10 { x[i] } else { varpi })
}

fn state(eta: [f64; 5], nu: [f64; 5]) -> State3 {
    State3::from([
        eta[0], eta[1], eta[2], eta[3], eta[4], nu[0], nu[1], nu[2], nu[3], nu[4],
    ])
}

/// The climbing and turning waypoints of `tests/path3d.rs`: ψ_p turns by
/// ≈ 3 rad, θ_p goes from +0.1 (climbing; z is down) to −0.2 (descending).
fn climbing_turn() -> Spline3 {
    Spline3::new(&[
        [0.0, 0.0, 0.0],
        [20.0, 4.0, -2.0],
        [38.0, 15.0, -6.0],
        [50.0, 32.0, -9.0],
        [54.0, 52.0, -10.0],
        [48.0, 70.0, -8.0],
        [34.0, 82.0, -4.0],
        [16.0, 86.0, 1.0],
        [0.0, 82.0, 4.0],
    ])
    .unwrap()
}

/// Case 1 line of Z21 (y = 5, z = 50, along x).
fn case1_line() -> Line3 {
    Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0]).unwrap()
}

/// Frame, errors and ṡ = v_t cosψ_e cosθ_e + k1 x_e (SPEC §8) at (x, ϖ).
fn geometry<P: Path<3>>(path: &P, x: &State3, varpi: f64, k1: f64) -> (Frame3, Errors3, f64) {
    let frame = Frame3::from_point(&path.point(varpi)).expect("regular frame");
    let v_i = rotation(x[3], x[4]) * Vector3::new(x[5], x[6], x[7]);
    let e = errors3(&Vector3::new(x[0], x[1], x[2]), x[3], x[4], &v_i, &frame);
    let sdot = e.vt * e.psi_e.cos() * e.theta_e.cos() + k1 * e.d_e[0];
    (frame, e, sdot)
}

/// Central differences D(τ), D(2τ) of `f` along `step` (±τ from z at t),
/// with the given components differenced through wrap(·).
fn central<const M: usize>(
    step: &impl Fn(f64, &Z, f64) -> Z,
    f: &impl Fn(f64, &Z) -> [f64; M],
    t: f64,
    z: &Z,
    tau: f64,
    wrapped: &[usize],
) -> ([f64; M], [f64; M]) {
    let d = |tau: f64| {
        let (p, m) = (f(t + tau, &step(t, z, tau)), f(t - tau, &step(t, z, -tau)));
        let mut out = [0.0; M];
        for i in 0..M {
            let diff = if wrapped.contains(&i) {
                wrap_angle(p[i] - m[i])
            } else {
                p[i] - m[i]
            };
            out[i] = diff / (2.0 * tau);
        }
        out
    };
    (d(tau), d(2.0 * tau))
}

/// Tolerance of a central difference (see the module documentation).
fn fd_tol(d1: f64, d2: f64, analytic: f64, size: f64, tau: f64) -> f64 {
    2.0 * (d2 - d1).abs() / 3.0 + 8.0 * EPS * size / tau + 1e-10 * (1.0 + analytic.abs())
}

/// Worst (|error|, |error|/tol) over a run, for the report.
#[derive(Clone, Copy, Default)]
struct Worst {
    err: f64,
    ratio: f64,
}

impl Worst {
    /// Assert |fd − analytic| ≤ tol and ≤ 1e-7 (1 + |analytic|); record it.
    fn check(&mut self, label: &str, fd: f64, analytic: f64, tol: f64) {
        let err = (fd - analytic).abs();
        assert!(
            err <= tol && err <= 1e-7 * (1.0 + analytic.abs()),
            "{label}: analytic {analytic} vs central difference {fd} (err {err:e}, tol {tol:e})"
        );
        self.err = self.err.max(err);
        self.ratio = self.ratio.max(err / tol);
    }
}

// ---------------------------------------------------------------------------
// 1–2. Guidance identities and IMU flow rates along plant trajectories
// ---------------------------------------------------------------------------

/// The 5-DOF plant (no disturbance) on a smooth trajectory, with the
/// virtual target moving at ϖ̇ = ṡ/|P′(ϖ)|, ṡ from the kinematic law's
/// formula. Open loop the vehicle is unstable in pitch and yaw (the Munk
/// moments (m33 − m11) u w and (m11 − m22) u v beat the damping: at
/// u = 2 m/s a yaw-rate offset doubles in ≈ 1 s and the vehicle turns
/// round within 10 s), so the input is a slowly varying feed-forward plus
/// a smooth attitude feedback towards slowly varying references:
/// τ_u = base + amp sin(0.11 t + 0.3), τ_q = −K(θ − θ_ref(t)) − D q,
/// τ_r = −K(ψ − ψ_ref(t)) − D r, with K = 8000 N m/rad, D = 6000 N m s/rad
/// (net pitch/yaw stiffness ≈ K − 1100 N m/rad, damping ratio ≈ 0.5).
/// Everything is C∞ in (t, x), so the trajectory is smooth; the torques stay
/// far below the saturation (checked).
struct OpenLoop<P> {
    plant: DoPanPlant,
    path: P,
    k1: f64,
    /// Surge feed-forward base and amplitude, N.
    surge: (f64, f64),
    /// θ_ref = θ0 + θ1 t + 0.02 sin(0.2 t); ψ_ref = ψ0 + ψ1 t + 0.05 sin(0.3 t).
    theta_ref: (f64, f64),
    psi_ref: (f64, f64),
    /// The target's ṡ from the velocity relative to this current (inertial
    /// NED, m/s) instead of the ground velocity (None): the target of a
    /// layer that guides on the water-relative velocity.
    target_water: Option<[f64; 3]>,
}

impl<P: Path<3>> OpenLoop<P> {
    fn input(&self, t: f64, x: &State3) -> Forces3 {
        let (k, d) = (8000.0, 6000.0);
        let th = self.theta_ref.0 + self.theta_ref.1 * t + 0.02 * (0.2 * t).sin();
        let ps = self.psi_ref.0 + self.psi_ref.1 * t + 0.05 * (0.3 * t).sin();
        Forces3 {
            tau_u: self.surge.0 + self.surge.1 * (0.11 * t + 0.3).sin(),
            tau_q: -k * (x[3] - th) - d * x[8],
            tau_r: -k * (x[4] - ps) - d * x[9],
        }
    }
    fn deriv(&self, t: f64, z: &Z) -> Z {
        let (x, varpi) = split(z);
        let xd = self.plant.derivative(t, &x, &self.input(t, &x));
        let mut xt = x;
        if let Some(vc) = self.target_water {
            let nu_c = current_body(&vc, x[3], x[4]);
            for i in 0..3 {
                xt[5 + i] -= nu_c[i];
            }
        }
        let (_, _, sdot) = geometry(&self.path, &xt, varpi, self.k1);
        join(&xd, sdot / self.path.speed(varpi))
    }
    fn step(&self, t: f64, z: &Z, h: f64) -> Z {
        rk4(|tt, zz| self.deriv(tt, zz), t, z, h)
    }
}

/// d_e (3), ψ_e, θ_e, α, β and Z21's printed flow angles α_Z = atan(−w/u),
/// β_Z = atan(v/√(u² + w²)).
const SIG: [&str; 9] = [
    "x_e", "y_e", "z_e", "psi_e", "theta_e", "alpha", "beta", "alpha_Z", "beta_Z",
];
const WRAPPED: [usize; 2] = [3, 6];

fn signals<P: Path<3>>(lp: &OpenLoop<P>, z: &Z) -> [f64; 9] {
    let (x, varpi) = split(z);
    let (_, e, _) = geometry(&lp.path, &x, varpi, lp.k1);
    let (u, v, w) = (x[5], x[6], x[7]);
    [
        e.d_e[0],
        e.d_e[1],
        e.d_e[2],
        e.psi_e,
        e.theta_e,
        e.alpha,
        e.beta,
        (-w / u).atan(),
        (v / (u * u + w * w).sqrt()).atan(),
    ]
}

#[derive(Default)]
struct IdentityReport {
    rate: [Worst; 3],
    psi_e: Worst,
    theta_e: Worst,
    alphadot: Worst,
    betadot: Worst,
    vf: f64,
    /// Largest |FD − rate| of Z21's printed ω_F = (0, c2 ṡ, c1 ṡ).
    printed_omega: f64,
    /// Largest residual of the ψ̇_e / θ̇_e identities with α_Z, β_Z.
    printed_beta: f64,
    printed_alpha: f64,
    /// Ranges seen along the run.
    max_theta_p: f64,
    max_c1: f64,
    max_c2: f64,
    max_alpha: f64,
    max_beta: f64,
    min_v: f64,
    min_w: f64,
    max_v: f64,
    max_w: f64,
    max_torque: f64,
}

/// Run `lp` from `z0` for `t_end` s (h = 0.01) and check, at every 0.5 s:
/// (a) errors3_rate = D[d_e]; (b) D[ψ_e] = r/cosθ + D[β] − c1ṡ and
/// D[θ_e] = q + D[α] − c2ṡ; (c) v_F = v_t(cψ_e cθ_e, sψ_e cθ_e, −sθ_e);
/// and (2) the IMU α̇, β̇ of the kinematic layer (fresh at ϖ, after
/// `observe_rates` with the plant's true derivative) = D[α], D[β].
fn check_identities<P: Path<3> + Clone>(label: &str, lp: &OpenLoop<P>, z0: Z, t_end: f64) {
    let h = 0.01;
    let tau = 1e-4;
    let size = 100.0;
    let imu_cfg = Kinematic3Config {
        flow_rates: FlowRates::Imu,
        ..Kinematic3Config::PRACTICAL
    };
    let step = |t: f64, z: &Z, h: f64| lp.step(t, z, h);
    let sig = |_t: f64, z: &Z| signals(lp, z);
    let mut rep = IdentityReport {
        min_v: f64::INFINITY,
        min_w: f64::INFINITY,
        max_v: f64::NEG_INFINITY,
        max_w: f64::NEG_INFINITY,
        ..Default::default()
    };
    let mut z = z0;
    let n = (t_end / h).round() as usize;
    let every = (0.5 / h).round() as usize;
    for k in 0..=n {
        let t = k as f64 * h;
        let (x, varpi) = split(&z);
        rep.min_v = rep.min_v.min(x[6]);
        rep.max_v = rep.max_v.max(x[6]);
        rep.min_w = rep.min_w.min(x[7]);
        rep.max_w = rep.max_w.max(x[7]);
        if k % every == 0 {
            let (frame, e, sdot) = geometry(&lp.path, &x, varpi, lp.k1);
            let (d1, d2) = central(&step, &sig, t, &z, tau, &WRAPPED);
            let at = format!("{label} t = {t:.1}");
            // (a) the exact error rate.
            let rate = errors3_rate(&e, &frame, sdot);
            for i in 0..3 {
                let tol = fd_tol(d1[i], d2[i], rate[i], size, tau);
                rep.rate[i].check(&format!("{at}: d/dt {}", SIG[i]), d1[i], rate[i], tol);
            }
            // Z21's ω_F = (0, c2 ṡ, c1 ṡ) drops −sinθ_p c1 ṡ.
            let w_z21 = Vector3::new(0.0, frame.c2, frame.c1) * sdot;
            let printed = e.v_f - Vector3::new(sdot, 0.0, 0.0) - w_z21.cross(&e.d_e);
            for i in 0..3 {
                rep.printed_omega = rep.printed_omega.max((d1[i] - printed[i]).abs());
            }
            // (b) ψ̇_e = r/cosθ + β̇ − c1ṡ, θ̇_e = q + α̇ − c2ṡ, every rate a difference.
            let (q, r, theta) = (x[8], x[9], x[3]);
            let psi_rhs = r / theta.cos() + d1[6] - frame.c1 * sdot;
            let tol = fd_tol(d1[3], d2[3], d1[3], size, tau) + fd_tol(d1[6], d2[6], 0.0, size, tau);
            rep.psi_e
                .check(&format!("{at}: psi_e identity"), d1[3], psi_rhs, tol);
            let theta_rhs = q + d1[5] - frame.c2 * sdot;
            let tol = fd_tol(d1[4], d2[4], d1[4], size, tau) + fd_tol(d1[5], d2[5], 0.0, size, tau);
            rep.theta_e
                .check(&format!("{at}: theta_e identity"), d1[4], theta_rhs, tol);
            // The same identities with Z21's printed α_Z, β_Z (θ_v = θ + α_Z, ψ_v = ψ + β_Z).
            rep.printed_beta = rep
                .printed_beta
                .max((d1[3] - (r / theta.cos() + d1[8] - frame.c1 * sdot)).abs());
            rep.printed_alpha = rep
                .printed_alpha
                .max((d1[4] - (q + d1[7] - frame.c2 * sdot)).abs());
            // (c) v_F = v_t (cψ_e cθ_e, sψ_e cθ_e, −sθ_e), to rounding.
            let (sp, cp) = e.psi_e.sin_cos();
            let (st, ct) = e.theta_e.sin_cos();
            let vf = Vector3::new(cp * ct, sp * ct, -st) * e.vt;
            let dv = (vf - e.v_f).amax();
            assert!(dv <= 8.0 * EPS * e.vt, "{at}: v_F {:?} vs {vf:?}", e.v_f);
            rep.vf = rep.vf.max(dv / e.vt);
            // (2) IMU flow rates from a layer evaluated at this (x, ϖ).
            let mut kin = Kinematic3::new(&lp.path, imu_cfg, varpi).unwrap();
            assert!(kin.uses_rates());
            kin.observe_rates(&lp.plant.derivative(t, &x, &lp.input(t, &x)));
            let out = kin.step(&x, h).unwrap();
            assert_eq!((out.alpha, out.beta, out.varpi), (e.alpha, e.beta, varpi));
            assert!((out.sdot - sdot).abs() <= 4.0 * EPS * (1.0 + sdot.abs()));
            let tol = fd_tol(d1[5], d2[5], out.alphadot, size, tau);
            rep.alphadot
                .check(&format!("{at}: IMU alpha-dot"), d1[5], out.alphadot, tol);
            let tol = fd_tol(d1[6], d2[6], out.betadot, size, tau);
            rep.betadot
                .check(&format!("{at}: IMU beta-dot"), d1[6], out.betadot, tol);

            rep.max_theta_p = rep.max_theta_p.max(frame.theta_p.abs());
            rep.max_c1 = rep.max_c1.max(frame.c1.abs());
            rep.max_c2 = rep.max_c2.max(frame.c2.abs());
            rep.max_alpha = rep.max_alpha.max(e.alpha.abs());
            rep.max_beta = rep.max_beta.max(e.beta.abs());
            // Keep away from ψ_e = ±π and from the saturation.
            assert!(e.psi_e.abs() < 2.5, "{at}: psi_e = {}", e.psi_e);
            let cmd = lp.input(t, &x);
            assert_eq!(lp.plant.applied(&cmd), cmd, "{at}: input saturated");
            rep.max_torque = rep.max_torque.max(cmd.tau_q.abs().max(cmd.tau_r.abs()));
        }
        if k < n {
            z = lp.step(t, &z, h);
        }
    }
    let (x, varpi) = split(&z);
    let (_, e, _) = geometry(&lp.path, &x, varpi, lp.k1);
    eprintln!(
        "{label}: {t_end} s, end d_e = [{:.2}, {:.2}, {:.2}] m, |theta_p| <= {:.3}, |c1| <= {:.4}, |c2| <= {:.4}, |alpha| <= {:.3}, |beta| <= {:.3}, v in [{:.3}, {:.3}], w in [{:.3}, {:.3}]",
        e.d_e[0], e.d_e[1], e.d_e[2], rep.max_theta_p, rep.max_c1, rep.max_c2, rep.max_alpha,
        rep.max_beta, rep.min_v, rep.max_v, rep.min_w, rep.max_w
    );
    eprintln!(
        "  (a) |D[d_e] - errors3_rate| <= [{:.1e}, {:.1e}, {:.1e}] (err/tol {:.2}, {:.2}, {:.2}); Z21's omega_F = (0, c2 sdot, c1 sdot): {:.2e}",
        rep.rate[0].err, rep.rate[1].err, rep.rate[2].err, rep.rate[0].ratio, rep.rate[1].ratio,
        rep.rate[2].ratio, rep.printed_omega
    );
    eprintln!(
        "  (b) psi_e identity {:.1e} (err/tol {:.2}), theta_e identity {:.1e} ({:.2}); with Z21's printed beta_Z, alpha_Z: {:.2e}, {:.2e}",
        rep.psi_e.err, rep.psi_e.ratio, rep.theta_e.err, rep.theta_e.ratio, rep.printed_beta,
        rep.printed_alpha
    );
    eprintln!(
        "  (c) |v_F - v_t(...)|/v_t <= {:.1e};  (2) IMU |alpha-dot - D[alpha]| {:.1e} ({:.2}), |beta-dot - D[beta]| {:.1e} ({:.2})",
        rep.vf, rep.alphadot.err, rep.alphadot.ratio, rep.betadot.err, rep.betadot.ratio
    );
    // The checks can tell: Z21's printed ω_F and α_Z, β_Z miss by far more
    // than the finite-difference tolerance (≲ 1e-8 here).
    assert!(
        rep.printed_omega > 1e-4,
        "{label}: printed omega_F indistinguishable"
    );
    assert!(
        rep.printed_beta.max(rep.printed_alpha) > 1e-5,
        "{label}: printed flow angles indistinguishable"
    );
    // The sway and heave velocities keep their signs (|v|v, |w|w are only C¹ at 0).
    assert!(rep.min_v * rep.max_v > 0.0 && rep.min_w * rep.max_w > 0.0);
}

/// Helix of Z21 Case 2 (θ_p = −0.0239: descending; c1 = 0.0125 1/m,
/// c2 = 0). The vehicle starts 2.2 m off, heading 0.15 rad off the tangent,
/// with v, w, q, r ≠ 0 and a slowly varying input.
#[test]
fn guidance_identities_hold_along_a_plant_trajectory_on_the_helix() {
    let lp = OpenLoop {
        plant: DoPanPlant::new(DoPan::do_pan(), Disturbance::None).unwrap(),
        path: Helix::z21_case2(),
        k1: Kinematic3Config::PRACTICAL.k1,
        surge: (80.0, 20.0),
        theta_ref: (0.05, 0.006),
        psi_ref: (PI / 2.0 + 0.15, 0.025),
        target_water: None,
    };
    let x0 = state(
        [81.5, -1.0, 51.5, 0.05, PI / 2.0 + 0.15],
        [2.0, -0.05, 0.04, 0.01, 0.04],
    );
    check_identities("helix", &lp, join(&x0, 0.0), 20.0);
}

/// The climbing and turning spline (|P′| ≠ 1, c1 and c2 ≠ 0 and varying,
/// θ_p from +0.1 to −0.2).
#[test]
fn guidance_identities_hold_along_a_plant_trajectory_on_a_climbing_turning_spline() {
    let lp = OpenLoop {
        plant: DoPanPlant::new(DoPan::do_pan(), Disturbance::None).unwrap(),
        path: climbing_turn(),
        k1: Kinematic3Config::PRACTICAL.k1,
        surge: (80.0, 20.0),
        theta_ref: (0.12, 0.004),
        psi_ref: (0.15, 0.04),
        target_water: None,
    };
    let x0 = state(
        [2.0, -1.5, 1.0, 0.12, 0.15],
        [2.0, -0.05, 0.05, 0.008, 0.055],
    );
    check_identities("spline", &lp, join(&x0, 2.0), 25.0);
}

/// On a level path (θ_p = 0) with v = 0 the exact α = θ_e + θ_p − θ is
/// Z21's α_Z = atan(−w/u), and with w = 0 too β = atan2(v, u) (= β_Z): the
/// definitions coincide where Z21 derived them; they differ with v and w
/// both non-zero on a sloped path.
#[test]
fn exact_flow_angles_reduce_to_the_printed_ones_on_a_level_path() {
    let line = case1_line();
    let frame = Frame3::from_point(&line.point(3.0)).unwrap();
    let flow = |x: &State3| {
        let v_i = rotation(x[3], x[4]) * Vector3::new(x[5], x[6], x[7]);
        errors3(&Vector3::new(x[0], x[1], x[2]), x[3], x[4], &v_i, &frame)
    };
    for (th, ps, u, w) in [
        (0.3, 0.4, 2.0, 0.3),
        (-0.5, -1.0, 3.0, -0.4),
        (0.0, 2.0, 1.0, 0.1),
    ] {
        let e = flow(&state([1.0, 2.0, 3.0, th, ps], [u, 0.0, w, 0.0, 0.0]));
        let az = (-w / u).atan();
        assert!((e.alpha - az).abs() < 1e-15, "alpha {} vs {az}", e.alpha);
        assert!(e.beta.abs() < 1e-15, "beta {}", e.beta);
    }
    for (th, ps, u, v) in [(0.3, 0.4, 2.0, 0.3), (-0.5, -1.0, 3.0, -0.4)] {
        let e = flow(&state([1.0, 2.0, 3.0, th, ps], [u, v, 0.0, 0.0, 0.0]));
        // With w = 0 the velocity lies in the body x–y plane, tilted by θ:
        // its azimuth relative to ψ is atan2(v, u cosθ), not atan(v/u).
        let b = (v).atan2(u * th.cos());
        assert!((e.beta - b).abs() < 1e-15, "beta {} vs {b}", e.beta);
    }
    // A sloped path and v, w ≠ 0: α_Z misses α.
    let helix = Helix::z21_case2();
    let hf = Frame3::from_point(&helix.point(0.0)).unwrap();
    let x = state(
        [80.0, 0.0, 50.0, 0.2, PI / 2.0 + 0.3],
        [2.0, 0.3, 0.2, 0.0, 0.0],
    );
    let v_i = rotation(x[3], x[4]) * Vector3::new(x[5], x[6], x[7]);
    let e = errors3(&Vector3::new(x[0], x[1], x[2]), x[3], x[4], &v_i, &hf);
    let (az, bz) = (
        (-0.2_f64 / 2.0).atan(),
        (0.3 / (4.0_f64 + 0.04).sqrt()).atan(),
    );
    eprintln!(
        "sloped path, v, w != 0: alpha = {:.5} vs alpha_Z = {az:.5}, beta = {:.5} vs beta_Z = {bz:.5}",
        e.alpha, e.beta
    );
    assert!((e.alpha - az).abs() > 1e-3 && (e.beta - bz).abs() > 1e-3);
}

// ---------------------------------------------------------------------------
// 2b. The filtered flow rates
// ---------------------------------------------------------------------------

/// Least-squares fit of y_k ≈ a cos(ωt_k) + b sin(ωt_k) over the samples.
fn fit_harmonic(t: &[f64], y: &[f64], omega: f64) -> (f64, f64) {
    let (mut m, mut r) = (Matrix2::<f64>::zeros(), Vector2::<f64>::zeros());
    for (&ti, &yi) in t.iter().zip(y) {
        let g = Vector2::new((omega * ti).cos(), (omega * ti).sin());
        m += g * g.transpose();
        r += g * yi;
    }
    let s = m.lu().solve(&r).unwrap();
    (s[0], s[1])
}

/// RateFilter = s/(T_f s + 1) discretised for a zero-order hold:
/// y_{k+1} = a y_k + (1 − a) x_k, a = e^{−dt/T_f}, output d_k = (x_k − y_k)/T_f.
/// Its exact discrete response is H_d(ω) = (e^{jωdt} − 1)/(T_f(e^{jωdt} − a));
/// the continuous one H_c = jω/(1 + jωT_f) is, relative to the derivative
/// jω, the first-order lag with gain 1/√(1 + (ωT_f)²) and phase −atan(ωT_f).
/// Expanding in r = dt/T_f (done symbolically):
/// H_d/H_c = 1 + r/2 + r²/12 − j ωT_f (r²/12 + r³/24) + O(r⁴), so the
/// sampled filter's gain is high by r/2 + r²/12 and its phase late by
/// ωT_f r²/12, both to O(r⁴) (the r³ term only shifts the phase by
/// ωT_f r³/24 − ωT_f r³/24 = 0 after dividing by 1 + r/2).
///
/// Asserted on x = sin ωt, T_f = 0.1 s, ωT_f = 0.1 … 3, dt = 1e-3 and 5e-4
/// (r = 0.01, 0.005), gain and phase fitted by least squares over whole
/// periods after 100 T_f (the transient e^{−t/T_f} ≤ e^{−100} is gone):
/// (i) = H_d to 1e-9 (fit rounding); (ii) = the continuous lag times
/// (1 + r/2 + r²/12) in gain and minus ωT_f r²/12 in phase, to r³ (the
/// remainder is O(r⁴)); (iii) the plain gain error is ≈ r/2, i.e. halves with
/// dt (the lag itself is exact in the limit). Wrapping: a wrapped angle
/// input crossing ±π gives the same output as the unwrapped one.
#[test]
fn rate_filter_is_a_first_order_lag_of_the_derivative() {
    let t_f: f64 = 0.1;
    let mut lines = Vec::new();
    let mut worst_pred: f64 = 0.0;
    for &dt in &[1e-3, 5e-4] {
        let a = (-dt / t_f).exp();
        for &wt in &[0.1, 0.5, 1.0, 3.0] {
            let omega: f64 = wt / t_f;
            let mut f = RateFilter::new(t_f, false);
            let n_settle = (10.0 / dt) as usize; // 100 T_f
            let n_fit = (2.0 * (2.0 * PI / omega).max(1.0) / dt) as usize;
            let (mut ts, mut ys) = (Vec::new(), Vec::new());
            for k in 0..n_settle + n_fit {
                let t = k as f64 * dt;
                let d = f.update((omega * t).sin(), dt);
                if k >= n_settle {
                    ts.push(t);
                    ys.push(d);
                }
            }
            // d ≈ G ω cos(ωt + φ) = G ω (cosφ cos ωt − sinφ sin ωt).
            let (ca, sb) = fit_harmonic(&ts, &ys, omega);
            let gain = (ca * ca + sb * sb).sqrt() / omega;
            let phase = (-sb).atan2(ca);
            // Exact discrete response (relative to ω cos ωt: divide by jω).
            let (c, s) = ((omega * dt).cos(), (omega * dt).sin());
            let num = (c - 1.0, s);
            let den = (t_f * (c - a), t_f * s);
            let hd = {
                let d2 = den.0 * den.0 + den.1 * den.1;
                (
                    (num.0 * den.0 + num.1 * den.1) / d2,
                    (num.1 * den.0 - num.0 * den.1) / d2,
                )
            };
            // H_d / (jω): multiply by −j/ω.
            let rel = (hd.1 / omega, -hd.0 / omega);
            let gain_d = (rel.0 * rel.0 + rel.1 * rel.1).sqrt();
            let phase_d = rel.1.atan2(rel.0);
            let gain_c = 1.0 / (1.0 + wt * wt).sqrt();
            let phase_c = -wt.atan();
            assert!(
                (gain - gain_d).abs() < 1e-9 && (phase - phase_d).abs() < 1e-9,
                "dt {dt}, wT {wt}: fitted ({gain}, {phase}) vs discrete ({gain_d}, {phase_d})"
            );
            let r = dt / t_f;
            let g_pred = gain_c * (1.0 + 0.5 * r + r * r / 12.0);
            let p_pred = phase_c - wt * r * r / 12.0;
            assert!(
                (gain / g_pred - 1.0).abs() < r.powi(3) && (phase - p_pred).abs() < r.powi(3),
                "dt {dt}, wT {wt}: gain {gain} vs {g_pred}, phase {phase} vs {p_pred}"
            );
            let g_err = gain / gain_c - 1.0;
            assert!(
                (g_err - 0.5 * r).abs() < r * r,
                "gain error {g_err} vs dt/(2T_f) = {}",
                0.5 * r
            );
            worst_pred = worst_pred
                .max((gain / g_pred - 1.0).abs())
                .max((phase - p_pred).abs());
            lines.push(format!(
                "dt {dt:.0e} wT {wt}: gain {gain:.6} (1/sqrt(1+(wT)^2) = {gain_c:.6}, ratio-1 = {g_err:.2e}), phase {phase:.6} (-atan(wT) = {phase_c:.6}, diff {:.1e})",
                phase - phase_c
            ));
        }
    }
    for l in &lines {
        eprintln!("RateFilter T_f = 0.1: {l}");
    }
    eprintln!("  largest deviation from the r-expansion: {worst_pred:.1e}");

    // Angles: a wrapped input crossing ±π filters like the unwrapped one.
    let (mut fw, mut fu) = (RateFilter::new(t_f, true), RateFilter::new(t_f, false));
    let dt = 0.01;
    let mut worst: f64 = 0.0;
    let mut crossings = 0;
    let mut last = wrap_angle(3.0);
    for k in 0..2000 {
        let t = k as f64 * dt;
        let x = 3.0 + 0.6 * (1.3 * t).sin() + 0.05 * t;
        let xw = wrap_angle(x);
        if (xw - last).abs() > PI {
            crossings += 1;
        }
        last = xw;
        worst = worst.max((fw.update(xw, dt) - fu.update(x, dt)).abs());
    }
    eprintln!("wrapped RateFilter: {crossings} crossings of ±pi, max |difference| {worst:.1e}");
    assert!(crossings >= 2);
    assert!(worst < 1e-12, "wrapped filter differs by {worst}");
    // reset() forgets: the first output after a reset is 0 (y starts at x).
    fw.reset();
    assert_eq!(fw.update(1.234, dt), 0.0);
}

// ---------------------------------------------------------------------------
// 3. Lyapunov function of the kinematic layer
// ---------------------------------------------------------------------------

/// The kinematic layer closed on an ideally tracking vehicle: u = u_d,
/// v = w = 0, q = q_d, r = r_d, state y = [x, y, z, θ, ψ, ϖ], integrated by
/// RK4; ϖ̇ = ṡ/|P′(ϖ)|.
///
/// With v = w = 0 the velocity is along the body axis, v_I = u_d (cθcψ,
/// cθsψ, −sθ). On a level path (θ_p = 0) this gives θ_e = θ and
/// ψ_e = ψ − ψ_p, so α = β = 0 exactly. On a sloped path (the helix,
/// θ_p = −0.024) R_y(θ_p) mixes the angles and α, β ≠ 0 and vary: α̇, β̇
/// must be the exact rates. The layer's IMU option computes them from the
/// state derivative and the *measured* q, r: α̇ = θ̇_e + c2ṡ − q, with θ̇_e
/// from v̇_F. Since q_d itself contains −α̇, "q = q_d" is a fixed point
/// (q, r) = F(q, r); F is affine in (q, r) (ν̇ = 0, θ̇ = q, ψ̇ = r/cosθ enter
/// a_I linearly), so it is solved exactly from three evaluations. (The
/// layer has no entry point that evaluates the law at a given ϖ without
/// advancing it; a fresh `Kinematic3` at ϖ per evaluation does that through
/// the public API.)
struct KinLoop<'a, P> {
    path: &'a P,
    cfg: Kinematic3Config,
}

type Y = SVector<f64, 6>;

impl<P: Path<3>> KinLoop<'_, P> {
    fn law_at(&self, y: &Y, q: f64, r: f64) -> Kinematic3Out {
        let u = self.cfg.u_d;
        let (th, ps) = (y[3], y[4]);
        let x = state([y[0], y[1], y[2], th, ps], [u, 0.0, 0.0, q, r]);
        let v_i = rotation(th, ps) * Vector3::new(u, 0.0, 0.0);
        let xd = state([v_i[0], v_i[1], v_i[2], q, r / th.cos()], [0.0; 5]);
        let mut kin = Kinematic3::new(self.path, self.cfg, y[5]).unwrap();
        kin.observe_rates(&xd);
        kin.step(&x, 1e-3)
            .unwrap_or_else(|e| panic!("law failed at {y:?}: {e}"))
    }
    /// (q, r) = (q_d, r_d) and the layer's output there.
    fn solve(&self, y: &Y) -> (f64, f64, Kinematic3Out) {
        let f = |q: f64, r: f64| {
            let o = self.law_at(y, q, r);
            Vector2::new(o.q_d, o.r_d)
        };
        let b = f(0.0, 0.0);
        let a = Matrix2::from_columns(&[f(1.0, 0.0) - b, f(0.0, 1.0) - b]);
        let s = (Matrix2::identity() - a).lu().solve(&b).unwrap();
        let out = self.law_at(y, s[0], s[1]);
        let res = (Vector2::new(out.q_d, out.r_d) - s).amax();
        assert!(
            res <= 1e-12 * (1.0 + s.amax()),
            "fixed point residual {res}"
        );
        (s[0], s[1], out)
    }
    fn deriv(&self, y: &Y) -> Y {
        let (q, r, out) = self.solve(y);
        let u = self.cfg.u_d;
        let (th, ps) = (y[3], y[4]);
        let v = rotation(th, ps) * Vector3::new(u, 0.0, 0.0);
        Y::from([
            v[0],
            v[1],
            v[2],
            q,
            r / th.cos(),
            out.sdot / self.path.speed(y[5]),
        ])
    }
    fn step(&self, y: &Y, h: f64) -> Y {
        rk4(|_, yy| self.deriv(yy), 0.0, y, h)
    }
}

/// SPEC §8: V̇1 = −k1x_e²/γ − k2(θ_e−θ_app)² − k3(ψ_e−ψ_app)²
/// + v_t cosθ_e y_e sinψ_app/γ − v_t z_e sinθ_app/γ (with the cosθ_e factor).
fn v1_rate_spec(c: &Kinematic3Config, o: &Kinematic3Out) -> f64 {
    let g = c.gamma;
    -c.k1 * o.xe * o.xe / g
        - c.k2 * (o.theta_e - o.theta_app).powi(2)
        - c.k3 * (o.psi_e - o.psi_app).powi(2)
        + o.vt * o.theta_e.cos() * o.ye * o.psi_app.sin() / g
        - o.vt * o.ze * o.theta_app.sin() / g
}

/// The term Z21's printed law (no cosθ_e on the y_e cross term) leaves:
/// the ψ-part of V̇1 then holds −y_e v_t (sinψ_e − sinψ_app)/γ instead of
/// −y_e v_t cosθ_e (sinψ_e − sinψ_app)/γ, while ẏ_e y_e/γ still brings
/// +y_e v_t cosθ_e sinψ_e/γ, so V̇1 = (SPEC form) − y_e v_t (1 − cosθ_e)
/// (sinψ_e − sinψ_app)/γ.
fn v1_cross_term(c: &Kinematic3Config, o: &Kinematic3Out) -> f64 {
    -o.ye * o.vt * (1.0 - o.theta_e.cos()) * (o.psi_e.sin() - o.psi_app.sin()) / c.gamma
}

struct LyapReport {
    v0: f64,
    v_end: f64,
    max_rise: f64,
    worst: Worst,
    /// Largest |D[V1] − SPEC form| (for the printed law: the cross term).
    dev_spec: f64,
    max_theta_e: f64,
    max_theta: f64,
    max_alpha: f64,
    max_beta: f64,
    positive_rate: f64,
    /// (V1, z, θ_e) at t_end/2.
    mid: (f64, f64, f64),
}

/// Integrate the kinematic loop for `t_end` s with h = 2e-3 and check V1 at
/// every step (non-increasing up to the RK4 error) and its central-difference
/// rate (τ = 5e-5) every 0.25 s against the SPEC form, plus the cross term
/// if the law is the printed one. Rounding size for V1: |d_e|²/(2γ) is
/// formed from coordinates ≈ 100 m with |d_e| ≲ 5 m, so its rounding is
/// ≲ 5·100·ε/γ: S = 500/γ.
fn check_lyapunov<P: Path<3>>(
    label: &str,
    path: &P,
    cfg: Kinematic3Config,
    y0: Y,
    t_end: f64,
) -> LyapReport {
    let lp = KinLoop { path, cfg };
    let printed = !cfg.cos_theta_e;
    let h = 2e-3;
    let tau = 5e-5;
    let (_, _, o0) = lp.solve(&y0);
    let mut rep = LyapReport {
        v0: o0.lyapunov,
        v_end: 0.0,
        max_rise: 0.0,
        worst: Worst::default(),
        dev_spec: 0.0,
        max_theta_e: 0.0,
        max_theta: 0.0,
        max_alpha: 0.0,
        max_beta: 0.0,
        positive_rate: f64::NEG_INFINITY,
        mid: (0.0, 0.0, 0.0),
    };
    let step = |_t: f64, z: &Z, h: f64| {
        let y = Y::from_fn(|i, _| z[i]);
        let yn = lp.step(&y, h);
        Z::from_fn(|i, _| if i < 6 { yn[i] } else { 0.0 })
    };
    let v1 = |_t: f64, z: &Z| [lp.solve(&Y::from_fn(|i, _| z[i])).2.lyapunov];
    let n = (t_end / h).round() as usize;
    let every = (0.25 / h).round() as usize;
    let mut y = y0;
    let mut last_v = o0.lyapunov;
    for k in 0..=n {
        let (_, _, o) = lp.solve(&y);
        // Non-increasing, up to the RK4 error per step: ≲ (λh)⁵/5!·V1 with
        // λ ≲ 5 1/s, h = 2e-3, i.e. ~1e-12 V1 (measured: no rise at all).
        rep.max_rise = rep.max_rise.max(o.lyapunov - last_v);
        assert!(
            o.lyapunov <= last_v + 1e-11 * rep.v0,
            "{label} t = {:.3}: V1 rose from {last_v} to {}",
            k as f64 * h,
            o.lyapunov
        );
        last_v = o.lyapunov;
        rep.max_theta_e = rep.max_theta_e.max(o.theta_e.abs());
        rep.max_theta = rep.max_theta.max(y[3].abs());
        rep.max_alpha = rep.max_alpha.max(o.alpha.abs());
        rep.max_beta = rep.max_beta.max(o.beta.abs());
        if k % every == 0 {
            let zz = Z::from_fn(|i, _| if i < 6 { y[i] } else { 0.0 });
            let (d1, d2) = central(&step, &v1, 0.0, &zz, tau, &[]);
            let spec = v1_rate_spec(&cfg, &o);
            assert!(spec <= 1e-15, "{label}: SPEC form of V1-dot = {spec} > 0");
            let expect = if printed {
                spec + v1_cross_term(&cfg, &o)
            } else {
                spec
            };
            rep.positive_rate = rep.positive_rate.max(expect);
            let tol = fd_tol(d1[0], d2[0], expect, 500.0 / cfg.gamma, tau);
            rep.worst.check(
                &format!("{label} t = {:.2}: V1-dot", k as f64 * h),
                d1[0],
                expect,
                tol,
            );
            rep.dev_spec = rep.dev_spec.max((d1[0] - spec).abs());
        }
        if k == n / 2 {
            rep.mid = (o.lyapunov, y[2], o.theta_e);
        }
        if k < n {
            y = lp.step(&y, h);
        }
    }
    rep.v_end = last_v;
    eprintln!(
        "{label}: V1 {:.4} -> {:.3e} in {t_end} s, largest rise per step {:.1e}, |D[V1] - expected| <= {:.1e} (err/tol {:.2}), |D[V1] - SPEC form| <= {:.2e}, max V1-dot {:.2e}, |theta_e| <= {:.3}, |theta| <= {:.3}, |alpha| <= {:.1e}, |beta| <= {:.1e}; at t_end/2: V1 {:.6e}, z {:.6}, theta_e {:.6}",
        rep.v0, rep.v_end, rep.max_rise, rep.worst.err, rep.worst.ratio, rep.dev_spec,
        rep.positive_rate, rep.max_theta_e, rep.max_theta, rep.max_alpha, rep.max_beta,
        rep.mid.0, rep.mid.1, rep.mid.2
    );
    rep
}

fn kin_cfg(gamma: f64, cos_theta_e: bool) -> Kinematic3Config {
    Kinematic3Config {
        gamma,
        rate_limit: None,
        cos_theta_e,
        flow_rates: FlowRates::Imu,
        ..Kinematic3Config::Z21
    }
}

/// With the cosθ_e factor and no rate limit V1 is non-increasing and its
/// rate is exactly the SPEC form, for γ = 20 (Case 1 start (10, 10, 55):
/// d_e = (0, 5, 5)) and γ = 1 (the paper's weight, from a start 0.6 m off:
/// with 5 m errors the γ = 1 cross terms, ~20 rad/s, pitch the vehicle past
/// the 1.5 rad limit — SPEC §8), on the level line and on the sloped helix
/// (α, β ≠ 0 there).
#[test]
fn v1_is_non_increasing_with_the_spec_rate() {
    let line = case1_line();
    let helix = Helix::z21_case2();
    let r = check_lyapunov(
        "line, gamma 20",
        &line,
        kin_cfg(20.0, true),
        Y::from([10.0, 10.0, 55.0, 0.0, 0.0, 10.0]),
        20.0,
    );
    assert!(r.v_end < 1e-2 * r.v0 && r.max_theta_e > 0.3);
    // Level path: α = β = 0 to rounding.
    assert!(r.max_alpha < 1e-15 && r.max_beta < 1e-15);
    let r = check_lyapunov(
        "line, gamma 1",
        &line,
        kin_cfg(1.0, true),
        Y::from([10.0, 5.6, 50.4, 0.0, 0.1, 10.0]),
        10.0,
    );
    assert!(r.v_end < 1e-2 * r.v0);
    let r = check_lyapunov(
        "helix, gamma 20",
        &helix,
        kin_cfg(20.0, true),
        Y::from([84.0, 3.0, 48.0, -0.05, PI / 2.0 + 0.4, 0.0]),
        20.0,
    );
    assert!(r.v_end < 1e-2 * r.v0);
    assert!(
        r.max_alpha > 1e-4 && r.max_beta > 1e-4,
        "helix: alpha, beta vanish"
    );
}

/// Without the cosθ_e factor (Z21 as printed) the rate is the SPEC form
/// plus −y_e v_t (1 − cosθ_e)(sinψ_e − sinψ_app)/γ, which does not vanish
/// when θ_e ≠ 0: the test tells the two forms apart (the deviation from
/// the SPEC form is ≫ the finite-difference tolerance).
#[test]
fn printed_law_leaves_a_cross_term_in_v1_dot() {
    let line = case1_line();
    let r = check_lyapunov(
        "printed, line, gamma 20",
        &line,
        kin_cfg(20.0, false),
        Y::from([10.0, 10.0, 55.0, 0.0, 0.0, 10.0]),
        20.0,
    );
    assert!(r.max_theta_e > 0.3);
    assert!(
        r.dev_spec > 1e-3,
        "cross term {} too small to tell",
        r.dev_spec
    );
    let r = check_lyapunov(
        "printed, line, gamma 1",
        &line,
        kin_cfg(1.0, false),
        Y::from([10.0, 5.6, 50.4, 0.0, 0.1, 10.0]),
        10.0,
    );
    assert!(
        r.dev_spec > 1e-5,
        "cross term {} too small to tell",
        r.dev_spec
    );
}

// ---------------------------------------------------------------------------
// 4. f(a, b) = (sin a − sin b)/(a − b)
// ---------------------------------------------------------------------------

/// sin x / x by its Taylor series (to x²⁰; for |x| ≤ 0.3 the next term is
/// < 1e-30).
fn sinc_series(x: f64) -> f64 {
    let x2 = x * x;
    let mut term = 1.0;
    let mut sum = 1.0;
    for k in 1..=10 {
        term *= -x2 / ((2 * k) as f64 * (2 * k + 1) as f64);
        sum += term;
    }
    sum
}

/// (1 − cos x)/x by its series x/2 − x³/24 + … (to x¹⁹).
fn one_minus_cos_over_x(x: f64) -> f64 {
    let x2 = x * x;
    let mut term = x / 2.0;
    let mut sum = term;
    for k in 2..=10 {
        term *= -x2 / ((2 * k - 1) as f64 * (2 * k) as f64);
        sum += term;
    }
    sum
}

/// References independent of the library's midpoint form: with d = a − b
/// (exact in f64 for the pairs used, Sterbenz), sin a = sin b cos d +
/// cos b sin d gives f = cos b · sinc d − sin b · (1 − cos d)/d, both
/// factors by series (|d| ≤ 0.3) or by sin d/d and 2 sin²(d/2)/d. Each factor
/// is within ~3ε (std's sin, cos within 1 ulp, a few roundings), so the
/// reference is within 3ε·κ relative, κ = (|cos b sinc d| + |sin b (1 −
/// cos d)/d|)/|f| the cancellation factor of the difference (asserted ≤ 6
/// for the pairs used: largest at b = 1.5, d = 0.1, where cos b = 0.07).
/// The library's midpoint form m = (a + b)/2 rounds m by ε|m|/2, which moves
/// cos m by ε|m tan m|/2 relative (≤ 11ε for the pairs used, all with
/// |cos m| ≥ 0.07). Sum ≤ 18ε + 11ε ≈ 6.4e-15 < 1e-14, the bound asserted.
/// At a = b the result must be cos a exactly.
#[test]
fn sin_difference_quotient_is_accurate_across_the_series_switch() {
    let seps = [
        0.0, 1e-12, -1e-12, 1e-8, 1e-4, 1.999e-4, 2e-4, 2.001e-4, -2.001e-4, 1e-3, 0.1, 0.5,
    ];
    let bases = [0.3, -0.7, 1.2, 1.5, -1.4, 2.0, 0.0, 1e-3];
    let mut worst: f64 = 0.0;
    let mut worst_at = (0.0, 0.0);
    let mut worst_kappa: f64 = 0.0;
    for &b in &bases {
        for &s in &seps {
            let a: f64 = b + s;
            let d = a - b;
            let f = sin_difference_quotient(a, b);
            assert!(f.is_finite(), "f({a}, {b}) = {f}");
            if d == 0.0 {
                assert_eq!(f, a.cos(), "f(a, a) must be cos a");
                continue;
            }
            let (p1, p2) = (b.cos() * sinc_series_any(d), b.sin() * one_minus_cos_any(d));
            let reference = p1 - p2;
            let kappa = (p1.abs() + p2.abs()) / reference.abs();
            assert!(kappa <= 6.0, "cancellation {kappa} at ({a}, {b})");
            worst_kappa = worst_kappa.max(kappa);
            // The series is for small d; at d = 0.5 the direct formula is
            // accurate too (|sin a − sin b| ≥ 0.04 here): cross-check it.
            if d.abs() >= 0.1 {
                // Its error: ~ε(|sin a| + |sin b|) from the two sines over
                // |sin a − sin b| (cancellation), plus ~2ε.
                let direct = (a.sin() - b.sin()) / d;
                let bound = 2.0 * EPS * (a.sin().abs() + b.sin().abs()) / (a.sin() - b.sin()).abs()
                    + 4.0 * EPS;
                assert!(
                    (direct - reference).abs() <= bound * reference.abs(),
                    "direct {direct:e} vs reference {reference:e} at ({a}, {b})"
                );
            }
            let rel = (f - reference).abs() / reference.abs();
            if rel > worst {
                worst = rel;
                worst_at = (a, b);
            }
            assert!(
                rel < 1e-14,
                "f({a}, {b}) = {f:e} vs reference {reference:e}: rel {rel:e}"
            );
        }
    }
    // Continuity across the switch at |a − b| = 2e-4 (|h| = 1e-4): the two
    // branches agree to a few ε (the series' next term is h⁶/5040 ≈ 2e-28).
    let b: f64 = 0.8;
    let below = sin_difference_quotient(b + 2e-4 * (1.0 - 1e-9), b);
    let above = sin_difference_quotient(b + 2e-4 * (1.0 + 1e-9), b);
    let slope = -0.5 * b.sin(); // ∂f/∂a at a ≈ b
    let jump = (above - below - slope * 4e-13).abs();
    eprintln!(
        "sin_difference_quotient: worst relative error {worst:.1e} (at a = {}, b = {}; reference cancellation factor <= {worst_kappa:.2}), jump across the series switch {jump:.1e}",
        worst_at.0, worst_at.1
    );
    assert!(jump < 4.0 * EPS, "jump {jump:e} at the switch");
    // The naive quotient at a − b = 1e-12 loses ~4 digits; the library does not.
    let (a, b) = (0.5_f64 + 1e-12, 0.5_f64);
    let naive = (a.sin() - b.sin()) / (a - b);
    let good = sin_difference_quotient(a, b);
    let reference = b.cos() * sinc_series(a - b) - b.sin() * one_minus_cos_over_x(a - b);
    eprintln!(
        "  at a - b = 1e-12: naive rel. error {:.1e}, library {:.1e}",
        (naive - reference).abs() / reference,
        (good - reference).abs() / reference
    );
    assert!((naive - reference).abs() / reference > 1e-8);
}

/// sinc by series for |x| ≤ 0.3, by sin x / x beyond (accurate there).
fn sinc_series_any(x: f64) -> f64 {
    if x.abs() <= 0.3 {
        sinc_series(x)
    } else {
        x.sin() / x
    }
}

/// (1 − cos x)/x by series for |x| ≤ 0.3, by 2 sin²(x/2)/x beyond.
fn one_minus_cos_any(x: f64) -> f64 {
    if x.abs() <= 0.3 {
        one_minus_cos_over_x(x)
    } else {
        2.0 * (0.5 * x).sin().powi(2) / x
    }
}

// ---------------------------------------------------------------------------
// 6. Bad input at run time
// ---------------------------------------------------------------------------

/// Which run-time error a case must give.
type Expect = fn(&RunError) -> bool;

/// SPEC §8 / the layer's checks: |θ| ≥ pitch limit → PitchLimit; a NaN or
/// infinite state → NonFiniteState (a bad dt → InvalidTimeStep); a vertical line (ψ_p undefined:
/// the frame does not exist) → PathNotRegular at the first tick; u = v = w =
/// 0 → SpeedTooLow. Checked on the layer itself, on both controllers and
/// through `sim::run` (failure at step 0, no sample recorded).
#[test]
fn bad_input_at_run_time_is_a_typed_status() {
    let line = case1_line();
    let cfg = Kinematic3Config::PRACTICAL;
    let lim = cfg.pitch_limit;
    let ok = state([10.0, 10.0, 55.0, 0.0, 0.0], [3.0, 0.0, 0.0, 0.0, 0.0]);
    let with = |i: usize, v: f64| {
        let mut x = ok;
        x[i] = v;
        x
    };
    let vertical = Line3::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap();
    let cases: Vec<(&str, State3, bool, Expect)> = vec![
        (
            "theta = +limit",
            with(3, lim),
            false,
            |e| matches!(e, RunError::PitchLimit { theta } if *theta == 1.5),
        ),
        (
            "theta = -limit",
            with(3, -lim),
            false,
            |e| matches!(e, RunError::PitchLimit { theta } if *theta == -1.5),
        ),
        ("theta = 2", with(3, 2.0), false, |e| {
            matches!(e, RunError::PitchLimit { .. })
        }),
        ("NaN x", with(0, f64::NAN), false, |e| {
            *e == RunError::NonFiniteState
        }),
        ("NaN r", with(9, f64::NAN), false, |e| {
            *e == RunError::NonFiniteState
        }),
        ("inf theta", with(3, f64::INFINITY), false, |e| {
            *e == RunError::NonFiniteState
        }),
        ("NaN theta", with(3, f64::NAN), false, |e| {
            *e == RunError::NonFiniteState
        }),
        (
            "u = v = w = 0",
            with(5, 0.0),
            false,
            |e| matches!(e, RunError::SpeedTooLow { vt } if *vt == 0.0),
        ),
        (
            "vertical line",
            ok,
            true,
            |e| matches!(e, RunError::PathNotRegular { mu } if *mu == 10.0),
        ),
    ];
    let veh = DoPan::do_pan();
    let plant = DoPanPlant::new(veh, Disturbance::None).unwrap();
    let sim = SimConfig::new(0.05, 1.0, 1).unwrap();
    for (label, x, vert, expect) in cases {
        // The layer alone.
        let e = if vert {
            Kinematic3::new(vertical, cfg, 10.0).unwrap().step(&x, 0.05)
        } else {
            Kinematic3::new(line, cfg, 10.0).unwrap().step(&x, 0.05)
        }
        .unwrap_err();
        assert!(expect(&e), "{label}: layer gave {e:?}");
        // Both controllers, through the simulator.
        let mut outs = Vec::new();
        if vert {
            let mut c = AdaptiveFuzzy::new(vertical, FuzzyConfig::PRACTICAL, 10.0).unwrap();
            outs.push(run(&plant, &mut c, &x, &sim, |_| {}));
            let fs = FsmcConfig {
                kinematic: cfg,
                ..FsmcConfig::Z21
            };
            let mut c = FuzzySmc::new(veh, vertical, fs, 10.0).unwrap();
            outs.push(run(&plant, &mut c, &x, &sim, |_| {}));
        } else {
            let mut c = AdaptiveFuzzy::new(line, FuzzyConfig::PRACTICAL, 10.0).unwrap();
            outs.push(run(&plant, &mut c, &x, &sim, |_| {}));
            let fs = FsmcConfig {
                kinematic: cfg,
                ..FsmcConfig::Z21
            };
            let mut c = FuzzySmc::new(veh, line, fs, 10.0).unwrap();
            outs.push(run(&plant, &mut c, &x, &sim, |_| {}));
        }
        for out in outs {
            let f = out
                .failure
                .unwrap_or_else(|| panic!("{label}: run did not fail"));
            assert!(
                f.step == 0 && f.t == 0.0 && out.samples == 0 && expect(&f.error),
                "{label}: sim gave {f:?} after {} samples",
                out.samples
            );
        }
        eprintln!("{label}: {e}");
    }
    // Just inside the pitch limit, a speed at the threshold and a NaN dt.
    let mut k = Kinematic3::new(line, cfg, 10.0).unwrap();
    assert!(k.step(&with(3, lim - 1e-9), 0.05).is_ok());
    assert!(matches!(
        k.step(&ok, f64::NAN),
        Err(RunError::InvalidTimeStep { .. })
    ));
    assert!(matches!(
        k.step(&ok, 0.0),
        Err(RunError::InvalidTimeStep { .. })
    ));
    let slow = with(5, 1e-7);
    assert!(matches!(
        k.step(&slow, 0.05),
        Err(RunError::SpeedTooLow { .. })
    ));
    // A nearly vertical line still has a frame (h > 1e-12 |P′|) and works.
    let steep = Line3::new([0.0, 0.0, 0.0], [1e-6, 0.0, 1.0]).unwrap();
    assert!(Kinematic3::new(steep, cfg, 0.0)
        .unwrap()
        .step(&ok, 0.05)
        .is_ok());
}

/// The 3-D meaning of the velocity in a current (issue 9 item 4, SPEC §8,
/// §13): the 5-DOF plant's ν is ground-referenced (its kinetics act on
/// ν − R_IBᵀV_c), so the guidance layer of the Z21 controllers, which reads
/// ν, already uses the ground velocity. Along a plant trajectory in a
/// current (V_c = (0.3, −0.25, 0.05) m/s NED) on the helix, every identity
/// of `check_identities` holds with ν (the IMU α̇, β̇ included); the error
/// rate formed from the water-relative ν_r = ν − R_IBᵀV_c misses D[d_e] by
/// the current (negative control).
#[test]
fn guidance_identities_hold_in_a_current_with_the_plants_ground_nu() {
    let vc = [0.3, -0.25, 0.05];
    let lp = OpenLoop {
        plant: DoPanPlant::new(DoPan::do_pan(), Disturbance::Current { velocity: vc }).unwrap(),
        path: Helix::z21_case2(),
        k1: Kinematic3Config::PRACTICAL.k1,
        surge: (80.0, 20.0),
        theta_ref: (0.05, 0.006),
        psi_ref: (PI / 2.0 + 0.15, 0.025),
        target_water: None,
    };
    let x0 = state(
        [81.5, -1.0, 51.5, 0.05, PI / 2.0 + 0.15],
        [2.0, -0.05, 0.04, 0.01, 0.04],
    );
    let z0 = join(&x0, 0.0);
    check_identities("helix in a current", &lp, z0, 20.0);
    // Negative control: the water-relative velocity's error rate.
    let (h, tau) = (0.01, 1e-4);
    let step = |t: f64, z: &Z, h: f64| lp.step(t, z, h);
    let de = |_t: f64, z: &Z| {
        let (x, varpi) = split(z);
        geometry(&lp.path, &x, varpi, lp.k1).1.d_e.into()
    };
    let mut z = z0;
    let mut miss: f64 = 0.0;
    for k in 0..=1000 {
        let t = k as f64 * h;
        if k % 100 == 0 {
            let (x, varpi) = split(&z);
            let (d1, _) = central::<3>(&step, &de, t, &z, tau, &[]);
            let nu_c = current_body(&vc, x[3], x[4]);
            let mut xw = x;
            for i in 0..3 {
                xw[5 + i] -= nu_c[i];
            }
            let frame = Frame3::from_point(&lp.path.point(varpi)).unwrap();
            // With the target's true rate ṡ, so that the only difference
            // is v_F: that of ν_r misses the current's R_Fᵀ V_c.
            let (_, _, sdot) = geometry(&lp.path, &x, varpi, lp.k1);
            let (_, ew, _) = geometry(&lp.path, &xw, varpi, lp.k1);
            let rate_w = errors3_rate(&ew, &frame, sdot);
            for i in 0..3 {
                miss = miss.max((d1[i] - rate_w[i]).abs());
            }
        }
        z = lp.step(t, &z, h);
    }
    eprintln!("helix in a current: the water-relative error rate misses D[d_e] by up to {miss:.3} m/s (|V_c| = 0.39 m/s)");
    assert!(miss > 0.1, "{miss:e}");
}

/// The `velocity` of the Z21 controllers in a current (SPEC §8, §13),
/// along the plant trajectory of the previous test (helix, V_c = (0.3,
/// −0.25, 0.05) m/s NED): the adaptive fuzzy controller stepped with the
/// state (ν over ground) and the water-relative ν_r = ν − R_IBᵀV_c
/// (`step_with_water_velocity`, IMU flow rates), fresh at (x, ϖ) each time,
/// the virtual target moving as that mode's layer moves it.
/// * `"ground"`: the approach-angle rates its law uses (read back from its
///   flight-path rates: ψ̇_app = ω_ψ + k3(ψ_e − ψ_app) + y_e v_t cosθ_e
///   f(ψ_e, ψ_app)/γ, θ̇_app = ω_θ + k2(θ_e − θ_app) − z_e v_t f(θ_e, θ_app)/γ)
///   are the central differences of ψ_app(y_e), θ_app(z_e) along the
///   trajectory: its ḋ_e is the exact rate of the geometric errors (SPEC §8).
/// * Both: the IMU α̇, β̇ are D[α], D[β] of the mode's own velocity (for a
///   constant current d/dt(R_IB ν_r) = a_I), with the tolerances of
///   `check_identities`; the kinetic error u_e = u_r − u_d.
/// * `"water"`: its approach-angle rates miss D[ψ_app] by the current's
///   part (> 0.01 rad/s somewhere: the negative control).
#[test]
fn velocity_modes_in_a_current_give_the_rates_of_their_velocity() {
    use auv_core::control::{Controller, VelocityRef};
    use auv_core::guidance::three::ApproachAngles3;
    let vc = [0.3, -0.25, 0.05];
    let x0 = state(
        [81.5, -1.0, 51.5, 0.05, PI / 2.0 + 0.15],
        [2.0, -0.05, 0.04, 0.01, 0.04],
    );
    let kc = Kinematic3Config {
        flow_rates: FlowRates::Imu,
        ..Kinematic3Config::PRACTICAL
    };
    let cfg = FuzzyConfig {
        kinematic: kc,
        ..FuzzyConfig::PRACTICAL
    };
    let approach = ApproachAngles3::new(kc.psi_a, kc.theta_a, kc.k_psi, kc.k_theta).unwrap();
    let water_nu = |x: &State3| -> [f64; 3] {
        let nu_c = current_body(&vc, x[3], x[4]);
        [x[5] - nu_c[0], x[6] - nu_c[1], x[7] - nu_c[2]]
    };
    let (h, tau, size) = (0.01, 1e-4, 100.0);
    let (mut app, mut flow_g, mut flow_w) =
        ([Worst::default(); 2], Worst::default(), Worst::default());
    let mut miss: f64 = 0.0;
    for (mode, label) in [
        (VelocityRef::Ground, "ground"),
        (VelocityRef::Water, "water"),
    ] {
        let lp = OpenLoop {
            plant: DoPanPlant::new(DoPan::do_pan(), Disturbance::Current { velocity: vc }).unwrap(),
            path: Helix::z21_case2(),
            k1: kc.k1,
            surge: (80.0, 20.0),
            theta_ref: (0.05, 0.006),
            psi_ref: (PI / 2.0 + 0.15, 0.025),
            target_water: (mode == VelocityRef::Water).then_some(vc),
        };
        // ψ_app(y_e), θ_app(z_e) of the geometric errors, then α, β of the mode's velocity.
        let sig = |_t: f64, z: &Z| -> [f64; 4] {
            let (mut x, varpi) = split(z);
            let (_, e, _) = geometry(&lp.path, &x, varpi, lp.k1);
            if mode == VelocityRef::Water {
                let nr = water_nu(&x);
                x[5] = nr[0];
                x[6] = nr[1];
                x[7] = nr[2];
            }
            let (_, ef, _) = geometry(&lp.path, &x, varpi, lp.k1);
            [
                approach.psi_app(e.d_e[1]).0,
                approach.theta_app(e.d_e[2]).0,
                ef.alpha,
                ef.beta,
            ]
        };
        let step = |t: f64, z: &Z, h: f64| lp.step(t, z, h);
        let mut z = join(&x0, 0.0);
        for k in 0..=2000 {
            let t = k as f64 * h;
            if k % 50 == 0 {
                let (x, varpi) = split(&z);
                let nu_r = water_nu(&x);
                assert_eq!(lp.plant.water_velocity(t, &x), Some(nu_r));
                let (d1, d2) = central(&step, &sig, t, &z, tau, &[3]);
                let at = format!("t = {t:.1} {label}");
                let mut c = AdaptiveFuzzy::new(&lp.path, cfg, varpi)
                    .unwrap()
                    .with_velocity(mode);
                assert_eq!(c.velocity(), mode);
                c.observe_rates(&lp.plant.derivative(t, &x, &lp.input(t, &x)));
                let (_, d) = c.step_with_water_velocity(&x, &nu_r, h).unwrap();
                let o = d.kin;
                assert_eq!(d.errors[0], nu_r[0] - o.u_d, "{at}: u_e water-relative");
                let psi_app_dot = o.omega_psi
                    + kc.k3 * (o.psi_e - o.psi_app)
                    + o.ye * o.vt * o.theta_e.cos() * sin_difference_quotient(o.psi_e, o.psi_app)
                        / kc.gamma;
                let theta_app_dot = o.omega_theta + kc.k2 * (o.theta_e - o.theta_app)
                    - o.ze * o.vt * sin_difference_quotient(o.theta_e, o.theta_app) / kc.gamma;
                let w = if mode == VelocityRef::Ground {
                    &mut flow_g
                } else {
                    &mut flow_w
                };
                let tol = fd_tol(d1[2], d2[2], o.alphadot, size, tau);
                w.check(&format!("{at}: IMU alpha-dot"), d1[2], o.alphadot, tol);
                let tol = fd_tol(d1[3], d2[3], o.betadot, size, tau);
                w.check(&format!("{at}: IMU beta-dot"), d1[3], o.betadot, tol);
                for (i, rate) in [psi_app_dot, theta_app_dot].into_iter().enumerate() {
                    if mode == VelocityRef::Ground {
                        let tol = fd_tol(d1[i], d2[i], rate, size, tau);
                        let what = ["psi_app", "theta_app"][i];
                        app[i].check(&format!("{at}: d/dt {what}"), d1[i], rate, tol);
                    } else {
                        miss = miss.max((d1[i] - rate).abs());
                    }
                }
            }
            z = lp.step(t, &z, h);
        }
    }
    eprintln!(
        "velocity modes in a current: ground |D[psi_app] - law|, |D[theta_app] - law| <= {:.1e}, {:.1e} (err/tol {:.2}, {:.2}); IMU flow rates ground {:.1e} ({:.2}), water {:.1e} ({:.2}); the water mode's approach-angle rates miss by up to {miss:.3} rad/s",
        app[0].err, app[1].err, app[0].ratio, app[1].ratio, flow_g.err, flow_g.ratio, flow_w.err,
        flow_w.ratio
    );
    assert!(miss > 0.01, "{miss:e}");
}
