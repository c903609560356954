//! The 6-DOF model and the REMUS 100 preset against MSS's own `remus100.m`
//! (PARAMETERS.md, REMUS 100: run in GNU Octave, RK4 h = 0.05 s), energy
//! conservation, RK4's order, the current and the pitch limit.

use auv_core::model::{
    Actuators, CrossFlowCd, Forces6, Plant, Remus100, Remus100Params, SixDof, SixDofPlant, State6,
};
use auv_core::RunError;
use nalgebra::{Vector3, Vector6};

fn run(
    v: &Remus100,
    x0: State6,
    cmd: Actuators,
    h: f64,
    duration: f64,
    mut sink: impl FnMut(f64, &State6),
) -> State6 {
    let n = (duration / h).round() as usize;
    let mut x = x0;
    sink(0.0, &x);
    for k in 0..n {
        x = v.step(k as f64 * h, &x, &cmd, h, 1);
        sink((k + 1) as f64 * h, &x);
    }
    x
}

fn surge(u: f64) -> State6 {
    let mut x = State6::zeros();
    x[6] = u;
    x
}

/// MSS's measure: the mean of the x and y extents over the second half of a
/// 300 s turn at 1525 rpm started at 2.54 m/s.
fn turning_diameter(v: &Remus100, delta_r_deg: f64) -> (f64, f64) {
    let cmd = Actuators {
        rpm: 1525.0,
        delta_r: delta_r_deg.to_radians(),
        delta_s: 0.0,
    };
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let end = run(v, surge(2.54), cmd, 0.05, 300.0, |t, x| {
        if t >= 150.0 {
            xmin = xmin.min(x[0]);
            xmax = xmax.max(x[0]);
            ymin = ymin.min(x[1]);
            ymax = ymax.max(x[1]);
        }
    });
    (0.5 * ((xmax - xmin) + (ymax - ymin)), end[11])
}

#[test]
fn turning_circles_match_mss_within_3_percent() {
    let v = Remus100::mss();
    for (deg, mss_d, mss_r) in [
        (5.0, 53.07, 0.0946),
        (10.0, 32.30, 0.1533),
        (15.0, 24.47, 0.1993),
    ] {
        let (d, r) = turning_diameter(&v, deg);
        let rel = (d - mss_d) / mss_d;
        println!("delta_r = {deg} deg: D = {d:.3} m (MSS {mss_d}, {:+.2} %), r = {r:.4} rad/s (MSS {mss_r})", 100.0 * rel);
        assert!(rel.abs() <= 0.03, "delta_r = {deg}: D = {d} vs {mss_d}");
        assert!(
            (r.abs() - mss_r).abs() / mss_r <= 0.03,
            "end yaw rate {r} vs {mss_r}"
        );
    }
}

#[test]
fn speed_trials_match_mss_within_1_percent() {
    let v = Remus100::mss();
    for (rpm, mss_u) in [
        (500.0, 0.8281),
        (1000.0, 1.6642),
        (1300.0, 2.1645),
        (1525.0, 2.5396),
    ] {
        let cmd = Actuators {
            rpm,
            delta_r: 0.0,
            delta_s: 0.0,
        };
        let end = run(&v, surge(1.0), cmd, 0.05, 100.0, |_, _| {});
        let rel = (end[6] - mss_u) / mss_u;
        println!(
            "{rpm} rpm: u = {:.4} m/s (MSS {mss_u}, {:+.3} %)",
            end[6],
            100.0 * rel
        );
        assert!(rel.abs() <= 0.01, "{rpm} rpm: u = {} vs {mss_u}", end[6]);
    }
}

/// The hull with damping, lift/drag, cross-flow and restoring off.
fn conservative() -> SixDof {
    let mut p = Remus100Params::<f64>::mss().body;
    p.linear_damping = Vector6::zeros();
    p.quadratic_damping = Vector6::zeros();
    p.lift_drag.area = 0.0;
    p.cross_flow.cd = CrossFlowCd::Constant(0.0);
    p.weight = 0.0;
    p.buoyancy = 0.0;
    SixDof::new(p).unwrap()
}

fn tumbling() -> State6 {
    State6::from_iterator([
        0.0, 0.0, 0.0, 0.1, -0.2, 0.3, 1.5, 0.3, -0.2, 0.4, 0.15, -0.25,
    ])
}

#[test]
fn kinetic_energy_is_conserved_without_dissipation() {
    let body = conservative();
    let plant = SixDofPlant {
        body,
        current: Vector3::zeros(),
    };
    let h = 0.01;
    let mut x = tumbling();
    let nu = |x: &State6| Vector6::from_iterator(x.iter().skip(6).copied());
    let e0 = body.kinetic_energy(&nu(&x));
    let mut worst = 0.0_f64;
    for k in 0..5000 {
        x = plant.step(k as f64 * h, &x, &Forces6::default(), h, 1);
        worst = worst.max(((body.kinetic_energy(&nu(&x)) - e0) / e0).abs());
    }
    println!("kinetic energy: max relative drift {worst:.3e} over 50 s");
    assert!(worst <= 1e-9, "drift {worst}");
    // Negative control: the full MSS C_A (no mask) is skew too, but damping is not.
    let mut p = *body.params();
    p.linear_damping = Vector6::repeat(0.01);
    let lossy = SixDofPlant {
        body: SixDof::new(p).unwrap(),
        current: Vector3::zeros(),
    };
    let mut y = tumbling();
    for k in 0..5000 {
        y = lossy.step(k as f64 * h, &y, &Forces6::default(), h, 1);
    }
    let drift = (lossy.body.kinetic_energy(&nu(&y)) - e0) / e0;
    assert!(drift < -1e-3, "damping must dissipate: {drift}");
}

/// RK4's global error falls as h⁴ on the REMUS 100 with propeller, fins,
/// damping, lift/drag, restoring and a current — with the cross-flow drag as
/// a constant-C_d quadratic on a state where no strip's cross-flow velocity
/// changes sign. (MSS's C_d(Re) table is piecewise linear in Re and |v|v is
/// only C¹ where v crosses 0: an integrand that is not C⁴ cannot show the
/// fourth order, whatever the integrator; `full_model_converges` below.)
fn order_ratio(v: &Remus100, x0: State6, t: f64) -> (f64, f64, f64) {
    let cmd = Actuators {
        rpm: 1300.0,
        delta_r: 0.2,
        delta_s: -0.1,
    };
    let solve = |h: f64| run(v, x0, cmd, h, t, |_, _| {});
    let reference = solve(0.0025);
    let err = |h: f64| (solve(h) - reference).norm();
    let (e1, e2) = (err(0.2), err(0.1));
    (e1, e2, e1 / e2)
}

#[test]
fn rk4_is_fourth_order_on_the_full_model() {
    let mut p = Remus100Params::<f64>::mss();
    p.body.cross_flow.cd = CrossFlowCd::Constant(0.8);
    let v = Remus100::new(p, Vector3::new(0.2, 0.1, 0.0)).unwrap();
    let mut x0 = surge(1.8);
    x0[7] = 0.3;
    x0[11] = 0.05;
    let (e1, e2, ratio) = order_ratio(&v, x0, 2.0);
    println!("RK4 (smooth model): error {e1:.3e} (h = 0.2), {e2:.3e} (h = 0.1), ratio {ratio:.2}");
    assert!(ratio > 13.0 && ratio < 19.0, "ratio {ratio}");
}

#[test]
fn full_model_converges() {
    let v = Remus100::mss();
    let mut x0 = surge(1.8);
    x0[7] = 0.1;
    x0[11] = 0.05;
    let (e1, e2, ratio) = order_ratio(&v, x0, 2.0);
    println!("RK4 (MSS model, C_d(Re) table): error {e1:.3e} (h = 0.2), {e2:.3e} (h = 0.1), ratio {ratio:.2}");
    assert!(e2 < e1 && e2 < 1e-3, "{e1} {e2}");
}

#[test]
fn a_vehicle_at_rest_in_the_water_drifts_with_the_current() {
    let mut v = Remus100::mss();
    v.current = Vector3::new(0.3, -0.2, 0.05);
    // At rest in the water: ν = ν_c = Rᵀ V_c, rotating with the body.
    let mut x = State6::zeros();
    x[3] = 0.1;
    x[4] = -0.15;
    x[5] = 0.7;
    x[11] = 0.0;
    let nu_c = auv_core::model::six_dof::rotation(x[3], x[4], x[5]).transpose() * v.current;
    x[6] = nu_c[0];
    x[7] = nu_c[1];
    x[8] = nu_c[2];
    let d = v.try_derivative(&x, &Actuators::default()).unwrap();
    let ground = Vector3::new(d[0], d[1], d[2]);
    assert!((ground - v.current).norm() < 1e-12, "{ground}");
    // Relative velocity zero → no hydrodynamic force; only g(η) acts (r_G below r_B).
    let nu_r = v.body().relative_velocity(&x, &v.current);
    assert!(nu_r.norm() < 1e-12);
}

#[test]
fn pitch_limit_is_a_typed_error() {
    let v = Remus100::mss();
    let mut x = surge(1.0);
    x[4] = 86f64.to_radians();
    match v.try_derivative(&x, &Actuators::default()) {
        Err(RunError::PitchLimit { theta }) => assert!((theta - x[4]).abs() < 1e-15),
        other => panic!("{other:?}"),
    }
    assert!(v.derivative(0.0, &x, &Actuators::default())[0].is_nan());
    x[4] = 84f64.to_radians();
    assert!(v.try_derivative(&x, &Actuators::default()).is_ok());
}

#[test]
fn derivative_of_the_kinematics_matches_finite_differences() {
    // Θ̇ = T(Θ) ω: check against dR/dt = R S(ω) by a central difference of R along Θ̇.
    let v = Remus100::mss();
    let x = tumbling();
    let d = v.try_derivative(&x, &Actuators::default()).unwrap();
    let rot = |p: f64, t: f64, s: f64| auv_core::model::six_dof::rotation(p, t, s);
    let eps = 1e-6;
    let rp = rot(x[3] + eps * d[3], x[4] + eps * d[4], x[5] + eps * d[5]);
    let rm = rot(x[3] - eps * d[3], x[4] - eps * d[4], x[5] - eps * d[5]);
    let rdot = (rp - rm) / (2.0 * eps);
    let w = Vector3::new(x[9], x[10], x[11]);
    let expect = rot(x[3], x[4], x[5]) * auv_core::model::six_dof::skew(&w);
    assert!((rdot - expect).norm() < 1e-8, "{}", (rdot - expect).norm());
}

/// The horizontal-plane reduction on the same turns: turning diameter within
/// 2 % of the full 6-DOF model's (issue 12), by MSS's measure.
#[test]
fn horizontal_reduction_turns_within_2_percent() {
    use auv_core::model::remus100::Horizontal3;
    let full = Remus100::mss();
    let planar = Horizontal3::new(full);
    for deg in [5.0, 10.0, 15.0] {
        let (d6, _) = turning_diameter(&full, deg);
        let cmd = Actuators {
            rpm: 1525.0,
            delta_r: f64::to_radians(deg),
            delta_s: 0.0,
        };
        let mut x = nalgebra::Vector6::new(0.0, 0.0, 0.0, 2.54, 0.0, 0.0);
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for k in 0..6000 {
            x = planar.step(k as f64 * 0.05, &x, &cmd, 0.05, 1);
            if (k + 1) as f64 * 0.05 >= 150.0 {
                xmin = xmin.min(x[0]);
                xmax = xmax.max(x[0]);
                ymin = ymin.min(x[1]);
                ymax = ymax.max(x[1]);
            }
        }
        let d3 = 0.5 * ((xmax - xmin) + (ymax - ymin));
        let rel = (d3 - d6) / d6;
        println!(
            "delta_r = {deg} deg: 3-DOF D = {d3:.3} m, 6-DOF {d6:.3} m ({:+.2} %)",
            100.0 * rel
        );
        assert!(rel.abs() <= 0.02, "{deg}: {d3} vs {d6}");
    }
}
