//! Physics and property tests of auv-core against SPEC §0–5: RK4 order,
//! path geometry against finite differences, closed-loop convergence
//! numbers of the fixed-rate loop, invariants of the runs, what the 2-D
//! model conserves, and behaviour on bad input.
//!
//! (The derivative chain of SPEC §5 and the Lyapunov properties are in
//! `lyapunov.rs`.)
//!
//! Every tolerance below is derived in the comment next to it; the measured
//! values are printed (`cargo test --test physics -- --nocapture`).

use auv_core::control::{Backstepping, Controller, Diagnostics2, Gains2, Kinematic};
use auv_core::integrate::{rk4, rk4_substeps};
use auv_core::math::wrap_angle;
use auv_core::model::{Forces2, Infante, InfanteParams, KinematicCommand, KinematicInfante, Plant};
use auv_core::path::{Circle, Frame2, Line, Path, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use auv_core::RunError;
use nalgebra::{SVector, Vector1, Vector2, Vector6};
use std::f64::consts::PI;

const EPS: f64 = f64::EPSILON;

/// Table I coefficients as printed in SPEC §2 (not read from the library).
const TABLE_I_A: [f64; 5] = [0.0, 0.866, -0.02, 1e-5, 1.5e-6];
const TABLE_I_B: [f64; 5] = [0.0, 0.5, -5e-4, 1e-5, 1e-7];

/// `n` fixed RK4 steps of size `t_end / n` from t = 0.
fn integrate<const N: usize, F>(f: F, x0: &SVector<f64, N>, t_end: f64, n: usize) -> SVector<f64, N>
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let h = t_end / n as f64;
    let mut x = *x0;
    for i in 0..n {
        x = rk4(&f, i as f64 * h, &x, h);
    }
    x
}

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|e| format!("{e:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

// ---------------------------------------------------------------------------
// 1. RK4
// ---------------------------------------------------------------------------

/// Global errors at T for h = T/n_k (n doubling) and their successive ratios.
fn convergence<const N: usize, F>(
    f: F,
    x0: &SVector<f64, N>,
    t_end: f64,
    ns: &[usize],
    exact: &SVector<f64, N>,
) -> (Vec<f64>, Vec<f64>)
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| (integrate(&f, x0, t_end, n) - exact).norm())
        .collect();
    let ratios = errs.windows(2).map(|w| w[0] / w[1]).collect();
    (errs, ratios)
}

/// SPEC §0: the plant is integrated with classical RK4, global error O(h⁴):
/// halving h divides the error at a fixed T by 2⁴ = 16. The plant is the
/// open-loop Infante model with a constant non-zero input, from a state with
/// u, v, r ≠ 0.
///
/// The model has v|v| terms (d_v, d_r): f is C^∞ only where v ≠ 0, so the
/// start is chosen with v < 0, r > 0, u > 0 — then v̇ < 0 at v = 0⁻ and v never
/// changes sign (asserted along the reference solution). The second case
/// below shows what happens when it does.
#[test]
fn rk4_is_fourth_order_on_the_infante_plant() {
    let plant = Infante::infante();
    let input = Forces2 {
        f: 1500.0,
        gamma: 3000.0,
    };
    let f = |t: f64, x: &Vector6<f64>| plant.derivative(t, x, &input);
    let x0 = Vector6::new(1.0, -2.0, 0.2, 1.5, -0.3, 0.1);
    let t_end = 20.0;
    // h = 0.4, 0.2, 0.1, 0.05; reference with h = 0.05/64: its error is
    // 64⁴ ≈ 1.7e7 times smaller than the finest tested one.
    let ns = [50, 100, 200, 400];
    let n_ref = 400 * 64;
    let h_ref = t_end / n_ref as f64;
    let mut x = x0;
    for i in 0..n_ref {
        x = rk4(f, i as f64 * h_ref, &x, h_ref);
        assert!(
            x[4] < 0.0 && x[3] > 0.0 && x[5] > 0.0,
            "precondition: v keeps its sign (t = {})",
            i as f64 * h_ref
        );
    }
    let reference = x;
    let (errs, ratios) = convergence(f, &x0, t_end, &ns, &reference);
    eprintln!(
        "plant, smooth (v < 0 throughout): reference {:?}",
        reference.as_slice()
    );
    eprintln!(
        "  errors at T = {t_end}: {}, ratios {ratios:.3?}",
        sci(&errs)
    );
    // Round-off floor: ~ n·ε·|x| ≤ 400·2.2e-16·100 ≈ 1e-11; the smallest
    // tested error must be far above it for the ratio to mean anything.
    assert!(
        errs[3] > 1e3 * 400.0 * EPS * reference.norm(),
        "round-off would dominate: {errs:?}"
    );
    for r in &ratios {
        assert!(
            (14.0..=18.0).contains(r),
            "error ratios {ratios:?} (errors {errs:?}) are not 2^4"
        );
    }

    // Same plant from a state where v crosses zero (v0 = +0.3, r > 0 drives v
    // negative): f is only C¹ in v at v = 0 (v|v|), and the fourth order is
    // lost — measured ratios 4.4, 6.5, 11.4, 5.5 for h = 0.8 … 0.025 at T = 10
    // with (F, Γ) = (1500, 800). This is the model, not the integrator.
    let input2 = Forces2 {
        f: 1500.0,
        gamma: 800.0,
    };
    let f2 = |t: f64, x: &Vector6<f64>| plant.derivative(t, x, &input2);
    let y0 = Vector6::new(0.0, 0.0, 0.2, 1.5, 0.3, 0.1);
    let reference2 = integrate(f2, &y0, 10.0, 400 * 64);
    let (errs2, ratios2) = convergence(f2, &y0, 10.0, &[50, 100, 200, 400], &reference2);
    eprintln!(
        "plant, v crossing 0: errors {}, ratios {ratios2:.3?}",
        sci(&errs2)
    );
    assert!(
        ratios2.iter().any(|r| *r < 12.0),
        "expected order loss at the v|v| kink: {ratios2:?}"
    );
}

/// RK4 on y′ = y cos t, y(0) = 1, whose solution is exp(sin t): a
/// non-autonomous scalar ODE, checks that the stages use t + h/2, t + h.
#[test]
fn rk4_is_fourth_order_on_a_scalar_ode_with_known_solution() {
    let f = |t: f64, y: &Vector1<f64>| Vector1::new(y[0] * t.cos());
    let t_end: f64 = 10.0;
    let exact = Vector1::new(t_end.sin().exp());
    // h = 0.05, 0.025, 0.0125. Coarser steps are not yet asymptotic: the
    // O(h⁵) term of the global error makes the ratio 16(1 + O(h)); measured
    // 10.9 for 0.2 → 0.1 and 13.9 for 0.1 → 0.05. Finer ones approach the
    // rounding floor (≤ n·ε·|y| ≈ 3e-13 at n = 800, against an error of 5e-11).
    let ns = [200, 400, 800];
    let (errs, ratios) = convergence(f, &Vector1::new(1.0), t_end, &ns, &exact);
    eprintln!("y' = y cos t: errors {}, ratios {ratios:.3?}", sci(&errs));
    assert!(
        errs[2] > 100.0 * 800.0 * EPS * exact[0],
        "round-off would dominate: {errs:?}"
    );
    for r in &ratios {
        assert!(
            (14.0..=18.0).contains(r),
            "error ratios {ratios:?} (errors {errs:?}) are not 2^4"
        );
    }
    // A time-shifted stage (e.g. k2 at t instead of t + h/2) would make the
    // method first order on this non-autonomous ODE.
    assert!(errs[0] < 1e-7, "{errs:?}");
}

/// `rk4_substeps(f, t, x, h, n)` is n RK4 steps of h/n at t + i·h/n
/// (bit-for-bit), n = 0 is treated as 1, and `Plant::step` is exactly that
/// (after `hold`, which the kinematic model uses to set u and r).
#[test]
fn rk4_substeps_equals_repeated_rk4() {
    let plant = Infante::infante();
    // Time-dependent forcing so that the stage times matter.
    let f = |t: f64, x: &Vector6<f64>| {
        plant.derivative(
            t,
            x,
            &Forces2 {
                f: 1000.0 + 200.0 * t.sin(),
                gamma: 300.0 * t.cos(),
            },
        )
    };
    let x0 = Vector6::new(1.0, 2.0, 0.3, 1.2, 0.2, -0.1);
    let (t0, h) = (1.3, 0.3);
    for n in [1u32, 2, 3, 7, 16] {
        let hs = h / n as f64;
        let mut x = x0;
        for i in 0..n {
            x = rk4(f, t0 + i as f64 * hs, &x, hs);
        }
        assert_eq!(rk4_substeps(f, t0, &x0, h, n), x, "n = {n}");
    }
    assert_eq!(rk4_substeps(f, t0, &x0, h, 0), rk4(f, t0, &x0, h));

    let input = Forces2 {
        f: 800.0,
        gamma: -150.0,
    };
    for n in [1u32, 4] {
        let direct = rk4_substeps(|t, x| plant.derivative(t, x, &input), t0, &x0, h, n);
        assert_eq!(plant.step(t0, &x0, &input, h, n), direct);
    }
    let kin = KinematicInfante(plant);
    let cmd = KinematicCommand { u: 1.7, r: 0.05 };
    let mut held = x0;
    held[3] = cmd.u;
    held[5] = cmd.r;
    let direct = rk4_substeps(|t, x| kin.derivative(t, x, &cmd), t0, &held, h, 3);
    let stepped = kin.step(t0, &x0, &cmd, h, 3);
    assert_eq!(stepped, direct);
    assert_eq!(
        (stepped[3], stepped[5]),
        (cmd.u, cmd.r),
        "the kinematic plant holds u and r"
    );
}

// ---------------------------------------------------------------------------
// 2. Path geometry
// ---------------------------------------------------------------------------

fn cdiff(f: impl Fn(f64) -> Vector2<f64>, mu: f64, tau: f64) -> Vector2<f64> {
    (f(mu + tau) - f(mu - tau)) / (2.0 * tau)
}

/// Bound on |Σ cᵢ μⁱ|⁽ᵏ⁾ over |μ| ≤ m: Σ |cᵢ| i!/(i−k)! m^{i−k}. It bounds the
/// k-th derivative and, times a few ε, the rounding error of evaluating it.
fn abs_poly_bound(c: &[f64], k: usize, m: f64) -> f64 {
    c.iter()
        .enumerate()
        .filter(|(i, _)| *i >= k)
        .map(|(i, ci)| {
            let falling: f64 = ((i - k + 1)..=i).map(|j| j as f64).product();
            ci.abs() * falling * m.powi((i - k) as i32)
        })
        .sum()
}

/// Check P′, P″, P‴ against central differences of P, P′, P″. With step τ
/// the difference of f = P⁽ᵏ⁾ has truncation error ≤ τ²/6·max|P⁽ᵏ⁺³⁾| and
/// rounding error ≤ c·ε·A_k/τ, A_k a bound on the terms summed to get
/// P⁽ᵏ⁾ (c = 20 covers Horner's γ_2n for n ≤ 5 and the two evaluations);
/// `bounds(k, μ)` returns (max|P⁽ᵏ⁺³⁾| near μ, A_k) per coordinate.
fn check_derivatives<P: Path<2>>(
    name: &str,
    path: &P,
    mus: &[f64],
    tau: f64,
    bounds: impl Fn(usize, f64) -> [(f64, f64); 2],
) {
    let mut worst: f64 = 0.0; // largest error / tolerance
    for &mu in mus {
        let pt = path.point(mu);
        let analytic = [pt.d1, pt.d2, pt.d3];
        for k in 0..3 {
            let fd = cdiff(
                |m| {
                    let q = path.point(m);
                    [q.p, q.d1, q.d2][k]
                },
                mu,
                tau,
            );
            let b = bounds(k, mu);
            for c in 0..2 {
                let (m3, a) = b[c];
                let tol = 2.0 * (tau * tau / 6.0 * m3 + 20.0 * EPS * a / tau);
                let err = (fd[c] - analytic[k][c]).abs();
                worst = worst.max(err / tol);
                assert!(
                    err <= tol,
                    "{name}: d{}/dmu^{} coordinate {c} at mu = {mu}: analytic {} vs central difference {} (err {err:e} > tol {tol:e})",
                    k + 1,
                    k + 1,
                    analytic[k][c],
                    fd[c]
                );
            }
        }
    }
    eprintln!("{name}: derivatives vs central differences: worst err/tol = {worst:.3}");
}

fn mu_grid() -> Vec<f64> {
    // Negative and positive μ, not aligned with anything special.
    (0..=30).map(|i| -60.0 + 7.1 * i as f64).collect()
}

/// SPEC §2: every path carries analytic P′, P″, P‴.
#[test]
fn path_derivatives_match_central_differences() {
    let tau = 1e-3;
    let mus = mu_grid();

    // Line: P linear, so the differences are exact up to rounding.
    let start = [3.0, -2.0];
    let line = Line::new(start, 0.7).unwrap();
    check_derivatives("line", &line, &mus, tau, |k, mu| {
        let a = if k == 0 {
            start[0].abs().max(start[1].abs()) + mu.abs()
        } else {
            1.0
        };
        [(0.0, a), (0.0, a)]
    });

    // Circle: |P⁽ⁿ⁾| = R^{1−n} per coordinate; evaluating sin/cos at
    // w·μ costs ε·|wμ| relative.
    let (centre, radius) = ([5.0, -3.0], 20.0);
    for cw in [false, true] {
        let circle = Circle::new(centre, radius, cw).unwrap();
        check_derivatives(
            if cw { "circle cw" } else { "circle ccw" },
            &circle,
            &mus,
            tau,
            |k, mu| {
                let m3 = radius.powi(1 - (k as i32 + 3));
                let a = radius.powi(1 - k as i32) * (1.0 + (mu / radius).abs())
                    + if k == 0 { 5.0 } else { 0.0 };
                [(m3, a), (m3, a)]
            },
        );
    }

    // Table I polynomial, bounds from the SPEC's coefficients.
    let poly = Polynomial::table_i();
    check_derivatives("Table I polynomial", &poly, &mus, tau, |k, mu| {
        let m = mu.abs() + tau;
        [
            (
                abs_poly_bound(&TABLE_I_A, k + 3, m),
                abs_poly_bound(&TABLE_I_A, k, m),
            ),
            (
                abs_poly_bound(&TABLE_I_B, k + 3, m),
                abs_poly_bound(&TABLE_I_B, k, m),
            ),
        ]
    });
    // And the values themselves are the SPEC's polynomial.
    for &mu in &mus {
        let p = poly.point(mu).p;
        let x: f64 = TABLE_I_A
            .iter()
            .enumerate()
            .map(|(i, a)| a * mu.powi(i as i32))
            .sum();
        let y: f64 = TABLE_I_B
            .iter()
            .enumerate()
            .map(|(i, b)| b * mu.powi(i as i32))
            .sum();
        let scale =
            abs_poly_bound(&TABLE_I_A, 0, mu.abs()) + abs_poly_bound(&TABLE_I_B, 0, mu.abs());
        assert!(
            (p[0] - x).abs() + (p[1] - y).abs() <= 20.0 * EPS * scale,
            "mu = {mu}: {p:?} vs ({x}, {y})"
        );
    }
}

/// SPEC §2 on a circle of radius R: ψ_F = φ + σπ/2 (φ = σμ/R the polar angle,
/// σ = +1 CCW, −1 CW), c_c = σ/R (positive for a left turn), g_c = 0, |P′| = 1.
/// The only errors are rounding: sin/cos at wμ (ε·|wμ|), and the exactly-zero
/// terms of g_c, which round to ~ε/R² (tolerance 1e-15).
#[test]
fn frame_on_a_circle_is_the_analytic_one() {
    for cw in [false, true] {
        let sigma = if cw { -1.0 } else { 1.0 };
        for radius in [0.5, 20.0, 300.0] {
            let circle = Circle::new([5.0, -3.0], radius, cw).unwrap();
            for &mu in &mu_grid() {
                let fr = Frame2::from_point(&circle.point(mu)).unwrap();
                let phi = sigma * mu / radius;
                let expected_psi = wrap_angle(phi + sigma * PI / 2.0);
                let tol_angle = 10.0 * EPS * (1.0 + phi.abs());
                assert!(
                    wrap_angle(fr.psi_f - expected_psi).abs() <= tol_angle,
                    "cw {cw} R {radius} mu {mu}: psi_f {} vs {expected_psi}",
                    fr.psi_f
                );
                assert!(fr.psi_f > -PI && fr.psi_f <= PI);
                assert!(
                    (fr.cc - sigma / radius).abs() <= 10.0 * EPS * (1.0 + phi.abs()) / radius,
                    "cc {} vs {}",
                    fr.cc,
                    sigma / radius
                );
                assert!(fr.gc.abs() <= 1e-15, "gc {} on a circle", fr.gc);
                assert!((fr.speed - 1.0).abs() <= 4.0 * EPS * (1.0 + phi.abs()));
                assert!((fr.p - circle.point(mu).p).norm() == 0.0);
            }
        }
    }
    // A line: ψ_F = heading, c_c = g_c = 0 exactly.
    for heading in [-3.0_f64, -0.4, 0.0, 1.2, 3.1] {
        let fr = Frame2::from_point(&Line::new([1.0, 2.0], heading).unwrap().point(-7.5)).unwrap();
        assert!(wrap_angle(fr.psi_f - heading).abs() <= 4.0 * EPS);
        assert_eq!((fr.cc, fr.gc), (0.0, 0.0));
    }
}

/// SPEC §2 on the Table I polynomial, against the definitions: c_c is the
/// arc-length rate of the tangent angle, c_c = dψ_F/dμ / |P′|, and
/// g_c = dc_c/dμ / |P′|. Both are checked by central differences in μ with
/// τ = 1e-2. Truncation error τ²/6·f‴ is estimated from the same differences
/// at 2τ (D(2τ) − D(τ) = 3·τ²f‴/6 + O(τ⁴)); tolerance = 2× that estimate plus
/// rounding 20ε·|f|/τ, f = ψ_F (≤ π) or c_c. The check can fail: an error
/// in the analytic value does not change the estimate. ψ_F is differenced
/// through wrap(·), so a crossing of ±π costs nothing.
#[test]
fn polynomial_curvature_and_its_rate_match_the_definitions() {
    let poly = Polynomial::table_i();
    let frame = |mu: f64| Frame2::from_point(&poly.point(mu)).unwrap();
    let tau = 1e-2;
    let (mut worst_cc, mut worst_gc): (f64, f64) = (0.0, 0.0);
    let (mut max_cc, mut max_gc): (f64, f64) = (0.0, 0.0);
    let mut mus = mu_grid();
    mus.extend([-0.3, 0.0, 0.25, 1.0]);
    for &mu in &mus {
        let fr = frame(mu);
        let d_psi =
            |t: f64| wrap_angle(frame(mu + t).psi_f - frame(mu - t).psi_f) / (2.0 * t) / fr.speed;
        let d_cc = |t: f64| (frame(mu + t).cc - frame(mu - t).cc) / (2.0 * t) / fr.speed;
        let (a, b) = (d_psi(tau), d_psi(2.0 * tau));
        let tol = 2.0 * (b - a).abs() / 3.0 + 20.0 * EPS * PI / tau / fr.speed;
        assert!(
            (fr.cc - a).abs() <= tol,
            "mu {mu}: cc {} vs dpsi_f/ds {a} (tol {tol:e})",
            fr.cc
        );
        worst_cc = worst_cc.max((fr.cc - a).abs());
        let (a, b) = (d_cc(tau), d_cc(2.0 * tau));
        let tol = 2.0 * (b - a).abs() / 3.0 + 20.0 * EPS * fr.cc.abs().max(1e-3) / tau / fr.speed;
        assert!(
            (fr.gc - a).abs() <= tol,
            "mu {mu}: gc {} vs dcc/ds {a} (tol {tol:e})",
            fr.gc
        );
        worst_gc = worst_gc.max((fr.gc - a).abs());
        max_cc = max_cc.max(fr.cc.abs());
        max_gc = max_gc.max(fr.gc.abs());
        // |P′| is the speed.
        assert!((fr.speed - poly.point(mu).d1.norm()).abs() <= 4.0 * EPS * fr.speed);
        assert!((fr.speed - poly.speed(mu)).abs() <= 4.0 * EPS * fr.speed);
    }
    // The curvature is not trivially zero on this grid, so the checks bite.
    assert!(
        max_cc > 1e-2 && max_gc > 1e-4,
        "max |cc| {max_cc}, max |gc| {max_gc}"
    );
    eprintln!("Table I: max |cc| = {max_cc:.3e}, max |gc| = {max_gc:.3e}; worst |cc - FD| = {worst_cc:.2e}, |gc - FD| = {worst_gc:.2e}");
}

// ---------------------------------------------------------------------------
// 5./6. Closed-loop runs of the fixed-rate loop
// ---------------------------------------------------------------------------

/// One recorded tick of a run.
#[derive(Clone, Copy, Debug)]
struct Rec {
    t: f64,
    x: Vector6<f64>,
    d: Diagnostics2,
}

struct Run {
    recs: Vec<Rec>,
    outcome: auv_core::sim::Outcome,
}

impl Run {
    /// Last time at which `pred` failed (None if it held throughout).
    fn last_violation(&self, pred: impl Fn(&Rec) -> bool) -> Option<f64> {
        self.recs.iter().rev().find(|r| !pred(r)).map(|r| r.t)
    }
    fn max_after(&self, t0: f64, f: impl Fn(&Rec) -> f64) -> f64 {
        self.recs
            .iter()
            .filter(|r| r.t >= t0 - 1e-9)
            .map(f)
            .fold(0.0, f64::max)
    }
    fn min_of(&self, f: impl Fn(&Rec) -> f64) -> f64 {
        self.recs.iter().map(f).fold(f64::INFINITY, f64::min)
    }
    fn at(&self, t: f64) -> &Rec {
        self.recs
            .iter()
            .find(|r| (r.t - t).abs() < 1e-9)
            .expect("sample time")
    }
}

fn simulate<P, C>(plant: &P, ctrl: &mut C, x0: [f64; 6], dt: f64, duration: f64) -> Run
where
    P: Plant<6>,
    C: Controller<6, Command = P::Input, Diagnostics = Diagnostics2>,
{
    let cfg = SimConfig::new(dt, duration, 1).unwrap();
    let mut recs = Vec::with_capacity(cfg.samples());
    let outcome = run(plant, ctrl, &Vector6::from(x0), &cfg, |s| {
        recs.push(Rec {
            t: s.t,
            x: *s.state,
            d: *s.diagnostics,
        })
    });
    assert_eq!(outcome.samples, recs.len());
    Run { recs, outcome }
}

const LS07_START: [f64; 6] = [-20.0, 30.0, 0.0, 0.5, 0.0, 0.0];
const CENTRE_START: [f64; 6] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0];

fn table_i() -> Path2 {
    Polynomial::table_i().into()
}
fn circle20() -> Path2 {
    Circle::new([0.0, 0.0], 20.0, false).unwrap().into()
}

/// Invariants every run of a 2-D controller must keep (SPEC §0, §1, §3):
/// a complete run, finite states, v_t > 0, denominator 1 − q3 cos²β ≥ 1 − q3 > 0
/// (cos²β ≤ 1 — the structural reason it cannot vanish when q3 < 1),
/// ψ ∈ (−π, π]. Returns (min v_t, min denominator, wraps).
fn check_invariants(name: &str, run: &Run, model: &Infante) -> (f64, f64, u32) {
    assert!(
        run.outcome.failure.is_none(),
        "{name}: {:?}",
        run.outcome.failure
    );
    for r in &run.recs {
        assert!(
            r.x.iter().all(|v| v.is_finite()),
            "{name}: non-finite state at t = {}",
            r.t
        );
        assert!(
            r.d.psi_e > -PI && r.d.psi_e <= PI,
            "{name}: psi = {} at t = {}",
            r.d.psi_e,
            r.t
        );
        assert!(r.d.s1.is_finite() && r.d.y1.is_finite() && r.d.lyapunov.is_finite());
    }
    let min_vt = run.min_of(|r| r.d.vt);
    let min_den = run.min_of(|r| r.d.denominator);
    assert!(min_vt > 0.0, "{name}: v_t reached {min_vt}");
    assert!(
        min_den >= 1.0 - model.q3() - 1e-12,
        "{name}: denominator {min_den} < 1 - q3"
    );
    let wraps = run.recs.last().unwrap().d.psi_wraps;
    (min_vt, min_den, wraps)
}

/// The issue's acceptance numbers for the dynamic controller, LS07 scenario
/// (Table I path, u_d = 1, start (−20, 30, 0) with u = 0.5, exact model,
/// LS07 gains, dt = 0.01 s, one RK4 step per period):
/// |y1|, |s1| < 0.1 m for t ≥ 30 s; after 100 s |y1| < 1e-4 m, |u − u_d| < 1e-4 m/s.
/// Measured: the 0.1 m band is entered for good at t ≈ 29.6 s (|y1|; |s1| at
/// 25.7 s) — a 0.4 s margin on the 30 s requirement, which is why the
/// requirement is asserted as stated and the settling time printed.
#[test]
fn ls07_dynamic_controller_meets_the_acceptance_numbers() {
    let plant = Infante::infante();
    let mut ctrl = Backstepping::new(plant, table_i(), Gains2::LS07, 0.0).unwrap();
    let run = simulate(&plant, &mut ctrl, LS07_START, 0.01, 120.0);
    let (min_vt, min_den, wraps) = check_invariants("LS07 dynamic", &run, &plant);
    let settle_y1 = run.last_violation(|r| r.d.y1.abs() < 0.1).unwrap_or(0.0);
    let settle_s1 = run.last_violation(|r| r.d.s1.abs() < 0.1).unwrap_or(0.0);
    let settle_1mm = run
        .last_violation(|r| r.d.y1.abs() < 1e-3 && r.d.s1.abs() < 1e-3)
        .unwrap_or(0.0);
    let y1_100 = run.max_after(100.0, |r| r.d.y1.abs());
    let s1_100 = run.max_after(100.0, |r| r.d.s1.abs());
    let ue_100 = run.max_after(100.0, |r| (r.x[3] - 1.0).abs());
    eprintln!(
        "LS07 dynamic: last |y1| >= 0.1 at {settle_y1:.2} s, last |s1| >= 0.1 at {settle_s1:.2} s, last max(|y1|,|s1|) >= 1 mm at {settle_1mm:.2} s; \
         t >= 100 s: max |y1| = {y1_100:.3e}, |s1| = {s1_100:.3e}, |u - u_d| = {ue_100:.3e}; min v_t = {min_vt}, min denominator = {min_den:.6}, psi wraps = {wraps}"
    );
    assert!(run.max_after(30.0, |r| r.d.y1.abs().max(r.d.s1.abs())) < 0.1);
    assert!(y1_100 < 1e-4 && ue_100 < 1e-4);
    // The run starts inside the bend (c_c·y1 > 1, SPEC §3): the target races
    // ahead. v_t never drops below its initial 0.5 m/s.
    assert!(min_vt >= 0.5 - 1e-12);
}

/// The same scenario for the kinematic controller (LS07 Prop. 1) on the
/// kinematically driven plant (u, r set each period, v from the sway
/// dynamics). u = u_d after the first period by construction. Measured:
/// settles into the 0.1 m band at ≈ 29.1 s; after 100 s |y1| ~ 1e-7 m.
/// The same acceptance numbers hold and are asserted.
#[test]
fn ls07_kinematic_controller_meets_the_acceptance_numbers() {
    let model = Infante::infante();
    let mut ctrl = Kinematic::new(model, table_i(), Gains2::LS07, 0.0).unwrap();
    let run = simulate(&KinematicInfante(model), &mut ctrl, LS07_START, 0.01, 120.0);
    let (min_vt, min_den, wraps) = check_invariants("LS07 kinematic", &run, &model);
    let settle = run
        .last_violation(|r| r.d.y1.abs() < 0.1 && r.d.s1.abs() < 0.1)
        .unwrap_or(0.0);
    let y1_100 = run.max_after(100.0, |r| r.d.y1.abs());
    let s1_100 = run.max_after(100.0, |r| r.d.s1.abs());
    let ue = run.max_after(0.01, |r| (r.x[3] - 1.0).abs());
    eprintln!(
        "LS07 kinematic: last max(|y1|,|s1|) >= 0.1 at {settle:.2} s; t >= 100 s: max |y1| = {y1_100:.3e}, |s1| = {s1_100:.3e}; \
         max |u - u_d| after the first period = {ue:e}; min v_t = {min_vt}, min denominator = {min_den:.6}, wraps = {wraps}"
    );
    assert!(run.max_after(30.0, |r| r.d.y1.abs().max(r.d.s1.abs())) < 0.1);
    assert!(y1_100 < 1e-4);
    assert_eq!(ue, 0.0, "the kinematic plant holds u = u_d exactly");
    // Kinematic Lyapunov value V1 = ½(ψ−δ)² reported in the diagnostics.
    for r in &run.recs {
        let e = r.d.psi_e - r.d.delta;
        assert!((r.d.lyapunov - 0.5 * e * e).abs() <= 4.0 * EPS * (1.0 + r.d.lyapunov));
        assert_eq!(r.d.eps, 0.0);
    }
}

/// Circle, centre (0, 0), R = 20 m, start at the centre heading along x with
/// u = 1 (target at (20, 0) with tangent +y: s1 = 0, y1 = +20 m, so
/// c_c·y1 = 1 exactly — the edge of the region c_c·y1 > 1 that SPEC §3 flags
/// as locally unstable for the target): no failure, no NaN, |y1| < 1e-3 m
/// for t ≥ 60 s. Measured: |y1| < 1e-8 after 60 s for both controllers
/// (settling into 0.1 m at ≈ 24.7 s), so 1e-3 has a wide margin.
#[test]
fn circle_from_the_centre_converges_for_both_controllers() {
    let model = Infante::infante();
    let mut dynamic = Backstepping::new(model, circle20(), Gains2::LS07, 0.0).unwrap();
    let run_d = simulate(&model, &mut dynamic, CENTRE_START, 0.01, 100.0);
    let mut kinematic = Kinematic::new(model, circle20(), Gains2::LS07, 0.0).unwrap();
    let run_k = simulate(
        &KinematicInfante(model),
        &mut kinematic,
        CENTRE_START,
        0.01,
        100.0,
    );
    for (name, run) in [("circle dynamic", &run_d), ("circle kinematic", &run_k)] {
        let (min_vt, min_den, wraps) = check_invariants(name, run, &model);
        let settle = run
            .last_violation(|r| r.d.y1.abs() < 0.1 && r.d.s1.abs() < 0.1)
            .unwrap_or(0.0);
        let y1_60 = run.max_after(60.0, |r| r.d.y1.abs());
        let s1_60 = run.max_after(60.0, |r| r.d.s1.abs());
        eprintln!(
            "{name}: last max(|y1|,|s1|) >= 0.1 at {settle:.2} s; t >= 60 s: max |y1| = {y1_60:.3e}, |s1| = {s1_60:.3e}; \
             min v_t = {min_vt}, min denominator = {min_den:.6}, wraps = {wraps}"
        );
        assert!(y1_60 < 1e-3, "{name}: |y1| = {y1_60} after 60 s");
        let d0 = run.recs[0].d;
        assert!(
            d0.s1.abs() < 1e-12 && (d0.y1 - 20.0).abs() < 1e-12,
            "start: s1 {}, y1 {}",
            d0.s1,
            d0.y1
        );
    }
}

/// LJ08's second start (60, −40, ψ_B = π, u = 1) with u_d = 2: the vehicle
/// heads against the path, so ψ starts near ±π. ψ must stay in (−π, π] and the
/// run must complete; the wrap counter reports crossings of ±π (SPEC §3: ζ and
/// ε jump by 2πk1 there). Reported, not assumed: the number of wraps.
#[test]
fn heading_against_the_path_keeps_psi_wrapped() {
    let model = Infante::infante();
    let gains = Gains2 {
        u_d: 2.0,
        ..Gains2::LS07
    };
    let mut ctrl = Backstepping::new(model, table_i(), gains, 0.0).unwrap();
    let run = simulate(
        &model,
        &mut ctrl,
        [60.0, -40.0, PI, 1.0, 0.0, 0.0],
        0.01,
        100.0,
    );
    let (min_vt, min_den, wraps) = check_invariants("LJ08 start, dynamic", &run, &model);
    let psi0 = run.recs[0].d.psi_e;
    let max_psi = run.max_after(0.0, |r| r.d.psi_e.abs());
    let y1_end = run.recs.last().unwrap().d.y1;
    eprintln!("LJ08 start (u_d = 2): psi(0) = {psi0:.4}, max |psi| = {max_psi:.4}, wraps = {wraps}, min v_t = {min_vt:.4}, min denominator = {min_den:.6}, y1(100 s) = {y1_end:.3e}");
    assert!(psi0.abs() > 2.0, "the start heads against the path");
    // A wrap, if any, must correspond to a jump of ψ by ~2π between ticks,
    // and the counter must agree with the jumps seen in the record.
    let jumps = run
        .recs
        .windows(2)
        .filter(|w| (w[1].d.psi_e - w[0].d.psi_e).abs() > PI)
        .count() as u32;
    assert_eq!(jumps, wraps);
    assert!(y1_end.abs() < 1e-3);

    // A start on the path at P(0), heading against it with ψ = π − 0.05 and
    // turning at r = 3 rad/s: the dynamic controller cannot stop the turn at
    // once (the yaw rate is a state), so ψ is carried across +π and jumps to
    // −π (measured: one wrap, at t = 0.05 s). At the jump ζ = … − k1(ψ−δ) + …
    // gains 2πk1 and ε = r − ζ loses it (SPEC §3): over the tick,
    // Δε = k1·Δψ + dt·ε̇ + O(dt²), with the continuous-law rate
    // ε̇ = −k3ε − k5(ψ−δ) (≈ −7 rad/s² here, so dt·ε̇ ≈ −0.07). The O(dt²)
    // rest (curvature of ε and the zero-order hold) is ~1e-2 in this fast
    // transient (printed); tolerance 0.05, half the size of the dt·ε̇ term,
    // so omitting that term or the jump would fail. The run still converges.
    let psi_f0 = Frame2::from_point(&Polynomial::table_i().point(0.0))
        .unwrap()
        .psi_f;
    let x0 = [0.0, 0.0, psi_f0 + PI - 0.05, 1.0, 0.0, 3.0];
    let mut c = Backstepping::new(model, table_i(), Gains2::LS07, 0.0).unwrap();
    let run = simulate(&model, &mut c, x0, 0.01, 100.0);
    let (_, _, wraps) = check_invariants("turning across pi", &run, &model);
    let jumps: Vec<_> = run
        .recs
        .windows(2)
        .filter(|w| (w[1].d.psi_e - w[0].d.psi_e).abs() > PI)
        .collect();
    assert_eq!(jumps.len() as u32, wraps);
    assert!(wraps >= 1, "the start was built to carry psi across pi");
    for w in &jumps {
        let dpsi = w[1].d.psi_e - w[0].d.psi_e;
        let deps = w[1].d.eps - w[0].d.eps;
        let g = Gains2::LS07;
        let eps_rate = -g.k3 * w[0].d.eps - g.k5 * (w[0].d.psi_e - w[0].d.delta);
        let residual = deps - g.k1 * dpsi - 0.01 * eps_rate;
        eprintln!("wrap at t = {:.2}: psi {:.4} -> {:.4}, eps {:.4} -> {:.4}, eps jump - k1*dpsi - dt*eps_rate = {residual:.4}", w[1].t, w[0].d.psi_e, w[1].d.psi_e, w[0].d.eps, w[1].d.eps);
        assert!(
            (dpsi.abs() - 2.0 * PI).abs() < 0.2,
            "a wrap is a jump of ~2pi: {dpsi}"
        );
        assert!(
            residual.abs() < 0.05,
            "eps must jump by k1*dpsi at a wrap: residual {residual}"
        );
    }
    let y1_end = run.recs.last().unwrap().d.y1;
    eprintln!("turning across pi: wraps = {wraps}, y1(100 s) = {y1_end:.3e}");
    assert!(y1_end.abs() < 1e-3);
}

// ---------------------------------------------------------------------------
// The steady along-track bias
// ---------------------------------------------------------------------------

/// The backstepping law with the virtual target moved by forward Euler,
/// μ_{k+1} = μ_k + dt·ṡ/|P′(μ_k)| — the update SPEC §3 warns against —
/// built from the library's `law` so that only the μ update differs.
struct EulerTarget(Backstepping<Path2>);

impl Controller<6> for EulerTarget {
    type Command = Forces2;
    type Diagnostics = Diagnostics2;
    fn step(&mut self, x: &Vector6<f64>, dt: f64) -> Result<(Forces2, Diagnostics2), RunError> {
        let mu = self.0.mu();
        let (f, s) = self.0.law(x, mu)?;
        self.0.set_mu(mu + dt * s.l1.sdot / self.0.path().speed(mu));
        Ok((
            f,
            Diagnostics2 {
                mu,
                s1: s.l1.s1,
                y1: s.l1.y1,
                vt: s.l1.vt,
                denominator: s.l1.denominator,
                ..Default::default()
            },
        ))
    }
    fn reset(&mut self) {}
}

/// SPEC §3: moving the target by exactly ṡ·dt of arc length removes the O(dt)
/// s1 bias of a forward-Euler μ update.
///
/// What is left is the zero-order hold of ṡ itself: over a period
/// ṡ1 = −k2 s1_k + [v_t cos ψ(t) − v_t cos ψ(t_k)] + c_c y1 ṡ + …, so in
/// quasi-steady state s1 ≈ (g·dt/2 + c_c y1 ṡ)/k2 with g = d(v_t cos ψ)/dt,
/// which is not zero on the Table I path (the sway velocity follows the
/// slowly varying curvature). That residual is O(dt) with a small constant.
///
/// Measured at t = 100 s, dt = 0.01: s1 = −1.51e−8 m (the reference CSV of
/// the independent implementation has −1.5125e−8 at the same time);
/// forward Euler: −4.7e−5 m (≈ 3000× larger); s1 < 1e−9 only from t ≈ 170 s,
/// ≈ 5e−11 at 300 s. So "|s1| < 1e−9 after 100 s" does not hold for this
/// scenario; what holds, and is asserted, is the prediction above, the
/// ratio to forward Euler, the O(dt) scaling, and |s1| < 1e−10 at 300 s.
#[test]
fn along_track_bias_is_the_zoh_lag_not_a_target_update_error() {
    let model = Infante::infante();
    let s1_at = |dt: f64, t: f64| {
        let mut ctrl = Backstepping::new(model, table_i(), Gains2::LS07, 0.0).unwrap();
        simulate(&model, &mut ctrl, LS07_START, dt, t).at(t).d.s1
    };
    let dt = 0.01;
    let mut ctrl = Backstepping::new(model, table_i(), Gains2::LS07, 0.0).unwrap();
    let run = simulate(&model, &mut ctrl, LS07_START, dt, 300.0);
    let path = table_i();
    // The ZOH prediction at a few late times, with g from the recorded samples.
    for t in [100.0, 150.0, 200.0, 290.0] {
        let k = (t / dt).round() as usize;
        let (rm, r0, rp) = (&run.recs[k - 1], &run.recs[k], &run.recs[k + 1]);
        let vc = |r: &Rec| r.d.vt * r.d.psi_e.cos();
        let g = (vc(rp) - vc(rm)) / (2.0 * dt);
        let cc = Frame2::from_point(&path.point(r0.d.mu)).unwrap().cc;
        let predicted = (g * dt / 2.0 + cc * r0.d.y1 * r0.d.sdot) / Gains2::LS07.k2;
        eprintln!(
            "t = {t}: s1 = {:.4e}, ZOH prediction (g dt/2 + cc y1 sdot)/k2 = {predicted:.4e}",
            r0.d.s1
        );
        // Leading-order prediction: neglected terms are O(dt²)·(derivatives)
        // and the slow drift of s1 itself (ṡ1·(time constant)); measured
        // agreement is within ~7 %; accept 20 %.
        assert!(
            (r0.d.s1 - predicted).abs() <= 0.2 * predicted.abs(),
            "t = {t}: s1 {} vs {predicted}",
            r0.d.s1
        );
    }
    let s1_100 = run.at(100.0).d.s1;
    let s1_300 = run.at(300.0).d.s1;
    // Same scenario, forward-Euler target.
    let mut euler = EulerTarget(Backstepping::new(model, table_i(), Gains2::LS07, 0.0).unwrap());
    let euler_run = simulate(&model, &mut euler, LS07_START, dt, 100.0);
    let s1_euler = euler_run.at(100.0).d.s1;
    // O(dt) scaling of the remaining lag.
    let s1_half = s1_at(dt / 2.0, 100.0);
    eprintln!(
        "s1 bias: t = 100 s: {s1_100:.4e} m (dt = 0.01), {s1_half:.4e} m (dt = 0.005), forward-Euler target {s1_euler:.4e} m (ratio {:.0}); t = 300 s: {s1_300:.3e} m",
        s1_euler / s1_100
    );
    // Regression against the independent reference trajectory (CSV row t = 100).
    assert!(
        (s1_100 - (-1.512543959e-08)).abs() < 1e-3 * 1.5125e-8,
        "s1(100) = {s1_100}"
    );
    assert!(s1_100.abs() < 1e-7, "{s1_100}");
    assert!(
        s1_euler.abs() > 1e3 * s1_100.abs(),
        "forward Euler {s1_euler} vs exact arc length {s1_100}"
    );
    assert!(
        s1_euler.abs() > 1e-5,
        "the forward-Euler bias SPEC §3 describes (≈1e-5 m): {s1_euler}"
    );
    let ratio = s1_100 / s1_half;
    assert!(
        (1.8..=2.2).contains(&ratio),
        "s1 bias should be O(dt): ratio {ratio}"
    );
    assert!(s1_300.abs() < 1e-10, "{s1_300}");
}

// ---------------------------------------------------------------------------
// 6. What the 2-D model conserves
// ---------------------------------------------------------------------------

/// Infante with every damping term zero and the given Y_r.
fn undamped(y_r: f64) -> Infante {
    Infante::new(InfanteParams {
        X_uu: 0.0,
        X_vv: 0.0,
        Y_v: 0.0,
        Y_vv: 0.0,
        N_v: 0.0,
        N_vv: 0.0,
        N_r: 0.0,
        Y_r: y_r,
        ..InfanteParams::INFANTE
    })
    .unwrap()
}

fn kinetic_energy(m: &Infante, x: &Vector6<f64>) -> f64 {
    0.5 * (m.m_u * x[3] * x[3] + m.m_v * x[4] * x[4] + m.m_r * x[5] * x[5])
}

/// SPEC §1 with F = Γ = 0 and no damping: m_u u̇ = 0, m_v v̇ = −m_ur u r,
/// m_r ṙ = 0. So u and r are conserved (and with them ½m_u u² + ½m_r r²), v
/// grows linearly, v(t) = v0 − (m_ur/m_v) u r t, and the kinetic energy
/// T = ½(m_u u² + m_v v² + m_r r²) is NOT conserved:
/// dT/dt = −m_ur u v r. The 2-D model drops the surge Coriolis term
/// (m_v v r in m_u u̇) and the Munk moment ((m_u − m_v) u v in m_r ṙ); the
/// test adds them back in a test-side plant and shows T is then conserved —
/// so the drift is the model's, not the integrator's. Choosing Y_r so that
/// m_ur = m_u (the rigid-body value) does not help; m_ur = 0 (Y_r = m)
/// decouples sway and conserves T trivially.
#[test]
fn undamped_model_conserves_u_and_r_but_not_kinetic_energy() {
    let x0 = Vector6::new(0.0, 0.0, 0.3, 1.5, 0.2, 0.1);
    let zero = Forces2::default();
    let (t_end, n) = (20.0, 2000);
    for (label, y_r) in [
        ("Infante Y_r", InfanteParams::INFANTE.Y_r),
        ("m_ur = m_u", InfanteParams::INFANTE.X_udot),
    ] {
        let m = undamped(y_r);
        if label == "m_ur = m_u" {
            assert!((m.m_ur - m.m_u).abs() < 1e-9);
        }
        let x = integrate(|t, x| m.derivative(t, x, &zero), &x0, t_end, n);
        let (u, r) = (x0[3], x0[5]);
        assert_eq!(
            (x[3], x[5]),
            (u, r),
            "{label}: u and r are conserved exactly (their derivatives are exactly 0)"
        );
        let q3 = m.q3();
        let v_exact = x0[4] - q3 * u * r * t_end;
        // v̇ is constant, which RK4 integrates exactly: only rounding (n·ε·|v|).
        assert!(
            (x[4] - v_exact).abs() <= 10.0 * n as f64 * EPS * (1.0 + v_exact.abs()),
            "{label}: v {} vs {v_exact}",
            x[4]
        );
        assert!(
            (x[2] - (x0[2] + r * t_end)).abs() <= 10.0 * n as f64 * EPS,
            "{label}: psi"
        );
        let (t0, t1) = (kinetic_energy(&m, &x0), kinetic_energy(&m, &x));
        let t_exact = 0.5 * (m.m_u * u * u + m.m_v * v_exact * v_exact + m.m_r * r * r);
        assert!(
            (t1 - t_exact).abs() <= 1e-10 * t_exact,
            "{label}: T {t1} vs {t_exact}"
        );
        eprintln!(
            "{label}: T(0) = {t0:.3} J, T({t_end}) = {t1:.3} J ({:+.1} %); v: {} -> {:.4}",
            100.0 * (t1 - t0) / t0,
            x0[4],
            x[4]
        );
        assert!(
            (t1 - t0).abs() > 0.1 * t0,
            "{label}: the 2-D model does not conserve T"
        );

        // With the dropped rigid-body terms restored (and m_ur replaced by
        // m_u, its rigid-body value), T is conserved to the RK4 accuracy:
        // dT/dt = m_u u (m_v v r/m_u) + m_v v (−m_u u r/m_v) + m_r r ((m_u − m_v) u v/m_r) = 0.
        let full = |_t: f64, s: &Vector6<f64>| {
            let (u, v, r) = (s[3], s[4], s[5]);
            let (sp, cp) = s[2].sin_cos();
            Vector6::new(
                u * cp - v * sp,
                u * sp + v * cp,
                r,
                m.m_v * v * r / m.m_u,
                -m.m_u * u * r / m.m_v,
                (m.m_u - m.m_v) * u * v / m.m_r,
            )
        };
        let xf = integrate(full, &x0, t_end, n);
        let drift = (kinetic_energy(&m, &xf) - t0).abs() / t0;
        eprintln!(
            "  with surge Coriolis and Munk terms: relative T drift {drift:.2e} (h = {})",
            t_end / n as f64
        );
        // RK4 is not symplectic, but its global error here is O(h⁴) ~ 1e-8
        // at h = 0.01 (measured drift: 1.7e-14).
        assert!(drift < 1e-8);
    }
    // m_ur = 0: v̇ = 0, everything constant, T conserved exactly.
    let m = undamped(InfanteParams::INFANTE.m);
    assert_eq!(m.q3(), 0.0);
    let x = integrate(|t, x| m.derivative(t, x, &zero), &x0, t_end, n);
    assert_eq!((x[3], x[4], x[5]), (x0[3], x0[4], x0[5]));
}

// ---------------------------------------------------------------------------
// 7. Bad input at run time
// ---------------------------------------------------------------------------

/// SPEC §0 / error.rs: a control tick never panics; a non-finite measurement
/// is `NonFiniteState`, a bad time step `InvalidTimeStep`, v_t = 0 is `SpeedTooLow`, and a failed
/// tick does not advance the controller's target.
#[test]
fn controller_step_rejects_bad_measurements() {
    let model = Infante::infante();
    let mut dynamic = Backstepping::new(model, table_i(), Gains2::LS07, 1.5).unwrap();
    let mut kinematic = Kinematic::new(model, table_i(), Gains2::LS07, 1.5).unwrap();
    let good = Vector6::from(LS07_START);
    for i in 0..6 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = good;
            x[i] = bad;
            assert_eq!(
                dynamic.step(&x, 0.01).unwrap_err(),
                RunError::NonFiniteState,
                "state[{i}] = {bad}"
            );
            assert_eq!(
                kinematic.step(&x, 0.01).unwrap_err(),
                RunError::NonFiniteState,
                "state[{i}] = {bad}"
            );
        }
    }
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                dynamic.step(&good, dt).unwrap_err(),
                RunError::InvalidTimeStep { .. }
            ),
            "dt = {dt}"
        );
        assert!(
            matches!(
                kinematic.step(&good, dt).unwrap_err(),
                RunError::InvalidTimeStep { .. }
            ),
            "dt = {dt}"
        );
    }
    let mut still = good;
    still[3] = 0.0;
    still[4] = 0.0;
    assert_eq!(
        dynamic.step(&still, 0.01).unwrap_err(),
        RunError::SpeedTooLow { vt: 0.0 }
    );
    assert_eq!(
        kinematic.step(&still, 0.01).unwrap_err(),
        RunError::SpeedTooLow { vt: 0.0 }
    );
    assert_eq!(
        (dynamic.mu(), kinematic.mu()),
        (1.5, 1.5),
        "failed ticks must not move the target"
    );
    // And the controllers still work afterwards.
    assert!(dynamic.step(&good, 0.01).is_ok() && kinematic.step(&good, 0.01).is_ok());
    assert!(dynamic.mu() != 1.5);
}

/// `sim::run` ends a run that blows up with `failure: Some(..)`, having
/// passed every sample computed before the failure to the sink — never a
/// panic. Three ways: a control period far too long for the loop (dt = 2 s:
/// the state overflows within a few periods), a crafted state that
/// overflows in one period (u = 1e150), and a start the law cannot
/// evaluate (NaN, v_t = 0: failure at tick 0, no samples).
#[test]
fn sim_run_reports_failure_and_keeps_the_samples() {
    let model = Infante::infante();
    let cases: [(&str, [f64; 6], f64, Option<RunError>); 4] = [
        ("dt = 2 s", LS07_START, 2.0, Some(RunError::NonFiniteState)),
        (
            "u = 1e150",
            [-20.0, 30.0, 0.0, 1e150, 0.0, 0.0],
            0.01,
            Some(RunError::NonFiniteState),
        ),
        (
            "NaN start",
            [f64::NAN, 30.0, 0.0, 0.5, 0.0, 0.0],
            0.01,
            Some(RunError::NonFiniteState),
        ),
        (
            "v_t = 0",
            [-20.0, 30.0, 0.0, 0.0, 0.0, 0.0],
            0.01,
            Some(RunError::SpeedTooLow { vt: 0.0 }),
        ),
    ];
    for (name, x0, dt, expected) in cases {
        let mut ctrl = Backstepping::new(model, table_i(), Gains2::LS07, 0.0).unwrap();
        let cfg = SimConfig::new(dt, 200.0 * dt, 1).unwrap();
        let mut calls = 0usize;
        let mut last_k = None;
        let mut all_finite = true;
        let out = run(&model, &mut ctrl, &Vector6::from(x0), &cfg, |s| {
            assert_eq!(s.k, calls, "samples arrive in order");
            calls += 1;
            last_k = Some(s.k);
            all_finite &= s.state.iter().all(|v| v.is_finite())
                && s.command.f.is_finite()
                && s.command.gamma.is_finite();
        });
        let failure = out
            .failure
            .unwrap_or_else(|| panic!("{name}: expected a failure"));
        eprintln!("{name}: {failure:?}, {calls} samples of {}", cfg.samples());
        assert_eq!(Some(failure.error), expected, "{name}");
        assert_eq!(out.samples, calls, "{name}");
        assert_eq!(
            failure.step, calls,
            "{name}: the failing tick is the one after the last sample"
        );
        assert!((failure.t - failure.step as f64 * dt).abs() < 1e-12);
        assert!(calls < cfg.samples());
        assert!(all_finite, "{name}: every recorded sample is finite");
        if name == "dt = 2 s" || name == "u = 1e150" {
            assert!(calls >= 1, "{name}: samples before the blow-up are kept");
        } else {
            assert_eq!(calls, 0);
        }
    }
}
