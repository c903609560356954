//! Ocean currents (SPEC §13): the 2-D plants in a constant or sampled
//! current, and the sampled current of the 5-DOF plant.

use auv_core::model::disturbance::current_body;
use auv_core::model::{
    ground_velocity_body, Current2, Disturbance, DoPan, DoPanParams, DoPanPlant, Forces2, Forces3,
    InCurrent, Infante, InfanteRich, KinematicCommand, KinematicInfante, Plant, RichTerms, State3,
    VelocitySeries,
};
use nalgebra::{Vector3, Vector6};

/// A vehicle at rest in the water (u = v = r = 0, no forces) moves with the
/// current exactly: every kinetic term vanishes at zero relative velocity, so
/// (u, v, r, ψ_B) stay 0 bit for bit and the position is p0 + V_c t (up to
/// the rounding of the sum).
#[test]
fn vehicle_at_rest_in_the_water_moves_with_the_current() {
    let vc = [0.3, -0.2];
    let pl = InCurrent {
        plant: Infante::infante(),
        current: Current2::constant(vc).unwrap(),
    };
    let x0 = Vector6::new(5.0, -7.0, 0.7, 0.0, 0.0, 0.0);
    let (dt, n) = (0.01, 20_000);
    let mut x = x0;
    for k in 0..n {
        x = pl.step(k as f64 * dt, &x, &Forces2::default(), dt, 1);
    }
    let t = n as f64 * dt;
    assert_eq!([x[2], x[3], x[4], x[5]], [0.7, 0.0, 0.0, 0.0]);
    let err = ((x[0] - (x0[0] + vc[0] * t)).powi(2) + (x[1] - (x0[1] + vc[1] * t)).powi(2)).sqrt();
    eprintln!("at rest in a current, 200 s: |p - (p0 + V_c t)| = {err:.2e} m");
    assert!(err < 1e-10, "{err:e}");
}

/// The §1 dynamics do not depend on (x, y), so under open-loop forces a run
/// in a constant current is the still-water run shifted by V_c t: the same
/// (ψ_B, u, v, r) and p(t) = p_still(t) + V_c t. Checked for the base, rich
/// and kinematic plants, with a turning vehicle.
#[test]
fn a_current_shifts_the_still_water_trajectory_by_vc_t() {
    let vc = [-0.25, 0.4];
    let base = Infante::infante();
    let rich = InfanteRich::new(base, RichTerms::default()).unwrap();
    let cur = Current2::constant(vc).unwrap();
    fn check<P: Plant<6>>(
        label: &str,
        still: &P,
        moving: &InCurrent<P>,
        input: P::Input,
        vc: [f64; 2],
    ) {
        let (dt, n) = (0.02, 5000);
        let x0 = Vector6::new(1.0, 2.0, 0.3, 1.2, 0.1, 0.05);
        let (mut a, mut b) = (x0, x0);
        let mut worst: f64 = 0.0;
        for k in 0..n {
            let t = k as f64 * dt;
            a = still.step(t, &a, &input, dt, 2);
            b = moving.step(t, &b, &input, dt, 2);
            let t1 = t + dt;
            let mut shifted = a;
            shifted[0] += vc[0] * t1;
            shifted[1] += vc[1] * t1;
            worst = worst.max((b - shifted).amax());
        }
        eprintln!("{label}: max |x_current - (x_still + V_c t)| = {worst:.2e}");
        assert!((a[2] - x0[2]).abs() > 1.0, "{label}: the vehicle must turn");
        assert!(worst < 1e-9, "{label}: {worst:e}");
    }
    let f = Forces2 {
        f: 300.0,
        gamma: 150.0,
    };
    check(
        "infante",
        &base,
        &InCurrent {
            plant: base,
            current: cur.clone(),
        },
        f,
        vc,
    );
    check(
        "infante_rich",
        &rich,
        &InCurrent {
            plant: rich,
            current: cur.clone(),
        },
        f,
        vc,
    );
    let k = KinematicInfante(base);
    let cmd = KinematicCommand { u: 1.2, r: 0.05 };
    check(
        "kinematic",
        &k,
        &InCurrent {
            plant: k,
            current: cur,
        },
        cmd,
        vc,
    );
}

/// A sampled current, linearly interpolated: a vehicle at rest in the water
/// ends at p0 + ∫V_c dt. RK4 integrates the piecewise-linear V_c exactly
/// when the sample times fall on step boundaries.
#[test]
fn a_sampled_current_carries_a_vehicle_at_rest_by_its_integral() {
    let t = [0.0, 10.0, 30.0, 40.0];
    let v = [[0.0, 0.0], [0.5, -0.2], [0.5, 0.3], [-0.1, 0.0]];
    let s = VelocitySeries::new(&t, &v).unwrap();
    // ∫ of the piecewise-linear series over [0, 50] (held after 40 s).
    let mut integral = [0.0; 2];
    for i in 0..3 {
        for (c, slot) in integral.iter_mut().enumerate() {
            *slot += 0.5 * (v[i][c] + v[i + 1][c]) * (t[i + 1] - t[i]);
        }
    }
    for (c, slot) in integral.iter_mut().enumerate() {
        *slot += v[3][c] * 10.0;
    }
    let pl = InCurrent {
        plant: Infante::infante(),
        current: Current2::Series(s.clone()),
    };
    let (dt, n) = (0.05, 1000);
    let mut x = Vector6::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        x = pl.step(k as f64 * dt, &x, &Forces2::default(), dt, 1);
    }
    let err = (x[0] - integral[0]).abs().max((x[1] - integral[1]).abs());
    eprintln!(
        "sampled current: p(50 s) = ({:.6}, {:.6}), exact {integral:?}, error {err:.1e}",
        x[0], x[1]
    );
    assert!(err < 1e-11, "{err:e}");
    // The interpolant and its slope.
    assert_eq!(s.velocity(-1.0), [0.0, 0.0]);
    assert_eq!(s.velocity(45.0), [-0.1, 0.0]);
    assert!((s.velocity(20.0)[1] - 0.05).abs() < 1e-15);
    assert_eq!(s.acceleration(20.0), [0.0, 0.025]);
    assert_eq!(s.acceleration(10.0), [0.0, 0.025]);
    assert_eq!(s.acceleration(45.0), [0.0, 0.0]);
    assert_eq!(s.acceleration(-1.0), [0.0, 0.0]);
}

#[test]
fn bad_currents_name_their_key() {
    assert_eq!(
        Current2::constant([f64::NAN, 0.0]).unwrap_err().field(),
        "disturbance.velocity"
    );
    assert_eq!(
        VelocitySeries::<2>::new(&[], &[]).unwrap_err().field(),
        "disturbance.t"
    );
    assert_eq!(
        VelocitySeries::new(&[0.0, 0.0], &[[0.0; 2]; 2])
            .unwrap_err()
            .field(),
        "disturbance.t"
    );
    assert_eq!(
        VelocitySeries::new(&[0.0], &[[0.0; 3]; 2])
            .unwrap_err()
            .field(),
        "disturbance.velocity"
    );
    assert_eq!(
        VelocitySeries::new(&[0.0], &[[f64::INFINITY, 0.0]])
            .unwrap_err()
            .field(),
        "disturbance.velocity"
    );
}

/// The ground velocity in body axes is (u, v) + R(ψ_B)ᵀ V_c: rotated back
/// to the inertial frame it is the kinematics' (ẋ, ẏ) of the plant in the current.
#[test]
fn ground_velocity_is_the_plants_kinematics() {
    let vc = [0.3, -0.4];
    let pl = InCurrent {
        plant: Infante::infante(),
        current: Current2::constant(vc).unwrap(),
    };
    for psi in [-2.0f64, 0.0, 0.6, 3.0] {
        let x = Vector6::new(0.0, 0.0, psi, 1.3, -0.2, 0.1);
        let d = pl.derivative(0.0, &x, &Forces2::default());
        let (ug, vg) = ground_velocity_body(psi, x[3], x[4], vc);
        let (s, c) = psi.sin_cos();
        assert!((ug * c - vg * s - d[0]).abs() < 1e-15);
        assert!((ug * s + vg * c - d[1]).abs() < 1e-15);
    }
}

/// 3-D: a sampled current whose samples are all equal is the constant
/// current, and a vehicle at rest in a varying current (level, so that the
/// restoring moment stays 0) keeps ν_r = 0 and moves by ∫V_c dt: the term
/// R_IBᵀ V̇_c of ν̇_c is what makes it (without it the vehicle lags the water).
/// The step dt = 1/16 s is exact in binary, so the kinks of V_c fall on step
/// boundaries; what remains is the one stage of the step ending at a kink
/// that sees the next segment's slope: |ν_r| ≤ (dt/6)·|ΔV̇_c| (7.4e-4 m/s
/// here), against |V_c| ~ 0.7 m/s of lag without the term. Away from kinks
/// the identity is exact: checked by finite differences first.
#[test]
fn five_dof_plant_in_a_sampled_current() {
    let vehicle = DoPan::new(DoPanParams::DO_PAN).unwrap();
    let vc = [0.4, -0.3, 0.05];
    let constant = DoPanPlant::new(vehicle, Disturbance::Current { velocity: vc }).unwrap();
    let flat = DoPanPlant::new(
        vehicle,
        Disturbance::CurrentSeries(VelocitySeries::new(&[0.0, 5.0], &[vc, vc]).unwrap()),
    )
    .unwrap();
    let x = State3::from([1.0, 2.0, 30.0, 0.2, 1.0, 2.0, 0.1, -0.1, 0.05, 0.03]);
    let cmd = Forces3 {
        tau_u: 500.0,
        tau_q: 10.0,
        tau_r: -20.0,
    };
    for t in [0.0, 2.5, 7.0] {
        assert_eq!(
            constant.derivative(t, &x, &cmd),
            flat.derivative(t, &x, &cmd)
        );
    }

    let t = [0.0, 20.0, 40.0];
    let v = [[0.0, 0.0, 0.0], [0.6, -0.3, 0.1], [0.2, 0.4, 0.0]];
    let varying = DoPanPlant::new(
        vehicle,
        Disturbance::CurrentSeries(VelocitySeries::new(&t, &v).unwrap()),
    )
    .unwrap();
    // d/dt (R_IBᵀ(θ, ψ) V_c(t)) along θ̇ = q, ψ̇ = r/cosθ equals the plant's ν̇
    // at ν = ν_c (the kinetics vanish at ν_r = 0), for any attitude and rates.
    for (th, ps, q, r, tm) in [(0.3, 1.0, 0.05, -0.08, 7.0), (-0.6, -2.0, -0.1, 0.2, 31.0)] {
        let h = 1e-5;
        let nu_c = current_body(&series_at(&varying, tm), th, ps);
        let xs = State3::from([0.0, 0.0, 50.0, th, ps, nu_c[0], nu_c[1], nu_c[2], q, r]);
        let at = |s: f64| {
            current_body(
                &series_at(&varying, tm + s),
                th + q * s,
                ps + r / th.cos() * s,
            )
        };
        let fd = (at(h) - at(-h)) / (2.0 * h);
        let d = varying.derivative(tm, &xs, &Forces3::default());
        // Restoring and Munk moments act on q, r only; u̇, v̇, ẇ are ν̇_c here.
        let got = Vector3::new(d[5], d[6], d[7]);
        assert!((got - fd).norm() < 1e-9, "{got} vs {fd}");
    }
    let (dt, n) = (0.0625, 800);
    let psi0 = 0.8;
    let mut x = State3::from([0.0, 0.0, 50.0, 0.0, psi0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let mut worst_rel: f64 = 0.0;
    for k in 0..n {
        x = varying.step(k as f64 * dt, &x, &Forces3::default(), dt, 1);
        let vc_t = match &varying.disturbance {
            Disturbance::CurrentSeries(s) => s.velocity((k + 1) as f64 * dt),
            _ => unreachable!(),
        };
        let nu_c = current_body(&vc_t, x[3], x[4]);
        worst_rel = worst_rel.max((Vector3::new(x[5], x[6], x[7]) - nu_c).norm());
    }
    let mut integral = [0.0; 3];
    for i in 0..2 {
        for (c, slot) in integral.iter_mut().enumerate() {
            *slot += 0.5 * (v[i][c] + v[i + 1][c]) * (t[i + 1] - t[i]);
        }
    }
    for (c, slot) in integral.iter_mut().enumerate() {
        *slot += v[2][c] * 10.0; // held after 40 s
    }
    let kink = |i: usize| -> f64 {
        let a0 = Vector3::from(v[i]) - Vector3::from(v[i - 1]);
        let a1 = if i + 1 < v.len() {
            Vector3::from(v[i + 1]) - Vector3::from(v[i])
        } else {
            Vector3::zeros()
        };
        (a1 / 20.0 - a0 / 20.0).norm()
    };
    let bound = dt / 6.0 * kink(1).max(kink(2));
    let err = (x[0] - integral[0])
        .abs()
        .max((x[1] - integral[1]).abs())
        .max((x[2] - 50.0 - integral[2]).abs());
    eprintln!(
        "5-DOF, sampled current from rest: max |nu_r| = {worst_rel:.1e} m/s (bound {bound:.1e}), position error {err:.1e} m, theta {:.1e}, psi - psi0 {:.1e}",
        x[3],
        x[4] - psi0
    );
    assert!(worst_rel <= 1.01 * bound, "{worst_rel:e} > {bound:e}");
    assert!(err < 0.05, "{err:e}");
    // The kinks' small ν_r excites the Munk moments a little.
    assert!((x[4] - psi0).abs() < 1e-2 && x[3].abs() < 1e-2);
}

fn series_at(p: &DoPanPlant, t: f64) -> [f64; 3] {
    match &p.disturbance {
        Disturbance::CurrentSeries(s) => s.velocity(t),
        _ => unreachable!(),
    }
}
