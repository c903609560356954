//! The fault policy (control::supervisor) and the realistic loop
//! (realistic): hold on a missing or non-finite measurement with the states
//! untouched, stale → safe command after the timeout, invalid dt → error,
//! jitter, recovery after a gap, reset, bumpless start (switching
//! controllers in flight), actuator limits and the robust controller's
//! anti-windup, sensors in the loop.

use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{
    Backstepping, Controller, FaultPolicy, Gains2, Kinematic, Robust, RobustConfig, Status,
    Supervisor,
};
use auv_core::model::{Forces2, Infante, InfanteParams, KinematicCommand, Plant};
use auv_core::path::{Path2, Polynomial};
use auv_core::realistic::{run_realistic, ActuatorLimits2, Ideal, Limited2, SensorConfig, Sensors};
use auv_core::sim::{run, SimConfig};
use auv_core::RunError;
use nalgebra::Vector6;

const DT: f64 = 0.01;

fn table_i() -> Path2 {
    Polynomial::table_i().into()
}

fn x0() -> Vector6<f64> {
    Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0)
}

fn dynamic() -> Backstepping<Path2> {
    Backstepping::new(Infante::infante(), table_i(), Gains2::LS07, 0.0).unwrap()
}

fn misestimated() -> Infante {
    let e = [
        0.3, -0.4, 0.5, -0.3, 0.4, -0.5, 0.35, 0.45, -0.35, 0.5, -0.4, 0.3, -0.45,
    ];
    let a = InfanteParams::INFANTE.to_array();
    Infante::new(InfanteParams::from_array(core::array::from_fn(|i| {
        a[i] * (1.0 + e[i])
    })))
    .unwrap()
}

fn robust_cfg() -> RobustConfig {
    RobustConfig::new(
        Gains2::LS07,
        LJ08_Q_BOUNDS,
        DEFAULT_LAMBDA_P,
        DEFAULT_LAMBDA_D,
    )
}

fn robust() -> Robust<Path2> {
    Robust::new(misestimated(), table_i(), robust_cfg(), 0.0).unwrap()
}

/// The state after `secs` of the nominal dynamic loop from `x0`, and the
/// controller then.
fn fly(secs: f64) -> (Vector6<f64>, Backstepping<Path2>, Forces2) {
    let plant = Infante::infante();
    let mut c = dynamic();
    let mut x = x0();
    let mut cmd = Forces2::default();
    for _ in 0..(secs / DT).round() as usize {
        cmd = c.step(&x, DT).unwrap().0;
        x = plant.step(0.0, &x, &cmd, DT, 1);
    }
    (x, c, cmd)
}

#[test]
fn hold_returns_the_last_command_and_leaves_the_states_untouched() {
    let (x, c, _) = fly(5.0);
    for inner in [0, 1] {
        // Both a dynamic and a robust controller.
        let policy = FaultPolicy::new(1.0, 0.5, Forces2::default()).unwrap();
        let mut bs = Supervisor::new(c.clone(), policy);
        let mut rb = Supervisor::new(robust(), policy);
        let ok = if inner == 0 {
            bs.step(Some(&x), DT).unwrap().command
        } else {
            rb.step(Some(&x), DT).unwrap().command
        };
        let (bs_before, rb_before) = (bs.clone(), rb.clone());
        let mut bad = x;
        bad[4] = f64::NAN;
        let mut inf = x;
        inf[0] = f64::INFINITY;
        for m in [None, Some(&bad), Some(&inf)] {
            let t = if inner == 0 {
                bs.step(m, DT).unwrap()
            } else {
                rb.step(m, DT).unwrap()
            };
            assert_eq!(t.status, Status::Hold);
            assert_eq!(t.command, ok);
        }
        // Nothing of the controllers moved (μ, estimates, switching memory).
        assert_eq!(bs.inner(), bs_before.inner());
        assert_eq!(rb.inner(), rb_before.inner());
        let counts = if inner == 0 { bs.counts() } else { rb.counts() };
        assert_eq!((counts.ok, counts.hold), (1, 3));
    }
}

#[test]
fn past_the_timeout_the_safe_command_and_stale() {
    let (x, c, _) = fly(5.0);
    let safe = Forces2 {
        f: 12.0,
        gamma: -3.0,
    };
    let mut s = Supervisor::new(c, FaultPolicy::new(0.055, 10.0, safe).unwrap());
    let ok = s.step(Some(&x), DT).unwrap().command;
    let statuses: Vec<(Status, Forces2)> = (0..8)
        .map(|_| {
            let t = s.step(None, DT).unwrap();
            (t.status, t.command)
        })
        .collect();
    // 5 ticks (0.05 s ≤ 0.055 s) hold, then stale.
    for (k, (st, cmd)) in statuses.iter().enumerate() {
        if k < 5 {
            assert_eq!((*st, *cmd), (Status::Hold, ok), "tick {k}");
        } else {
            assert_eq!((*st, *cmd), (Status::Stale, safe), "tick {k}");
        }
    }
    assert_eq!(s.counts().stale, 3);
    // A valid measurement ends it (gap 0.09 s < gap limit: no recovery).
    assert_eq!(s.step(Some(&x), DT).unwrap().status, Status::Ok);
    // Before any measurement the held command is the safe one.
    let mut fresh = Supervisor::new(dynamic(), FaultPolicy::new(1.0, 1.0, safe).unwrap());
    let t = fresh.step(None, DT).unwrap();
    assert_eq!((t.status, t.command), (Status::Hold, safe));
}

#[test]
fn invalid_time_steps_are_errors_and_change_nothing() {
    let (x, c, _) = fly(2.0);
    let mut s = Supervisor::new(c, FaultPolicy::default());
    s.step(Some(&x), DT).unwrap();
    let before = s.clone();
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match s.step(Some(&x), dt) {
            Err(RunError::InvalidTimeStep { .. }) => {}
            other => panic!("dt = {dt}: {other:?}"),
        }
        assert!(s.step(None, dt).is_err());
    }
    assert_eq!(s, before);
    // Bad policies are configuration errors naming the field.
    let z = Forces2::<f64>::default();
    assert_eq!(
        FaultPolicy::new(0.0, 1.0, z).unwrap_err().field(),
        "timeout"
    );
    assert_eq!(
        FaultPolicy::new(1.0, f64::NAN, z).unwrap_err().field(),
        "gap_limit"
    );
    let nan = Forces2 {
        f: f64::NAN,
        gamma: 0.0,
    };
    assert_eq!(
        FaultPolicy::new(1.0, 1.0, nan).unwrap_err().field(),
        "safe_command"
    );
    assert!(FaultPolicy::new(f64::INFINITY, f64::INFINITY, z).is_ok());
}

/// LS07 closed loop with the period drawn in [5, 15] ms each tick (the
/// controller gets the actual dt): it converges as with a fixed 10 ms.
#[test]
fn jittery_ticks_converge_like_fixed_ones() {
    let plant = Infante::infante();
    let mut s = Supervisor::new(dynamic(), FaultPolicy::default());
    let mut x = x0();
    let mut t = 0.0;
    let mut k: u64 = 1;
    let mut y1 = f64::NAN;
    while t < 100.0 {
        // A small LCG: deterministic jitter.
        k = k
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let dt = 0.005 + 0.01 * ((k >> 11) as f64 / (1u64 << 53) as f64);
        let tick = s.step(Some(&x), dt).unwrap();
        assert_eq!(tick.status, Status::Ok);
        y1 = tick.diagnostics.y1;
        x = plant.step(t, &x, &tick.command, dt, 1);
        t += dt;
    }
    // Fixed-rate LS07 from (−20, 30) ends below 1e-3 m at 100 s.
    assert!(y1.abs() < 1e-3, "y1 = {y1}");
}

#[test]
fn a_long_gap_recovers_the_target_a_short_one_does_not() {
    for (gap_ticks, recovers) in [(80usize, true), (20, false)] {
        let plant = Infante::infante();
        let mut s = Supervisor::new(
            dynamic(),
            FaultPolicy::new(10.0, 0.5, Forces2::default()).unwrap(),
        );
        let mut x = x0();
        let mut cmd = Forces2::default();
        for k in 0..6500 {
            let meas = if (6000..6000 + gap_ticks).contains(&k) {
                None
            } else {
                Some(&x)
            };
            let t = s.step(meas, DT).unwrap();
            if k == 6000 + gap_ticks {
                if recovers {
                    assert_eq!(t.status, Status::Recovered);
                    // The target re-initialised to the foot of the normal: s1 = 0.
                    assert!(t.diagnostics.s1.abs() < 1e-9, "s1 = {}", t.diagnostics.s1);
                } else {
                    assert_eq!(t.status, Status::Ok);
                    // The target stood still during the 0.2 s gap while the
                    // vehicle moved on at ≈ 1 m/s: s1 ≈ 0.2 m (negative control).
                    assert!(
                        (t.diagnostics.s1 - 0.2).abs() < 0.02,
                        "s1 = {}",
                        t.diagnostics.s1
                    );
                }
            }
            cmd = t.command;
            x = plant.step(0.0, &x, &cmd, DT, 1);
        }
        assert_eq!(s.counts().recovered, recovers as u64);
        let _ = cmd;
    }
}

#[test]
fn reset_restores_the_initial_state() {
    let plant = Infante::infante();
    let fresh = Supervisor::new(robust(), FaultPolicy::default());
    let mut s = fresh.clone();
    let mut x = x0();
    for k in 0..500 {
        let t = s
            .step(if k % 7 == 3 { None } else { Some(&x) }, DT)
            .unwrap();
        x = plant.step(0.0, &x, &t.command, DT, 1);
    }
    assert_ne!(s, fresh);
    s.reset();
    assert_eq!(s, fresh);
}

/// Switching controllers in flight: after 30 s of the dynamic controller,
/// the robust one takes over with a bumpless start from the state and the
/// applied command: its first command equals it, and the run goes on.
#[test]
fn bumpless_start_continues_the_applied_command() {
    let plant = Infante::infante();
    let (mut x, _, applied) = fly(30.0);
    let mut s = Supervisor::new(robust(), FaultPolicy::default());
    // Without it the robust law's first command jumps (negative control).
    let cold = s.clone().step(Some(&x), DT).unwrap().command;
    assert!((cold.gamma - applied.gamma).abs() > 1.0 || (cold.f - applied.f).abs() > 1.0);
    s.start_from(&x, applied).unwrap();
    let first = s.step(Some(&x), DT).unwrap();
    assert!(
        (first.command.f - applied.f).abs() < 1e-9 * applied.f.abs().max(1.0),
        "{first:?} {applied:?}"
    );
    assert!((first.command.gamma - applied.gamma).abs() < 1e-9 * applied.gamma.abs().max(1.0));
    assert!(first.diagnostics.s1.abs() < 1e-9);
    let mut cmd = first.command;
    for _ in 0..3000 {
        x = plant.step(0.0, &x, &cmd, DT, 1);
        cmd = s.step(Some(&x), DT).unwrap().command;
    }
    assert!(s.inner().mu().is_finite());
    assert!(x.iter().all(|v| v.is_finite()));
    // The dynamic and kinematic controllers: the target from the position.
    let mut k = Supervisor::new(
        Kinematic::new(Infante::infante(), table_i(), Gains2::LS07, 0.0).unwrap(),
        FaultPolicy::new(1.0, 1.0, KinematicCommand { u: 1.0, r: 0.0 }).unwrap(),
    );
    k.start_from(&x, KinematicCommand { u: 1.0, r: 0.0 })
        .unwrap();
    assert!(k.step(Some(&x), DT).unwrap().diagnostics.s1.abs() < 1e-9);
    assert!(s
        .start_from(
            &x,
            Forces2 {
                f: f64::NAN,
                gamma: 0.0
            }
        )
        .is_err());
}

/// The realistic loop with ideal sensors and actuators is the plain loop,
/// bit for bit.
#[test]
fn ideal_realistic_run_is_the_plain_run() {
    let plant = Infante::infante();
    let cfg = SimConfig::new(DT, 20.0, 1).unwrap();
    let mut plain = Vec::new();
    let mut c = dynamic();
    run(&plant, &mut c, &x0(), &cfg, |s| {
        plain.push((*s.state, *s.command))
    });
    let mut real = Vec::new();
    let mut sup = Supervisor::new(dynamic(), FaultPolicy::default());
    let mut sensors = Sensors::new(SensorConfig::ideal(), 0);
    let out = run_realistic(
        &plant,
        &mut sup,
        &mut Ideal,
        &mut sensors,
        &x0(),
        &cfg,
        |s| real.push((*s.state, *s.command)),
    );
    assert!(out.failure.is_none());
    assert_eq!(plain, real);
}

/// The robust controller with tight actuator limits: with anti-windup its
/// estimates stay bounded, without it adaptation drifts.
#[test]
fn anti_windup_keeps_the_robust_estimates_bounded() {
    let plant = Infante::infante();
    let cfg = SimConfig::new(DT, 120.0, 1).unwrap();
    let lim = ActuatorLimits2::new(400.0, 150.0, f64::INFINITY, f64::INFINITY).unwrap();
    let mut drift = [0.0; 2];
    for (i, aw) in [true, false].into_iter().enumerate() {
        let mut rc = robust_cfg();
        rc.anti_windup = aw;
        let c = Robust::new(misestimated(), table_i(), rc, 0.0).unwrap();
        let p0 = c.p_hat();
        let mut sup = Supervisor::new(c, FaultPolicy::default());
        let mut act = Limited2::new(lim);
        let mut sensors = Sensors::new(SensorConfig::ideal(), 0);
        let mut worst: f64 = 0.0;
        let mut saturated = 0;
        let out = run_realistic(&plant, &mut sup, &mut act, &mut sensors, &x0(), &cfg, |s| {
            let p = s.controller.p_hat();
            let rel = (0..7)
                .map(|j| ((p[j] - p0[j]) / p0[j]).abs())
                .fold(0.0, f64::max);
            worst = worst.max(rel);
            saturated += (s.applied != s.command) as usize;
        });
        assert!(out.failure.is_none(), "{out:?}");
        assert!(saturated > 100, "the limits must bite: {saturated}");
        drift[i] = worst;
        if aw {
            assert!(sup.inner().frozen()[1] > 0);
        } else {
            assert_eq!(sup.inner().frozen(), [0, 0]);
        }
    }
    eprintln!(
        "largest relative change of p̂: anti-windup {:.3}, unprotected {:.3}",
        drift[0], drift[1]
    );
    assert!(drift[0] < 1.0, "{drift:?}");
    assert!(drift[1] > 3.0 * drift[0], "{drift:?}");
}

/// Sensors in the loop: LS07 with the noise stays bounded; 10 %
/// dropouts are held, the run does not stop.
#[test]
fn noisy_and_dropping_sensors_keep_the_loop_bounded() {
    let plant = Infante::infante();
    let cfg = SimConfig::new(DT, 150.0, 1).unwrap();
    let sigma = [0.1, 0.1, 0.01, 0.02, 0.02, 0.005];
    for (noise, dropout) in [(sigma, 0.0), ([0.0; 6], 0.1)] {
        let mut sup = Supervisor::new(dynamic(), FaultPolicy::default());
        let mut sensors = Sensors::new(SensorConfig::new(noise, 0, dropout).unwrap(), 0);
        let mut worst_late: f64 = 0.0;
        let mut worst_s1: f64 = 0.0;
        let mut holds = 0;
        let out = run_realistic(
            &plant,
            &mut sup,
            &mut Ideal,
            &mut sensors,
            &x0(),
            &cfg,
            |s| {
                if s.t > 100.0 {
                    worst_late = worst_late.max(s.diagnostics.y1.abs());
                    worst_s1 = worst_s1.max(s.diagnostics.s1.abs());
                }
                holds += (s.status == Status::Hold) as u64;
            },
        );
        assert!(out.failure.is_none(), "{out:?}");
        assert_eq!(holds, sup.counts().hold);
        assert_eq!(holds, sensors.dropouts());
        if dropout > 0.0 {
            assert!((1200..1800).contains(&holds), "{holds}");
            assert!(worst_late < 1e-3, "{worst_late}");
            // The target advances over the held ticks too: s1 grows by
            // ≈ 1 cm per held tick and is taken back at once, no steady lag
            // (advancing by the tick's own dt only leaves s1 ≈ 0.1–0.2 m).
            assert!(worst_s1 < 0.05, "{worst_s1}");
        } else {
            assert!(worst_late < 1.0, "{worst_late}");
        }
    }
}

/// The fault policy and the realistic loop in f32 (firmware precision): the
/// same hold/stale behaviour, and LS07 with the noise, 10 % dropouts
/// and limits stays bounded and ends within centimetres of the f64 run.
#[test]
fn f32_supervisor_and_realistic_loop() {
    let plant = Infante::<f32>::infante();
    let path: Path2<f32> = Polynomial::table_i().into();
    let ctrl = Backstepping::new(plant, path, Gains2::ls07(), 0.0).unwrap();
    let safe = Forces2 {
        f: 1.0_f32,
        gamma: 0.0,
    };
    let mut s = Supervisor::new(
        ctrl.clone(),
        FaultPolicy::new(0.055_f32, 0.5, safe).unwrap(),
    );
    let x = Vector6::<f32>::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
    let ok = s.step(Some(&x), 0.01).unwrap().command;
    let mut nan = x;
    nan[2] = f32::NAN;
    assert_eq!(s.step(Some(&nan), 0.01).unwrap().command, ok);
    for _ in 0..5 {
        s.step(None, 0.01).unwrap();
    }
    assert_eq!(s.step(None, 0.01).unwrap().status, Status::Stale);
    assert!(s.step(Some(&x), f32::NAN).is_err());

    let sigma = [0.1, 0.1, 0.01, 0.02, 0.02, 0.005];
    let lim = [2000.0, 2000.0, 1e5, 1e5];
    let end32 = {
        let mut sup = Supervisor::new(ctrl, FaultPolicy::default());
        let mut sensors = Sensors::new(
            SensorConfig::new(sigma.map(|v| v as f32), 1, 0.1).unwrap(),
            0,
        );
        let mut act = Limited2::new(
            ActuatorLimits2::new(lim[0] as f32, lim[1] as f32, lim[2] as f32, lim[3] as f32)
                .unwrap(),
        );
        let cfg = SimConfig::new(0.01_f32, 100.0, 1).unwrap();
        let mut end = [0.0_f32; 2];
        let out = run_realistic(&plant, &mut sup, &mut act, &mut sensors, &x, &cfg, |s| {
            end = [s.state[0], s.state[1]];
        });
        assert!(out.failure.is_none(), "{out:?}");
        assert!(sup.counts().hold > 800);
        end
    };
    let end64 = {
        let plant = Infante::infante();
        let mut sup = Supervisor::new(dynamic(), FaultPolicy::default());
        let mut sensors = Sensors::new(SensorConfig::new(sigma, 1, 0.1).unwrap(), 0);
        let mut act = Limited2::new(ActuatorLimits2::new(lim[0], lim[1], lim[2], lim[3]).unwrap());
        let cfg = SimConfig::new(DT, 100.0, 1).unwrap();
        let mut end = [0.0; 2];
        run_realistic(&plant, &mut sup, &mut act, &mut sensors, &x0(), &cfg, |s| {
            end = [s.state[0], s.state[1]];
        });
        end
    };
    let gap = (end32[0] as f64 - end64[0]).hypot(end32[1] as f64 - end64[1]);
    eprintln!("f32 vs f64 realistic LS07 end position: {gap:.3e} m");
    assert!(gap < 0.05, "{gap}");
}
