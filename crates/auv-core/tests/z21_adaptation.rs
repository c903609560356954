//! What the adaptation of the practical adaptive fuzzy controller does, by
//! ablation (issue 7): Case 1 (a–d) and Case 2 of Z21, on the nominal plant
//! and on a plant whose inertias and sway damping the controller
//! misestimates (plant m11, m22, m33 +30 %, m55, m66 +25 %, d22 +50 % above
//! the controller's nominal Do & Pan values), at dt = 0.05 s and 0.01 s, with
//! * the adaptation on (configuration `practical`);
//! * ξ̂, D̂ frozen (ζ_ξ = ζ_D = 0; ĝ still adapts);
//! * ĝ frozen (ζ_g = 0; ξ̂, D̂ adapt);
//!
//! and `practical_si` (issue 4's design) for comparison.
//!
//! Metrics are those of `Result.metrics()` (python/auvpath/result.py), so the
//! table printed here is what `auvpath compare` reports: settling time (the
//! first time from which cross-track √(y_e² + z_e²) and |x_e| stay below
//! 0.5 m; Case 2: before the 100 s onset), RMS cross-track over the last
//! 40 % of the run, disturbance peak (max cross-track from 100 s) and
//! recovery (from 100 s until below 0.5 m for good), final |u − u_d|; and,
//! over the last 40 % of the undisturbed part, the share of the mean
//! command supplied by ξ̂ᵀS and D̂ and the growth of D̂ and ĝ (drift).
//!
//! Printed: `cargo test --release -p auv-core --test z21_adaptation -- --nocapture`.

use auv_core::control::{AdaptiveFuzzy, FuzzyConfig};
use auv_core::model::{Disturbance, DoPan, DoPanParams, DoPanPlant, State3};
use auv_core::path::{Helix, Line3, Path3};
use auv_core::sim::{run, SimConfig};
use std::f64::consts::PI;

const ONSET: f64 = 100.0;
const STARTS: [[f64; 3]; 4] = [
    [10.0, 10.0, 55.0],
    [11.0, 11.0, 45.0],
    [9.0, 0.0, 44.0],
    [8.0, -1.0, 56.0],
];
const CASES: [&str; 5] = ["1a", "1b", "1c", "1d", "2"];

#[derive(Clone, Copy, PartialEq, Debug)]
enum Variant {
    Adaptive,
    XiDFrozen,
    GFrozen,
    PracticalSi,
}

impl Variant {
    fn config(self) -> FuzzyConfig {
        let p = FuzzyConfig::PRACTICAL;
        match self {
            Variant::Adaptive => p,
            Variant::XiDFrozen => FuzzyConfig {
                zeta_xi: [0.0; 3],
                zeta_d: [0.0; 3],
                ..p
            },
            Variant::GFrozen => FuzzyConfig {
                zeta_g: [0.0; 3],
                ..p
            },
            Variant::PracticalSi => FuzzyConfig::PRACTICAL_SI,
        }
    }
    fn name(self) -> &'static str {
        match self {
            Variant::Adaptive => "adaptive",
            Variant::XiDFrozen => "xi, D frozen",
            Variant::GFrozen => "g frozen",
            Variant::PracticalSi => "practical_si",
        }
    }
}

/// The plant the controller misestimates (issue 7).
fn mismatched() -> DoPanParams {
    let n = DoPanParams::DO_PAN;
    DoPanParams {
        m11: 1.3 * n.m11,
        m22: 1.3 * n.m22,
        m33: 1.3 * n.m33,
        m55: 1.25 * n.m55,
        m66: 1.25 * n.m66,
        d22: 1.5 * n.d22,
        ..n
    }
}

struct Metrics {
    ok: bool,
    settling: Option<f64>,
    rms: f64,
    peak: Option<f64>,
    recovery: Option<f64>,
    u_error: f64,
    /// |mean adaptive part| / |mean τ| per channel over the steady window.
    share: [f64; 3],
    /// D̂ and ĝ growth over the last 20 % of the undisturbed part, relative.
    d_growth: [f64; 3],
    g_end: [f64; 3],
}

/// `_settled_from` of result.py: the first time from which `inside` holds at
/// every later sample (None if not at the last).
fn settled_from(t: &[f64], inside: &[bool]) -> Option<f64> {
    if !*inside.last()? {
        return None;
    }
    match inside.iter().rposition(|&b| !b) {
        None => Some(t[0]),
        Some(i) => Some(t[i + 1]),
    }
}

/// One recorded tick: t, cross-track, |x_e|, u − u_d, τ, its adaptive part, D̂, ĝ.
type Tick = (f64, f64, f64, f64, [f64; 3], [f64; 3], [f64; 3], [f64; 3]);

fn simulate(case: usize, variant: Variant, plant: DoPanParams, dt: f64) -> Metrics {
    simulate_with(case, variant.config(), plant, dt)
}

fn simulate_with(case: usize, config: FuzzyConfig, plant: DoPanParams, dt: f64) -> Metrics {
    let case2 = case == 4;
    let (path, x0, varpi0, duration): (Path3, State3, f64, f64) = if case2 {
        (
            Helix::new([0.0, 0.0], 80.0, 0.2618, 50.0, 0.5)
                .unwrap()
                .into(),
            State3::from([
                90.0,
                -5.0,
                45.0,
                -PI / 4.0,
                3.0 * PI / 4.0,
                3.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ]),
            0.0,
            200.0,
        )
    } else {
        let s = STARTS[case];
        (
            Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
                .unwrap()
                .into(),
            State3::from([s[0], s[1], s[2], 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0]),
            s[0],
            100.0,
        )
    };
    let plant = DoPanPlant::new(
        DoPan::new(plant).unwrap(),
        Disturbance::Z21 { sudden: case2 },
    )
    .unwrap();
    let mut ctrl = AdaptiveFuzzy::new(path, config, varpi0).unwrap();
    let cfg = SimConfig::new(dt, duration, 1).unwrap();
    let mut rec: Vec<Tick> = Vec::new();
    let out = run(&plant, &mut ctrl, &x0, &cfg, |s| {
        let k = &s.diagnostics.kin;
        let ch = s.controller.channels();
        rec.push((
            s.t,
            k.ye.hypot(k.ze),
            k.xe.abs(),
            s.state[5] - k.u_d,
            [s.command.tau_u, s.command.tau_q, s.command.tau_r],
            core::array::from_fn(|i| ch[i].adaptive),
            core::array::from_fn(|i| ch[i].d),
            core::array::from_fn(|i| ch[i].g),
        ));
    });
    let ok = out.failure.is_none();
    let t: Vec<f64> = rec.iter().map(|r| r.0).collect();
    let end = *t.last().unwrap();
    let before: Vec<usize> = (0..rec.len()).filter(|&k| !case2 || t[k] < ONSET).collect();
    let inside: Vec<bool> = before
        .iter()
        .map(|&k| rec[k].1 < 0.5 && rec[k].2 < 0.5)
        .collect();
    let tb: Vec<f64> = before.iter().map(|&k| t[k]).collect();
    let settling = if ok { settled_from(&tb, &inside) } else { None };
    let tail: Vec<f64> = rec
        .iter()
        .filter(|r| r.0 >= 0.6 * end)
        .map(|r| r.1 * r.1)
        .collect();
    let rms = (tail.iter().sum::<f64>() / tail.len() as f64).sqrt();
    let (mut peak, mut recovery) = (None, None);
    if case2 && ok {
        let after: Vec<usize> = (0..rec.len()).filter(|&k| t[k] >= ONSET).collect();
        peak = Some(after.iter().map(|&k| rec[k].1).fold(0.0, f64::max));
        let ta: Vec<f64> = after.iter().map(|&k| t[k]).collect();
        let ins: Vec<bool> = after.iter().map(|&k| rec[k].1 < 0.5).collect();
        recovery = settled_from(&ta, &ins).map(|b| (b - ONSET).max(0.0));
    }
    // The steady window: the last 40 % of the undisturbed part.
    let t_end = if case2 { ONSET } else { end };
    let win: Vec<_> = rec
        .iter()
        .filter(|r| r.0 >= 0.6 * t_end && r.0 < t_end)
        .collect();
    let share = core::array::from_fn(|i| {
        let a: f64 = win.iter().map(|r| r.5[i]).sum();
        let c: f64 = win.iter().map(|r| r.4[i]).sum();
        (a / c).abs()
    });
    let at = |time: f64| {
        rec.iter()
            .find(|r| r.0 >= time - 1e-9)
            .unwrap_or(rec.last().unwrap())
    };
    let (d0, d1) = (at(0.8 * t_end).6, win.last().map_or([0.0; 3], |r| r.6));
    let d_growth = core::array::from_fn(|i| (d1[i] - d0[i]) / d1[i].max(1e-300));
    Metrics {
        ok,
        settling,
        rms,
        peak,
        recovery,
        u_error: rec.last().unwrap().3.abs(),
        share,
        d_growth,
        g_end: rec.last().unwrap().7,
    }
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or("never".into(), |x| format!("{x:.prec$}"))
}

struct Row {
    dt: f64,
    mis: bool,
    case: usize,
    variant: Variant,
    m: Metrics,
}

fn table(variants: &[Variant], dts: &[f64]) -> Vec<Row> {
    let mut rows = Vec::new();
    for &dt in dts {
        for mis in [false, true] {
            let plant = if mis {
                mismatched()
            } else {
                DoPanParams::DO_PAN
            };
            for case in 0..5 {
                for &variant in variants {
                    let m = simulate(case, variant, plant, dt);
                    rows.push(Row {
                        dt,
                        mis,
                        case,
                        variant,
                        m,
                    });
                }
            }
        }
    }
    eprintln!("| dt [s] | plant | case | adaptation | settling [s] | RMS cross-track, last 40 % [m] | disturbance peak [m] | recovery [s] | final abs(u − u_d) [m/s] | share of the steady command from ξ̂ᵀS + D̂ (u, q, r) | D̂ growth, last 20 % | final ĝ |");
    eprintln!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let m = &r.m;
        eprintln!(
            "| {} | {} | {} | {} | {} | {:.3} | {} | {} | {:.3} | {:.2}, {:.2}, {:.2} | {:.1} %, {:.1} %, {:.1} % | {:.2}, {:.2}, {:.2} |{}",
            r.dt,
            if r.mis { "mismatched" } else { "nominal" },
            CASES[r.case],
            r.variant.name(),
            opt(m.settling, 2),
            m.rms,
            if r.case == 4 { opt(m.peak, 3) } else { "—".into() },
            if r.case == 4 { opt(m.recovery, 2) } else { "—".into() },
            m.u_error,
            m.share[0],
            m.share[1],
            m.share[2],
            100.0 * m.d_growth[0],
            100.0 * m.d_growth[1],
            100.0 * m.d_growth[2],
            m.g_end[0],
            m.g_end[1],
            m.g_end[2],
            if m.ok { "" } else { " failed" }
        );
    }
    rows
}

fn find(rows: &[Row], dt: f64, mis: bool, case: usize, variant: Variant) -> &Metrics {
    &rows
        .iter()
        .find(|r| r.dt == dt && r.mis == mis && r.case == case && r.variant == variant)
        .unwrap()
        .m
}

/// The ablation, asserted:
/// * adaptation on: the mismatched Case 2 settles within 30 s and keeps its
///   disturbance peak ≤ 1.5 m, back within 10 s (dt = 0.05 and 0.01 s);
/// * ξ̂, D̂ frozen is measurably worse on every run: the final surge error
///   (ξ̂ᵀS is the integral action that takes the steady surge load — drag
///   and disturbance, ≈ 350 N; frozen, the proportional term must carry it
///   with u_e = L/(k4 b (1 + ĝ)) ≈ 0.07 m/s) is ≥ 5× larger, and the RMS
///   cross-track (the pitch and yaw loads, ~10³ N m, left to the
///   proportional term as standing rate errors) ≥ 1.5× larger wherever the
///   adaptive run settles;
/// * the adaptation carries the steady load: on the nominal plant ξ̂ᵀS + D̂
///   supply ≥ 90 % of the mean surge command, ≥ 40 % of pitch's, ≥ 60 % of
///   yaw's, and D̂ converges (grows < 2 % over the last 20 % of the steady
///   part) where `practical_si`'s D̂ drifts (> 10 %);
/// * ĝ frozen: on the mismatched plant at dt = 0.05 s Case 1a no longer
///   settles — the ramp of ĝ is what lifts the gain there.
#[test]
fn ablation_of_the_adaptation() {
    use Variant::*;
    let rows = table(&[Adaptive, XiDFrozen, GFrozen, PracticalSi], &[0.05, 0.01]);
    for dt in [0.05, 0.01] {
        for mis in [false, true] {
            let label = format!("dt {dt} mismatched {mis}");
            let case2 = find(&rows, dt, mis, 4, Adaptive);
            assert!(case2.ok, "{label}: case 2 failed");
            assert!(
                case2.settling.is_some_and(|t| t <= 30.0),
                "{label}: case 2 settling {:?}",
                case2.settling
            );
            assert!(
                case2.peak.is_some_and(|p| p <= 1.5),
                "{label}: case 2 peak {:?}",
                case2.peak
            );
            assert!(
                case2.recovery.is_some_and(|r| r <= 10.0),
                "{label}: case 2 recovery {:?}",
                case2.recovery
            );
            for (case, name) in CASES.iter().enumerate() {
                let (a, f) = (
                    find(&rows, dt, mis, case, Adaptive),
                    find(&rows, dt, mis, case, XiDFrozen),
                );
                let l = format!("{label} case {name}");
                assert!(
                    f.u_error >= 5.0 * a.u_error,
                    "{l}: |u - u_d| frozen {} vs {}",
                    f.u_error,
                    a.u_error
                );
                if a.settling.is_some_and(|t| t <= 30.0) {
                    assert!(
                        f.rms >= 1.5 * a.rms,
                        "{l}: RMS frozen {} vs {}",
                        f.rms,
                        a.rms
                    );
                }
                if !mis {
                    assert!(
                        a.share[0] >= 0.9 && a.share[1] >= 0.4 && a.share[2] >= 0.6,
                        "{l}: share {:?}",
                        a.share
                    );
                    assert!(
                        a.d_growth.iter().all(|&g| g < 0.02),
                        "{l}: D-hat growth {:?}",
                        a.d_growth
                    );
                    let si = find(&rows, dt, mis, case, PracticalSi);
                    assert!(
                        si.d_growth.iter().any(|&g| g > 0.10),
                        "{l}: practical_si D-hat growth {:?}",
                        si.d_growth
                    );
                }
            }
        }
    }
    // ĝ: a ramp from ĝ(0) = 1 towards its bound, further on the heavier plant.
    for dt in [0.05, 0.01] {
        for case in 0..5 {
            let (n, m) = (
                find(&rows, dt, false, case, Adaptive),
                find(&rows, dt, true, case, Adaptive),
            );
            let mean = |g: [f64; 3]| g.iter().sum::<f64>() / 3.0;
            assert!(
                n.g_end.iter().all(|&g| g > 1.0 && g <= 1.5),
                "dt {dt} case {case}: {:?}",
                n.g_end
            );
            assert!(
                mean(m.g_end) > mean(n.g_end),
                "dt {dt} case {case}: {:?} vs {:?}",
                m.g_end,
                n.g_end
            );
        }
    }
    let g_frozen = find(&rows, 0.05, true, 0, GFrozen);
    assert!(
        g_frozen.settling.is_none_or(|t| t > 30.0),
        "g frozen: {:?}",
        g_frozen.settling
    );
    // The frozen runs of the mismatched Case 2 at dt = 0.05 s.
    let f = find(&rows, 0.05, true, 4, XiDFrozen);
    eprintln!(
        "xi, D frozen, mismatched case 2, dt 0.05: settling {:?}, peak {:?}",
        f.settling, f.peak
    );
}

/// The retuned values of `FuzzyConfig::PRACTICAL` its doc comment justifies
/// by what happens without them: at ĝ_max = 3 the ramp of ĝ raises the yaw
/// gain of the mismatched Case 2 until it chatters (RMS cross-track over the
/// last 40 % > 1.4× that at 1.5); at ϵ = 0.05 the yaw loop of the nominal
/// Case 2 chatters after the sudden disturbance (> 2× that at ϵ = 0.1).
#[test]
fn the_retuned_values_are_needed() {
    use auv_core::control::FuzzyLaw;
    let with_law = |g_max: f64, boundary: f64| {
        let mut c = FuzzyConfig::PRACTICAL;
        if let FuzzyLaw::CertaintyEquivalent {
            g_max: g,
            boundary: b,
            ..
        } = &mut c.law
        {
            *g = g_max;
            *b = [boundary; 3];
        }
        c
    };
    let rms = |cfg: FuzzyConfig, case: usize, plant: DoPanParams| {
        simulate_with(case, cfg, plant, 0.05).rms
    };
    let (g15, g3) = (
        rms(with_law(1.5, 0.1), 4, mismatched()),
        rms(with_law(3.0, 0.1), 4, mismatched()),
    );
    eprintln!("mismatched case 2: RMS {g15:.4} m at g_max 1.5, {g3:.4} m at 3");
    assert!(g3 > 1.4 * g15);
    let (e10, e05) = (
        rms(with_law(1.5, 0.1), 4, DoPanParams::DO_PAN),
        rms(with_law(1.5, 0.05), 4, DoPanParams::DO_PAN),
    );
    eprintln!("nominal case 2: RMS {e10:.4} m at boundary 0.1, {e05:.4} m at 0.05");
    assert!(e05 > 2.0 * e10);
}
