//! The fault policy of the 3-D controllers (fuzzy, FSMC, 3-D LOS; issue 10
//! item 4): after a measurement gap beyond the gap limit the virtual target
//! is re-initialised at the foot of the normal from the vehicle
//! (`guidance::project_target`), the error integrals and the rate filters
//! restart and the parameter estimates are kept; the bumpless start makes
//! the first command the applied one. Negative controls: the same runs with
//! recovery disabled (the trait's default, what the 3-D laws did before).

use auv_core::control::{
    AdaptiveFuzzy, Controller, Diagnostics3, FaultPolicy, FsmcConfig, FuzzyConfig, FuzzySmc,
    Kinematic3Config, Los3, Los3Config, Los3Diagnostics, Status, Supervisor,
};
use auv_core::guidance::project_target;
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Forces3, Plant, State3};
use auv_core::path::{Helix, Path, Path3};
use auv_core::{Real, RunError};
use nalgebra::SVector;

/// Z21 Case 2's helix (R = 80 m, c = 0.2618 rad, z0 = 50 m, dz = 0.5 m).
fn helix() -> Path3 {
    Helix::new([0.0, 0.0], 80.0, 0.2618, 50.0, 0.5)
        .unwrap()
        .into()
}

/// A start 2 m off the helix at ϖ = 0, heading along it at 4 m/s.
/// Seconds simulated after the gap.
const AFTER: f64 = 60.0;

fn x0() -> State3 {
    State3::from([82.0, -2.0, 51.0, 0.0, 1.6, 4.0, 0.0, 0.0, 0.0, 0.0])
}

fn fuzzy() -> AdaptiveFuzzy<Path3> {
    AdaptiveFuzzy::new(helix(), FuzzyConfig::PRACTICAL, 0.0).unwrap()
}
/// The FSMC on the practical kinematic layer (on Z21's own, γ = 1 and no
/// rate limit, the vehicle pitches past the limit after the gap, with
/// recovery or without).
fn fsmc() -> FuzzySmc<Path3> {
    let cfg = FsmcConfig {
        kinematic: Kinematic3Config::PRACTICAL,
        ..FsmcConfig::Z21
    };
    FuzzySmc::new(DoPan::do_pan(), helix(), cfg, 0.0).unwrap()
}
fn los3() -> Los3<Path3> {
    Los3::new(DoPan::do_pan(), helix(), Los3Config::DEFAULT, 0.0).unwrap()
}

/// The law's path errors d_e and target ϖ of a tick.
trait PathErrors {
    fn d_e(&self) -> [f64; 3];
    fn varpi(&self) -> f64;
}
impl PathErrors for Diagnostics3 {
    fn d_e(&self) -> [f64; 3] {
        [self.kin.xe, self.kin.ye, self.kin.ze]
    }
    fn varpi(&self) -> f64 {
        self.kin.varpi
    }
}
impl PathErrors for Los3Diagnostics {
    fn d_e(&self) -> [f64; 3] {
        self.signals.d_e
    }
    fn varpi(&self) -> f64 {
        self.varpi
    }
}

/// The controller with recovery disabled: the trait's default `recover`
/// (nothing), everything else delegated.
#[derive(Clone)]
struct NoRecover<C>(C);
impl<T: Real, C: Controller<10, T>> Controller<10, T> for NoRecover<C> {
    type Command = C::Command;
    type Diagnostics = C::Diagnostics;
    fn step(
        &mut self,
        x: &SVector<T, 10>,
        dt: T,
    ) -> Result<(C::Command, C::Diagnostics), RunError> {
        self.0.step(x, dt)
    }
    fn reset(&mut self) {
        self.0.reset()
    }
    fn uses_rates(&self) -> bool {
        self.0.uses_rates()
    }
    fn observe_rates(&mut self, xdot: &SVector<T, 10>) {
        self.0.observe_rates(xdot)
    }
}

/// What a run with one long gap shows.
#[derive(Debug)]
struct GapRun {
    /// The law's |x_e| (m) at the recovered tick: 0 at the foot of the normal.
    xe_at_recovery: f64,
    /// ϖ used by the recovered tick, and the foot of the normal from the
    /// vehicle then (Newton from the tick's ϖ, to convergence).
    varpi: f64,
    foot: f64,
    /// The vehicle's distance to the path at the end of the gap, m.
    drift: f64,
    /// Largest |d_e| of the law over the 10 s before the gap (its steady
    /// level), over the [`AFTER`] s after the gap, and over their last 10 s (m).
    max_before: f64,
    max_after: f64,
    max_late: f64,
    /// Largest true distance to the path over the last 10 s, m.
    dist_late: f64,
    /// The error that stopped the run (time, error), if one did.
    failure: Option<(f64, RunError)>,
}

/// `sup` on the Do & Pan plant from [`x0`] for `before` s, then a gap of
/// `gap` s (no measurement: held, then the zero safe command, so the vehicle
/// coasts off the helix), then [`AFTER`] s with measurements.
fn gap_run<C>(mut sup: Supervisor<C, 10>, dt: f64, before: f64, gap: f64) -> GapRun
where
    C: Controller<10, Command = Forces3>,
    C::Diagnostics: PathErrors + Default,
{
    let plant = DoPanPlant::new(DoPan::do_pan(), Disturbance::None).unwrap();
    let path = helix();
    let mut x = x0();
    let n = ((before + gap + AFTER) / dt).round() as usize;
    let (start, end) = (
        (before / dt).round() as usize,
        ((before + gap) / dt).round() as usize,
    );
    let mut varpi_true = 0.0;
    let mut out = GapRun {
        xe_at_recovery: f64::NAN,
        varpi: f64::NAN,
        foot: f64::NAN,
        drift: f64::NAN,
        max_before: 0.0,
        max_after: 0.0,
        max_late: 0.0,
        dist_late: 0.0,
        failure: None,
    };
    for k in 0..n {
        let t = k as f64 * dt;
        let p = [x[0], x[1], x[2]];
        varpi_true = project_target(&path, p, varpi_true).unwrap();
        let dist = (path.point(varpi_true).p - nalgebra::Vector3::from(p)).norm();
        let meas = (k < start || k >= end).then_some(x);
        let tick = match sup.step(meas.as_ref(), dt) {
            Ok(tick) => tick,
            Err(e) => {
                out.failure = Some((t, e));
                break;
            }
        };
        if k == end {
            assert_eq!(tick.status, Status::Recovered, "tick {k}");
            out.drift = dist;
            out.xe_at_recovery = tick.diagnostics.d_e()[0].abs();
            out.varpi = tick.diagnostics.varpi();
            // The foot of the normal, to convergence from the tick's ϖ.
            let mut foot = out.varpi;
            for _ in 0..5 {
                foot = project_target(&path, p, foot).unwrap();
            }
            out.foot = foot;
        } else if k < start {
            assert_eq!(tick.status, Status::Ok, "tick {k}");
            if t >= before - 10.0 {
                let e = tick.diagnostics.d_e();
                out.max_before = out
                    .max_before
                    .max((e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt());
            }
        }
        if k >= end {
            let e = tick.diagnostics.d_e();
            let norm = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
            out.max_after = out.max_after.max(norm);
            if t >= before + gap + AFTER - 10.0 {
                out.max_late = out.max_late.max(norm);
                out.dist_late = out.dist_late.max(dist);
            }
        }
        x = plant.step(t, &x, &tick.command, dt, 1);
    }
    out
}

/// Timeout 1 s, gap limit 0.5 s, and a safe command that cruises straight
/// on: the surge force that holds u = 4 m/s against the model's drag, no
/// moments. During a long gap the vehicle leaves the helix along its tangent.
fn policy() -> FaultPolicy<Forces3> {
    let model = DoPan::do_pan();
    let cruise = State3::from([0.0, 0.0, 50.0, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 0.0]);
    let drag = model.kinetics(&cruise, &Forces3::default(), &[0.0; 5])[0];
    let safe = Forces3 {
        tau_u: -drag * model.params().m11,
        ..Forces3::default()
    };
    FaultPolicy::new(1.0, 0.5, safe).unwrap()
}

/// One long gap (6 s: 1 s held, then 5 s of the safe command while the
/// vehicle cruises straight off the helix) after 60 s on the path, per controller: with
/// recovery the recovered tick's target is the foot of the normal (x_e = 0,
/// ϖ the projection), and the errors converge again; without it the target
/// is stale (|x_e| of metres) and the errors are measurably worse, or the
/// run stops.
#[test]
fn a_long_gap_reinitialises_the_target_and_the_errors_converge() {
    let (before, gap) = (60.0, 6.0);
    let mut report = Vec::new();
    let mut rows = Vec::new();
    let mut check = |name: &str, with: GapRun, without: GapRun| {
        eprintln!("{name}: with recovery {with:?}");
        eprintln!("{name}: without recovery {without:?}");
        assert!(with.failure.is_none(), "{name}: {:?}", with.failure);
        // The vehicle drifted off the path during the gap.
        assert!(with.drift > 1.0, "{name}: drift {}", with.drift);
        // The target at the foot of the normal, to the projection's precision.
        assert!(
            with.xe_at_recovery < 1e-9,
            "{name}: x_e {}",
            with.xe_at_recovery
        );
        assert!(
            (with.varpi - with.foot).abs() < 1e-9,
            "{name}: {} vs {}",
            with.varpi,
            with.foot
        );
        // The errors converge again, to the law's steady level before the gap
        // (the 3-D LOS keeps a steady offset on the helix).
        let steady = 0.05 + 1.5 * with.max_before;
        assert!(
            with.max_late < steady,
            "{name}: late |d_e| {} vs {steady}",
            with.max_late
        );
        assert!(
            with.dist_late < steady,
            "{name}: late distance {}",
            with.dist_late
        );
        // Negative control: without recovery the target is stale…
        assert!(
            without.xe_at_recovery > 5.0,
            "{name}: stale x_e {}",
            without.xe_at_recovery
        );
        assert!((without.varpi - without.foot).abs() > 0.2, "{name}");
        // … and the law's errors after the gap are measurably worse, or the
        // run stops.
        let worse = match without.failure {
            Some((t, e)) => format!("the run stops at t = {t:.2} s ({e:?})"),
            None => {
                assert!(
                    without.max_after > 2.0 * with.max_after,
                    "{name}: {} vs {}",
                    without.max_after,
                    with.max_after
                );
                format!("{:.2} m", without.max_after)
            }
        };
        let cells = [
            with.drift,
            without.xe_at_recovery,
            with.max_after,
            if without.failure.is_some() {
                f64::NAN
            } else {
                without.max_after
            },
            with.max_late,
            with.max_before,
        ];
        rows.push((name.to_string(), cells));
        report.push(format!(
            "{name}: drift {:.2} m; stale |x_e| {:.1} m without recovery, {:.0e} m with; max |d_e| after the gap {:.2} m with recovery ({:.1e} m in the last 10 s, {:.1e} m before the gap), without: {worse}",
            with.drift, without.xe_at_recovery, with.xe_at_recovery, with.max_after, with.max_late, with.max_before
        ));
    };
    let dt = 0.05;
    check(
        "fuzzy (practical)",
        gap_run(Supervisor::new(fuzzy(), policy()), dt, before, gap),
        gap_run(
            Supervisor::new(NoRecover(fuzzy()), policy()),
            dt,
            before,
            gap,
        ),
    );
    check(
        "FSMC",
        gap_run(Supervisor::new(fsmc(), policy()), 0.01, before, gap),
        gap_run(
            Supervisor::new(NoRecover(fsmc()), policy()),
            0.01,
            before,
            gap,
        ),
    );
    check(
        "ALOS",
        gap_run(Supervisor::new(los3(), policy()), dt, before, gap),
        gap_run(
            Supervisor::new(NoRecover(los3()), policy()),
            dt,
            before,
            gap,
        ),
    );
    for line in report {
        eprintln!("{line}");
    }
    docs_table(&rows);
}

/// docs/realistic.md's long-gap table, cell by cell at the precision it
/// prints (its decimals, or two significant digits as `2.6e-6`); `stops`
/// where the run without recovery stopped (NaN here).
fn docs_table(rows: &[(String, [f64; 6])]) {
    let doc = include_str!("../../../docs/realistic.md");
    let start = doc
        .find("| 3-D controller | off the path")
        .expect("the long-gap table in docs/realistic.md");
    let table: Vec<&str> = doc[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert_eq!(table.len(), rows.len(), "rows of the docs table");
    for (name, values) in rows {
        let line = table
            .iter()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .unwrap_or_else(|| panic!("no row {name} in docs/realistic.md"));
        let cells: Vec<&str> = line
            .trim_matches('|')
            .split('|')
            .map(str::trim)
            .skip(1)
            .collect();
        assert_eq!(cells.len(), values.len(), "{name}");
        for (cell, &v) in cells.iter().zip(values) {
            let printed = if *cell == "stops" {
                if v.is_nan() {
                    "stops".to_string()
                } else {
                    format!("{v}")
                }
            } else if let Some((mantissa, _)) = cell.split_once('e') {
                let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len());
                format!("{v:.decimals$e}")
            } else {
                let decimals = cell.split_once('.').map_or(0, |(_, d)| d.len());
                format!("{v:.decimals$}")
            };
            assert_eq!(&printed, cell, "{name}: docs {cell}, measured {v}");
        }
    }
}

/// `ctrl` stepped on the plant for `secs` from [`x0`] (no faults): the
/// controller and the state then.
fn flown<C: Controller<10, Command = Forces3>>(mut ctrl: C, dt: f64, secs: f64) -> (C, State3) {
    let plant = DoPanPlant::new(DoPan::do_pan(), Disturbance::None).unwrap();
    let mut x = x0();
    for k in 0..(secs / dt).round() as usize {
        let (cmd, _) = ctrl.step(&x, dt).unwrap();
        x = plant.step(k as f64 * dt, &x, &cmd, dt, 1);
    }
    (ctrl, x)
}

/// The same state 20 m further along y (the vehicle moved on, the target
/// did not).
fn moved(x: &State3) -> State3 {
    let mut y = *x;
    y[1] += 20.0;
    y
}

/// What `recover` resets and keeps, per controller (module docs): the
/// target at the foot of the normal, the error integrals and rate filters
/// restarted, the parameter estimates untouched.
#[test]
fn recover_resets_the_integrators_and_filters_and_keeps_the_estimates() {
    let path = helix();
    let foot = |x: &State3, seed: f64| {
        let mut m = seed;
        for _ in 0..5 {
            m = project_target(&path, [x[0], x[1], x[2]], m).unwrap();
        }
        m
    };
    let dt = 0.05;
    // Fuzzy: ξ̂, D̂, ĝ kept; the next tick's α̇, β̇ are 0 (filters restarted).
    let (mut c, x) = flown(fuzzy(), dt, 20.0);
    let y = moved(&x);
    let channels = *c.channels();
    c.recover(&y).unwrap();
    assert_eq!(*c.channels(), channels);
    let (_, d) = c.step(&y, dt).unwrap();
    assert!((d.kin.varpi - foot(&y, d.kin.varpi)).abs() < 1e-9 && d.kin.xe.abs() < 1e-9);
    assert_eq!((d.kin.alphadot, d.kin.betadot), (0.0, 0.0));
    // Negative control: without recovery the target is where it was.
    let (mut c, x) = flown(fuzzy(), dt, 20.0);
    let (_, d) = c.step(&moved(&x), dt).unwrap();
    assert!(d.kin.xe.abs() > 5.0, "{:?}", d.kin);

    // FSMC: ξ̂ kept.
    let (mut c, x) = flown(fsmc(), 0.01, 20.0);
    let xi = c.xi();
    c.recover(&moved(&x)).unwrap();
    assert_eq!(c.xi(), xi);

    // 3-D LOS: integrals 0, ṙ_d = q̇_d = 0 on the next tick, estimates kept.
    let (mut c, x) = flown(los3(), dt, 20.0);
    let y = moved(&x);
    let est = c.estimates();
    assert!(
        c.integrals().iter().any(|v| v.abs() > 1e-5),
        "{:?}",
        c.integrals()
    );
    c.recover(&y).unwrap();
    assert_eq!((c.integrals(), c.estimates()), ([0.0; 2], est));
    assert!((c.varpi() - foot(&y, c.varpi())).abs() < 1e-9);
    let (_, d) = c.step(&y, dt).unwrap();
    assert_eq!((d.r_d_dot, d.q_d_dot, d.estimates), (0.0, 0.0, est));
    assert!(d.signals.d_e[0].abs() < 1e-9);
}

/// Bumpless start of a controller switched in during flight: the first
/// command at the state is the applied one (the 3-D LOS: τ_q, τ_r, its
/// integrators; τ_u has no state and is the law's). Negative control: the
/// plain recovery's first command is far from it.
#[test]
fn bumpless_start_continues_the_applied_command() {
    let applied = Forces3 {
        tau_u: 900.0,
        tau_q: -150.0,
        tau_r: 220.0,
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
    let far = |a: &Forces3| {
        (a.tau_q - applied.tau_q).abs() > 10.0 && (a.tau_r - applied.tau_r).abs() > 10.0
    };
    fn first<C: Controller<10, Command = Forces3>>(
        mut c: C,
        x: &State3,
        applied: &Forces3,
        bumpless: bool,
    ) -> Forces3 {
        if bumpless {
            c.bumpless_start(x, applied).unwrap();
        } else {
            c.recover(x).unwrap();
        }
        c.step(x, 0.05).unwrap().0
    }
    let (_, x) = flown(fuzzy(), 0.05, 20.0);
    let x = moved(&x);

    let cmd = first(fuzzy(), &x, &applied, true);
    assert!(
        close(cmd.tau_u, applied.tau_u)
            && close(cmd.tau_q, applied.tau_q)
            && close(cmd.tau_r, applied.tau_r),
        "fuzzy {cmd:?}"
    );
    assert!(far(&first(fuzzy(), &x, &applied, false)));

    let cmd = first(fsmc(), &x, &applied, true);
    assert!(
        close(cmd.tau_u, applied.tau_u)
            && close(cmd.tau_q, applied.tau_q)
            && close(cmd.tau_r, applied.tau_r),
        "FSMC {cmd:?}"
    );
    assert!(far(&first(fsmc(), &x, &applied, false)));

    let cmd = first(los3(), &x, &applied, true);
    assert!(
        close(cmd.tau_q, applied.tau_q) && close(cmd.tau_r, applied.tau_r),
        "LOS {cmd:?}"
    );
    let plain = first(los3(), &x, &applied, false);
    assert!(far(&plain));
    assert_eq!(cmd.tau_u, plain.tau_u);
}

/// The same recovery in f32 (the firmware precision): 30 s on the helix, a
/// 3 s gap (held, then the zero safe command), then the recovered tick's
/// target is the foot of the normal to the f32 rounding of the coordinates
/// (|x_e| ≤ 4 ε (1 + |p|₁) ≈ 1e-4 m); recovery disabled, it is metres off.
#[test]
fn f32_controllers_recover_at_the_foot_of_the_normal() {
    type F = f32;
    fn xe_after_gap<C>(ctrl: C, dt: F) -> F
    where
        C: Controller<10, F, Command = Forces3<F>>,
        C::Diagnostics: Default + Copy,
        C::Diagnostics: Into<[F; 3]>,
    {
        let plant = DoPanPlant::<F>::new(DoPan::do_pan(), Disturbance::None).unwrap();
        let policy = FaultPolicy::new(1.0, 0.5, Forces3::default()).unwrap();
        let mut sup = Supervisor::new(ctrl, policy);
        let mut x: SVector<F, 10> = x0().map(|v| v as F);
        let (start, end) = ((30.0 / dt).round() as usize, (33.0 / dt).round() as usize);
        for k in 0..=end {
            let meas = (k < start || k >= end).then_some(x);
            let tick = sup.step(meas.as_ref(), dt).unwrap();
            if k == end {
                assert_eq!(tick.status, Status::Recovered);
                return tick.diagnostics.into()[0].abs();
            }
            x = plant.step(k as F * dt, &x, &tick.command, dt, 1);
        }
        unreachable!()
    }
    let helix = || Helix::<F>::new([0.0, 0.0], 80.0, 0.2618, 50.0, 0.5).unwrap();
    let fz = || AdaptiveFuzzy::new(helix(), FuzzyConfig::PRACTICAL.cast(), 0.0).unwrap();
    let fs = || {
        let cfg = FsmcConfig {
            kinematic: Kinematic3Config::PRACTICAL,
            ..FsmcConfig::Z21
        };
        FuzzySmc::new(DoPan::<F>::do_pan(), helix(), cfg.cast(), 0.0).unwrap()
    };
    let lo = || {
        Los3::new(
            DoPan::<F>::do_pan(),
            helix(),
            Los3Config::DEFAULT.cast(),
            0.0,
        )
        .unwrap()
    };
    let tol = 4.0 * F::EPSILON * (1.0 + 80.0 + 80.0 + 60.0);
    let results = [
        (
            "fuzzy",
            xe_after_gap(D(fz()), 0.05),
            xe_after_gap(D(NoRecover(fz())), 0.05),
        ),
        (
            "FSMC",
            xe_after_gap(D(fs()), 0.01),
            xe_after_gap(D(NoRecover(fs())), 0.01),
        ),
        (
            "ALOS",
            xe_after_gap(L(lo()), 0.05),
            xe_after_gap(L(NoRecover(lo())), 0.05),
        ),
    ];
    for (name, with, without) in results {
        eprintln!("f32 {name}: |x_e| at the recovered tick {with:.1e} m with recovery, {without:.2} m without");
        assert!(with <= tol, "{name}: {with} > {tol}");
        assert!(without > 1.0, "{name}: {without}");
    }
}

/// A 3-D controller whose diagnostics give x_e, y_e, z_e (the f32 test's
/// adapters: `D` for the Lapierre-layer laws, `L` for the LOS).
struct D<C>(C);
struct L<C>(C);
#[derive(Clone, Copy, Default)]
struct De([f32; 3]);
impl From<De> for [f32; 3] {
    fn from(d: De) -> [f32; 3] {
        d.0
    }
}
impl<C: Controller<10, f32, Diagnostics = Diagnostics3<f32>>> Controller<10, f32> for D<C> {
    type Command = C::Command;
    type Diagnostics = De;
    fn step(&mut self, x: &SVector<f32, 10>, dt: f32) -> Result<(C::Command, De), RunError> {
        let (c, d) = self.0.step(x, dt)?;
        Ok((c, De([d.kin.xe, d.kin.ye, d.kin.ze])))
    }
    fn reset(&mut self) {
        self.0.reset()
    }
    fn recover(&mut self, x: &SVector<f32, 10>) -> Result<(), RunError> {
        self.0.recover(x)
    }
}
impl<C: Controller<10, f32, Diagnostics = Los3Diagnostics<f32>>> Controller<10, f32> for L<C> {
    type Command = C::Command;
    type Diagnostics = De;
    fn step(&mut self, x: &SVector<f32, 10>, dt: f32) -> Result<(C::Command, De), RunError> {
        let (c, d) = self.0.step(x, dt)?;
        Ok((c, De(d.signals.d_e)))
    }
    fn reset(&mut self) {
        self.0.reset()
    }
    fn recover(&mut self, x: &SVector<f32, 10>) -> Result<(), RunError> {
        self.0.recover(x)
    }
}
