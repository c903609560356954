//! The hand-derived derivative chain of the backstepping law (SPEC §5) and
//! the Lyapunov properties of both 2-D controllers (SPEC §4, §5).
//!
//! The continuous closed loop is built here, outside the library:
//! z = [x, y, ψ_B, u, v, r, μ],
//! ż = [Infante plant derivative with (F, Γ) = Backstepping::law(x, μ).0 ;
//!      μ̇ = ṡ/|P′(μ)|],
//! plant = controller model = `Infante::infante()` (exact model), integrated
//! by the library's `rk4`.
//!
//! One property of the model shapes the numerics: d_v and d_r contain v|v|,
//! and ḋ_v (hence ζ̇₀ and Γ) contains |v| v̇, so the closed-loop vector field
//! is only Lipschitz across v = 0. An RK4 step straddling v = 0 loses the
//! fourth order (measured: the V2 = V2(0)e^{−2t} error jumps from 1e-13 to
//! 1e-8 at the first crossing with h = 1e-3). Where a test needs the RK4
//! accuracy it therefore splits the step at the crossing (event location by
//! bisection), so that every RK4 step sees a smooth field.
//!
//! Measured values are printed (`cargo test --test lyapunov -- --nocapture`).

use auv_core::control::{Backstepping, Gains2, Kinematic, Signals};
use auv_core::integrate::rk4;
use auv_core::math::wrap_angle;
use auv_core::model::{Forces2, Infante, Plant};
use auv_core::path::{Path, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::{SVector, Vector6};

const EPS: f64 = f64::EPSILON;
const LS07_START: [f64; 6] = [-20.0, 30.0, 0.0, 0.5, 0.0, 0.0];

/// Non-unit gains: with the LS07 gains (all 1) a k1/k3/k5 mix-up or a
/// missing factor would be invisible.
const OTHER_GAINS: Gains2 = Gains2 {
    u_d: 1.2,
    k1: 0.7,
    k2: 1.3,
    k3: 1.6,
    k4: 0.9,
    k5: 1.4,
    k_delta: 0.6,
    psi_a: 0.9,
};

type Z = SVector<f64, 7>;

fn x6<const N: usize>(z: &SVector<f64, N>) -> Vector6<f64> {
    Vector6::new(z[0], z[1], z[2], z[3], z[4], z[5])
}

/// The continuous closed loop of the dynamic controller.
struct DynamicLoop {
    plant: Infante,
    ctrl: Backstepping<Path2>,
}

impl DynamicLoop {
    fn new(gains: Gains2) -> Self {
        let plant = Infante::infante();
        let ctrl = Backstepping::new(plant, Polynomial::table_i().into(), gains, 0.0).unwrap();
        DynamicLoop { plant, ctrl }
    }
    fn start(&self) -> Z {
        Z::from_iterator(LS07_START.iter().copied().chain([0.0]))
    }
    fn law(&self, z: &Z) -> (Forces2, Signals) {
        self.ctrl
            .law(&x6(z), z[6])
            .unwrap_or_else(|e| panic!("law failed at {z:?}: {e}"))
    }
    fn signals(&self, z: &Z) -> Signals {
        self.law(z).1
    }
    fn deriv(&self, z: &Z) -> Z {
        let x = x6(z);
        let (cmd, s) = self.law(z);
        let d = self.plant.derivative(0.0, &x, &cmd);
        Z::from_iterator(
            d.iter()
                .copied()
                .chain([s.l1.sdot / self.ctrl.path().speed(z[6])]),
        )
    }
    fn rk4(&self, z: &Z, h: f64) -> Z {
        rk4(|_, zz| self.deriv(zz), 0.0, z, h)
    }
}

/// One step of size h, split where the sway velocity `z[iv]` changes sign so
/// that no RK4 step straddles the |v| kink. Returns the sub-steps taken
/// (time increment, state after it).
fn step_split<const N: usize>(
    step: &impl Fn(&SVector<f64, N>, f64) -> SVector<f64, N>,
    z: &SVector<f64, N>,
    h: f64,
    iv: usize,
) -> Vec<(f64, SVector<f64, N>)> {
    let z1 = step(z, h);
    if z[iv] == 0.0 || z[iv].signum() == z1[iv].signum() {
        return vec![(h, z1)];
    }
    // Bisection for the fraction θ with v(step(z, θh)) = 0.
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if step(z, mid * h)[iv].signum() == z[iv].signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let zc = step(z, hi * h);
    vec![(hi * h, zc), ((1.0 - hi) * h, step(&zc, (1.0 - hi) * h))]
}

// ---------------------------------------------------------------------------
// SPEC §5 derivative chain against finite differences
// ---------------------------------------------------------------------------

const NAMES: [&str; 16] = [
    "s1", "y1", "psi", "v_t", "beta", "sdot", "y1dot", "delta", "deltadot", "zeta", "u", "v", "r",
    "betadot", "eps", "V2",
];

/// The signals whose time derivatives are checked, in the order of NAMES.
fn values(s: &Signals, z: &Z) -> [f64; 16] {
    let l = &s.l1;
    [
        l.s1, l.y1, l.psi, l.vt, l.beta, l.sdot, l.y1dot, l.delta, l.deltadot, s.zeta, z[3], z[4],
        z[5], l.betadot, s.eps, s.lyapunov,
    ]
}

/// The analytic derivatives the code reports. ζ̇ and β̈ use the plant's
/// actual yaw acceleration ṙ (not the law's ṙ*: these must agree with the
/// exact model, and that is checked separately); ε̇ and V̇2 are what the
/// theory promises on the closed loop.
fn derivatives(lp: &DynamicLoop, s: &Signals, z: &Z) -> [f64; 16] {
    let l = &s.l1;
    let g = lp.ctrl.gains();
    let rdot = lp.deriv(z)[5];
    let q3c = lp.plant.q3() * l.cos2b;
    [
        l.s1dot,
        l.y1dot,
        l.psidot,
        l.vtdot,
        l.betadot,
        s.sddot,
        s.y1ddot,
        l.deltadot,
        s.deltaddot,
        s.zetadot0 + q3c * rdot,
        l.udot,
        l.vdot,
        s.rdot,
        s.betaddot0 - q3c * rdot,
        -g.k3 * s.eps - g.k5 * (l.psi - l.delta),
        s.lyapunov_rate,
    ]
}

/// Central difference of every signal at z over ±τ (the states at t ± τ by
/// one RK4 step each, error O(τ⁵), negligible). ψ is differenced through
/// wrap(·).
fn central(lp: &DynamicLoop, z: &Z, tau: f64) -> [f64; 16] {
    let (zp, zm) = (lp.rk4(z, tau), lp.rk4(z, -tau));
    let (vp, vm) = (values(&lp.signals(&zp), &zp), values(&lp.signals(&zm), &zm));
    let mut out = [0.0; 16];
    for i in 0..16 {
        let d = if NAMES[i] == "psi" {
            wrap_angle(vp[i] - vm[i])
        } else {
            vp[i] - vm[i]
        };
        out[i] = d / (2.0 * tau);
    }
    out
}

/// Every derivative of SPEC §5 against a central difference along a
/// simulated trajectory of the continuous closed loop (LS07 start, Table I
/// path, exact model), 20 s with h = 1e-3, sampled in the slow approach
/// (t < 8), during the fast transient where the target races ahead
/// (t ≈ 8.5–11: ẏ1 up to ~70 m/s, |ṙ| ~ 5 rad/s²) and near convergence.
///
/// Error analysis: with τ = 5e-5 s the central difference has truncation
/// error τ²f‴/6 + O(τ⁴) and rounding error ~ε·S/τ (S ≲ 100 m: s1, y1 come
/// from coordinates of that size, so ≲ 5e-10). The truncation term is estimated from
/// the difference at 2τ: D(2τ) − D(τ) = 3·τ²f‴/6 + O(τ⁴). Tolerance =
/// 2 × that estimate + 4ε(1 + |x| + |y|)/τ + 1e-9(1 + |f′|). The estimate
/// does not involve the analytic value, so a wrong term fails unless it is
/// below the finite-difference accuracy (|f‴| reaches ~500·(1+|f′|) in the
/// transient, so τ²f‴/6 ≲ 2e-7·(1+|f′|); ~1e-10 elsewhere). Independently
/// every error must be ≤ 1e-6 (1 + |f′|).
fn check_chain(label: &str, gains: Gains2) {
    let lp = DynamicLoop::new(gains);
    let h = 1e-3;
    let tau = 5e-5;
    let samples = [
        0.05, 0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 8.5, 9.0, 9.3, 9.6, 10.0, 11.0, 13.0, 16.0, 19.5,
    ];
    let mut z = lp.start();
    let mut k = 0usize;
    let mut worst = [(0.0f64, 0.0f64); 16]; // (err/(1+|a|), err/tol)
    for &ts in &samples {
        while (k as f64) * h < ts - 1e-9 {
            z = lp.rk4(&z, h);
            k += 1;
        }
        let s = lp.signals(&z);
        // With the exact model the commanded ṙ* is the plant's ṙ.
        let rdot_plant = lp.deriv(&z)[5];
        assert!(
            (s.rdot - rdot_plant).abs() <= 1e-12 * (1.0 + s.rdot.abs()),
            "{label} t = {ts}: rdot* {} vs plant {rdot_plant}",
            s.rdot
        );
        assert!(s.l1.psi.abs() < 3.0, "{label}: psi near ±pi at t = {ts}");
        let a = derivatives(&lp, &s, &z);
        let d1 = central(&lp, &z, tau);
        let d2 = central(&lp, &z, 2.0 * tau);
        let floor = 4.0 * EPS * (1.0 + z[0].abs() + z[1].abs()) / tau;
        for i in 0..16 {
            let err = (d1[i] - a[i]).abs();
            let tol = 2.0 * (d2[i] - d1[i]).abs() / 3.0 + floor + 1e-9 * (1.0 + a[i].abs());
            assert!(
                err <= tol && err <= 1e-6 * (1.0 + a[i].abs()),
                "{label} t = {ts}: d/dt {} analytic {} vs central difference {} (err {err:e}, tol {tol:e})",
                NAMES[i],
                a[i],
                d1[i]
            );
            worst[i].0 = worst[i].0.max(err / (1.0 + a[i].abs()));
            worst[i].1 = worst[i].1.max(err / tol);
        }
    }
    let report: Vec<String> = NAMES
        .iter()
        .zip(worst)
        .map(|(n, (r, q))| format!("{n} {r:.1e} ({q:.2})"))
        .collect();
    eprintln!(
        "{label}: worst |FD - analytic|/(1+|f'|) (err/tol): {}",
        report.join(", ")
    );
}

#[test]
fn backstepping_derivative_chain_matches_finite_differences_ls07_gains() {
    check_chain("LS07 gains", Gains2::LS07);
}

#[test]
fn backstepping_derivative_chain_matches_finite_differences_other_gains() {
    check_chain("other gains", OTHER_GAINS);
}

// ---------------------------------------------------------------------------
// Lyapunov, continuous law
// ---------------------------------------------------------------------------

/// Integrate the dynamic loop to `t_end` with steps h split at v = 0,
/// calling `obs(t, z)` after every (sub-)step.
fn integrate_dynamic(lp: &DynamicLoop, h: f64, t_end: f64, mut obs: impl FnMut(f64, &Z)) {
    let mut z = lp.start();
    let mut t = 0.0;
    obs(t, &z);
    let step = |z: &Z, h: f64| lp.rk4(z, h);
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        for (dt, zn) in step_split(&step, &z, h, 4) {
            t += dt;
            z = zn;
            obs(t, &z);
        }
    }
}

/// SPEC §5 with the LS07 gains (k1 = … = k5 = 1): V̇2 = −(ψ−δ)² − ε² − (u−u_d)²
/// = −2V2, so V2(t) = V2(0)e^{−2t} exactly on the continuous closed loop.
///
/// Tolerance from the integrator: the relative error of V2 is the RK4
/// global error. With the steps split at v = 0 it is ~1e-12 in the slow
/// approach and accumulates to ~1e-7 (h = 1e-3) during the fast transient at
/// t ≈ 8.8–9.4 s (r up to 2.8 rad/s, target at ṡ ≈ 35 m/s), then stays; the
/// h = 2e-3 run is ≈ 13× worse (fourth order: 16×). Asserted: ≤ 1e-6 for
/// t ≤ 15 s and a ratio ≥ 10 — the error is integration error, not a
/// defect of the law (a wrong term in ζ̇₀ gives O(1) relative errors).
/// Beyond t ≈ 15 s V2 < 1e-13·V2(0) and absolute rounding of ε (~1e-16,
/// i.e. relative ~1e-9 and growing as 1/√V2) takes over, so the check stops.
/// Without the split, the step straddling v = 0 at t ≈ 5.99 s alone
/// injects ~1e-8.
#[test]
fn v2_decays_exactly_as_exp_minus_2t_with_unit_gains() {
    let lp = DynamicLoop::new(Gains2::LS07);
    let v0 = lp.signals(&lp.start()).lyapunov;
    let t_end = 15.0;
    let worst_rel = |h: f64| {
        let mut worst: f64 = 0.0;
        let mut crossings = 0usize;
        let mut last_v = 0.0f64;
        integrate_dynamic(&lp, h, t_end, |t, z| {
            let v2 = lp.signals(z).lyapunov;
            let exact = v0 * (-2.0 * t).exp();
            worst = worst.max((v2 - exact).abs() / exact);
            if z[4] != 0.0 && last_v != 0.0 && z[4].signum() != last_v.signum() {
                crossings += 1;
            }
            if z[4] != 0.0 {
                last_v = z[4];
            }
        });
        (worst, crossings)
    };
    let (e1, c1) = worst_rel(1e-3);
    let (e2, _) = worst_rel(2e-3);
    eprintln!("V2 = V2(0) e^(-2t), t <= {t_end} s, V2(0) = {v0:.6}: worst relative error {e1:.2e} (h = 1e-3), {e2:.2e} (h = 2e-3), ratio {:.1}; v changed sign {c1} times", e2 / e1);
    assert!(
        c1 >= 1,
        "the trajectory crosses v = 0 (the split steps are exercised)"
    );
    assert!(e1 <= 1e-6, "relative error {e1:e}");
    assert!(
        e2 / e1 >= 10.0,
        "error should shrink like h^4 (16x): {e2:e} vs {e1:e}"
    );
}

/// SPEC §5 with general gains: V̇2 = −k1k5(ψ−δ)² − k3ε² − k4(u−u_d)² ≤ 0, and
/// since V̇2 ≤ −2·min(k1, k3, k4)·V2 =: −c·V2, V2 decays at least like e^{−ct}.
/// Checked at every RK4 step (h = 1e-3, split at v = 0) over 20 s:
/// V2(t+h) ≤ V2(t)·e^{−c·h} + 1e-12·V2(0) (round-off-size allowance; the
/// integration error is ~1e-13·V2 here). Also ≤ V2(0)e^{−ct}·(1 + 1e-9).
/// Measured: V2 falls by e^{-c h} or more at every step, no rise at all.
#[test]
fn v2_is_non_increasing_on_the_continuous_loop_with_general_gains() {
    let g = OTHER_GAINS;
    let lp = DynamicLoop::new(g);
    let c = 2.0 * g.k1.min(g.k3).min(g.k4);
    let v0 = lp.signals(&lp.start()).lyapunov;
    let mut prev = (0.0, v0);
    let mut prev_rate = lp.signals(&lp.start()).lyapunov_rate;
    let mut max_rise = f64::NEG_INFINITY;
    let mut worst_trapezoid: f64 = 0.0;
    let mut steps = 0usize;
    integrate_dynamic(&lp, 1e-3, 20.0, |t, z| {
        let s = lp.signals(z);
        let v = s.lyapunov;
        if t > 0.0 {
            let (t0, v_prev) = prev;
            // The reported rate is V̇2: its trapezoidal integral over the step
            // is the change of V2 up to h³|V2‴|/12 (measured worst
            // 1.2e-5·|ΔV2|, printed; asserted 1e-4·|ΔV2| + 1e-16·V2(0) for
            // rounding), so a rate that were merely ≤ 0 — as the formula
            // −k1k5(ψ−δ)² − k3ε² − k4(u−u_d)² is by construction — without
            // being V̇2 fails here.
            let trapezoid = 0.5 * (t - t0) * (prev_rate + s.lyapunov_rate);
            let dv = v - v_prev;
            assert!(
                (dv - trapezoid).abs() <= 1e-4 * dv.abs() + 1e-16 * v0,
                "t = {t}: ΔV2 {dv:e} vs trapezoid of the reported rate {trapezoid:e}"
            );
            worst_trapezoid = worst_trapezoid.max((dv - trapezoid).abs() / dv.abs());
            let bound = v_prev * (-c * (t - t0)).exp();
            assert!(
                v <= bound + 1e-12 * v0,
                "t = {t}: V2 {v:e} > {bound:e} (previous {v_prev:e})"
            );
            assert!(
                v <= v0 * (-c * t).exp() * (1.0 + 1e-9) + 1e-12 * v0,
                "t = {t}: V2 {v:e}"
            );
            max_rise = max_rise.max((v - v_prev) / v0);
            steps += 1;
        }
        prev = (t, v);
        prev_rate = s.lyapunov_rate;
    });
    eprintln!("general gains: c = {c}, V2(0) = {v0:.6}, {steps} steps, largest (V2(t+h) - V2(t))/V2(0) = {max_rise:.3e}, worst |ΔV2 - trapezoid of V̇2|/|ΔV2| = {worst_trapezoid:.1e}");
    assert!(max_rise < 0.0);
}

/// SPEC §4, kinematic controller: with u = u_d and r from the law, the
/// sideslip rate is cancelled and ψ̇ − δ̇ = −k1(ψ−δ): V1 = ½(ψ−δ)² =
/// V1(0)e^{−2k1 t} exactly. The continuous loop, built here: state
/// [x, y, ψ_B, v, μ] with u ≡ u_d, r = Kinematic::law(x, μ), v̇ = Infante::v_dot.
/// k1 = 0.6 so that the rate is not 2. RK4 with h = 1e-3 split at v = 0
/// over 12 s (V1 falls to e^{-14.4} ≈ 6e-7 of V1(0)). The error is the RK4
/// global error, picked up in the fast transient at t ≈ 8 s (r up to
/// 2.7 rad/s) and then nearly constant: worst 4.0e-10 (h = 1e-3) and 6.4e-9
/// (h = 2e-3), ratio 16 = 2⁴. Asserted: ≤ 1e-8 and ratio ≥ 10. Later, as
/// ψ − δ → 1e-5 rad, the absolute state error (~1e-15 rad) makes the
/// relative error of V1 grow like 1/√V1 (~1e-9 at 15 s), so the check stops.
#[test]
fn v1_decays_as_exp_minus_2k1t_on_the_continuous_kinematic_loop() {
    let gains = Gains2 {
        k1: 0.6,
        ..Gains2::LS07
    };
    let model = Infante::infante();
    let ctrl = Kinematic::new(model, Path2::from(Polynomial::table_i()), gains, 0.0).unwrap();
    type W = SVector<f64, 5>;
    let full = |w: &W| Vector6::new(w[0], w[1], w[2], gains.u_d, w[3], 0.0);
    let law = |w: &W| {
        ctrl.law(&full(w), w[4])
            .unwrap_or_else(|e| panic!("kinematic law failed at {w:?}: {e}"))
    };
    let deriv = |w: &W| {
        let (cmd, l) = law(w);
        let (u, v, r) = (cmd.u, w[3], cmd.r);
        let (sp, cp) = w[2].sin_cos();
        W::new(
            u * cp - v * sp,
            u * sp + v * cp,
            r,
            model.v_dot(u, v, r),
            l.sdot / ctrl.path().speed(w[4]),
        )
    };
    let step = |w: &W, h: f64| rk4(|_, ww| deriv(ww), 0.0, w, h);
    let v1 = |w: &W| {
        let l = law(w).1;
        0.5 * (l.psi - l.delta).powi(2)
    };
    let w0 = W::new(LS07_START[0], LS07_START[1], LS07_START[2], 0.0, 0.0);
    let v10 = v1(&w0);
    let t_end = 12.0;
    let worst_rel = |h: f64| {
        let mut w = w0;
        let mut t = 0.0;
        let mut worst: f64 = 0.0;
        for _ in 0..(t_end / h).round() as usize {
            for (dt, wn) in step_split(&step, &w, h, 3) {
                t += dt;
                w = wn;
                let exact = v10 * (-2.0 * gains.k1 * t).exp();
                worst = worst.max((v1(&w) - exact).abs() / exact);
                // The kinematic law's u is u_d.
                assert_eq!(law(&w).0.u, gains.u_d);
            }
        }
        worst
    };
    let (e1, e2) = (worst_rel(1e-3), worst_rel(2e-3));
    eprintln!("kinematic: V1(0) = {v10:.6}, V1 = V1(0) e^(-2 k1 t) (k1 = {}) over {t_end} s to relative {e1:.2e} (h = 1e-3), {e2:.2e} (h = 2e-3), ratio {:.1}", gains.k1, e2 / e1);
    assert!(e1 <= 1e-8, "{e1:e}");
    assert!(
        e2 / e1 >= 10.0,
        "error should shrink like h^4: {e2:e} vs {e1:e}"
    );
}

// ---------------------------------------------------------------------------
// Lyapunov under the zero-order hold
// ---------------------------------------------------------------------------

struct ZohStats {
    /// Largest relative one-step rise (V2_{k+1} − V2_k)/V2_k, and V2_k there.
    max_rel_rise: f64,
    v_at_max_rise: f64,
    t_at_max_rise: f64,
    /// Largest one-step defect |η_{k+1} − Φ(dt)η_k|, η = (√k5(ψ−δ), ε, u−u_d).
    max_defect: f64,
}

/// `sim::run` of the LS07 scenario (dynamic controller, dt, one RK4 step per
/// period), 30 s (the largest rise happens at t ≈ 9 s, during the target's race).
///
/// The unit-gain error dynamics of the continuous law are linear:
/// d/dt(ψ−δ) = ε − (ψ−δ), ε̇ = −ε − (ψ−δ), d/dt(u−u_d) = −(u−u_d), whose flow
/// over dt is Φ = e^{−dt}·[rotation by −dt] ⊕ e^{−dt}. The one-step defect
/// d_k = η_{k+1} − Φη_k is what the hold adds: the held command differs from
/// the continuous law by O(t − t_k), so d_k = O(dt²). Because |Φη| ≤ e^{−dt}|η|,
/// every rise obeys ΔV2 ≤ |η||d| + ½|d|² − (1 − e^{−2dt})V2 (checked here).
fn zoh_run(dt: f64) -> ZohStats {
    let plant = Infante::infante();
    let g = Gains2::LS07;
    let mut ctrl = Backstepping::new(plant, Path2::from(Polynomial::table_i()), g, 0.0).unwrap();
    let cfg = SimConfig::new(dt, 30.0, 1).unwrap();
    let (c, s) = ((-dt).exp() * dt.cos(), (-dt).exp() * dt.sin());
    let mut prev: Option<(f64, [f64; 3])> = None;
    let mut st = ZohStats {
        max_rel_rise: f64::NEG_INFINITY,
        v_at_max_rise: 0.0,
        t_at_max_rise: 0.0,
        max_defect: 0.0,
    };
    let out = run(&plant, &mut ctrl, &Vector6::from(LS07_START), &cfg, |smp| {
        let d = smp.diagnostics;
        let eta = [
            g.k5.sqrt() * (d.psi_e - d.delta),
            d.eps,
            smp.state[3] - g.u_d,
        ];
        let v = 0.5 * (eta[0] * eta[0] + eta[1] * eta[1] + eta[2] * eta[2]);
        assert!(
            (v - d.lyapunov).abs() <= 1e-14 * (1.0 + v),
            "V2 bookkeeping"
        );
        if let Some((v_prev, e)) = prev {
            let phi = [
                c * e[0] + s * e[1],
                -s * e[0] + c * e[1],
                (-dt).exp() * e[2],
            ];
            let defect =
                ((eta[0] - phi[0]).powi(2) + (eta[1] - phi[1]).powi(2) + (eta[2] - phi[2]).powi(2))
                    .sqrt();
            st.max_defect = st.max_defect.max(defect);
            let rise = v - v_prev;
            let bound = (2.0 * v_prev).sqrt() * defect + 0.5 * defect * defect
                - (1.0 - (-2.0 * dt).exp()) * v_prev;
            assert!(
                rise <= bound + 1e-13 * (v_prev + 1e-12),
                "t = {}: rise {rise:e} above the ZOH bound {bound:e}",
                smp.t
            );
            if rise / v_prev > st.max_rel_rise {
                st.max_rel_rise = rise / v_prev;
                st.v_at_max_rise = v_prev;
                st.t_at_max_rise = smp.t;
            }
        }
        prev = Some((v, eta));
    });
    assert!(out.failure.is_none(), "{:?}", out.failure);
    st
}

/// SPEC §5: under the zero-order hold V2 may rise briefly; the rebound comes
/// from the O(dt²) one-step defect of the hold.
///
/// What the theory promises, and what is asserted:
/// - the defect scales like dt²: max|d| at dt = 0.01 over max|d| at 0.005 ≈ 4
///   (measured 3.99; accept [3.5, 4.5] — the next term is O(dt³), ~1 % here);
/// - every rise is bounded by the defect (see `zoh_run`);
/// - V2 does rise at dt = 0.01 (SPEC: by tens of percent per step; measured
///   56 % at t ≈ 9.07 s).
///
/// The largest *relative* rise does not scale like dt² in this scenario:
/// measured 0.56 (dt = 0.01) vs 0.25 (0.005), ratio 2.2 (and 2.5, 2.2, 2.1
/// for 0.02 → 0.0025). It occurs where V2 has collapsed to the level the
/// hold itself sustains (the continuous V2 would be ~1e-9 at t ≈ 9 s; the
/// sampled loop's V2 there is ~6e-6 ∝ dt²). There ΔV2/V2 ≈ √(2V2)|d|/V2 ∝
/// dt²/dt = dt: the ratio is ≈ 2, and V2 at the peak scales by ≈ 4. These two
/// predictions are asserted ([1.6, 2.6] and [3, 5]).
#[test]
fn zoh_rebound_of_v2_scales_with_the_hold_defect() {
    let a = zoh_run(0.01);
    let b = zoh_run(0.005);
    let defect_ratio = a.max_defect / b.max_defect;
    let rise_ratio = a.max_rel_rise / b.max_rel_rise;
    let v_ratio = a.v_at_max_rise / b.v_at_max_rise;
    eprintln!(
        "ZOH: dt = 0.01: max rel. rise {:.4} at t = {:.2} (V2 = {:.3e}), max defect {:.4e}; dt = 0.005: {:.4} at t = {:.3} (V2 = {:.3e}), {:.4e}; \
         ratios: defect {defect_ratio:.3}, relative rise {rise_ratio:.3}, V2 at the rise {v_ratio:.3}",
        a.max_rel_rise, a.t_at_max_rise, a.v_at_max_rise, a.max_defect, b.max_rel_rise, b.t_at_max_rise, b.v_at_max_rise, b.max_defect
    );
    assert!(
        a.max_rel_rise > 0.1,
        "V2 rises under the hold at dt = 0.01 (SPEC §5)"
    );
    assert!(
        (3.5..=4.5).contains(&defect_ratio),
        "hold defect should be O(dt^2): ratio {defect_ratio}"
    );
    assert!(
        (1.6..=2.6).contains(&rise_ratio),
        "relative rise at the ZOH floor should be O(dt): ratio {rise_ratio}"
    );
    assert!(
        (3.0..=5.0).contains(&v_ratio),
        "V2 at the largest rise should scale like dt^2: ratio {v_ratio}"
    );
}
