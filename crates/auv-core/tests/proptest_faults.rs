//! Property tests of the step path (issue 10, item 7): 10⁵ random
//! measurements and periods per controller — finite and wild values, NaN,
//! ±∞, huge and tiny magnitudes, non-positive and non-finite dt — through the
//! controller itself and through the fault policy. Never a panic; every
//! output is a finite command or a typed error / status.

use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{
    AdaptiveFuzzy, Backstepping, Controller, FaultPolicy, FiniteCommand, FsmcConfig, FuzzyConfig,
    FuzzySmc, Gains2, Kinematic, Robust, RobustConfig, Status, Supervisor,
};
use auv_core::model::{DoPan, Infante};
use auv_core::path::{Circle, Helix, Path2, Path3, Polynomial, Spline2};
use auv_core::Real;
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Cases × ticks per case = 10⁵ per controller.
const CASES: u32 = 100;
const TICKS: usize = 1000;

/// A tick's inputs drawn from `rng`: a measurement around a plausible state
/// (so the laws are exercised, not only rejected) with wild entries (10 %) mixed in
/// — large and tiny magnitudes, NaN, ±∞, any bit pattern — or none (10 %),
/// and a period that is mostly valid but also 0, negative, NaN, ∞ or huge.
fn draw<const N: usize>(
    rng: &mut Xoshiro256PlusPlus,
    typical: &[f64; N],
) -> (Option<SVector<f64, N>>, f64) {
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let wild = |u: &mut dyn FnMut() -> f64| match (u() * 15.0) as u32 {
        0..=5 => 100.0 * u() - 50.0,
        6 | 7 => 2e6 * u() - 1e6,
        8 => f64::NAN,
        9 => f64::INFINITY,
        10 => f64::NEG_INFINITY,
        11 => 0.0,
        12 => 1e300,
        13 => -1e-300,
        _ => f64::from_bits(((u() * 2f64.powi(32)) as u64) << 32 | (u() * 2f64.powi(32)) as u64),
    };
    let x = if u() < 0.1 {
        None
    } else {
        Some(SVector::from_fn(|i, _| {
            if u() < 0.9 {
                let d = 2.0 * u() - 1.0;
                typical[i] * (1.0 + 0.5 * d) + d
            } else {
                wild(&mut u)
            }
        }))
    };
    let dt = match (u() * 13.0) as u32 {
        0..=7 => 1e-4 + 0.5 * u(),
        8 => 0.0,
        9 => -u(),
        10 => f64::NAN,
        11 => f64::INFINITY,
        _ => 0.5 + 1e4 * u(),
    };
    (x, dt)
}

/// Run every tick through a fresh copy of the controller and through a
/// supervised copy; check the property.
fn check<const N: usize, T: Real, C>(name: &str, make: impl Fn() -> C, typical: [f64; N])
where
    C: Controller<N, T> + Clone,
    C::Command: FiniteCommand + Default,
    C::Diagnostics: Default,
{
    let mut runner = TestRunner::new(Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    });
    // proptest draws the seed of each case's stream of TICKS ticks (a failing
    // case is reported with its seed, reproducible).
    let ran = std::cell::Cell::new(0u64);
    let result = runner.run(&any::<u64>(), |seed| {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        // Drawn in f64, rounded to the controller's precision.
        let seq: Vec<_> = (0..TICKS)
            .map(|_| {
                let (x, dt) = draw(&mut rng, &typical);
                (x.map(|x| x.map(T::c)), T::c(dt))
            })
            .collect();
        let mut raw = make();
        let mut sup = Supervisor::new(
            make(),
            FaultPolicy::new(T::c(0.2), T::c(0.1), C::Command::default()).unwrap(),
        );
        for (x, dt) in &seq {
            if let Some(x) = x {
                match raw.step(x, *dt) {
                    Ok((cmd, _)) => {
                        prop_assert!(cmd.is_finite(), "{name}: non-finite command");
                        ran.set(ran.get() + 1);
                    }
                    Err(_) => {
                        // A typed error; the controller is rebuilt, as a caller would.
                        raw = make();
                    }
                }
            }
            match sup.step(x.as_ref(), *dt) {
                Ok(t) => {
                    prop_assert!(
                        t.command.is_finite(),
                        "{name}: non-finite supervised command"
                    );
                    let valid = x.is_some_and(|x| x.iter().all(|v| v.is_finite()));
                    prop_assert_eq!(
                        valid,
                        matches!(t.status, Status::Ok | Status::Recovered),
                        "{}: status {:?}",
                        name,
                        t.status
                    );
                }
                Err(_) => {
                    prop_assert!(
                        sup.step(None, T::c(0.01)).is_ok(),
                        "{name}: a hold after an error"
                    );
                    sup.reset();
                }
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    // The laws ran on a good share of the ticks (not everything rejected).
    let total = CASES as u64 * TICKS as u64;
    assert!(
        ran.get() > total / 20,
        "{name}: the law ran on {} of {total} ticks",
        ran.get()
    );
}

const STATE2: [f64; 6] = [-20.0, 30.0, 0.3, 1.0, 0.1, 0.05];
const STATE3: [f64; 10] = [5.0, -3.0, 50.0, 0.05, 0.2, 1.5, 0.1, 0.05, 0.01, 0.02];

fn paths2() -> [Path2; 3] {
    [
        Polynomial::table_i().into(),
        Circle::new([0.0, 0.0], 20.0, false).unwrap().into(),
        Spline2::new(&[[0.0, 0.0], [30.0, 5.0], [60.0, 0.0]])
            .unwrap()
            .into(),
    ]
}

#[test]
fn kinematic_never_panics() {
    let p = paths2()[2].clone();
    check(
        "kinematic",
        || Kinematic::new(Infante::infante(), p.clone(), Gains2::LS07, 0.0).unwrap(),
        STATE2,
    );
}

#[test]
fn dynamic_never_panics() {
    for p in paths2().into_iter().take(2) {
        check(
            "dynamic",
            || Backstepping::new(Infante::infante(), p.clone(), Gains2::LS07, 0.0).unwrap(),
            STATE2,
        );
    }
}

#[test]
fn f32_dynamic_and_robust_never_panic() {
    let path: Path2<f32> = Polynomial::table_i().into();
    check(
        "dynamic f32",
        || Backstepping::new(Infante::<f32>::infante(), path.clone(), Gains2::ls07(), 0.0).unwrap(),
        STATE2,
    );
    let cfg = RobustConfig::new(
        Gains2::LS07,
        LJ08_Q_BOUNDS,
        DEFAULT_LAMBDA_P,
        DEFAULT_LAMBDA_D,
    )
    .cast::<f32>();
    check(
        "robust f32",
        || Robust::new(Infante::<f32>::infante(), path.clone(), cfg, 0.0).unwrap(),
        STATE2,
    );
}

#[test]
fn robust_never_panics() {
    let cfg = RobustConfig::new(
        Gains2::LS07,
        LJ08_Q_BOUNDS,
        DEFAULT_LAMBDA_P,
        DEFAULT_LAMBDA_D,
    );
    check(
        "robust",
        || Robust::new(Infante::infante(), paths2()[0].clone(), cfg, 0.0).unwrap(),
        STATE2,
    );
}

#[test]
fn fuzzy_and_fsmc_never_panic() {
    let path: Path3 = Helix::z21_case2().into();
    check(
        "fuzzy",
        || AdaptiveFuzzy::new(path.clone(), FuzzyConfig::PRACTICAL, 0.0).unwrap(),
        STATE3,
    );
    check(
        "fsmc",
        || FuzzySmc::new(DoPan::do_pan(), path.clone(), FsmcConfig::Z21, 0.0).unwrap(),
        STATE3,
    );
}
