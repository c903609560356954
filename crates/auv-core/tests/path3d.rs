//! 3-D paths and the path frame {F} (SPEC §2, §8, §11): derivatives against
//! central differences, the helix frame against its closed form, c1, c2
//! against differences of ψ_p and θ_p on a climbing and turning spline,
//! PARAMETERS.md's helix numbers, and bad input.
//!
//! Measured values are printed (`cargo test --test path3d -- --nocapture`).

use auv_core::math::wrap_angle;
use auv_core::path::{Frame3, Helix, Line3, Path, Path3, PathPoint, Spline3};
use auv_core::Error;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

const EPS: f64 = f64::EPSILON;

fn cdiff(f: impl Fn(f64) -> Vector3<f64>, mu: f64, tau: f64) -> Vector3<f64> {
    (f(mu + tau) - f(mu - tau)) / (2.0 * tau)
}

/// Check P′, P″, P‴ against central differences of P, P′, P″ (as vectors).
/// With step τ the difference of f = P⁽ᵏ⁾ has truncation error
/// ≤ τ²/6 · max|P⁽ᵏ⁺³⁾| and rounding error ≤ c ε A_k / τ, A_k the size of the
/// terms summed to get P⁽ᵏ⁾ (c = 20 for the evaluations and the √3 of the
/// norm). `bounds(k, μ)` returns (max|P⁽ᵏ⁺³⁾| near μ, A_k). Returns the
/// worst error/tolerance and the worst absolute error.
fn check_derivatives<P: Path<3>>(
    name: &str,
    path: &P,
    mus: &[f64],
    tau: f64,
    bounds: impl Fn(usize, f64) -> (f64, f64),
) -> (f64, f64) {
    let (mut worst, mut worst_abs): (f64, f64) = (0.0, 0.0);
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
            let (m3, a) = bounds(k, mu);
            let tol = 2.0 * (tau * tau / 6.0 * m3 + 20.0 * EPS * a / tau);
            let err = (fd - analytic[k]).norm();
            worst = worst.max(err / tol);
            worst_abs = worst_abs.max(err);
            assert!(
                err <= tol,
                "{name}: P^({}) at mu = {mu}: analytic {:?} vs central difference {:?} (err {err:e} > tol {tol:e})",
                k + 1,
                analytic[k].as_slice(),
                fd.as_slice()
            );
        }
    }
    eprintln!(
        "{name}: derivatives vs central differences (tau = {tau}): worst err/tol = {worst:.3}, worst err = {worst_abs:.2e}"
    );
    (worst, worst_abs)
}

fn mu_grid() -> Vec<f64> {
    (0..=30).map(|i| -60.0 + 7.1 * i as f64).collect()
}

/// Waypoints of a path that climbs, turns left through ≈ 200° and descends
/// (NED: z < 0 is up).
fn climbing_turn() -> Vec<[f64; 3]> {
    vec![
        [0.0, 0.0, 0.0],
        [20.0, 4.0, -2.0],
        [38.0, 15.0, -6.0],
        [50.0, 32.0, -9.0],
        [54.0, 52.0, -10.0],
        [48.0, 70.0, -8.0],
        [34.0, 82.0, -4.0],
        [16.0, 86.0, 1.0],
        [0.0, 82.0, 4.0],
    ]
}

/// Sample points of a spline at least `gap` from every knot.
fn spline_probes(sp: &Spline3, per_segment: usize, gap: f64) -> Vec<f64> {
    let t = sp.knots();
    let mut out = Vec::new();
    for w in t.windows(2) {
        for j in 0..per_segment {
            let mu = w[0] + (w[1] - w[0]) * (j as f64 + 0.37) / per_segment as f64;
            if t.iter().all(|&k| (k - mu).abs() > gap) {
                out.push(mu);
            }
        }
    }
    out
}

fn unit_tangent(pt: &PathPoint<3>) -> Vector3<f64> {
    pt.d1 / pt.d1.norm()
}

fn check_rotation(name: &str, f: &Frame3, pt: &PathPoint<3>) {
    let r = f.r_if;
    assert!(
        (r.transpose() * r - Matrix3::identity()).norm() < 1e-14,
        "{name}: R_IF not orthonormal"
    );
    assert!((r.determinant() - 1.0).abs() < 1e-14, "{name}: det R_IF");
    let e1 = r * Vector3::x();
    assert!(
        (e1 - unit_tangent(pt)).norm() < 1e-14,
        "{name}: R_IF e1 {e1:?} is not the unit tangent"
    );
    // R_z(ψ_p) R_y(θ_p) exactly: e2 horizontal, built from the angles.
    let (sp, cp) = f.psi_p.sin_cos();
    let (st, ct) = f.theta_p.sin_cos();
    let rz = Matrix3::new(cp, -sp, 0.0, sp, cp, 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(ct, 0.0, st, 0.0, 1.0, 0.0, -st, 0.0, ct);
    assert!(
        (rz * ry - r).norm() < 1e-14,
        "{name}: R_IF is not R_z(psi_p) R_y(theta_p)"
    );
}

// ---------------------------------------------------------------------------
// 1. Derivatives against central differences
// ---------------------------------------------------------------------------

#[test]
fn line3_derivatives_match_central_differences() {
    let line = Line3::new([3.0, -4.0, 20.0], [2.0, 1.0, -2.0]).unwrap();
    assert!((line.direction() - Vector3::new(2.0, 1.0, -2.0) / 3.0).norm() < 1e-16);
    // P is affine: the differences are exact but for rounding of |P| ≈ |start| + |ϖ|.
    check_derivatives("Line3", &line, &mu_grid(), 1e-3, |k, mu| {
        (0.0, if k == 0 { 21.0 + mu.abs() } else { 1.0 })
    });
    // ϖ is arc length.
    let (a, b) = (line.point(-7.5), line.point(12.5));
    assert!(((b.p - a.p).norm() - 20.0).abs() < 1e-13);
    assert_eq!(line.speed(3.0), 1.0);
}

#[test]
fn helix_derivatives_match_central_differences() {
    for (r, c, dz) in [(80.0, 0.2618, 0.5), (15.0, -0.7, -2.0)] {
        let hx = Helix::new([5.0, -7.0], r, c, 50.0, dz).unwrap();
        // |P⁽ⁿ⁾| = R|c|ⁿ for n ≥ 2 (|P′| = √(R²c² + dz²)); rounding of
        // R cos(cϖ) grows with the argument |cϖ|.
        let bounds = |k: usize, mu: f64| {
            let arg = 1.0 + (c * mu).abs();
            let a = match k {
                0 => 60.0 + r * arg + (dz * mu).abs(),
                _ => r * c.abs().powi(k as i32) * arg + dz.abs(),
            };
            (r * c.abs().powi(k as i32 + 3), a)
        };
        check_derivatives(&format!("Helix R={r} c={c}"), &hx, &mu_grid(), 1e-3, bounds);
        let speed = (r * r * c * c + dz * dz).sqrt();
        for mu in mu_grid() {
            assert!((hx.point(mu).d1.norm() - speed).abs() < 1e-13 * speed);
        }
        assert!((hx.speed(1.0) - speed).abs() < 1e-15 * speed);
    }
}

#[test]
fn spline3_derivatives_match_central_differences() {
    let sp = Spline3::new(&climbing_turn()).unwrap();
    let delta = 1e-2;
    let probes = spline_probes(&sp, 7, 3.0 * delta);
    // Bounds from the spline itself: on a segment P‴ is quadratic, so its
    // central first and second differences with step δ are P⁗ and P⁽⁵⁾
    // exactly (away from the knots). A_k: the Taylor terms
    // Σ_{j≥k} |P⁽ʲ⁾| h^(j−k)/(j−k)! that Horner's evaluation sums.
    let h: f64 = 25.0;
    let bounds = |k: usize, mu: f64| {
        let q = |m: f64| sp.point(m);
        let (a, b, c) = (q(mu - delta), q(mu), q(mu + delta));
        let d4 = (c.d3 - a.d3).norm() / (2.0 * delta);
        let d5 = (c.d3 - b.d3 * 2.0 + a.d3).norm() / (delta * delta);
        let d3max = a.d3.norm().max(b.d3.norm()).max(c.d3.norm());
        let derivs = [b.p.norm(), b.d1.norm(), b.d2.norm(), b.d3.norm(), d4, d5];
        let m = [d3max + d4 * 1e-3, d4 + d5 * 1e-3, d5][k];
        let a_k: f64 = (k..6)
            .map(|j| derivs[j] * h.powi((j - k) as i32) / (1..=(j - k)).product::<usize>() as f64)
            .sum();
        (1.5 * m, a_k)
    };
    check_derivatives("Spline3 (climbing turn)", &sp, &probes, 1e-3, bounds);
    // Beyond the ends (straight extensions) as well.
    let tn = sp.length_parameter();
    check_derivatives(
        "Spline3 ends",
        &sp,
        &[-30.0, -5.0, tn + 5.0, tn + 40.0],
        1e-3,
        |k, mu| (0.0, if k == 0 { 200.0 + mu.abs() } else { 1.0 }),
    );
}

// ---------------------------------------------------------------------------
// 2. Path frame
// ---------------------------------------------------------------------------

/// On the helix x = R cos(cϖ), y = R sin(cϖ), z = z0 + dz ϖ:
/// P′ = (−Rc sin, Rc cos, dz), so ψ_p = cϖ + π/2 (c > 0; cϖ − π/2 for c < 0),
/// h = R|c|, θ_p = atan(−dz/(R|c|)) constant, c1 = dψ_p/ds = c/|P′|
/// (ψ_p grows by c per unit ϖ, and ds = |P′| dϖ), c2 = 0 (θ_p constant),
/// and the curvature κ = R c²/|P′|² = c1 cosθ_p (|c|).
#[test]
fn helix_frame_is_the_closed_form() {
    for (r, c, dz) in [
        (80.0_f64, 0.2618_f64, 0.5_f64),
        (15.0, -0.7, -2.0),
        (30.0, 0.1, 0.0),
    ] {
        let hx = Helix::new([5.0, -7.0], r, c, 50.0, dz).unwrap();
        let speed = (r * r * c * c + dz * dz).sqrt();
        let theta_p = (-dz / (r * c.abs())).atan();
        let c1 = c / speed;
        for mu in mu_grid() {
            let pt = hx.point(mu);
            let f = Frame3::from_point(&pt).unwrap();
            let psi_p = wrap_angle(c * mu + PI / 2.0 * c.signum());
            assert!(wrap_angle(f.psi_p - psi_p).abs() < 1e-12, "psi_p at {mu}");
            assert!((f.theta_p - theta_p).abs() < 1e-15, "theta_p at {mu}");
            assert!(
                (f.c1 - c1).abs() < 1e-15 * (1.0 + c1.abs()),
                "c1 {} vs {c1}",
                f.c1
            );
            assert!(f.c2.abs() < 1e-16, "c2 = {} on a helix", f.c2);
            assert!((f.speed - speed).abs() < 1e-13 * speed);
            assert_eq!(f.p, pt.p);
            check_rotation("helix", &f, &pt);
            let kappa = pt.d1.cross(&pt.d2).norm() / speed.powi(3);
            assert!((kappa - f.c1.abs() * f.theta_p.cos()).abs() < 1e-15);
            assert!((kappa - hx.curvature()).abs() < 1e-15);
        }
        // Descending (dz > 0 in NED) has θ_p < 0.
        assert_eq!(theta_p < 0.0, dz > 0.0);
    }
}

/// c1 = dψ_p/ds and c2 = dθ_p/ds against central differences of ψ_p(ϖ) and
/// θ_p(ϖ) divided by |P′|, on a spline that climbs, turns and descends. With
/// τ = 10⁻³ the truncation error is τ²/6·|ψ_p‴| ~ 1e-6·1e-4 and the rounding
/// error ~ ε·π/τ ~ 1e-12: a tolerance of 1e-9 1/m is generous for the
/// difference and tight against any formula error (c1 ~ 0.03, c2 ~ 0.01).
#[test]
fn c1_c2_match_differences_of_the_tangent_angles() {
    let sp = Spline3::new(&climbing_turn()).unwrap();
    let tau = 1e-3;
    let probes = spline_probes(&sp, 9, 2.0 * tau);
    let frame = |mu: f64| Frame3::from_point(&sp.point(mu)).unwrap();
    let (mut w1, mut w2, mut wk): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let (mut max_c1, mut max_c2, mut th_rng) = (0.0_f64, 0.0_f64, (0.0_f64, 0.0_f64));
    for &mu in &probes {
        let (a, f, b) = (frame(mu - tau), frame(mu), frame(mu + tau));
        let c1_fd = wrap_angle(b.psi_p - a.psi_p) / (2.0 * tau) / f.speed;
        let c2_fd = (b.theta_p - a.theta_p) / (2.0 * tau) / f.speed;
        w1 = w1.max((f.c1 - c1_fd).abs());
        w2 = w2.max((f.c2 - c2_fd).abs());
        max_c1 = max_c1.max(f.c1.abs());
        max_c2 = max_c2.max(f.c2.abs());
        th_rng = (th_rng.0.min(f.theta_p), th_rng.1.max(f.theta_p));
        let pt = sp.point(mu);
        check_rotation("spline", &f, &pt);
        // κ² = (c1 cosθ_p)² + c2² (see path/frame3.rs).
        let kappa = pt.d1.cross(&pt.d2).norm() / f.speed.powi(3);
        let k2 = (f.c1 * f.theta_p.cos()).hypot(f.c2);
        wk = wk.max((kappa - k2).abs() / kappa);
    }
    eprintln!(
        "spline frame ({} probes): |c1| <= {max_c1:.3e}, |c2| <= {max_c2:.3e}, theta_p in [{:.3}, {:.3}]; worst |c1 - FD| = {w1:.2e}, |c2 - FD| = {w2:.2e}; worst relative |kappa - sqrt((c1 cos theta_p)^2 + c2^2)| = {wk:.1e}",
        probes.len(),
        th_rng.0,
        th_rng.1
    );
    // The path really climbs, descends and turns.
    assert!(th_rng.0 < -0.1 && th_rng.1 > 0.1 && max_c1 > 0.02 && max_c2 > 0.005);
    assert!(w1 < 1e-9 && w2 < 1e-9, "c1 err {w1:e}, c2 err {w2:e}");
    assert!(wk < 1e-12, "curvature identity {wk:e}");
}

/// PARAMETERS.md: the Case 2 helix (R = 80 m, c = 0.2618, dz = 0.5) has
/// curvature 0.012493 1/m and |P′| = 20.95 m, here from P′ and P″.
#[test]
fn z21_helix_numbers_match_parameters_md() {
    let hx = Helix::z21_case2();
    assert_eq!(hx, Helix::new([0.0, 0.0], 80.0, 0.2618, 50.0, 0.5).unwrap());
    for mu in [0.0_f64, 3.7, 20.0, 150.0] {
        let pt = hx.point(mu);
        let speed = pt.d1.norm();
        let kappa = pt.d1.cross(&pt.d2).norm() / speed.powi(3);
        eprintln!("Z21 helix at {mu}: |P'| = {speed:.6}, curvature = {kappa:.8} 1/m");
        assert!((speed - 20.95).abs() < 5e-3, "|P'| = {speed}");
        assert!((kappa - 0.012493).abs() < 5e-7, "kappa = {kappa}");
        // Start of Case 2: P(0) = (80, 0, 50).
        if mu == 0.0 {
            assert_eq!(pt.p, Vector3::new(80.0, 0.0, 50.0));
        }
    }
}

#[test]
fn line3_frame_and_undefined_frames() {
    // Climbing line (z′ < 0 in NED): θ_p > 0.
    let line = Line3::new([0.0, 0.0, 10.0], [3.0, 0.0, -4.0]).unwrap();
    let pt = line.point(2.0);
    let f = Frame3::from_point(&pt).unwrap();
    assert_eq!(f.psi_p, 0.0);
    assert!((f.theta_p - (4.0f64 / 3.0).atan()).abs() < 1e-15);
    assert_eq!((f.c1, f.c2), (0.0, 0.0));
    check_rotation("line", &f, &pt);
    assert!((pt.p - Vector3::new(1.2, 0.0, 8.4)).norm() < 1e-15);
    // A huge (finite) direction is normalised without overflow.
    let big = Line3::new([0.0; 3], [1e308, -1e308, 0.0]).unwrap();
    let s = 0.5f64.sqrt();
    assert!((big.direction() - Vector3::new(s, -s, 0.0)).norm() < 1e-15);

    // Vertical tangent and P′ = 0: no frame.
    for d in [[0.0, 0.0, 1.0], [0.0, 0.0, -2.0]] {
        let v = Line3::new([0.0; 3], d).unwrap();
        assert_eq!(Frame3::from_point(&v.point(1.0)), None);
    }
    let still = PathPoint {
        p: Vector3::zeros(),
        d1: Vector3::zeros(),
        d2: Vector3::x(),
        d3: Vector3::zeros(),
    };
    assert_eq!(Frame3::from_point(&still), None);
    let nan = PathPoint {
        d1: Vector3::new(f64::NAN, 1.0, 0.0),
        ..still
    };
    assert_eq!(Frame3::from_point(&nan), None);
}

#[test]
fn path3_dispatches_to_its_variants() {
    let line = Line3::new([1.0, 2.0, 3.0], [1.0, 1.0, 0.0]).unwrap();
    let hx = Helix::z21_case2();
    let sp = Spline3::new(&climbing_turn()).unwrap();
    let mus = [-3.0, 0.0, 17.5, 90.0];
    let p: Path3 = line.into();
    assert!(matches!(p, Path3::Line(_)));
    for mu in mus {
        assert_eq!((p.point(mu), p.speed(mu)), (line.point(mu), line.speed(mu)));
    }
    let p: Path3 = hx.into();
    assert!(matches!(p, Path3::Helix(_)));
    for mu in mus {
        assert_eq!((p.point(mu), p.speed(mu)), (hx.point(mu), hx.speed(mu)));
    }
    let p: Path3 = sp.clone().into();
    assert!(matches!(p, Path3::Spline(_)));
    for mu in mus {
        assert_eq!((p.point(mu), p.speed(mu)), (sp.point(mu), sp.speed(mu)));
    }
}

// ---------------------------------------------------------------------------
// 3. Bad input
// ---------------------------------------------------------------------------

#[test]
fn bad_paths_are_rejected_with_their_field() {
    let degenerate = |e: Error| match e {
        Error::DegeneratePath { field, .. } => field,
        other => panic!("expected DegeneratePath, got {other:?}"),
    };
    assert_eq!(
        degenerate(Helix::new([0.0; 2], 0.0, 0.2, 0.0, 0.5).unwrap_err()),
        "radius"
    );
    assert_eq!(
        degenerate(Helix::new([0.0; 2], -3.0, 0.2, 0.0, 0.5).unwrap_err()),
        "radius"
    );
    assert_eq!(
        degenerate(Helix::new([0.0; 2], 80.0, 0.0, 0.0, 0.5).unwrap_err()),
        "c"
    );
    assert_eq!(
        degenerate(Line3::new([0.0; 3], [0.0; 3]).unwrap_err()),
        "direction"
    );
    assert_eq!(
        degenerate(Line3::new([0.0; 3], [0.0, -0.0, 0.0]).unwrap_err()),
        "direction"
    );

    let not_finite = |field| Error::NotFinite { field };
    let n = f64::NAN;
    let i = f64::INFINITY;
    assert_eq!(
        Helix::new([n, 0.0], 80.0, 0.2, 0.0, 0.5),
        Err(not_finite("center"))
    );
    assert_eq!(
        Helix::new([0.0; 2], i, 0.2, 0.0, 0.5),
        Err(not_finite("radius"))
    );
    assert_eq!(
        Helix::new([0.0; 2], n, 0.2, 0.0, 0.5),
        Err(not_finite("radius"))
    );
    assert_eq!(
        Helix::new([0.0; 2], 80.0, n, 0.0, 0.5),
        Err(not_finite("c"))
    );
    assert_eq!(
        Helix::new([0.0; 2], 80.0, 0.2, -i, 0.5),
        Err(not_finite("z0"))
    );
    assert_eq!(
        Helix::new([0.0; 2], 80.0, 0.2, 0.0, n),
        Err(not_finite("dz"))
    );
    assert_eq!(
        Line3::new([0.0, i, 0.0], [1.0, 0.0, 0.0]),
        Err(not_finite("start"))
    );
    assert_eq!(
        Line3::new([0.0; 3], [1.0, n, 0.0]),
        Err(not_finite("direction"))
    );
    assert_eq!(
        Line3::new([0.0; 3], [i, 0.0, 0.0]),
        Err(not_finite("direction"))
    );
    // |P′| overflowing.
    assert!(matches!(
        Helix::new([0.0; 2], 1e300, 1e10, 0.0, 0.5),
        Err(Error::OutOfRange {
            field: "radius",
            ..
        })
    ));
}
