//! The velocity of the 3-D Z21 controllers in a current (SPEC §13, issue 9
//! item 4): `velocity = "water"` (the default) guides on the water-relative
//! ν_r = ν − R_IBᵀV_c, `"ground"` on the 5-DOF state's ν (over ground); the
//! kinetic layer uses ν_r in both. Without a current both are the law as
//! before, bit for bit; on Z21 Case 1 in a 0.3 m/s current across the line
//! the water mode keeps the steady offset its kinematic law's equilibrium
//! predicts and the ground mode converges.
//!
//! Measured values are printed (`cargo test --test current3 -- --nocapture`).

use auv_core::control::{
    AdaptiveFuzzy, Controller, Diagnostics3, FsmcConfig, FuzzyConfig, FuzzySmc, Kinematic3Config,
    VelocityRef,
};
use auv_core::guidance::three::sin_difference_quotient;
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Forces3, Plant, State3};
use auv_core::path::{Line3, Path3};
use auv_core::sim::{run, SimConfig};

/// The current across the Case 1 line (NED, m/s): V⊥ = 0.3 m/s east.
const CROSS: [f64; 3] = [0.0, 0.3, 0.0];
/// The control period of the fuzzy runs (Z21's); the FSMC runs at 0.01 s (at
/// 0.05 s its pitch runs away on Case 1, as the bundled `z21_case1_a_fsmc` says).
const DT: f64 = 0.05;
const DT_FSMC: f64 = 0.01;

fn line() -> Path3 {
    Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into()
}

/// Z21 Case 1, start a (η0 = [10, 10, 55, 0, 0], ν0 = [3, 0, 0, 0, 0]).
fn start() -> State3 {
    State3::from([10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0])
}

fn plant(d: Disturbance) -> DoPanPlant {
    DoPanPlant::new(DoPan::do_pan(), d).unwrap()
}

fn fuzzy(mode: VelocityRef) -> AdaptiveFuzzy<Path3> {
    AdaptiveFuzzy::new(line(), FuzzyConfig::PRACTICAL, 10.0)
        .unwrap()
        .with_velocity(mode)
}

fn fsmc(mode: VelocityRef) -> FuzzySmc<Path3> {
    let cfg = FsmcConfig {
        kinematic: Kinematic3Config::PRACTICAL,
        ..FsmcConfig::Z21
    };
    FuzzySmc::new(DoPan::do_pan(), line(), cfg, 10.0)
        .unwrap()
        .with_velocity(mode)
}

/// Every tick's (state, command, diagnostics) of a run.
fn record<C>(
    p: &DoPanPlant,
    c: &mut C,
    dt: f64,
    duration: f64,
) -> Vec<(State3, Forces3, Diagnostics3)>
where
    C: Controller<10, Command = Forces3, Diagnostics = Diagnostics3>,
{
    let cfg = SimConfig::new(dt, duration, 1).unwrap();
    let mut out = Vec::with_capacity(cfg.samples());
    let o = run(p, c, &start(), &cfg, |s| {
        out.push((*s.state, *s.command, *s.diagnostics))
    });
    assert!(o.failure.is_none(), "{:?}", o.failure);
    out
}

/// Without a current the plant hands no water velocity, and both modes of
/// both controllers give the runs of the law as it was (the state's ν in
/// both layers), bit for bit; `step_with_water_velocity(x, ν)` is `step(x)`.
#[test]
fn without_a_current_both_modes_are_the_law_as_before() {
    for d in [Disturbance::None, Disturbance::Z21 { sudden: false }] {
        let p = plant(d);
        assert_eq!(p.water_velocity(0.0, &start()), None);
        let water = record(&p, &mut fuzzy(VelocityRef::Water), DT, 30.0);
        let ground = record(&p, &mut fuzzy(VelocityRef::Ground), DT, 30.0);
        assert_eq!(water, ground);
        let water = record(&p, &mut fsmc(VelocityRef::Water), DT_FSMC, 30.0);
        let ground = record(&p, &mut fsmc(VelocityRef::Ground), DT_FSMC, 30.0);
        assert_eq!(water, ground);
    }
    // The explicit call with the state's own velocity is the plain step.
    let (mut a, mut b) = (fuzzy(VelocityRef::Water), fuzzy(VelocityRef::Water));
    let (mut c, mut d) = (fsmc(VelocityRef::Ground), fsmc(VelocityRef::Ground));
    let p = plant(Disturbance::Z21 { sudden: false });
    let mut x = start();
    for k in 0..400 {
        let nu = [x[5], x[6], x[7]];
        let one = a.step(&x, DT).unwrap();
        assert_eq!(one, b.step_with_water_velocity(&x, &nu, DT).unwrap());
        assert_eq!(
            c.step(&x, DT).unwrap(),
            d.step_with_water_velocity(&x, &nu, DT).unwrap()
        );
        x = p.step(k as f64 * DT, &x, &one.0, DT, 1);
    }
    // A non-finite water velocity is a typed status, in either mode.
    for mode in [VelocityRef::Water, VelocityRef::Ground] {
        let e = fuzzy(mode).step_with_water_velocity(&start(), &[f64::NAN, 0.0, 0.0], DT);
        assert_eq!(e.unwrap_err(), auv_core::RunError::NonFiniteState);
        let e = fsmc(mode).step_with_water_velocity(&start(), &[0.0, f64::NAN, 0.0], DT);
        assert_eq!(e.unwrap_err(), auv_core::RunError::NonFiniteState);
    }
}

/// The water mode's steady cross-track offset on a straight line in a
/// current V⊥ across it (SPEC §8's yaw law seeing the water-relative
/// velocity). Holding the line over ground, the water-relative velocity
/// points at ψ_e = −asin(V⊥/v_t) and its layer sees ẏ_e = v_t sinψ_e = −V⊥
/// (θ_e = 0, ω_F = 0 on a line), so ψ̇_app = ψ_a k_ψ/2 · sech²(k_ψ y/2) V⊥.
/// With ψ̇_e = r/cosθ + β̇ = ω_ψ + r_e at θ = 0 and β̇ = 0 (steady), ψ_e stays
/// constant where the law's flight-path rate ω_ψ = −r_e, r_e the kinetic
/// layer's steady yaw-rate error:
///   ψ̇_app − k3(ψ_e − ψ_app) − y v_t f(ψ_e, ψ_app)/γ = −r_e,  ψ_app = −ψ_a tanh(k_ψ y/2):
/// the root y > 0, by bisection.
fn water_offset(c: &Kinematic3Config, v_perp: f64, vt: f64, r_e: f64) -> f64 {
    let psi_e = -(v_perp / vt).asin();
    let g = |y: f64| {
        let a = c.k_psi * y / 2.0;
        let psi_app = -c.psi_a * a.tanh();
        let sech2 = 1.0 - a.tanh() * a.tanh();
        c.psi_a * c.k_psi / 2.0 * sech2 * v_perp
            - c.k3 * (psi_e - psi_app)
            - y * vt * sin_difference_quotient(psi_e, psi_app) / c.gamma
            + r_e
    };
    let (mut lo, mut hi) = (0.0, 5.0);
    assert!(g(lo) > 0.0 && g(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Means of y_e, z_e, v_t and the yaw-rate error r_e over the last 20 % of a run.
fn tail(recs: &[(State3, Forces3, Diagnostics3)]) -> [f64; 4] {
    let from = recs.len() - recs.len() / 5;
    let n = (recs.len() - from) as f64;
    let mut m = [0.0; 4];
    for (_, _, d) in &recs[from..] {
        m[0] += d.kin.ye / n;
        m[1] += d.kin.ze / n;
        m[2] += d.kin.vt / n;
        m[3] += d.errors[2] / n;
    }
    m
}

/// Z21 Case 1 (start a, 200 s at dt = 0.05 s, FSMC 0.01 s) with a 0.3 m/s
/// current across the line instead of the Z21 disturbance: the practical
/// fuzzy controller and the FSMC (on the practical kinematic layer) with
/// either velocity. Water: the offset of [`water_offset`] at the run's mean
/// r_e within 0.1 %, and within 1 % of it at r_e = 0 (the kinematic law
/// alone); ground: |mean y_e| ≤ 1 cm (fuzzy) and ≤ 1 µm (FSMC), and
/// |mean z_e| ≤ 1 cm in all four runs.
#[test]
fn case1_cross_current_water_keeps_its_offset_ground_converges() {
    let p = plant(Disturbance::Current { velocity: CROSS });
    let cfg = Kinematic3Config::PRACTICAL;
    let runs = [
        (
            "fuzzy",
            record(&p, &mut fuzzy(VelocityRef::Water), DT, 200.0),
            record(&p, &mut fuzzy(VelocityRef::Ground), DT, 200.0),
            0.01,
        ),
        (
            "fsmc",
            record(&p, &mut fsmc(VelocityRef::Water), DT_FSMC, 200.0),
            record(&p, &mut fsmc(VelocityRef::Ground), DT_FSMC, 200.0),
            1e-6,
        ),
    ];
    for (name, water, ground, ground_bound) in &runs {
        let [yw, zw, vt, r_e] = tail(water);
        let [yg, zg, _, _] = tail(ground);
        let predicted = water_offset(&cfg, CROSS[1], vt, r_e);
        let kinematic = water_offset(&cfg, CROSS[1], vt, 0.0);
        eprintln!(
            "{name}: mean y_e over the last 20 %: water {yw:.6} m (predicted {predicted:.6} m at v_t = {vt:.4} m/s, mean r_e = {r_e:.2e} rad/s; {kinematic:.6} m at r_e = 0), ground {yg:.3e} m; mean z_e water {zw:.2e}, ground {zg:.2e} m"
        );
        assert!(
            ((yw - predicted) / predicted).abs() <= 1e-3,
            "{name}: {yw} vs {predicted}"
        );
        assert!(
            ((yw - kinematic) / kinematic).abs() <= 1e-2,
            "{name}: {yw} vs {kinematic}"
        );
        assert!(yg.abs() <= *ground_bound, "{name}: {yg}");
        assert!(zw.abs() <= 0.01 && zg.abs() <= 0.01, "{name}: {zw} {zg}");
        // The kinetic layer is water-relative in both: u_e = u_r − u_d, where
        // u_r = u − R_IBᵀV_c·e1 ≠ u (the vehicle crabs into the current).
        let (x, _, d) = ground.last().unwrap();
        let nu_r = p.water_velocity(200.0, x).unwrap();
        assert_eq!(d.errors[0], nu_r[0] - d.kin.u_d);
        assert!((nu_r[0] - x[5]).abs() > 1e-3, "{name}: {nu_r:?} {x}");
    }
}
