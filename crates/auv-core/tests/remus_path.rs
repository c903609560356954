//! Issue 12 items 3 and 7 in the core: 2-D path-following controllers
//! designed on the REMUS 100's Infante-form reduction steer the full 6-DOF
//! REMUS 100 at constant depth (and, for comparison, the reduction itself),
//! through the control allocation (F, Γ) → (rpm, δ_r) and the depth/pitch
//! autopilot on the stern planes (`control::steering::run_steered`), along
//! LS07's Table I path scaled by s = 2.
//!
//! Why s = 2 and not the length ratio 1.6/4.5: Table I's tightest bend has
//! an 8.38 m radius (the Infante's scale); scaled by the length ratio it is
//! 2.98 m, while the REMUS 100 turns no tighter than ≈ 10 m at full rudder
//! (24.5 m diameter at 15°, PARAMETERS.md). s = 2 puts the tightest bend at
//! 16.8 m, about the REMUS's 10° turning radius: the path is followable
//! with rudder to spare once on it.

use auv_core::control::{
    run_steered, Backstepping, Controller, DepthAutopilot, DepthGains, Gains2, Los, LosConfig,
    Robust, RobustConfig, SteeredPlant,
};
use auv_core::model::{remus100_infante, ActuatedInfante, Forces2, Remus100, State6};
use auv_core::path::{Path2, Polynomial};
use auv_core::sim::SimConfig;

const S: f64 = 2.0;
const U_D: f64 = 1.5;

/// LS07 Table I scaled by s: P_s(μ) = s P(μ/s), coefficients a_k s^(1−k).
fn table_i_scaled(s: f64) -> Path2 {
    let x = [0.0, 0.866, -0.02, 1e-5, 1.5e-6];
    let y = [0.0, 0.5, -5e-4, 1e-5, 1e-7];
    let sc = |c: &[f64]| -> Vec<f64> {
        c.iter()
            .enumerate()
            .map(|(k, a)| a * s.powi(1 - k as i32))
            .collect()
    };
    Path2::from(Polynomial::new(&sc(&x), &sc(&y)).unwrap())
}

#[derive(Debug)]
struct Stats {
    y1_tail: f64,
    u_tail: f64,
    depth_err: f64,
    sat_rudder: f64,
    sat_rpm: f64,
}

fn x0() -> State6 {
    let mut x = State6::zeros();
    x[0] = -20.0 * S;
    x[1] = 30.0 * S;
    x[2] = 10.0;
    x[6] = 1.0;
    x
}

/// 100 s at dt = 0.02 s; the tail is the last 50 s, the depth error after 20 s.
fn run<C: Controller<6, Command = Forces2>>(
    plant: &SteeredPlant,
    ctrl: &mut C,
    autopilot: bool,
    y1: impl Fn(&C::Diagnostics) -> f64,
) -> Stats {
    let cfg = SimConfig::new(0.02, 100.0, 1).unwrap();
    let x0 = x0();
    let mut ap = DepthAutopilot::new(DepthGains::REMUS100, x0[2]).unwrap();
    let mut st = Stats {
        y1_tail: 0.0,
        u_tail: 0.0,
        depth_err: 0.0,
        sat_rudder: 0.0,
        sat_rpm: 0.0,
    };
    let out = run_steered(
        plant,
        ctrl,
        if autopilot { Some(&mut ap) } else { None },
        &x0,
        &cfg,
        |s| {
            if s.t >= 50.0 {
                st.y1_tail = st.y1_tail.max(y1(s.diagnostics).abs());
                st.u_tail = st.u_tail.max((s.state[6] - U_D).abs());
            }
            if s.t >= 20.0 {
                st.depth_err = st.depth_err.max((s.state[2] - x0[2]).abs());
            }
            st.sat_rudder += s.allocated.saturated.delta_r as u8 as f64;
            st.sat_rpm += s.allocated.saturated.rpm as u8 as f64;
        },
    );
    assert!(out.failure.is_none(), "{:?}", out.failure);
    st.sat_rudder /= out.samples as f64;
    st.sat_rpm /= out.samples as f64;
    st
}

fn plants() -> (SteeredPlant, SteeredPlant) {
    let v = Remus100::mss();
    let reduced = ActuatedInfante {
        model: remus100_infante(&v, None).unwrap(),
        vehicle: v,
    };
    (SteeredPlant::SixDof(v), SteeredPlant::Reduced(reduced))
}

fn design_model() -> auv_core::model::Infante {
    remus100_infante(&Remus100::mss(), None)
        .unwrap()
        .design_model(U_D)
        .unwrap()
}

fn gains() -> Gains2 {
    Gains2 {
        u_d: U_D,
        k_delta: 1.0 / S,
        ..Gains2::LS07
    }
}

/// The row of docs/vehicles.md's results table for (controller, plant):
/// (|y1|, |u − u_d|, |z − z_d|, rudder saturated %).
fn doc_row(controller: &str, plant: &str) -> [f64; 4] {
    let doc = include_str!("../../../docs/vehicles.md");
    let prefix = format!("| {controller} | {plant} | ");
    let line = doc
        .lines()
        .find(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("no row {prefix} in docs/vehicles.md"));
    let cells: Vec<f64> = line[prefix.len()..]
        .split('|')
        .filter(|c| !c.trim().is_empty())
        .map(|c| {
            c.trim()
                .trim_end_matches(" m/s")
                .trim_end_matches(" m")
                .trim_end_matches(" %")
                .parse()
                .unwrap_or_else(|_| panic!("cell {c:?} of {line}"))
        })
        .collect();
    [cells[0], cells[1], cells[2], cells[3]]
}

/// The run against its docs row at the precision printed (4 decimals, the
/// percentage 1).
fn check_doc(controller: &str, plant: &str, st: &Stats) {
    let row = doc_row(controller, plant);
    let got = [st.y1_tail, st.u_tail, st.depth_err, 100.0 * st.sat_rudder];
    for (i, (g, d)) in got.iter().zip(row).enumerate() {
        let tol = if i == 3 { 0.05 } else { 5e-5 };
        assert!(
            (g - d).abs() <= tol + 1e-12,
            "docs/vehicles.md {controller}/{plant} column {i}: {g} vs {d}"
        );
    }
}

fn report(name: &str, six: &Stats, red: &Stats) {
    println!(
        "{name}: 6-DOF plant: max |y1| (t >= 50 s) {:.4} m, max |u - u_d| {:.4} m/s, max |z - z_d| (t >= 20 s) {:.4} m, \
         rudder saturated {:.1} % of ticks, rpm {:.1} %; reduced plant: max |y1| {:.4} m, max |u - u_d| {:.4} m/s, rudder saturated {:.1} %",
        six.y1_tail,
        six.u_tail,
        six.depth_err,
        100.0 * six.sat_rudder,
        100.0 * six.sat_rpm,
        red.y1_tail,
        red.u_tail,
        100.0 * red.sat_rudder
    );
    assert_eq!(six.sat_rpm, 0.0);
    assert_eq!(red.depth_err, 0.0);
}

#[test]
fn dynamic_controller_steers_the_remus_at_constant_depth() {
    let (six, red) = plants();
    let mk = || Backstepping::new(design_model(), table_i_scaled(S), gains(), 0.0).unwrap();
    let a = run(&six, &mut mk(), true, |d| d.y1);
    let b = run(&red, &mut mk(), true, |d| d.y1);
    report("dynamic", &a, &b);
    check_doc("dynamic", "6-DOF", &a);
    check_doc("dynamic", "reduced", &b);
    assert!(a.y1_tail < 0.03 && a.u_tail < 0.01, "{a:?}");
    assert!(a.depth_err < 0.03, "{a:?}");
    assert!(b.y1_tail < 0.03, "{b:?}");
    // Negative control: without the depth autopilot the turns change depth.
    let c = run(&six, &mut mk(), false, |d| d.y1);
    println!(
        "dynamic without the autopilot: max |z - z_d| {:.3} m",
        c.depth_err
    );
    assert!(c.depth_err > 5.0 * a.depth_err, "{c:?}");
}

#[test]
fn robust_controller_steers_the_remus_at_constant_depth() {
    let (six, red) = plants();
    let m = design_model();
    let br = |q: f64| {
        let (a, b) = (0.7 * q, 1.3 * q);
        [a.min(b), a.max(b)]
    };
    // LJ08's ±30 % switching brackets around the design model's q; the
    // adaptation gains scaled from LJ08's (30, 100) by the REMUS's m_r and
    // m_u against the Infante's (7.8/3350, 32.8/2376).
    let cfg = RobustConfig::new(
        gains(),
        [br(m.q1()), br(m.q2()), br(m.q3())],
        [0.07; 7],
        [1.4; 3],
    );
    let mk = || Robust::new(m, table_i_scaled(S), cfg, 0.0).unwrap();
    let a = run(&six, &mut mk(), true, |d| d.y1);
    let b = run(&red, &mut mk(), true, |d| d.y1);
    report("robust", &a, &b);
    check_doc("robust", "6-DOF", &a);
    check_doc("robust", "reduced", &b);
    assert!(a.y1_tail < 0.01 && a.u_tail < 0.01, "{a:?}");
    assert!(a.depth_err < 0.03, "{a:?}");
    assert!(b.y1_tail < 0.01, "{b:?}");
}

/// ALOS on the curved path: the guidance has no curvature feed-forward, so
/// it lags on the bends by metres (Δ = 10 m ≈ 6 L; k_ψ = 1, k_r = 2, k_i = 0.1:
/// the default autopilot gains k_ψ = k_r = 3 demand 10× the rudder's yaw
/// moment and limit-cycle against its saturation).
#[test]
fn los_controller_steers_the_remus_at_constant_depth() {
    let (six, red) = plants();
    let cfg = LosConfig {
        u_d: U_D,
        lookahead: 10.0,
        k_psi: 1.0,
        k_r: 2.0,
        k_i: 0.1,
        ..LosConfig::DEFAULT
    };
    let mk = || Los::new(design_model(), table_i_scaled(S), cfg, 0.0).unwrap();
    let a = run(&six, &mut mk(), true, |d| d.common.y1);
    let b = run(&red, &mut mk(), true, |d| d.common.y1);
    report("los", &a, &b);
    check_doc("ALOS", "6-DOF", &a);
    check_doc("ALOS", "reduced", &b);
    assert!(a.y1_tail < 3.0 && a.u_tail < 0.03, "{a:?}");
    assert!(a.depth_err < 0.03, "{a:?}");
    assert!(b.y1_tail < 3.0, "{b:?}");
}

/// The 2-D steered loop behind actuator dynamics: with every time constant
/// zero it is the static plant bit for bit; with PVS's lags (T_n = 1 s,
/// T_δ = 0.1 s, 0.5 rad/s) the fins move within their rate limit and the
/// run still follows the path (max |y1| after 50 s below 0.1 m).
#[test]
fn steered_runs_behind_actuator_dynamics() {
    use auv_core::model::{Actuated, ActuatorDynamics, Actuators};
    let v = Remus100::mss();
    let cfg = SimConfig::new(0.02, 100.0, 1).unwrap();
    let rec = |plant: &SteeredPlant| {
        let mut ctrl = Backstepping::new(design_model(), table_i_scaled(S), gains(), 0.0).unwrap();
        let mut ap = DepthAutopilot::new(DepthGains::REMUS100, x0()[2]).unwrap();
        let mut out = Vec::new();
        let o = run_steered(plant, &mut ctrl, Some(&mut ap), &x0(), &cfg, |s| {
            out.push((*s.state, *s.positions, s.diagnostics.y1, s.t))
        });
        assert!(o.failure.is_none(), "{:?}", o.failure);
        out
    };
    let a = rec(&SteeredPlant::SixDof(v));
    let off = Actuated::new(v, ActuatorDynamics::off()).unwrap();
    let b = rec(&SteeredPlant::Actuated(off, Actuators::default()));
    assert_eq!(a.len(), 5001);
    assert!(a.iter().zip(&b).all(|(p, q)| p.0 == q.0 && p.1 == q.1));
    let lag = ActuatorDynamics {
        rpm_time_constant: 1.0,
        rpm_rate_limit: f64::INFINITY,
        fin_time_constant: 0.1,
        fin_rate_limit: 0.5,
    };
    let pos0 = Actuators {
        rpm: 1000.0,
        delta_r: 0.0,
        delta_s: 0.0,
    };
    let c = rec(&SteeredPlant::Actuated(
        Actuated::new(v, lag).unwrap(),
        pos0,
    ));
    let rate = c
        .windows(2)
        .map(|w| (w[1].1.delta_r - w[0].1.delta_r).abs())
        .fold(0.0, f64::max);
    assert!(rate <= 0.5 * 0.02 + 1e-12, "{rate}");
    let tail = c
        .iter()
        .filter(|s| s.3 >= 50.0)
        .map(|s| s.2.abs())
        .fold(0.0, f64::max);
    println!("dynamic controller behind PVS's actuator lags: max |y1|, t >= 50 s: {tail:.4} m");
    assert!(tail < 0.1, "{tail}");
    assert!(c.iter().zip(&a).any(|(p, q)| p.0 != q.0));
}
