//! Nothing allocates in a control tick or an RK4 step: a counting global
//! allocator (test-only; the core itself forbids `unsafe`) watches a few
//! thousand ticks of each controller, and of a whole `sim::run` whose sink
//! writes into preallocated buffers.

use auv_core::control::{Backstepping, Controller, Gains2, Kinematic};
use auv_core::model::{Infante, KinematicInfante, Plant};
use auv_core::path::{Circle, Path2, Polynomial, Spline2};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;
// Per-thread count, so tests running in parallel do not see each other.
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = f();
    (ALLOCATIONS.with(Cell::get) - before, r)
}

#[test]
fn control_ticks_and_rk4_do_not_allocate() {
    let plant = Infante::infante();
    let spline: Path2 = Spline2::new(&[[0.0, 0.0], [30.0, 5.0], [60.0, 0.0], [90.0, -10.0]])
        .unwrap()
        .into();
    for path in [
        Polynomial::table_i().into(),
        Circle::new([0.0, 0.0], 20.0, false).unwrap().into(),
        spline,
    ] {
        let mut dynamic = Backstepping::new(plant, path.clone(), Gains2::LS07, 0.0).unwrap();
        let mut kin = Kinematic::new(plant, path, Gains2::LS07, 0.0).unwrap();
        let kplant = KinematicInfante(plant);
        let (n, ok) = count(|| {
            let mut x = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
            let mut xk = x;
            let mut ok = true;
            for _ in 0..2000 {
                let (f, _) = dynamic.step(&x, 0.01).unwrap();
                x = plant.step(0.0, &x, &f, 0.01, 2);
                let (c, _) = kin.step(&xk, 0.01).unwrap();
                xk = kplant.step(0.0, &xk, &c, 0.01, 1);
                ok &= x.iter().chain(xk.iter()).all(|v| v.is_finite());
            }
            ok
        });
        assert!(ok);
        assert_eq!(n, 0, "{n} allocations in 2000 ticks");
    }
}

#[test]
fn simulation_loop_does_not_allocate() {
    let plant = Infante::infante();
    let mut ctrl =
        Backstepping::new(plant, Path2::from(Polynomial::table_i()), Gains2::LS07, 0.0).unwrap();
    let cfg = SimConfig::new(0.01, 50.0, 1).unwrap();
    let mut y1 = vec![0.0; cfg.samples()];
    let (n, out) = count(|| {
        run(
            &plant,
            &mut ctrl,
            &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
            &cfg,
            |s| y1[s.k] = s.diagnostics.y1,
        )
    });
    assert!(out.failure.is_none());
    assert_eq!(out.samples, cfg.samples());
    assert_eq!(n, 0);
    assert!(y1[cfg.steps].abs() < 0.1);
}

#[test]
fn robust_and_3d_ticks_do_not_allocate() {
    use auv_core::control::{
        AdaptiveFuzzy, FsmcConfig, FuzzyConfig, FuzzySmc, Kinematic3Config, Robust, RobustConfig,
    };
    use auv_core::model::{Disturbance, DoPan, DoPanPlant};
    use auv_core::path::{Helix, Path3, Spline3};

    let plant = Infante::infante();
    let cfg = RobustConfig::new(
        Gains2::LS07,
        [[-0.1051, -0.0526], [-0.2534, -0.0676], [0.5, 0.7]],
        auv_core::control::robust::DEFAULT_LAMBDA_P,
        auv_core::control::robust::DEFAULT_LAMBDA_D,
    );
    let mut robust = Robust::new(plant, Path2::from(Polynomial::table_i()), cfg, 0.0).unwrap();
    let veh = DoPan::do_pan();
    let plant3 = DoPanPlant::new(veh, Disturbance::Z21 { sudden: true }).unwrap();
    let spline: Path3 = Spline3::new(&[
        [0.0, 0.0, 50.0],
        [40.0, 10.0, 55.0],
        [80.0, 0.0, 60.0],
        [120.0, -20.0, 58.0],
    ])
    .unwrap()
    .into();
    let starts = [
        [82.0, -1.0, 51.0, 0.0, 1.6, 3.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 51.0, 0.0, 0.2, 3.0, 0.0, 0.0, 0.0, 0.0],
    ];
    for (path, x30) in [Path3::from(Helix::z21_case2()), spline]
        .into_iter()
        .zip(starts)
    {
        let mut fuzzy = AdaptiveFuzzy::new(path.clone(), FuzzyConfig::PRACTICAL, 0.0).unwrap();
        let fcfg = FsmcConfig {
            kinematic: Kinematic3Config::PRACTICAL,
            ..FsmcConfig::Z21
        };
        let mut fsmc = FuzzySmc::new(veh, path, fcfg, 0.0).unwrap();
        let (n, ok) = count(|| {
            let mut x = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
            let mut x3 = nalgebra::SVector::<f64, 10>::from(x30);
            let mut ok = true;
            for k in 0..1000 {
                let (f, _) = robust.step(&x, 0.01).unwrap();
                x = plant.step(0.0, &x, &f, 0.01, 1);
                let (c, _) = fuzzy.step(&x3, 0.05).unwrap();
                let (c2, _) = fsmc.step(&x3, 0.05).unwrap();
                let _ = c2;
                x3 = plant3.step(k as f64 * 0.05, &x3, &c, 0.05, 1);
                ok &= x.iter().chain(x3.iter()).all(|v| v.is_finite());
            }
            ok
        });
        assert!(ok);
        assert_eq!(n, 0, "{n} allocations in 1000 ticks");
    }
}

#[test]
fn f32_simulation_loop_does_not_allocate() {
    let plant = Infante::<f32>::infante();
    let path: Path2<f32> = Polynomial::table_i().into();
    let mut ctrl = Backstepping::new(plant, path, Gains2::ls07(), 0.0).unwrap();
    let cfg = SimConfig::new(0.01_f32, 50.0, 1).unwrap();
    let mut y1 = vec![0.0_f32; cfg.samples()];
    let (n, out) = count(|| {
        run(
            &plant,
            &mut ctrl,
            &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
            &cfg,
            |s| y1[s.k] = s.diagnostics.y1,
        )
    });
    assert!(out.failure.is_none());
    assert_eq!(out.samples, cfg.samples());
    assert_eq!(n, 0);
    assert!(y1[cfg.steps].abs() < 0.1);
}

/// The LOS ticks (2-D in a current, 3-D on the helix) and the plants in a
/// current do not allocate.
#[test]
fn los_ticks_and_currents_do_not_allocate() {
    use auv_core::control::{Los, Los3, Los3Config, Los3Guidance, LosConfig, LosGuidance};
    use auv_core::model::{Current2, Disturbance, DoPan, DoPanPlant, InCurrent};
    use auv_core::path::{Helix, Path3};

    let plant = InCurrent {
        plant: Infante::infante(),
        current: Current2::constant([0.1, 0.3]).unwrap(),
    };
    let veh = DoPan::do_pan();
    let plant3 = DoPanPlant::new(
        veh,
        Disturbance::Current {
            velocity: [0.0, 0.3, 0.0],
        },
    )
    .unwrap();
    for (g2, g3) in [
        (LosGuidance::Alos, Los3Guidance::Alos),
        (LosGuidance::Ilos, Los3Guidance::Ilos),
        (LosGuidance::PlosCourse, Los3Guidance::Alos),
    ] {
        let cfg = LosConfig {
            guidance: g2,
            ..LosConfig::DEFAULT
        };
        let mut los = Los::new(plant.plant, Path2::from(Polynomial::table_i()), cfg, 0.0).unwrap();
        let cfg3 = Los3Config {
            guidance: g3,
            ..Los3Config::DEFAULT
        };
        let mut los3 = Los3::new(veh, Path3::from(Helix::z21_case2()), cfg3, 0.0).unwrap();
        let (n, ok) = count(|| {
            let mut x = Vector6::new(-2.0, 3.0, 0.0, 1.0, 0.0, 0.0);
            let mut x3 = nalgebra::SVector::<f64, 10>::from([
                90.0, -5.0, 45.0, 0.0, 1.6, 3.0, 0.0, 0.0, 0.0, 0.0,
            ]);
            let mut ok = true;
            for k in 0..1000 {
                let (f, _) = los.step(&x, 0.01).unwrap();
                x = plant.step(k as f64 * 0.01, &x, &f, 0.01, 1);
                let (c, _) = los3.step(&x3, 0.05).unwrap();
                x3 = plant3.step(k as f64 * 0.05, &x3, &c, 0.05, 1);
                ok &= x.iter().chain(x3.iter()).all(|v| v.is_finite());
            }
            ok
        });
        assert!(ok);
        assert_eq!(n, 0, "{g2:?}/{g3:?}: {n} allocations");
    }
}

/// Issue 10: a 10⁶-tick run under realistic conditions (noisy, delayed,
/// dropping sensors; magnitude- and rate-limited actuators; the fault
/// policy) holds its memory flat: not one allocation after construction.
#[test]
fn a_million_realistic_ticks_do_not_allocate() {
    use auv_core::control::{FaultPolicy, Supervisor};
    use auv_core::model::Forces2;
    use auv_core::realistic::{run_realistic, ActuatorLimits2, Limited2, SensorConfig, Sensors};

    let plant = Infante::infante();
    let path: Path2 = Circle::new([0.0, 0.0], 30.0, false).unwrap().into();
    let ctrl = Backstepping::new(plant, path, Gains2::LS07, 0.0).unwrap();
    let mut sup = Supervisor::new(ctrl, FaultPolicy::<Forces2>::default());
    let noise = [0.1, 0.1, 0.01, 0.02, 0.02, 0.005];
    let mut sensors = Sensors::new(
        SensorConfig::new(noise, 2, 0.1)
            .unwrap()
            .with_outages(&[[0.3, 0.6]])
            .unwrap(),
        0,
    );
    let mut act = Limited2::new(ActuatorLimits2::new(2000.0, 2000.0, 1e4, 1e4).unwrap());
    let cfg = SimConfig::new(0.01, 1e4, 1).unwrap();
    assert_eq!(cfg.steps, 1_000_000);
    let mut worst: f64 = 0.0;
    let (n, out) = count(|| {
        run_realistic(
            &plant,
            &mut sup,
            &mut act,
            &mut sensors,
            &Vector6::new(31.0, 0.0, 1.5, 1.0, 0.0, 0.0),
            &cfg,
            |s| {
                if s.t > 100.0 {
                    worst = worst.max((s.state[0].hypot(s.state[1]) - 30.0).abs());
                }
            },
        )
    });
    assert!(out.failure.is_none(), "{out:?}");
    assert_eq!(out.samples, 1_000_001);
    assert_eq!(n, 0, "{n} allocations in 10^6 ticks");
    assert!(worst < 1.0, "distance from the circle up to {worst} m");
    assert!(sup.counts().hold > 90_000);
}

#[test]
fn six_dof_rk4_does_not_allocate() {
    use auv_core::model::{Actuators, Remus100, State6};
    let mut v = Remus100::mss();
    v.current = nalgebra::Vector3::new(0.3, 0.2, 0.05);
    let cmd = Actuators {
        rpm: 1400.0,
        delta_r: 0.2,
        delta_s: -0.05,
    };
    let (n, ok) = count(|| {
        let mut x = State6::zeros();
        x[6] = 2.0;
        for k in 0..500 {
            x = v.step(k as f64 * 0.05, &x, &cmd, 0.05, 1);
        }
        x.iter().all(|v| v.is_finite())
    });
    assert!(ok);
    assert_eq!(n, 0, "{n} allocations in 500 RK4 steps");
}

#[test]
fn actuated_six_dof_rk4_does_not_allocate() {
    use auv_core::model::{Actuated, ActuatorDynamics, Actuators, Remus100, State6};
    let dynamics = ActuatorDynamics {
        rpm_time_constant: 1.0,
        rpm_rate_limit: 200.0,
        fin_time_constant: 0.1,
        fin_rate_limit: 0.3,
    };
    let p = Actuated::new(Remus100::mss(), dynamics).unwrap();
    let cmd = Actuators {
        rpm: 1400.0,
        delta_r: 0.2,
        delta_s: -0.05,
    };
    let mut x6 = State6::zeros();
    x6[6] = 2.0;
    let x0 = p.initial(&x6, &Actuators::default());
    let (n, ok) = count(|| {
        let mut x = x0;
        for k in 0..500 {
            x = p.step(k as f64 * 0.05, &x, &cmd, 0.05, 1);
        }
        x.iter().all(|v| v.is_finite())
    });
    assert!(ok);
    assert_eq!(n, 0, "{n} allocations in 500 actuated RK4 steps");
}

/// Issue 9 item 4: the Z21 controllers in a current, either velocity, through
/// the simulation loop (the plant's water-relative velocity handed beside the
/// state each tick) and the explicit `step_with_water_velocity`: no allocation.
#[test]
fn z21_ticks_with_the_water_velocity_do_not_allocate() {
    use auv_core::control::{
        AdaptiveFuzzy, FsmcConfig, FuzzyConfig, FuzzySmc, Kinematic3Config, VelocityRef,
    };
    use auv_core::model::{Disturbance, DoPan, DoPanPlant, Plant};
    use auv_core::path::{Line3, Path3};
    use auv_core::sim::{run, SimConfig};

    let veh = DoPan::do_pan();
    let plant = DoPanPlant::new(
        veh,
        Disturbance::Current {
            velocity: [0.0, 0.3, 0.0],
        },
    )
    .unwrap();
    let path: Path3 = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into();
    let x0 =
        nalgebra::SVector::<f64, 10>::from([10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0]);
    let fcfg = FsmcConfig {
        kinematic: Kinematic3Config::PRACTICAL,
        ..FsmcConfig::Z21
    };
    for mode in [VelocityRef::Water, VelocityRef::Ground] {
        let mut fuzzy = AdaptiveFuzzy::new(path.clone(), FuzzyConfig::PRACTICAL, 10.0)
            .unwrap()
            .with_velocity(mode);
        let mut fsmc = FuzzySmc::new(veh, path.clone(), fcfg, 10.0)
            .unwrap()
            .with_velocity(mode);
        let cfg = SimConfig::new(0.05, 50.0, 1).unwrap();
        let (n, ok) = count(|| {
            let mut ok = true;
            let out = run(&plant, &mut fuzzy, &x0, &cfg, |s| {
                ok &= s.state.iter().all(|v| v.is_finite())
            });
            ok &= out.failure.is_none();
            let mut x = x0;
            for k in 0..1000 {
                let t = k as f64 * 0.01;
                let nu_r = plant.water_velocity(t, &x).unwrap();
                let (c, _) = fsmc.step_with_water_velocity(&x, &nu_r, 0.01).unwrap();
                x = plant.step(t, &x, &c, 0.01, 1);
                ok &= x.iter().all(|v| v.is_finite());
            }
            ok
        });
        assert!(ok);
        assert_eq!(n, 0, "{mode:?}: {n} allocations");
    }
}
