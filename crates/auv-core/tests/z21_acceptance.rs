//! Closed-loop acceptance numbers of the Z21 controllers on the 5-DOF Do &
//! Pan plant with the Z21 disturbance (SPEC §7–11, issue 4): the practical
//! adaptive fuzzy configuration on Case 1 (line, four starts) and Case 2
//! (helix, sudden disturbance on 100–105 s) at dt = 0.05 s and 0.01 s, its
//! boundedness at dt = 0.1 s, saturation, the paper configuration's early
//! failure as a status, and the fuzzy SMC baseline against the practical
//! controller.
//!
//! Metrics (computed here from the recorded samples, not by the library):
//! * cross-track error ct = √(y_e² + z_e²) (≥ max(|y_e|, |z_e|), so the
//!   0.5 m criteria are checked in the stricter form);
//! * settling time: the first sample time after which ct < 0.5 m and
//!   |x_e| < 0.5 m hold at every later sample of the window (Case 2: up to
//!   the disturbance onset at 100 s);
//! * steady RMS: RMS of ct over the last 40 % of the run (Case 2: over
//!   60–100 s, 40 % of the undisturbed part, so the disturbance does not
//!   count);
//! * disturbance peak: max ct on [100 s, end]; recovery: the last time
//!   ct ≥ 0.5 m after 100 s, minus 100 s;
//! * saturation fraction: share of ticks whose *commanded* force exceeds a
//!   limit in some channel (the applied force never does: checked);
//! * total variation of τ_r: Σ|τ_r,k+1 − τ_r,k| of the command over the run
//!   (N m; a chattering measure, grows as dt shrinks for a chattering law).
//!
//! Measured values are printed (`cargo test --test z21_acceptance --
//! --nocapture`); the comparison table of the last test goes into the
//! issue note.

use auv_core::control::{
    AdaptiveFuzzy, Controller, Diagnostics3, FlowRates, FsmcConfig, FuzzyConfig, FuzzySmc,
    Kinematic3Config,
};
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Forces3, State3};
use auv_core::path::{Helix, Line3, Path3};
use auv_core::sim::{run, Failure, SimConfig};
use auv_core::RunError;
use std::f64::consts::PI;

/// Saturation limits of Z21 eq. 41 (τ_u, τ_q, τ_r).
const LIMITS: [f64; 3] = [2.0e4, 1.5e4, 1.5e4];
/// u_d of Case 1 and 2 (the configurations' own; checked).
const U_D: f64 = 4.0;
const CASE1_STARTS: [[f64; 3]; 4] = [
    [10.0, 10.0, 55.0],
    [11.0, 11.0, 45.0],
    [9.0, 0.0, 44.0],
    [8.0, -1.0, 56.0],
];
const ONSET: f64 = 100.0;

/// One recorded tick.
#[derive(Clone, Copy)]
struct Rec {
    t: f64,
    xe: f64,
    ct: f64,
    /// u − u_d from the state.
    ue: f64,
    theta: f64,
    cmd: [f64; 3],
    applied: [f64; 3],
    /// Every recorded number (state, command, diagnostics) finite.
    finite: bool,
}

struct Run {
    recs: Vec<Rec>,
    failure: Option<Failure>,
    dt: f64,
}

fn all_finite(x: &State3, c: &Forces3, d: &Diagnostics3) -> bool {
    let k = &d.kin;
    let kin = [
        k.varpi,
        k.xe,
        k.ye,
        k.ze,
        k.psi_e,
        k.theta_e,
        k.psi_app,
        k.theta_app,
        k.alpha,
        k.beta,
        k.alphadot,
        k.betadot,
        k.vt,
        k.sdot,
        k.u_d,
        k.q_d,
        k.r_d,
        k.omega_theta,
        k.omega_psi,
        k.lyapunov,
    ];
    x.iter()
        .chain([c.tau_u, c.tau_q, c.tau_r].iter())
        .chain(kin.iter())
        .chain(d.errors.iter())
        .all(|v| v.is_finite())
}

fn simulate<C>(plant: &DoPanPlant, ctrl: &mut C, x0: &State3, dt: f64, duration: f64) -> Run
where
    C: Controller<10, Command = Forces3, Diagnostics = Diagnostics3>,
{
    let cfg = SimConfig::new(dt, duration, 1).unwrap();
    let mut recs = Vec::with_capacity(cfg.samples());
    let out = run(plant, ctrl, x0, &cfg, |s| {
        let k = &s.diagnostics.kin;
        assert_eq!(k.u_d, U_D);
        let a = plant.applied(s.command);
        recs.push(Rec {
            t: s.t,
            xe: k.xe,
            ct: k.ye.hypot(k.ze),
            ue: s.state[5] - U_D,
            theta: s.state[3],
            cmd: [s.command.tau_u, s.command.tau_q, s.command.tau_r],
            applied: [a.tau_u, a.tau_q, a.tau_r],
            finite: all_finite(s.state, s.command, s.diagnostics),
        });
    });
    assert_eq!(out.samples, recs.len());
    Run {
        recs,
        failure: out.failure,
        dt,
    }
}

impl Run {
    fn end(&self) -> f64 {
        self.recs.last().map_or(0.0, |r| r.t)
    }
    /// First time after which ct < 0.5 and |x_e| < 0.5 for every sample
    /// with t < `until`; None if the last sample before `until` violates it.
    fn settling(&self, until: f64) -> Option<f64> {
        let win: Vec<&Rec> = self.recs.iter().filter(|r| r.t < until).collect();
        let bad = |r: &Rec| !(r.ct < 0.5 && r.xe.abs() < 0.5);
        match win.iter().rposition(|r| bad(r)) {
            None => Some(0.0),
            Some(i) if i + 1 < win.len() => Some(win[i + 1].t),
            Some(_) => None,
        }
    }
    fn rms(&self, from: f64, to: f64) -> f64 {
        let v: Vec<f64> = self
            .recs
            .iter()
            .filter(|r| r.t >= from && r.t <= to)
            .map(|r| r.ct * r.ct)
            .collect();
        (v.iter().sum::<f64>() / v.len() as f64).sqrt()
    }
    fn max_of(&self, from: f64, f: impl Fn(&Rec) -> f64) -> f64 {
        self.recs
            .iter()
            .filter(|r| r.t >= from)
            .map(f)
            .fold(0.0, f64::max)
    }
    /// Last time ≥ `from` with ct ≥ 0.5, minus `from` (0 if none).
    fn recovery(&self, from: f64) -> f64 {
        self.recs
            .iter()
            .filter(|r| r.t >= from && r.ct >= 0.5)
            .map(|r| r.t - from)
            .fold(0.0, f64::max)
    }
    /// Share of ticks with a commanded force beyond a limit.
    fn saturated(&self) -> f64 {
        let n = self
            .recs
            .iter()
            .filter(|r| (0..3).any(|i| r.cmd[i].abs() > LIMITS[i]))
            .count();
        n as f64 / self.recs.len() as f64
    }
    /// Share of ticks with the command beyond the limit, per channel.
    fn saturated_by_channel(&self) -> [f64; 3] {
        core::array::from_fn(|i| {
            let n = self
                .recs
                .iter()
                .filter(|r| r.cmd[i].abs() > LIMITS[i])
                .count();
            n as f64 / self.recs.len() as f64
        })
    }
    fn sat_text(&self) -> String {
        let c = self.saturated_by_channel();
        format!(
            "commanded beyond a limit {:.1} % of ticks (tau_u {:.1} %, tau_q {:.1} %, tau_r {:.1} %)",
            100.0 * self.saturated(),
            100.0 * c[0],
            100.0 * c[1],
            100.0 * c[2]
        )
    }
    fn tv_r(&self) -> f64 {
        self.recs
            .windows(2)
            .map(|w| (w[1].cmd[2] - w[0].cmd[2]).abs())
            .sum()
    }
    /// The invariants every run must keep: one sample per tick, the applied
    /// forces within the limits (and equal to the clamped command), every
    /// sample finite.
    fn check_invariants(&self, label: &str) {
        for (k, r) in self.recs.iter().enumerate() {
            assert!(
                (r.t - k as f64 * self.dt).abs() <= 1e-9,
                "{label}: tick times"
            );
        }
        for r in &self.recs {
            assert!(r.finite, "{label}: non-finite sample at t = {}", r.t);
            for (i, lim) in LIMITS.iter().enumerate() {
                assert!(
                    r.applied[i].abs() <= *lim && r.applied[i] == r.cmd[i].clamp(-lim, *lim),
                    "{label} t = {}: channel {i} command {} applied {}",
                    r.t,
                    r.cmd[i],
                    r.applied[i]
                );
            }
        }
    }
}

fn plant(sudden: bool) -> DoPanPlant {
    DoPanPlant::new(DoPan::do_pan(), Disturbance::Z21 { sudden }).unwrap()
}

fn line() -> Path3 {
    Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into()
}

fn helix() -> Path3 {
    Helix::new([0.0, 0.0], 80.0, 0.2618, 50.0, 0.5)
        .unwrap()
        .into()
}

fn case1_start(p: [f64; 3]) -> State3 {
    State3::from([p[0], p[1], p[2], 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0])
}

fn case2_start() -> State3 {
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
    ])
}

/// A Case 1 run of the adaptive fuzzy controller in `cfg` from start `i`.
fn case1_with(cfg: FuzzyConfig, i: usize, dt: f64) -> Run {
    let s = CASE1_STARTS[i];
    let mut c = AdaptiveFuzzy::new(line(), cfg, s[0]).unwrap();
    simulate(&plant(false), &mut c, &case1_start(s), dt, 100.0)
}

fn case2_with(cfg: FuzzyConfig, dt: f64) -> Run {
    let mut c = AdaptiveFuzzy::new(helix(), cfg, 0.0).unwrap();
    simulate(&plant(true), &mut c, &case2_start(), dt, 200.0)
}

/// The acceptance configuration at dt = 0.05 and 0.01 s is `practical`; the
/// boundedness claim at dt = 0.1 s is `practical_si`'s (the practical
/// configuration fails there: `practical_fails_at_dt_0_1_with_a_status`).
fn config_at(dt: f64) -> FuzzyConfig {
    if dt == 0.1 {
        FuzzyConfig::PRACTICAL_SI
    } else {
        FuzzyConfig::PRACTICAL
    }
}

fn case1_practical(i: usize, dt: f64) -> Run {
    case1_with(config_at(dt), i, dt)
}

fn case2_practical(dt: f64) -> Run {
    case2_with(config_at(dt), dt)
}

fn case2_fsmc(dt: f64, flow_rates: FlowRates) -> Run {
    let cfg = FsmcConfig {
        kinematic: Kinematic3Config {
            flow_rates,
            ..Kinematic3Config::PRACTICAL
        },
        ..FsmcConfig::Z21
    };
    let mut c = FuzzySmc::new(DoPan::do_pan(), helix(), cfg, 0.0).unwrap();
    simulate(&plant(true), &mut c, &case2_start(), dt, 200.0)
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("never".into(), |t| format!("{t:.2} s"))
}

/// Case 1, practical configuration, all four starts, dt = 0.05 s and
/// 0.01 s: ct and |x_e| below 0.5 m within 30 s and staying there; steady
/// RMS of ct over the last 40 s ≤ 0.1 m; |u − u_d| ≤ 0.2 m/s at the end;
/// |θ| < 1.2 rad throughout; the run completes; applied forces within the
/// limits. At dt = 0.1 s every `practical_si` run completes (no failure
/// status, so |θ| stays below the 1.5 rad limit) and stays bounded: ct ≤
/// 3 m after 30 s (measured worst 2.12 m, start c), ≤ 0.2 m for the others
/// (measured 0.13 m).
#[test]
fn case1_practical_meets_the_acceptance_numbers() {
    for dt in [0.05, 0.01, 0.1] {
        for i in 0..4 {
            let r = case1_practical(i, dt);
            let label = format!("case 1 start {i} dt {dt}");
            r.check_invariants(&label);
            assert!(r.failure.is_none(), "{label}: failed {:?}", r.failure);
            assert!((r.end() - 100.0).abs() < 1e-9);
            let settle = r.settling(f64::INFINITY);
            let rms = r.rms(60.0, 100.0);
            let ue = r.recs.last().unwrap().ue;
            let max_th = r.max_of(0.0, |x| x.theta.abs());
            let late = r.max_of(30.0, |x| x.ct);
            eprintln!(
                "{label}: settling {}, steady RMS {rms:.4} m, max ct after 30 s {late:.3} m, final |u - u_d| {:.4} m/s, max |theta| {max_th:.3} rad, {}, TV(tau_r) {:.3e} N m",
                fmt_opt(settle),
                ue.abs(),
                r.sat_text(),
                r.tv_r()
            );
            if dt == 0.1 {
                // Bounded: completed (so |θ| stayed below the 1.5 rad limit)
                // and ct ≤ 3 m after 30 s (practical_si; measured worst
                // 2.12 m, start c, which settles only at 69.6 s); ≤ 0.2 m for
                // the others (measured 0.13 m).
                let bound = if i == 2 { 3.0 } else { 0.2 };
                assert!(late <= bound, "{label}: ct {late} after 30 s");
                continue;
            }
            assert!(max_th < 1.2, "{label}: |theta| reached {max_th}");
            assert!(
                settle.is_some_and(|t| t <= 30.0),
                "{label}: settling {settle:?}"
            );
            assert!(rms <= 0.1, "{label}: steady RMS {rms}");
            assert!(ue.abs() <= 0.2, "{label}: final u - u_d = {ue}");
        }
    }
}

/// Case 2 (helix, sudden disturbance 100–105 s), practical configuration,
/// dt = 0.05 s and 0.01 s: settles (ct, |x_e| < 0.5 m) within 30 s and stays
/// until the onset; peak ct on [100 s, 200 s] ≤ 1.5 m; back below 0.5 m
/// within 10 s of the onset and staying; |θ| < 1.2 rad. At dt = 0.1 s the
/// `practical_si` run completes and stays bounded (ct ≤ 3 m after 30 s;
/// measured 2.04 m, the disturbance peak).
#[test]
fn case2_practical_meets_the_acceptance_numbers() {
    for dt in [0.05, 0.01, 0.1] {
        let r = case2_practical(dt);
        let label = format!("case 2 dt {dt}");
        r.check_invariants(&label);
        assert!(r.failure.is_none(), "{label}: failed {:?}", r.failure);
        let settle = r.settling(ONSET);
        let peak = r.max_of(ONSET, |x| x.ct);
        let rec = r.recovery(ONSET);
        let rms = r.rms(60.0, ONSET);
        let max_th = r.max_of(0.0, |x| x.theta.abs());
        let late = r.max_of(30.0, |x| x.ct);
        eprintln!(
            "{label}: settling {}, steady RMS (60-100 s) {rms:.4} m, disturbance peak {peak:.3} m, recovery {rec:.2} s after onset, max ct after 30 s {late:.3} m, max |theta| {max_th:.3}, {}, TV(tau_r) {:.3e} N m",
            fmt_opt(settle),
            r.sat_text(),
            r.tv_r()
        );
        if dt == 0.1 {
            assert!(late <= 3.0, "{label}: ct {late} after 30 s");
            continue;
        }
        assert!(max_th < 1.2, "{label}: |theta| reached {max_th}");
        assert!(
            settle.is_some_and(|t| t <= 30.0),
            "{label}: settling {settle:?}"
        );
        assert!(peak <= 1.5, "{label}: disturbance peak {peak}");
        assert!(rec <= 10.0, "{label}: recovery {rec} s");
        // The disturbance is felt (the peak is above the steady error).
        assert!(peak > 2.0 * rms, "{label}: peak {peak} vs steady {rms}");
    }
}

/// The practical configuration at dt = 0.1 s: k(1 + ĝ)·dt = 12.3·2·0.1 > 2,
/// the pitch and yaw loops chatter at the control rate and the estimates
/// integrate the chatter. Measured: Case 1 a, b, d and Case 2 end with the
/// pitch past its limit at 62–89 s (reported as a status; the samples before
/// it stand); start c completes but never settles. Each run is held to its
/// own outcome (a failure in [50 s, 95 s] for the four, no settling for c).
#[test]
fn practical_fails_at_dt_0_1_with_a_status() {
    let runs: Vec<(String, bool, Run)> = (0..4)
        .map(|i| {
            (
                format!("case 1 start {i}"),
                i != 2,
                case1_with(FuzzyConfig::PRACTICAL, i, 0.1),
            )
        })
        .chain([(
            "case 2".to_string(),
            true,
            case2_with(FuzzyConfig::PRACTICAL, 0.1),
        )])
        .collect();
    for (label, fails, r) in &runs {
        r.check_invariants(label);
        if *fails {
            let f = r
                .failure
                .unwrap_or_else(|| panic!("practical dt 0.1 {label}: completed"));
            eprintln!("practical dt 0.1 {label}: {} at {:.2} s", f.error, f.t);
            assert!(
                matches!(f.error, auv_core::RunError::PitchLimit { .. }),
                "{label}: {f:?}"
            );
            assert!((50.0..=95.0).contains(&f.t), "{label}: failed at {} s", f.t);
            assert_eq!(
                r.recs.len(),
                f.step,
                "{label}: samples before the failure stand"
            );
        } else {
            assert!(r.failure.is_none(), "{label}: {:?}", r.failure);
            eprintln!(
                "practical dt 0.1 {label}: completed, settling {}",
                fmt_opt(r.settling(f64::INFINITY))
            );
            assert!(
                r.settling(f64::INFINITY).is_none(),
                "{label} settles at 0.1 s"
            );
        }
    }
}

/// The paper configuration (Z21's printed kinematic law, γ = 1, no limit,
/// sign() law in SI units, ĝ unbounded) on Case 1 fails early — with a
/// status, never a NaN in a recorded sample — at dt = 0.05 s and 0.01 s.
/// SPEC §9: in SI units ĝ must grow to ≈ m11 ≈ 10³ and ĝ̇ ∝ ĝ³ escapes
/// (NonFiniteEstimate). The printed *kinematic* law alone (with the
/// practical kinetic law) fails too, through the pitch (SPEC §8: cross terms
/// ~15 rad/s for 5 m errors pitch the vehicle past the limit within ~1 s).
#[test]
fn paper_configuration_fails_early_with_a_status() {
    let printed_kinematics = FuzzyConfig {
        kinematic: Kinematic3Config::Z21,
        ..FuzzyConfig::PRACTICAL_SI
    };
    for (name, cfg) in [
        ("paper config", FuzzyConfig::Z21),
        (
            "printed kinematic law + practical kinetic law",
            printed_kinematics,
        ),
    ] {
        for dt in [0.05, 0.01] {
            for (i, s) in CASE1_STARTS.iter().enumerate() {
                let mut c = AdaptiveFuzzy::new(line(), cfg, s[0]).unwrap();
                let r = simulate(&plant(false), &mut c, &case1_start(*s), dt, 100.0);
                let label = format!("{name}, case 1 start {i}, dt {dt}");
                let f = r.failure.unwrap_or_else(|| panic!("{label}: must fail"));
                let max_th = r.max_of(0.0, |x| x.theta.abs());
                eprintln!(
                    "{label}: failed at t = {:.2} s (step {}): {}; {} samples recorded, max |theta| {max_th:.3}, commanded beyond a limit {:.0} % of ticks",
                    f.t,
                    f.step,
                    f.error,
                    r.recs.len(),
                    100.0 * r.saturated()
                );
                r.check_invariants(&label);
                assert!(f.t <= 5.0, "{label}: failed only at {}", f.t);
                assert_eq!(r.recs.len(), f.step, "samples before the failure stand");
            }
        }
    }
}

/// Fuzzy SMC (Do & Pan nominal model = the plant without disturbance,
/// practical kinematic layer) against the practical adaptive fuzzy
/// controller on Case 2. Printed as the comparison table of the issue note.
///
/// Asserted (what SPEC §10 and the runs justify): at dt = 0.01 s with the
/// filtered flow rates the FSMC completes, settles within 30 s and recovers
/// from the disturbance (bounded: peak ≤ 3 m, back under 0.5 m within 20 s);
/// its disturbance peak is larger than the practical controller's at the
/// same dt; the applied forces stay within the limits in every run.
#[test]
fn fuzzy_smc_against_the_practical_controller_on_case2() {
    struct Row {
        name: String,
        run: Run,
    }
    let rows = vec![
        Row {
            name: "practical dt 0.05".into(),
            run: case2_practical(0.05),
        },
        Row {
            name: "practical dt 0.01".into(),
            run: case2_practical(0.01),
        },
        Row {
            name: "FSMC filtered dt 0.01".into(),
            run: case2_fsmc(0.01, FlowRates::Filtered { t_f: 0.1 }),
        },
        Row {
            name: "FSMC filtered dt 0.05".into(),
            run: case2_fsmc(0.05, FlowRates::Filtered { t_f: 0.1 }),
        },
        Row {
            name: "FSMC IMU dt 0.05".into(),
            run: case2_fsmc(0.05, FlowRates::Imu),
        },
        Row {
            name: "FSMC IMU dt 0.01".into(),
            run: case2_fsmc(0.01, FlowRates::Imu),
        },
    ];
    eprintln!("| controller | settling (s) | steady RMS 60-100 s (m) | peak ct >= 100 s (m) | recovery (s) | max ct 30-100 s (m) | TV(tau_r) (N m) | sat. ticks | status |");
    eprintln!("|---|---|---|---|---|---|---|---|---|");
    for row in &rows {
        let r = &row.run;
        r.check_invariants(&row.name);
        let status = match r.failure {
            None => "completed".to_string(),
            Some(f) => format!(
                "failed at {:.2} s: {} (max ct before: {:.2} m)",
                f.t,
                f.error,
                r.max_of(0.0, |x| x.ct)
            ),
        };
        let steady_max = r
            .recs
            .iter()
            .filter(|x| x.t >= 30.0 && x.t < ONSET)
            .map(|x| x.ct)
            .fold(0.0, f64::max);
        // Windows the run did not reach are "n/a".
        let reached = |t: f64, v: String| if r.end() >= t { v } else { "n/a".into() };
        eprintln!(
            "| {} | {} | {} | {} | {} | {} | {:.3e} | {:.1} % | {} |",
            row.name,
            r.settling(ONSET)
                .map_or("never".into(), |t| format!("{t:.2}")),
            reached(ONSET - 1.0, format!("{:.4}", r.rms(60.0, ONSET))),
            reached(199.0, format!("{:.3}", r.max_of(ONSET, |x| x.ct))),
            reached(199.0, format!("{:.2}", r.recovery(ONSET))),
            reached(ONSET - 1.0, format!("{steady_max:.3}")),
            r.tv_r(),
            100.0 * r.saturated(),
            status
        );
    }
    let (prac, fsmc) = (&rows[1].run, &rows[2].run);
    assert!(fsmc.failure.is_none(), "FSMC dt 0.01: {:?}", fsmc.failure);
    let settle = fsmc.settling(ONSET);
    assert!(
        settle.is_some_and(|t| t <= 30.0),
        "FSMC settling {settle:?}"
    );
    let (pk_f, pk_p) = (fsmc.max_of(ONSET, |x| x.ct), prac.max_of(ONSET, |x| x.ct));
    assert!(pk_f <= 3.0 && fsmc.recovery(ONSET) <= 20.0);
    assert!(pk_f > pk_p, "FSMC peak {pk_f} vs practical {pk_p}");
    // At dt = 0.05 s with filtered derivatives the FSMC does not work (SPEC
    // §10 reports a yaw limit cycle; here a pitch oscillation grows): it
    // fails through the pitch (measured: at 6.05 s), never settled before.
    let slow = &rows[3].run;
    let f = slow.failure.expect("FSMC at dt 0.05 s must fail");
    assert!(
        matches!(f.error, RunError::PitchLimit { .. }) && f.t < 10.0,
        "FSMC dt 0.05: {f:?}"
    );
    assert!(slow.settling(f.t).is_none());
}
