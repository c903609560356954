//! Ground velocity in the kinematic layer of the 2-D Lapierre laws (issue 9
//! item 4, SPEC §13): the identities of SPEC §3 hold with the ground
//! velocity, the Lyapunov rates of LS07 Prop. 1 and 2 are kept, and the
//! dynamic controller rejects a constant cross current.

use auv_core::control::{
    layer1_in_current, Backstepping, Controller, Gains2, Kinematic, VelocityRef,
};
use auv_core::guidance::{errors2, ApproachAngle};
use auv_core::math::wrap_angle;
use auv_core::model::{
    ground_velocity_body, Current2, InCurrent, Infante, KinematicInfante, Plant,
};
use auv_core::path::{Frame2, Line, Path, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;

const VC: [f64; 2] = [0.25, -0.35];

/// ν_c = R(ψ_B)ᵀ V_c at state `x`.
fn nc(x: &Vector6<f64>) -> [f64; 2] {
    let (ug, vg) = ground_velocity_body(x[2], x[3], x[4], VC);
    [ug - x[3], vg - x[4]]
}

/// Geometric errors with the ground velocity at (x, μ).
fn geo(path: &Path2, x: &Vector6<f64>, mu: f64) -> (f64, f64, f64, f64) {
    let f = Frame2::from_point(&path.point(mu)).unwrap();
    let (ug, vg) = ground_velocity_body(x[2], x[3], x[4], VC);
    let e = errors2(x[0], x[1], x[2], ug, vg, &f);
    (e.s1, e.y1, e.psi, e.beta)
}

/// ṡ1, ẏ1, β̇, ψ̇ of the ground-velocity layer against central differences of
/// the geometric errors along the closed-loop flow in a current, on the
/// curved Table I path; the water-velocity layer misses the current in ẏ1
/// (negative control).
#[test]
fn spec3_identities_hold_with_the_ground_velocity() {
    let path: Path2 = Polynomial::table_i().into();
    let model = Infante::infante();
    let plant = InCurrent {
        plant: model,
        current: Current2::constant(VC).unwrap(),
    };
    let g = Gains2::LS07;
    let approach = ApproachAngle::new(g.psi_a, g.k_delta).unwrap();
    let mut c = Backstepping::new(model, path.clone(), g, 0.0)
        .unwrap()
        .with_velocity(VelocityRef::Ground);
    let mut x = Vector6::new(-2.0, 4.0, 0.3, 1.0, 0.0, 0.0);
    let dt = 0.02;
    let (mut worst, mut worst_water) = (0.0f64, 0.0f64);
    let mut t = 0.0;
    for k in 0..3000 {
        c.observe_rates(&plant.derivative(t, &x, &Default::default()));
        let mu = c.mu();
        let (cmd, _) = c.step(&x, dt).unwrap();
        if k % 200 == 50 {
            let (u, v, r) = (x[3], x[4], x[5]);
            let udot = -g.k4 * (u - g.u_d);
            let l = layer1_in_current(
                &path,
                &g,
                &approach,
                &x,
                mu,
                model.q3(),
                udot,
                model.v_dot(u, v, r),
                nc(&x),
            )
            .unwrap();
            let xdot = plant.derivative(t, &x, &cmd);
            let mudot = l.sdot / path.speed(mu);
            let h = 1e-5;
            let at = |s: f64| geo(&path, &(x + xdot * s), mu + mudot * s);
            let (p, m) = (at(h), at(-h));
            let fd = [
                (p.0 - m.0) / (2.0 * h),
                (p.1 - m.1) / (2.0 * h),
                wrap_angle(p.3 - m.3) / (2.0 * h),
                wrap_angle(p.2 - m.2) / (2.0 * h),
            ];
            for (an, f) in [l.s1dot, l.y1dot, l.betadot, l.psidot].iter().zip(fd) {
                worst = worst.max((an - f).abs() / f.abs().max(1e-2));
            }
            // The water-relative layer at the same point.
            let fw = Frame2::from_point(&path.point(mu)).unwrap();
            let ew = errors2(x[0], x[1], x[2], u, v, &fw);
            let y1dot_water =
                -fw.cc * (ew.vt * ew.psi.cos() + g.k2 * ew.s1) * ew.s1 + ew.vt * ew.psi.sin();
            worst_water = worst_water.max((y1dot_water - fd[1]).abs());
        }
        x = plant.step(t, &x, &cmd, dt, 1);
        t += dt;
    }
    eprintln!("ground-velocity layer: worst relative error of s1', y1', beta', psi' {worst:.1e}; water layer's y1' off by up to {worst_water:.2} m/s");
    assert!(worst < 1e-6, "{worst:e}");
    assert!(worst_water > 0.1);
}

/// LS07 Prop. 2 with the ground velocity: along the continuous closed loop
/// in a current V̇2 = −k1k5(ψ−δ)² − k3ε² − k4(u−u_d)², by central differences
/// of V2 (the law evaluated at each perturbed state with its own ν_c).
#[test]
fn dynamic_lyapunov_rate_holds_with_the_ground_velocity() {
    let path: Path2 = Polynomial::table_i().into();
    let model = Infante::infante();
    let plant = InCurrent {
        plant: model,
        current: Current2::constant(VC).unwrap(),
    };
    let g = Gains2::LS07;
    let mut c = Backstepping::new(model, path.clone(), g, 0.0)
        .unwrap()
        .with_velocity(VelocityRef::Ground);
    let mut x = Vector6::new(-2.0, 4.0, 0.3, 1.2, 0.1, 0.05);
    let dt = 0.02;
    let mut worst: f64 = 0.0;
    let mut t = 0.0;
    for k in 0..2000 {
        c.observe_rates(&plant.derivative(t, &x, &Default::default()));
        let mu = c.mu();
        let (cmd, _) = c.step(&x, dt).unwrap();
        if k % 200 == 30 {
            let (_, s) = c.law_with(&x, mu, Some(nc(&x))).unwrap();
            let xdot = plant.derivative(t, &x, &cmd);
            let mudot = s.l1.sdot / path.speed(mu);
            let h = 1e-5;
            let v2 = |e: f64| {
                c.law_with(&(x + xdot * e), mu + mudot * e, Some(nc(&(x + xdot * e))))
                    .unwrap()
                    .1
                    .lyapunov
            };
            let fd = (v2(h) - v2(-h)) / (2.0 * h);
            worst = worst.max((fd - s.lyapunov_rate).abs() / s.lyapunov_rate.abs().max(1e-6));
        }
        x = plant.step(t, &x, &cmd, dt, 1);
        t += dt;
    }
    eprintln!("dynamic, ground velocity, current {VC:?}: V2' vs the Prop. 2 rate, worst relative error {worst:.1e}");
    assert!(worst < 1e-5, "{worst:e}");
}

/// LS07 Prop. 1 with the ground velocity: d/dt (ψ − δ) = −k1 (ψ − δ) for the
/// ground course, on the kinematic plant in a current.
#[test]
fn kinematic_law_holds_with_the_ground_velocity() {
    let path: Path2 = Polynomial::table_i().into();
    let model = Infante::infante();
    let plant = InCurrent {
        plant: KinematicInfante(model),
        current: Current2::constant(VC).unwrap(),
    };
    let g = Gains2::LS07;
    let approach = ApproachAngle::new(g.psi_a, g.k_delta).unwrap();
    let mut c = Kinematic::new(model, path.clone(), g, 0.0)
        .unwrap()
        .with_velocity(VelocityRef::Ground);
    let mut x = Vector6::new(-2.0, 4.0, 0.3, 1.0, 0.0, 0.0);
    let dt = 0.02;
    let mut worst: f64 = 0.0;
    let mut t = 0.0;
    for k in 0..2000 {
        c.observe_rates(&plant.derivative(t, &x, &Default::default()));
        let mu = c.mu();
        let (cmd, _) = c.step(&x, dt).unwrap();
        let mut xh = x;
        plant.hold(&mut xh, &cmd);
        if k % 200 == 30 {
            let (u, v, r) = (xh[3], xh[4], xh[5]);
            let l = layer1_in_current(
                &path,
                &g,
                &approach,
                &xh,
                mu,
                model.q3(),
                0.0,
                model.v_dot(u, v, r),
                nc(&xh),
            )
            .unwrap();
            let xdot = plant.derivative(t, &xh, &cmd);
            let mudot = l.sdot / path.speed(mu);
            let h = 1e-5;
            let e_at = |s: f64| {
                let xs = xh + xdot * s;
                let (_, y1, psi, _) = geo(&path, &xs, mu + mudot * s);
                psi - approach.eval(y1).0
            };
            let fd = (e_at(h) - e_at(-h)) / (2.0 * h);
            let want = -g.k1 * (l.psi - l.delta);
            worst = worst.max((fd - want).abs() / want.abs().max(1e-4));
        }
        x = plant.step(t, &x, &cmd, dt, 1);
        t += dt;
    }
    eprintln!("kinematic, ground velocity: d(psi - delta)/dt vs -k1 (psi - delta), worst relative error {worst:.1e}");
    assert!(worst < 1e-5, "{worst:e}");
}

/// The straight line: u_d = 1.5 m/s, a 0.3 m/s current V across the
/// line, 20 m off, 400 s, dt = 0.05 s; mean y1 over the last 20 %. With the
/// ground velocity the dynamic controller converges. With the water velocity
/// it keeps an offset, predicted as follows: at the steady state r = 0,
/// u = u_d, v = 0, the water course is ψ = −asin(V/u) (the ground course
/// parallel to the line), but the law sees ẏ1 = w := v_t sin ψ = −V, so
/// ζ = δ′w − k1 e, ζ̇₀ = δ″w² + k1 δ′w (e = ψ − δ), and ṙ* = 0 needs
/// (k1k3 + k5) e = δ″w² + (k1 + k3) δ′w, solved for y1 by bisection.
#[test]
fn dynamic_controller_in_a_cross_current() {
    let vc = [0.0, 0.3];
    let plant = InCurrent {
        plant: Infante::infante(),
        current: Current2::constant(vc).unwrap(),
    };
    let path: Path2 = Line::new([0.0, 0.0], 0.0).unwrap().into();
    let g = Gains2 {
        u_d: 1.5,
        ..Gains2::LS07
    };
    let mut out = Vec::new();
    for mode in [VelocityRef::Water, VelocityRef::Ground] {
        let mut c = Backstepping::new(Infante::infante(), path.clone(), g, 0.0)
            .unwrap()
            .with_velocity(mode);
        let cfg = SimConfig::new(0.05, 400.0, 1).unwrap();
        let x0 = Vector6::new(0.0, -20.0, 0.0, 1.5, 0.0, 0.0);
        let (mut sum, mut n) = (0.0, 0);
        let o = run(&plant, &mut c, &x0, &cfg, |s| {
            if s.t >= 320.0 {
                sum += s.diagnostics.y1;
                n += 1;
            }
        });
        assert!(o.failure.is_none(), "{mode:?}: {:?}", o.failure);
        out.push(sum / n as f64);
    }
    let approach = ApproachAngle::new(g.psi_a, g.k_delta).unwrap();
    let (psi, w) = (-(0.3f64 / 1.5).asin(), -0.3);
    let f = |y: f64| {
        let (d, d1, d2) = approach.eval(y);
        (g.k1 * g.k3 + g.k5) * (psi - d) - d2 * w * w - (g.k1 + g.k3) * d1 * w
    };
    let (mut lo, mut hi) = (0.0, 5.0);
    assert!(f(lo) < 0.0 && f(hi) > 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let want = 0.5 * (lo + hi);
    eprintln!(
        "dynamic, cross current 0.3 m/s: water velocity: steady y1 = {:.4} m (predicted {want:.4} m); ground velocity: {:.2e} m",
        out[0], out[1]
    );
    assert!((out[0] / want - 1.0).abs() < 0.01, "{} vs {want}", out[0]);
    assert!(out[1].abs() <= 0.01, "{}", out[1]);
}

/// Without a ground reading (a step-level use that never calls
/// observe_rates) the ground mode is the water law, bit for bit; and the
/// water mode ignores readings.
#[test]
fn ground_mode_without_a_reading_is_the_water_law() {
    let path: Path2 = Line::new([0.0, 0.0], 0.3).unwrap().into();
    let x = Vector6::new(1.0, 5.0, 0.1, 1.1, 0.05, 0.02);
    let mut w = Backstepping::new(Infante::infante(), path.clone(), Gains2::LS07, 0.0).unwrap();
    let mut gd = w.clone().with_velocity(VelocityRef::Ground);
    assert!(gd.uses_rates() && !w.uses_rates());
    assert_eq!(w.step(&x, 0.01).unwrap(), gd.step(&x, 0.01).unwrap());
    w.observe_rates(&Vector6::new(5.0, 5.0, 0.0, 0.0, 0.0, 0.0));
    let fresh = Backstepping::new(Infante::infante(), path, Gains2::LS07, 0.0).unwrap();
    assert_eq!(w.law(&x, 0.0).unwrap(), fresh.law(&x, 0.0).unwrap());
}
