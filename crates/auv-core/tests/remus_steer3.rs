//! Issue 12, the 3-D controllers on the REMUS 100: the fuzzy, FSMC and 3-D
//! LOS laws (SPEC §9–§12), designed on the vehicle's 5-DOF Do & Pan-form
//! reduction (`remus100_do_pan`), steer the full 6-DOF REMUS 100 (and the
//! reduction itself) through the allocation (τ_u, τ_q, τ_r) → (rpm, δ_s, δ_r)
//! (`control::steering::run_steered3`) along a descending helix scaled to the
//! REMUS's turning ability: radius 30 m (the REMUS turns no tighter than
//! ≈ 12 m at full rudder, 24.5 m diameter at 15°), 0.05 m of depth per metre
//! of horizontal arc (a flight-path angle of 2.9°), at 1.5 m/s.

use auv_core::control::{
    run_steered3, AdaptiveFuzzy, Allocation, Controller, FuzzyConfig, Los3, Los3Config, Saturation,
    SteeredPlant3,
};
use auv_core::model::{
    remus100_do_pan, Actuated, ActuatedDoPan, ActuatorDynamics, Actuators, Forces3, Plant,
    Remus100, State3, State6,
};
use auv_core::path::{Helix, Path, Path3};
use auv_core::sim::SimConfig;

const U_D: f64 = 1.5;
const R: f64 = 30.0;

fn helix() -> Path3 {
    // ϖ in metres of horizontal arc: c = 1/R, dz = 0.05 m per unit ϖ.
    Helix::new([0.0, 0.0], R, 1.0 / R, 10.0, 0.05)
        .unwrap()
        .into()
}

/// Start 5 m outside the helix, 3 m above it, heading along it.
fn x0() -> State6 {
    let mut x = State6::zeros();
    x[0] = R + 5.0;
    x[1] = 0.0;
    x[2] = 7.0;
    x[5] = std::f64::consts::FRAC_PI_2;
    x[6] = U_D;
    x
}

#[derive(Debug)]
struct Stats {
    /// max distance to the path near the virtual target (ϖ ± 20 m) over the
    /// last 40 % of the run, m.
    dist_tail: f64,
    /// max |u − u_d| over the same samples, m/s.
    u_tail: f64,
    sat_rpm: f64,
    sat_r: f64,
    sat_s: f64,
    max_roll: f64,
    samples: usize,
    ok: bool,
}

fn distance(path: &Path3, varpi_guess: f64, p: [f64; 3]) -> f64 {
    // Nearest point by a fine scan around the guess (the helix is regular).
    let mut best = f64::INFINITY;
    for i in -400..=400 {
        let w = varpi_guess + i as f64 * 0.05;
        let q = path.point(w).p;
        let d = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)).sqrt();
        best = best.min(d);
    }
    best
}

fn run<C: Controller<10, Command = Forces3>>(
    plant: &SteeredPlant3,
    ctrl: &mut C,
    seconds: f64,
    varpi: impl Fn(&C) -> f64,
) -> Stats {
    let dt = 0.02;
    let cfg = SimConfig::new(dt, seconds, 1).unwrap();
    let path = helix();
    let tail = (0.6 * seconds / dt) as usize;
    let mut s = Stats {
        dist_tail: 0.0,
        u_tail: 0.0,
        sat_rpm: 0.0,
        sat_r: 0.0,
        sat_s: 0.0,
        max_roll: 0.0,
        samples: 0,
        ok: false,
    };
    let out = run_steered3(plant, ctrl, &x0(), &Actuators::default(), &cfg, |smp| {
        let x = smp.state;
        s.max_roll = s.max_roll.max(x[3].abs());
        let sat = smp.allocated.saturated;
        s.sat_rpm += f64::from(u8::from(sat.rpm));
        s.sat_r += f64::from(u8::from(sat.delta_r));
        s.sat_s += f64::from(u8::from(sat.delta_s));
        if smp.k >= tail {
            let d = distance(&path, varpi(smp.controller), [x[0], x[1], x[2]]);
            s.dist_tail = s.dist_tail.max(d);
            s.u_tail = s.u_tail.max((x[6] - U_D).abs());
        }
    });
    s.samples = out.samples;
    s.ok = out.failure.is_none();
    let n = out.samples as f64;
    s.sat_rpm /= n;
    s.sat_r /= n;
    s.sat_s /= n;
    s
}

fn los(v: &Remus100) -> Los3<Path3> {
    let cfg = Los3Config {
        u_d: U_D,
        lookahead_h: 10.0,
        lookahead_v: 10.0,
        ..Los3Config::DEFAULT
    };
    Los3::new(remus100_do_pan(v, U_D).unwrap(), helix(), cfg, 0.0).unwrap()
}

/// The bundled `remus100_helix_fuzzy`'s design: the practical configuration
/// in the REMUS's acceleration units, the kinematic layer scaled to it.
fn fuzzy(v: &Remus100) -> AdaptiveFuzzy<Path3> {
    let m = *remus100_do_pan(v, U_D).unwrap().params();
    let mut cfg = FuzzyConfig::PRACTICAL;
    cfg.kinematic.u_d = U_D;
    cfg.kinematic.k_psi = 0.2;
    cfg.kinematic.k_theta = 0.2;
    cfg.kinematic.theta_a = 0.3;
    cfg.kinematic.k2 = 1.0;
    cfg.kinematic.k3 = 1.0;
    cfg.kinematic.rate_limit = Some(0.1);
    cfg.k[1] = 2.0;
    cfg.k[2] = 2.0;
    cfg.scale = [m.m11, m.m55, m.m66];
    AdaptiveFuzzy::new(helix(), cfg, 0.0).unwrap()
}

/// A controller whose pitch (`flip = 1`) or yaw (`flip = 2`) demand is
/// negated: the same as a sign error in the δ_s or δ_r allocation (δ is
/// linear in its moment, the drag even in δ, the clamp symmetric).
struct Flipped<C>(C, usize);

impl<C: Controller<10, Command = Forces3>> Controller<10> for Flipped<C> {
    type Command = Forces3;
    type Diagnostics = C::Diagnostics;
    fn step(
        &mut self,
        x: &auv_core::model::State3,
        dt: f64,
    ) -> Result<(Forces3, C::Diagnostics), auv_core::RunError> {
        let (mut f, d) = self.0.step(x, dt)?;
        if self.1 == 1 {
            f.tau_q = -f.tau_q;
        } else {
            f.tau_r = -f.tau_r;
        }
        Ok((f, d))
    }
    fn reset(&mut self) {
        self.0.reset()
    }
}

/// Below saturation the 3-D allocation inverts its forward model: the
/// achieved (τ_u, τ_q, τ_r) equal the demand to 1e-12 (relative), at
/// several water-relative velocities, with the signs of δ_s, δ_r those of
/// −τ_q, τ_r (x_s = x_r < 0: the stern planes pitch nose down for δ_s > 0).
#[test]
fn allocation3_round_trips_below_saturation() {
    let a = Allocation::<f64>::new(Remus100::mss());
    let mut worst = 0.0f64;
    for (u, v, w, tu, tq, tr) in [
        (1.5f64, 0.1, 0.05, 10.0f64, 1.0f64, -0.8f64),
        (1.5, -0.1, -0.02, 2.0, -1.5, 1.2),
        (2.0, 0.0, 0.0, 25.0, 0.3, 0.0),
        (1.0, 0.05, 0.1, -0.5, -0.4, 0.5),
        (1.2, 0.0, 0.0, -4.0, 0.0, 0.0),
        (1.0, 0.0, 0.0, -20.0, 0.2, -0.2), // reverse thrust
    ] {
        let nu = nalgebra::Vector6::new(u, v, w, 0.01, -0.02, 0.03);
        let d = Forces3 {
            tau_u: tu,
            tau_q: tq,
            tau_r: tr,
        };
        let out = a.allocate3(&nu, &d);
        assert_eq!(out.saturated, Saturation::default(), "{u} {tu} {tq} {tr}");
        for (got, want) in [
            (out.achieved.tau_u, tu),
            (out.achieved.tau_q, tq),
            (out.achieved.tau_r, tr),
        ] {
            let e = (got - want).abs() / want.abs().max(1.0);
            worst = worst.max(e);
            assert!(e <= 1e-12, "{got} vs {want}");
        }
        assert!(tq == 0.0 || out.actuators.delta_s.signum() == -tq.signum());
        assert!(tr == 0.0 || out.actuators.delta_r.signum() == tr.signum());
        // the forward model's whole force: X, M, N are the achieved rows
        assert_eq!(out.tau[4], out.achieved.tau_q);
    }
    println!("allocate3 round trip: worst relative error {worst:e}");
    // beyond the limits: clamped at the limit, reported per actuator
    let nu = nalgebra::Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
    let lim = a.limits3(1.5);
    let out = a.allocate3(
        &nu,
        &Forces3 {
            tau_u: 5.0,
            tau_q: 2.0 * lim[1],
            tau_r: 0.5 * lim[2],
        },
    );
    assert!(out.saturated.delta_s && !out.saturated.delta_r && !out.saturated.rpm);
    assert_eq!(
        out.actuators.delta_s,
        -Remus100::<f64>::mss().fins().delta_max
    );
    assert!((out.achieved.tau_q - lim[1]).abs() < 1e-12);
    let out = a.allocate3(
        &nu,
        &Forces3 {
            tau_u: 2.0 * lim[0],
            tau_q: 0.0,
            tau_r: -2.0 * lim[2],
        },
    );
    assert!(out.saturated.rpm && out.saturated.delta_r && !out.saturated.delta_s);
    assert_eq!(out.actuators.rpm, 1525.0);
}

/// The three controllers converge on the full 6-DOF REMUS 100 (max distance
/// to the helix over the last 40 % of 200 s), and a sign flip in the δ_s or
/// δ_r allocation makes the same run diverge (negative controls).
#[test]
fn controllers_converge_and_sign_flips_diverge() {
    let v = Remus100::mss();
    let six = SteeredPlant3::SixDof(v);
    let s = run(&six, &mut los(&v), 200.0, |c| c.varpi());
    println!("LOS on the 6-DOF REMUS: {s:?}");
    assert!(s.ok && s.dist_tail < 0.05 && s.u_tail < 0.01, "{s:?}");
    assert!(s.max_roll > 0.0 && s.max_roll < 0.05);
    let s = run(&six, &mut fuzzy(&v), 200.0, |c| c.kinematic().varpi());
    println!("fuzzy on the 6-DOF REMUS: {s:?}");
    assert!(s.ok && s.dist_tail < 0.06 && s.u_tail < 0.01, "{s:?}");
    for flip in [1, 2] {
        let s = run(&six, &mut Flipped(los(&v), flip), 200.0, |c| c.0.varpi());
        println!("LOS, flip {flip}: {s:?}");
        assert!(!s.ok || s.dist_tail > 5.0, "flip {flip}: {s:?}");
        let s = run(&six, &mut Flipped(fuzzy(&v), flip), 200.0, |c| {
            c.0.kinematic().varpi()
        });
        println!("fuzzy, flip {flip}: {s:?}");
        assert!(!s.ok || s.dist_tail > 5.0, "flip {flip}: {s:?}");
    }
}

/// With every actuator time constant zero the actuated plant is the static
/// one bit for bit, in the 3-D steered loop too.
#[test]
fn static_actuator_dynamics_are_the_static_plant() {
    let v = Remus100::mss();
    let cfg = SimConfig::new(0.02, 20.0, 1).unwrap();
    let rec = |p: &SteeredPlant3| {
        let mut out = Vec::new();
        run_steered3(p, &mut los(&v), &x0(), &Actuators::default(), &cfg, |s| {
            out.push(*s.state)
        });
        out
    };
    let a = rec(&SteeredPlant3::SixDof(v));
    let b = rec(&SteeredPlant3::Actuated(
        Actuated::new(v, ActuatorDynamics::off()).unwrap(),
    ));
    assert_eq!(a.len(), 1001);
    assert_eq!(a, b);
}

/// The reduced plant's kinetics equal the 6-DOF vehicle's rows (u, v, w, q,
/// r) in straight, level flight through a current, where the Do & Pan form
/// drops nothing that acts: at ν_r = (u, 0, 0, 0, 0, 0) the only forces are
/// drag, thrust and the fins, and the current's ν̇_c terms vanish (q = r = 0).
#[test]
fn reduced_plant_matches_the_6dof_rows_in_straight_flight() {
    let p = auv_core::model::Remus100Params::mss();
    let v = Remus100::new(p, nalgebra::Vector3::new(0.3, -0.2, 0.0)).unwrap();
    let red = ActuatedDoPan {
        model: remus100_do_pan(&v, 1.5).unwrap(),
        vehicle: v,
    };
    let cmd = Actuators {
        rpm: 1200.0,
        delta_r: 0.0,
        delta_s: 0.0,
    };
    // over ground: the body velocity whose water-relative part is (1.5, 0, 0)
    let psi: f64 = 0.4;
    let (s, c) = psi.sin_cos();
    let uc = 0.3 * c - 0.2 * s;
    let vc = -0.3 * s - 0.2 * c;
    let x10 = State3::from([0.0, 0.0, 5.0, 0.0, psi, 1.5 + uc, vc, 0.0, 0.0, 0.0]);
    let mut x12 = State6::zeros();
    for (i, j) in [
        (0, 0),
        (1, 1),
        (2, 2),
        (3, 4),
        (4, 5),
        (5, 6),
        (6, 7),
        (7, 8),
        (8, 10),
        (9, 11),
    ] {
        x12[j] = x10[i];
    }
    let d5 = red.derivative(0.0, &x10, &cmd);
    let d6 = v.derivative(0.0, &x12, &cmd);
    // surge: the same thrust and drag X (D₁₁ faded at U₀ = 1.5 = U_r); the 6-DOF
    // acceleration is (M⁻¹)₁₁ X where the form has 1/m11: M's m z_G coupling of
    // surge and pitch, dropped by the form, is the whole difference (0.14 %)
    let x_force = red.model.params().m11 * d5[5];
    let minv = v.body().mass_inverse()[(0, 0)];
    assert!(
        (d6[6] - minv * x_force).abs() < 1e-12,
        "{} {}",
        d6[6],
        minv * x_force
    );
    assert!((d6[6] / d5[5] - 1.0).abs() > 1e-3);
    // the kinematics over ground
    for (i, j) in [(0, 0), (1, 1), (2, 2)] {
        assert!((d5[i] - d6[j]).abs() < 1e-12);
    }
}
