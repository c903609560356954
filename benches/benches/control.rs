//! Real-time budget of auv-core (criterion).
//!
//! Groups:
//! - `tick`: one control tick of each controller (law + virtual-target update),
//!   the LOS laws (`los_plos`, `los_ilos`, `los_alos`) beside the Lapierre ones;
//!   `tick3d`: the 3-D laws (fuzzy, FSMC, `los3_alos`, `los3_ilos`);
//! - `plant`: one RK4 step of the Infante model over dt = 0.01 s, and of the
//!   6-DOF REMUS 100 (`rk4_remus100_6dof`, h = 0.05 s);
//! - `tick+rk4`: one dynamic-controller tick plus one RK4 step — the per-period
//!   cost of a simulated control loop (budget: ≤ 1 µs on the project's 2-core
//!   development machines; a 100 Hz loop on a microcontroller-class core at
//!   ~1/50 of that speed still spends < 0.5 % of its period);
//! - `scenario`: a whole 300 s run at dt = 0.01 s (30 000 ticks) with samples
//!   recorded, as `auvpath.simulate` does.
//!
//! Run: `cargo bench -p auv-bench`. States are taken from a real trajectory
//! (the LS07 start after 5 s), not from a trivial point.

use auv_core::control::{
    AdaptiveFuzzy, Backstepping, Controller, FsmcConfig, FuzzyConfig, FuzzySmc, Gains2, Kinematic,
    Kinematic3Config, Los, Los3, Los3Config, LosConfig, LosGuidance, Robust, RobustConfig,
};
use auv_core::model::{
    Actuated, ActuatorDynamics, Actuators, Disturbance, DoPan, DoPanPlant, Forces2, Forces3,
    Infante, KinematicInfante, Plant, Remus100, State6,
};
use auv_core::path::{Helix, Path2, Path3, Polynomial};
use auv_core::sim::{run, SimConfig};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector6;
use std::hint::black_box;

fn setup() -> (Infante, Backstepping<Path2>, Vector6<f64>) {
    let plant = Infante::infante();
    let mut ctrl =
        Backstepping::new(plant, Path2::from(Polynomial::table_i()), Gains2::LS07, 0.0).unwrap();
    let cfg = SimConfig::new(0.01, 5.0, 1).unwrap();
    let mut x = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
    run(&plant, &mut ctrl, &x.clone(), &cfg, |s| x = *s.state);
    (plant, ctrl, x)
}

fn ticks(c: &mut Criterion) {
    let (plant, ctrl, x) = setup();
    let mut g = c.benchmark_group("tick");
    let mut dynamic = ctrl.clone();
    g.bench_function("dynamic", |b| {
        b.iter(|| {
            let mu = dynamic.mu();
            let out = dynamic.step(black_box(&x), black_box(0.01));
            dynamic.set_mu(mu);
            out
        })
    });
    let mut kin = Kinematic::new(
        plant,
        Path2::from(Polynomial::table_i()),
        Gains2::LS07,
        ctrl.mu(),
    )
    .unwrap();
    g.bench_function("kinematic", |b| {
        b.iter(|| {
            let out = kin.step(black_box(&x), black_box(0.01));
            kin.reset();
            out
        })
    });
    let rcfg = RobustConfig::new(
        Gains2 {
            u_d: 1.0,
            ..Gains2::LS07
        },
        [[-0.1051, -0.0526], [-0.2534, -0.0676], [0.5, 0.7]],
        auv_core::control::robust::DEFAULT_LAMBDA_P,
        auv_core::control::robust::DEFAULT_LAMBDA_D,
    );
    let robust = Robust::new(plant, Path2::from(Polynomial::table_i()), rcfg, ctrl.mu()).unwrap();
    g.bench_function("robust", |b| {
        b.iter_batched_ref(
            || robust.clone(),
            |c| c.step(black_box(&x), black_box(0.01)),
            criterion::BatchSize::SmallInput,
        )
    });
    for (name, guidance) in [
        ("los_plos", LosGuidance::PlosHeading),
        ("los_ilos", LosGuidance::Ilos),
        ("los_alos", LosGuidance::Alos),
    ] {
        let cfg = LosConfig {
            guidance,
            ..LosConfig::DEFAULT
        };
        let los = Los::new(plant, Path2::from(Polynomial::table_i()), cfg, ctrl.mu()).unwrap();
        g.bench_function(name, |b| {
            b.iter_batched_ref(
                || los.clone(),
                |c| c.step(black_box(&x), black_box(0.01)),
                criterion::BatchSize::SmallInput,
            )
        });
    }
    g.finish();

    // 3-D: the Z21 helix case, from a state on a real trajectory (after 20 s).
    let veh = DoPan::do_pan();
    let plant3 = DoPanPlant::new(veh, Disturbance::Z21 { sudden: true }).unwrap();
    let helix: Path3 = Helix::z21_case2().into();
    let mut fuzzy = AdaptiveFuzzy::new(helix.clone(), FuzzyConfig::PRACTICAL, 0.0).unwrap();
    let mut x3 = nalgebra::SVector::<f64, 10>::from([
        90.0, -5.0, 45.0, -0.785, 2.356, 3.0, 0.0, 0.0, 0.0, 0.0,
    ]);
    run(
        &plant3,
        &mut fuzzy,
        &x3.clone(),
        &SimConfig::new(0.05, 20.0, 1).unwrap(),
        |s| x3 = *s.state,
    );
    let fsmc = FuzzySmc::new(
        veh,
        helix,
        FsmcConfig {
            kinematic: Kinematic3Config::PRACTICAL,
            ..FsmcConfig::Z21
        },
        fuzzy.kinematic().varpi(),
    )
    .unwrap();
    let mut g = c.benchmark_group("tick3d");
    g.bench_function("fuzzy", |b| {
        b.iter_batched_ref(
            || fuzzy.clone(),
            |c| c.step(black_box(&x3), 0.05),
            criterion::BatchSize::SmallInput,
        )
    });
    g.bench_function("fsmc", |b| {
        b.iter_batched_ref(
            || fsmc.clone(),
            |c| c.step(black_box(&x3), 0.05),
            criterion::BatchSize::SmallInput,
        )
    });
    for (name, guidance) in [
        ("los3_alos", auv_core::control::Los3Guidance::Alos),
        ("los3_ilos", auv_core::control::Los3Guidance::Ilos),
    ] {
        let cfg = Los3Config {
            guidance,
            ..Los3Config::DEFAULT
        };
        let los3 = Los3::new(
            veh,
            Path3::from(Helix::z21_case2()),
            cfg,
            fuzzy.kinematic().varpi(),
        )
        .unwrap();
        g.bench_function(name, |b| {
            b.iter_batched_ref(
                || los3.clone(),
                |c| c.step(black_box(&x3), 0.05),
                criterion::BatchSize::SmallInput,
            )
        });
    }
    let cmd3 = Forces3 {
        tau_u: 800.0,
        tau_q: -2000.0,
        tau_r: 3000.0,
    };
    g.bench_function("rk4_do_pan", |b| {
        b.iter(|| plant3.step(100.0, black_box(&x3), black_box(&cmd3), 0.05, 1))
    });
    g.finish();

    let mut g = c.benchmark_group("plant");
    let cmd = Forces2 {
        f: 120.0,
        gamma: -300.0,
    };
    g.bench_function("rk4_infante", |b| {
        b.iter(|| plant.step(0.0, black_box(&x), black_box(&cmd), 0.01, 1))
    });
    g.bench_function("rk4_kinematic", |b| {
        let k = KinematicInfante(plant);
        let kc = auv_core::model::KinematicCommand { u: 1.0, r: 0.05 };
        b.iter(|| k.step(0.0, black_box(&x), black_box(&kc), 0.01, 1))
    });
    // The 6-DOF REMUS 100 (MSS formulation) in a turn, with propeller, fins,
    // cross-flow strips and a current: one RK4 step over 0.05 s (MSS's h).
    let mut remus = Remus100::mss();
    remus.current = nalgebra::Vector3::new(0.3, 0.2, 0.0);
    let x6 = State6::from_iterator([
        5.0, -3.0, 1.0, 0.02, -0.03, 0.8, 2.2, 0.15, -0.05, 0.01, 0.02, 0.15,
    ]);
    let a6 = Actuators {
        rpm: 1400.0,
        delta_r: 0.2,
        delta_s: -0.05,
    };
    g.bench_function("rk4_remus100_6dof", |b| {
        b.iter(|| remus.step(0.0, black_box(&x6), black_box(&a6), 0.05, 1))
    });
    // The same behind actuator dynamics (PVS's lags, a fin rate limit): the
    // 15-state plant, actuator positions integrated with the vehicle.
    let actuated = Actuated::new(
        remus,
        ActuatorDynamics {
            rpm_time_constant: 1.0,
            rpm_rate_limit: f64::INFINITY,
            fin_time_constant: 0.1,
            fin_rate_limit: 0.3,
        },
    )
    .unwrap();
    let x15 = actuated.initial(
        &x6,
        &Actuators {
            rpm: 1300.0,
            delta_r: 0.1,
            delta_s: 0.0,
        },
    );
    g.bench_function("rk4_remus100_6dof_actuated", |b| {
        b.iter(|| actuated.step(0.0, black_box(&x15), black_box(&a6), 0.05, 1))
    });
    g.finish();

    let mut g = c.benchmark_group("tick+rk4");
    let mut dynamic = ctrl.clone();
    g.bench_function("dynamic", |b| {
        b.iter(|| {
            let mu = dynamic.mu();
            let (f, _) = dynamic.step(black_box(&x), 0.01).unwrap();
            dynamic.set_mu(mu);
            plant.step(0.0, &x, &f, 0.01, 1)
        })
    });
    g.finish();
}

fn scenario(c: &mut Criterion) {
    let plant = Infante::infante();
    let ctrl =
        Backstepping::new(plant, Path2::from(Polynomial::table_i()), Gains2::LS07, 0.0).unwrap();
    let cfg = SimConfig::new(0.01, 300.0, 1).unwrap();
    let x0 = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
    let mut g = c.benchmark_group("scenario");
    g.sample_size(20);
    g.bench_function("ls07_dynamic_30000_ticks", |b| {
        b.iter(|| {
            let mut c = ctrl.clone();
            let mut y1 = Vec::with_capacity(cfg.samples());
            run(&plant, &mut c, &x0, &cfg, |s| y1.push(s.diagnostics.y1));
            y1
        })
    });
    g.finish();
}

criterion_group!(benches, ticks, scenario);
criterion_main!(benches);
