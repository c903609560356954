//! Both precisions in one run: the key properties of the integrator, the
//! guidance, each controller and the closed loops, written once over
//! `T: Real` and instantiated for `f32` and `f64`, plus the distance of an
//! `f32` LS07 run from the `f64` one.
//!
//! Tolerances scale with the precision's machine epsilon ε_T (f64: 2.2e-16,
//! f32: 1.2e-7); each test derives its own scaling next to it. Measured values
//! are printed (`cargo test -p auv-core --test precision -- --nocapture`).

use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{
    AdaptiveFuzzy, Backstepping, Controller, FsmcConfig, FuzzyConfig, FuzzySmc, Gains2, Kinematic,
    Kinematic3Config, Los, Los3, Los3Config, Los3Guidance, LosConfig, LosGuidance, Robust,
    RobustConfig,
};
use auv_core::guidance::ApproachAngle;
use auv_core::integrate::rk4;
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Forces2, Infante, KinematicInfante, Plant};
use auv_core::path::{Frame2, Line3, Path, Path2, Path3, Polynomial};
use auv_core::sim::{run, SimConfig};
use auv_core::{cast, cast_array, Real};
use nalgebra::{SVector, Vector2, Vector6};

fn eps<T: Real>() -> f64 {
    T::EPSILON.to_f64()
}

const LS07_START: [f64; 6] = [-20.0, 30.0, 0.0, 0.5, 0.0, 0.0];

// ---------------------------------------------------------------------------
// Integrator
// ---------------------------------------------------------------------------

/// Global RK4 error of the harmonic oscillator ẍ = −x over t ∈ [0, 2] with step h.
fn rk4_error<T: Real>(h: f64) -> f64 {
    let n = (2.0 / h).round() as usize;
    let mut x = SVector::<T, 2>::new(T::one(), T::zero());
    let hh = T::c(h);
    for k in 0..n {
        let t = T::from_count(k) * hh;
        x = rk4(|_, x| SVector::<T, 2>::new(x[1], -x[0]), t, &x, hh);
    }
    let t = 2.0_f64;
    ((x[0].to_f64() - t.cos()).powi(2) + (x[1].to_f64() + t.sin()).powi(2)).sqrt()
}

/// The observed order log2(e(h)/e(h/2)) at h = 0.4: the global error is
/// ≈ C h⁴ with C ≈ t/120 (e(0.2) ≈ 3e-5), and rounding adds about n·ε_T
/// (n = 10 steps: 1.2e-6 in f32, 2e-15 in f64), which shifts the observed
/// order by at most log2(1 + nε_T/e) ≈ 0.06 in f32. So the order must lie
/// within 4 ± 0.2 in both precisions; a third-order slip gives 3.
fn rk4_order<T: Real>() -> f64 {
    (rk4_error::<T>(0.4) / rk4_error::<T>(0.2)).log2()
}

#[test]
fn rk4_is_fourth_order_in_both_precisions() {
    for (name, p) in [("f64", rk4_order::<f64>()), ("f32", rk4_order::<f32>())] {
        println!("RK4 observed order {name}: {p:.4}");
        assert!((p - 4.0).abs() < 0.2, "{name}: order {p}");
    }
}

// ---------------------------------------------------------------------------
// Guidance: approach angle derivatives against central differences
// ---------------------------------------------------------------------------

/// δ′, δ″ of δ(y1) = −ψ_a tanh(k_δ y1) against central differences with
/// h = ε_T^{1/3}: truncation h²/6 |δ^{(n+3)}| and rounding ε_T |δ^{(n)}|/h
/// are both O(ε_T^{2/3}) times bounds of the derivatives, all ≤ ψ_a k_δ^m·2
/// (|tanh^{(m)}| ≤ 2 for m ≤ 5); with k_δ = 0.8 < 1 their sum is below
/// 2 ψ_a (1/6 + 1) ε_T^{2/3} < 4 ε_T^{2/3} (f64: 1.5e-10, f32: 1e-4).
fn approach_fd_error<T: Real>() -> f64 {
    let a = ApproachAngle::<T>::new(T::c(0.7), T::c(0.8)).unwrap();
    let h = eps::<T>().cbrt();
    let mut worst = 0.0_f64;
    for y in [-3.0, -0.4, 0.0, 0.3, 2.5] {
        let (yp, ym) = (T::c(y + h), T::c(y - h));
        let hh = (yp - ym).to_f64(); // the step actually taken after rounding
        let (_, d1, d2) = a.eval(T::c(y));
        let fd1 = (a.eval(yp).0 - a.eval(ym).0).to_f64() / hh;
        let fd2 = (a.eval(yp).1 - a.eval(ym).1).to_f64() / hh;
        worst = worst
            .max((d1.to_f64() - fd1).abs())
            .max((d2.to_f64() - fd2).abs());
    }
    worst
}

#[test]
fn approach_angle_derivatives_in_both_precisions() {
    for (name, err, e) in [
        ("f64", approach_fd_error::<f64>(), eps::<f64>()),
        ("f32", approach_fd_error::<f32>(), eps::<f32>()),
    ] {
        let tol = 4.0 * e.powf(2.0 / 3.0);
        println!("approach angle FD error {name}: {err:.3e} (bound {tol:.3e})");
        assert!(err < tol, "{name}: {err} ≥ {tol}");
    }
}

// ---------------------------------------------------------------------------
// Models and paths: the f32 instance computes the f64 law to rounding
// ---------------------------------------------------------------------------

/// Relative disagreement of the f32 and f64 instances on the same (f32-
/// representable) inputs, in units of ε_f32, for the Infante derivative and
/// the Table I path frame. The evaluation is a short chain of well-conditioned
/// operations (products, sums of terms of one sign or far from cancellation,
/// sin/cos of |ψ| < 4): each result carries at most a few tens of roundings,
/// so the error stays below 64 ε_f32 of the result's scale.
#[test]
fn f32_models_and_paths_match_f64_to_rounding() {
    let m64 = Infante::infante();
    let m32 = Infante::<f32>::infante();
    let mut worst = 0.0_f64;
    for s in [
        [-20.0, 30.0, 0.0, 0.5, 0.0, 0.0],
        [3.0, -4.0, 1.3, 1.2, -0.2, 0.1],
        [100.0, 50.0, -2.9, 0.8, 0.3, -0.3],
    ] {
        let x32: Vector6<f32> = Vector6::from(cast_array::<f64, f32, 6>(s));
        let x64: Vector6<f64> = x32.map(|v| v as f64);
        let u = Forces2 {
            f: 800.0,
            gamma: -150.0,
        };
        let d32 = m32.derivative(
            0.0,
            &x32,
            &Forces2 {
                f: 800.0,
                gamma: -150.0,
            },
        );
        let d64 = m64.derivative(0.0, &x64, &u);
        for i in 0..6 {
            let scale = d64.abs().max();
            worst = worst.max((d32[i] as f64 - d64[i]).abs() / (scale * eps::<f32>()));
        }
    }
    let p32 = Polynomial::<f32>::table_i();
    // The f32 path has f32-rounded coefficients: compare with the f64 path
    // built from the same rounded coefficients.
    let p64r = Polynomial::new(
        &[
            0.0,
            0.866_f32 as f64,
            -0.02_f32 as f64,
            1e-5_f32 as f64,
            1.5e-6_f32 as f64,
        ],
        &[0.0, 0.5, -5e-4_f32 as f64, 1e-5_f32 as f64, 1e-7_f32 as f64],
    )
    .unwrap();
    assert_ne!(
        Polynomial::table_i(),
        p64r,
        "the coefficients do round in f32"
    );
    for mu in [0.0_f32, 7.5, 40.0, 120.0] {
        let a = p32.point(mu);
        let b = p64r.point(mu as f64);
        let f32f = Frame2::from_point(&a).unwrap();
        let f64f = Frame2::from_point(&b).unwrap();
        for (x, y) in [
            (a.p.norm() as f64, b.p.norm()),
            (f32f.psi_f as f64, f64f.psi_f),
            (f32f.speed as f64, f64f.speed),
        ] {
            worst = worst.max((x - y).abs() / (y.abs().max(1.0) * eps::<f32>()));
        }
        // Curvature: relative to its own scale |c_c| + |g_c|·|P′|.
        let cscale = f64f.cc.abs() + f64f.gc.abs() * f64f.speed;
        worst = worst.max((f32f.cc as f64 - f64f.cc).abs() / (cscale * eps::<f32>()));
    }
    println!("f32 models/paths vs f64: worst {worst:.2} eps_f32");
    assert!(worst < 64.0, "{worst} eps_f32");
}

// ---------------------------------------------------------------------------
// Closed loops in both precisions
// ---------------------------------------------------------------------------

/// Final (|s1|, |y1|, |ψ − δ|) and the largest position norm of a 2-D run.
fn final_errors<T, P, C>(plant: &P, ctrl: &mut C, duration: f64) -> ([f64; 3], f64)
where
    T: Real,
    P: Plant<6, T>,
    C: Controller<6, T, Command = P::Input, Diagnostics = auv_core::control::Diagnostics2<T>>,
{
    let x0: Vector6<T> = Vector6::from(cast_array::<f64, T, 6>(LS07_START));
    let cfg = SimConfig::new(T::c(0.01), T::c(duration), 1).unwrap();
    let mut last = [f64::NAN; 3];
    let mut reach = 0.0_f64;
    let out = run(plant, ctrl, &x0, &cfg, |s| {
        let d = s.diagnostics;
        last = [d.s1.to_f64(), d.y1.to_f64(), (d.psi_e - d.delta).to_f64()];
        reach = reach.max(Vector2::new(s.state[0], s.state[1]).norm().to_f64());
    });
    assert!(out.failure.is_none(), "{:?}", out.failure);
    (last.map(f64::abs), reach)
}

/// The three 2-D controllers from the LS07 start on the Table I path for
/// 150 s. In exact arithmetic the errors decay exponentially (LS07 Prop. 1,
/// 2; LJ08 with the exact model's q inside the bounds): the f64 runs end
/// below 1e-6. The floor of a T run is the rounding of the errors
/// themselves: s1, y1 are differences of positions of size L (the largest
/// |position|, ~ 100 m), each rounded to ε_T L, and ψ − δ differences of
/// angles of size π; the feedback then holds them within a small multiple
/// of that floor. The bound 1e-6 + 64 ε_T (L + π) is 1e-6 in f64 (the
/// rounding term is 1.4e-12) and 1e-3 in f32.
fn closed_loops<T: Real>() -> Vec<(&'static str, [f64; 3], f64)> {
    let model = Infante::<T>::infante();
    let path: Path2<T> = Polynomial::<T>::table_i().into();
    let mut out = Vec::new();
    let mut k = Kinematic::new(model, path.clone(), Gains2::ls07(), T::zero()).unwrap();
    let (e, l) = final_errors(&KinematicInfante(model), &mut k, 150.0);
    out.push(("kinematic", e, l));
    let mut b = Backstepping::new(model, path.clone(), Gains2::ls07(), T::zero()).unwrap();
    let (e, l) = final_errors(&model, &mut b, 150.0);
    out.push(("dynamic", e, l));
    let cfg = RobustConfig::new(
        Gains2::ls07(),
        LJ08_Q_BOUNDS.map(cast_array),
        cast_array(DEFAULT_LAMBDA_P),
        cast_array(DEFAULT_LAMBDA_D),
    );
    let mut r = Robust::new(model, path, cfg, T::zero()).unwrap();
    let (e, l) = final_errors(&model, &mut r, 150.0);
    out.push(("robust", e, l));
    out
}

fn check_closed_loops<T: Real>(name: &str) {
    for (ctrl, e, reach) in closed_loops::<T>() {
        let tol = 1e-6 + 64.0 * eps::<T>() * (reach + core::f64::consts::PI);
        println!(
            "{name} {ctrl}: |s1|, |y1|, |psi-delta| = {:.2e}, {:.2e}, {:.2e} (bound {tol:.2e}, L = {reach:.1} m)",
            e[0], e[1], e[2]
        );
        for v in e {
            assert!(v < tol, "{name} {ctrl}: {e:?} ≥ {tol}");
        }
    }
}

#[test]
fn closed_loops_2d_converge_f64() {
    check_closed_loops::<f64>("f64");
}

#[test]
fn closed_loops_2d_converge_f32() {
    check_closed_loops::<f32>("f32");
}

// ---------------------------------------------------------------------------
// 3-D controllers in both precisions
// ---------------------------------------------------------------------------

/// Largest |position error| over the last 20 s of a Z21 Case 1 run (line,
/// start (10, 10, 55), ϖ0 = 10, constant disturbance of Z21 eq. 42) of 100 s at
/// dt = 0.05. The practical fuzzy law holds the tracking error at the
/// 0.1-m level (tests/z21_acceptance.rs) the
/// rounding of positions of size 300 m adds 64 ε_T·300 (4e-12 m in f64,
/// 2e-3 m in f32), so the same bound 0.5 m holds for both precisions and a
/// broken f32 law (no convergence: errors of metres) fails it.
fn tracking_3d<T: Real, C>(name: &str, mut ctrl: C) -> f64
where
    C: Controller<
        10,
        T,
        Command = auv_core::model::Forces3<T>,
        Diagnostics = auv_core::control::Diagnostics3<T>,
    >,
{
    let plant = DoPanPlant::new(DoPan::<T>::do_pan(), Disturbance::Z21 { sudden: false }).unwrap();
    let x0 = SVector::<T, 10>::from(cast_array::<f64, T, 10>([
        10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0,
    ]));
    let cfg = SimConfig::new(T::c(0.05), T::c(100.0), 1).unwrap();
    let mut worst = 0.0_f64;
    let out = run(&plant, &mut ctrl, &x0, &cfg, |s| {
        if s.t.to_f64() >= 80.0 {
            let d = &s.diagnostics.kin;
            let e = (d.xe * d.xe + d.ye * d.ye + d.ze * d.ze).sqrt().to_f64();
            worst = worst.max(e);
        }
    });
    assert!(out.failure.is_none(), "{name}: {:?}", out.failure);
    worst
}

fn line3<T: Real>() -> Path3<T> {
    Line3::new(cast_array([0.0, 5.0, 50.0]), cast_array([1.0, 0.0, 0.0]))
        .unwrap()
        .into()
}

fn check_3d<T: Real>(name: &str) {
    let fuzzy =
        AdaptiveFuzzy::new(line3::<T>(), FuzzyConfig::PRACTICAL.cast(), T::c(10.0)).unwrap();
    let e_fuzzy = tracking_3d(&format!("{name} fuzzy"), fuzzy);
    println!("{name}: 3-D tracking error over the last 20 s: fuzzy {e_fuzzy:.3e} m");
    assert!(e_fuzzy < 0.5, "{name} fuzzy: {e_fuzzy}");
}

#[test]
fn controllers_3d_track_in_both_precisions() {
    check_3d::<f64>("f64");
    check_3d::<f32>("f32");
}

// ---------------------------------------------------------------------------
// f32 against f64: LS07 (ls07_fig3_6's setup)
// ---------------------------------------------------------------------------

/// Positions of the ls07_fig3_6 run (Table I path, dynamic controller, exact
/// model, LS07 gains, dt = 0.01 s, 150 s, start (−20, 30), u = 0.5 m/s).
fn ls07_positions<T: Real>() -> Vec<[f64; 2]> {
    let model = Infante::<T>::infante();
    let path: Path2<T> = Polynomial::<T>::table_i().into();
    let mut c = Backstepping::new(model, path, Gains2::ls07(), T::zero()).unwrap();
    let x0: Vector6<T> = Vector6::from(cast_array::<f64, T, 6>(LS07_START));
    let cfg = SimConfig::new(T::c(0.01), T::c(150.0), 1).unwrap();
    let mut xs = Vec::with_capacity(cfg.samples());
    let out = run(&model, &mut c, &x0, &cfg, |s| {
        xs.push([cast::<T, f64>(s.state[0]), cast::<T, f64>(s.state[1])])
    });
    assert!(out.failure.is_none());
    xs
}

/// The measured distance (printed): 1.7e-4 m at the end, 2.5e-4 m at worst
/// (at t = 149 s). Both runs converge onto the same path, so the distance is
/// along the path and creeps up over the run: the f32 virtual-target
/// parameter μ (≈ 150 at the end) is advanced by increments ṡ·dt ≈ 0.01, each
/// rounded to half an ulp of μ (≤ 7.6e-6), and the vehicle follows the target;
/// the position rounding itself is ε_f32·150 m ≈ 1.8e-5 m. The asserted
/// bounds are the measured values rounded up (2e-4 m, 3e-4 m): a change of
/// the f32 arithmetic that costs accuracy fails them.
#[test]
fn ls07_f32_run_stays_near_the_f64_run() {
    let a = ls07_positions::<f64>();
    let b = ls07_positions::<f32>();
    assert_eq!(a.len(), b.len());
    let d: Vec<f64> = a
        .iter()
        .zip(&b)
        .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt())
        .collect();
    let end = *d.last().unwrap();
    let (k, worst) = d.iter().enumerate().fold(
        (0, 0.0_f64),
        |acc, (i, &v)| if v > acc.1 { (i, v) } else { acc },
    );
    println!(
        "LS07 f32 vs f64 position: end {end:.3e} m, worst {worst:.3e} m at t = {:.2} s",
        k as f64 * 0.01
    );
    assert!(end < END_BOUND, "end {end}");
    assert!(worst < WORST_BOUND, "worst {worst}");
    assert!(end > 0.0, "the two precisions do differ");
}

/// ls07_fig3_6 in f32: position distance from the f64 run at the end, m.
const END_BOUND: f64 = 2e-4;
/// ls07_fig3_6 in f32: largest position distance from the f64 run, m.
const WORST_BOUND: f64 = 3e-4;

// ---------------------------------------------------------------------------
// f32 against f64: the LOS controllers' closed loops
// ---------------------------------------------------------------------------

/// The distance at the end and at worst (m) between two position histories.
fn gap(a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let d: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(p, q)| {
            p.iter()
                .zip(q)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    (*d.last().unwrap(), d.iter().copied().fold(0.0, f64::max))
}

/// Positions of a 2-D LOS closed loop: the LS07 setup of [`ls07_positions`]
/// (exact Infante plant, Table I path, start (−20, 30), dt = 0.01 s, 150 s)
/// with the LOS controller's defaults and `guidance`.
fn los_positions<T: Real>(guidance: LosGuidance) -> Vec<Vec<f64>> {
    let model = Infante::<T>::infante();
    let path: Path2<T> = Polynomial::<T>::table_i().into();
    let cfg = LosConfig {
        guidance,
        ..LosConfig::DEFAULT
    };
    let mut c = Los::new(model, path, cfg.cast(), T::zero()).unwrap();
    let x0: Vector6<T> = Vector6::from(cast_array::<f64, T, 6>(LS07_START));
    let cfg = SimConfig::new(T::c(0.01), T::c(150.0), 1).unwrap();
    let mut xs = Vec::with_capacity(cfg.samples());
    let out = run(&model, &mut c, &x0, &cfg, |s| {
        xs.push(vec![s.state[0].to_f64(), s.state[1].to_f64()])
    });
    assert!(out.failure.is_none(), "{guidance:?}: {:?}", out.failure);
    xs
}

/// Positions of a 3-D LOS closed loop (Do & Pan plant without disturbance,
/// the line of [`line3`], start (10, 10, 55) at 3 m/s, dt = 0.05 s, 100 s).
fn los3_positions<T: Real>(guidance: Los3Guidance) -> Vec<Vec<f64>> {
    let model = DoPan::<T>::do_pan();
    let plant = DoPanPlant::new(model, Disturbance::None).unwrap();
    let cfg = Los3Config {
        guidance,
        ..Los3Config::DEFAULT
    };
    let mut c = Los3::new(model, line3::<T>(), cfg.cast(), T::c(10.0)).unwrap();
    let x0 = SVector::<T, 10>::from(cast_array::<f64, T, 10>([
        10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0,
    ]));
    let cfg = SimConfig::new(T::c(0.05), T::c(100.0), 1).unwrap();
    let mut xs = Vec::with_capacity(cfg.samples());
    let out = run(&plant, &mut c, &x0, &cfg, |s| {
        xs.push((0..3).map(|i| s.state[i].to_f64()).collect())
    });
    assert!(out.failure.is_none(), "{guidance:?}: {:?}", out.failure);
    xs
}

/// The f32 LOS runs against the f64 ones (printed; `-- --nocapture`).
/// Measured, 2-D (end / worst, m): PLOS heading 2.9e-4 / 6.6e-4, PLOS
/// course 6.8e-4 / 7.5e-4, ILOS 5.5e-4 / 7.4e-4, ALOS 4.1e-4 / 4.2e-4;
/// 3-D: ALOS 7.1e-3 / 7.1e-3, ILOS 7.6e-3 / 7.6e-3. As for LS07 (above),
/// both runs converge onto the same path and the distance is along it: the
/// f32 target parameter's increments ṡ·dt are each rounded to half an ulp
/// of the parameter (2-D: μ ≈ 150, ≤ 7.6e-6 per tick; 3-D: ϖ ≈ 300 after
/// 100 s, ≤ 1.5e-5 per tick of 0.05 s, whose increments 0.15 m lose more
/// relative precision), so the 3-D distance grows over the whole run and
/// is largest at its end. The bounds are the largest measured values
/// rounded up (1e-3 m in 2-D, 1e-2 m in 3-D): an f32 law that loses
/// accuracy (a constant rounded to f32 too early, an O(ε_f32) error
/// amplified by a wrong term) fails them, and the f32 run must differ.
#[test]
fn los_f32_runs_stay_near_the_f64_runs() {
    for guidance in [
        LosGuidance::PlosHeading,
        LosGuidance::PlosCourse,
        LosGuidance::Ilos,
        LosGuidance::Alos,
    ] {
        let (end, worst) = gap(
            &los_positions::<f64>(guidance),
            &los_positions::<f32>(guidance),
        );
        println!("LOS {guidance:?} f32 vs f64 position: end {end:.3e} m, worst {worst:.3e} m");
        assert!(end < LOS_END_BOUND, "{guidance:?}: end {end}");
        assert!(worst < LOS_WORST_BOUND, "{guidance:?}: worst {worst}");
        assert!(end > 0.0, "{guidance:?}: the two precisions do differ");
    }
    for guidance in [Los3Guidance::Alos, Los3Guidance::Ilos] {
        let (end, worst) = gap(
            &los3_positions::<f64>(guidance),
            &los3_positions::<f32>(guidance),
        );
        println!("LOS3 {guidance:?} f32 vs f64 position: end {end:.3e} m, worst {worst:.3e} m");
        assert!(end < LOS3_END_BOUND, "{guidance:?}: end {end}");
        assert!(worst < LOS3_WORST_BOUND, "{guidance:?}: worst {worst}");
        assert!(end > 0.0, "{guidance:?}: the two precisions do differ");
    }
}

/// 2-D LOS in f32: position distance from the f64 run at the end, m.
const LOS_END_BOUND: f64 = 1e-3;
/// 2-D LOS in f32: largest position distance from the f64 run, m.
const LOS_WORST_BOUND: f64 = 1e-3;
/// 3-D LOS in f32: position distance from the f64 run at the end, m.
const LOS3_END_BOUND: f64 = 1e-2;
/// 3-D LOS in f32: largest position distance from the f64 run, m.
const LOS3_WORST_BOUND: f64 = 1e-2;

// ---------------------------------------------------------------------------
// One tick of every controller: f32 against f64 from the same state
// ---------------------------------------------------------------------------

/// Relative distance |c32 − c64| / |c64| of two commands.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let n = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
        / n
}

/// The first ticks of each controller in f32 and in f64 from the same
/// (f32-representable) states, their commands compared. The laws chain up to
/// three layers of derivatives (ζ → ζ̇ → ṙ*, or the 3-D guidance rates and
/// the fuzzy kinetics), each of which may cancel terms up to ~10 times the
/// result, so the relative rounding error of a command is bounded by ~10³
/// roundings of a few ε: 4096 ε_f32 = 4.9e-4. A wrong constant, a lost term
/// or an f32 overflow in any one layer shows as an O(1) disagreement.
#[test]
fn every_controller_tick_agrees_in_f32_and_f64() {
    let b64 = LS07_START;
    let starts2 = [
        b64,
        [5.0, -3.0, 0.4, 1.1, 0.1, -0.05],
        [60.0, 10.0, 2.5, 0.7, -0.1, 0.1],
    ];
    let mut worst = [0.0_f64; 7];
    for s in starts2 {
        let x32: Vector6<f32> = Vector6::from(cast_array::<f64, f32, 6>(s));
        let x64 = x32.map(|v| v as f64);
        let tick =
            |k: usize, c32: &[f64], c64: &[f64], w: &mut [f64; 7]| w[k] = w[k].max(rel(c32, c64));
        let (m32, m64) = (Infante::<f32>::infante(), Infante::infante());
        let (p32, p64): (Path2<f32>, Path2) =
            (Polynomial::table_i().into(), Polynomial::table_i().into());
        let mut k32 = Kinematic::new(m32, p32.clone(), Gains2::ls07(), 0.0).unwrap();
        let mut k64 = Kinematic::new(m64, p64.clone(), Gains2::LS07, 0.0).unwrap();
        let (a, _) = k32.step(&x32, 0.01).unwrap();
        let (b, _) = k64.step(&x64, 0.01).unwrap();
        tick(0, &[a.u as f64, a.r as f64], &[b.u, b.r], &mut worst);
        let mut d32 = Backstepping::new(m32, p32.clone(), Gains2::ls07(), 0.0).unwrap();
        let mut d64 = Backstepping::new(m64, p64.clone(), Gains2::LS07, 0.0).unwrap();
        let (a, _) = d32.step(&x32, 0.01).unwrap();
        let (b, _) = d64.step(&x64, 0.01).unwrap();
        tick(
            1,
            &[a.f as f64, a.gamma as f64],
            &[b.f, b.gamma],
            &mut worst,
        );
        let cfg64 = RobustConfig::new(
            Gains2::LS07,
            LJ08_Q_BOUNDS,
            DEFAULT_LAMBDA_P,
            DEFAULT_LAMBDA_D,
        );
        for guidance in [
            LosGuidance::PlosCourse,
            LosGuidance::Ilos,
            LosGuidance::Alos,
        ] {
            let cfg = LosConfig {
                guidance,
                ..LosConfig::DEFAULT
            };
            let mut l32 = Los::new(m32, p32.clone(), cfg.cast(), 0.0).unwrap();
            let mut l64 = Los::new(m64, p64.clone(), cfg, 0.0).unwrap();
            for _ in 0..3 {
                let (a, _) = l32.step(&x32, 0.01).unwrap();
                let (b, _) = l64.step(&x64, 0.01).unwrap();
                tick(
                    5,
                    &[a.f as f64, a.gamma as f64],
                    &[b.f, b.gamma],
                    &mut worst,
                );
            }
        }
        let mut r32 = Robust::new(m32, p32, cfg64.cast(), 0.0).unwrap();
        let mut r64 = Robust::new(m64, p64, cfg64, 0.0).unwrap();
        for _ in 0..3 {
            let (a, _) = r32.step(&x32, 0.01).unwrap();
            let (b, _) = r64.step(&x64, 0.01).unwrap();
            tick(
                2,
                &[a.f as f64, a.gamma as f64],
                &[b.f, b.gamma],
                &mut worst,
            );
        }
    }
    for s in [
        [10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0],
        [9.0, 0.0, 44.0, 0.1, -0.2, 2.5, 0.1, -0.1, 0.02, 0.03],
    ] {
        let x32 = SVector::<f32, 10>::from(cast_array::<f64, f32, 10>(s));
        let x64 = x32.map(|v| v as f64);
        let mut f32c =
            AdaptiveFuzzy::new(line3::<f32>(), FuzzyConfig::PRACTICAL.cast(), 10.0).unwrap();
        let mut f64c = AdaptiveFuzzy::new(line3::<f64>(), FuzzyConfig::PRACTICAL, 10.0).unwrap();
        let fsmc = FsmcConfig {
            kinematic: Kinematic3Config::PRACTICAL,
            ..FsmcConfig::Z21
        };
        let mut s32 =
            FuzzySmc::new(DoPan::<f32>::do_pan(), line3::<f32>(), fsmc.cast(), 10.0).unwrap();
        let mut s64 = FuzzySmc::new(DoPan::do_pan(), line3::<f64>(), fsmc, 10.0).unwrap();
        for guidance in [Los3Guidance::Alos, Los3Guidance::Ilos] {
            let cfg = Los3Config {
                guidance,
                ..Los3Config::DEFAULT
            };
            let mut l32 =
                Los3::new(DoPan::<f32>::do_pan(), line3::<f32>(), cfg.cast(), 10.0).unwrap();
            let mut l64 = Los3::new(DoPan::do_pan(), line3::<f64>(), cfg, 10.0).unwrap();
            for _ in 0..3 {
                let (a, _) = l32.step(&x32, 0.05).unwrap();
                let (b, _) = l64.step(&x64, 0.05).unwrap();
                worst[6] = worst[6].max(rel(
                    &[a.tau_u as f64, a.tau_q as f64, a.tau_r as f64],
                    &[b.tau_u, b.tau_q, b.tau_r],
                ));
            }
        }
        for _ in 0..3 {
            let (a, _) = f32c.step(&x32, 0.05).unwrap();
            let (b, _) = f64c.step(&x64, 0.05).unwrap();
            worst[3] = worst[3].max(rel(
                &[a.tau_u as f64, a.tau_q as f64, a.tau_r as f64],
                &[b.tau_u, b.tau_q, b.tau_r],
            ));
            let (a, _) = s32.step(&x32, 0.05).unwrap();
            let (b, _) = s64.step(&x64, 0.05).unwrap();
            worst[4] = worst[4].max(rel(
                &[a.tau_u as f64, a.tau_q as f64, a.tau_r as f64],
                &[b.tau_u, b.tau_q, b.tau_r],
            ));
        }
    }
    let names = [
        "kinematic",
        "dynamic",
        "robust",
        "fuzzy",
        "fsmc",
        "los",
        "los3",
    ];
    for (n, w) in names.iter().zip(worst) {
        println!("{n}: f32 vs f64 command {:.1} eps_f32", w / eps::<f32>());
        assert!(w < 64.0 * eps::<f32>(), "{n}: {w}");
    }
}
