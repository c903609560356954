//! Actuator dynamics (issue 12, item 4): step responses against the
//! first-order solution, the rate limit held exactly (to rounding), the
//! dynamics off bit for bit the static vehicle, and the REMUS 100 turning
//! circle still within 3 % of MSS with fast actuators.

use auv_core::model::{Actuated, ActuatorDynamics, Actuators, Plant, Remus100, State15, State6};

fn dynamics(tn: f64, rn: f64, tf: f64, rf: f64) -> ActuatorDynamics {
    ActuatorDynamics {
        rpm_time_constant: tn,
        rpm_rate_limit: rn,
        fin_time_constant: tf,
        fin_rate_limit: rf,
    }
}

fn surge(u: f64) -> State6 {
    let mut x = State6::zeros();
    x[6] = u;
    x
}

/// `n` control periods of `dt` from `x0` under `cmd`, every state kept.
fn run(p: &Actuated, x0: State15, cmd: Actuators, dt: f64, n: usize) -> Vec<State15> {
    let mut out = Vec::with_capacity(n + 1);
    let mut x = x0;
    out.push(x);
    for k in 0..n {
        x = p.step(k as f64 * dt, &x, &cmd, dt, 1);
        out.push(x);
    }
    out
}

#[test]
fn step_responses_match_the_first_order_solution() {
    let inf = f64::INFINITY;
    let p = Actuated::new(Remus100::mss(), dynamics(1.0, inf, 0.1, inf)).unwrap();
    let cmd = Actuators {
        rpm: 1000.0,
        delta_r: 0.2,
        delta_s: -0.1,
    };
    let x0 = p.initial(&surge(1.0), &Actuators::default());
    let dt = 0.01;
    let xs = run(&p, x0, cmd, dt, 500);
    let (mut e_rpm, mut e_fin) = (0.0_f64, 0.0_f64);
    for (k, x) in xs.iter().enumerate() {
        let t = k as f64 * dt;
        e_rpm = e_rpm.max((x[12] - 1000.0 * (1.0 - (-t / 1.0).exp())).abs());
        e_fin = e_fin.max((x[13] - 0.2 * (1.0 - (-t / 0.1).exp())).abs());
        e_fin = e_fin.max((x[14] + 0.1 * (1.0 - (-t / 0.1).exp())).abs());
    }
    // RK4's global error on ȧ = (A − a)/T: to leading order a local error
    // A e^(−t/T) (h/T)⁵/120 per step, summed over t/h steps:
    // A (t/T) e^(−t/T) (h/T)⁴/120, largest at t = T: A (h/T)⁴/(120 e).
    let lead = |a: f64, z: f64| a * z.powi(4) / (120.0 * core::f64::consts::E);
    assert!(e_rpm < 1.1 * lead(1000.0, dt / 1.0), "rpm error {e_rpm}");
    assert!(e_fin > 0.9 * lead(0.2, dt / 0.1), "fin error {e_fin}");
    // Exactly: RK4 multiplies the distance to the target by
    // P(z) = 1 + z + z²/2 + z³/6 + z⁴/24, z = −h/T, in each step, so the lag
    // is a_k = A (1 − P^k): the fin states match it to rounding (the lag
    // does not depend on the vehicle), and their largest distance to the
    // first-order solution is max_k A |P^k − e^(kz)|.
    let z = -dt / 0.1;
    let pz = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z.powi(4) / 24.0;
    let mut predicted = 0.0_f64;
    for (k, x) in xs.iter().enumerate() {
        let pk = pz.powi(k as i32);
        assert!(
            (x[13] - 0.2 * (1.0 - pk)).abs() < 1e-15,
            "k = {k}: {}",
            x[13]
        );
        assert!(
            (x[14] + 0.1 * (1.0 - pk)).abs() < 1e-15,
            "k = {k}: {}",
            x[14]
        );
        predicted = predicted.max(0.2 * (pk - (k as f64 * z).exp()).abs());
    }
    assert!((e_fin - predicted).abs() < 1e-15, "{e_fin} vs {predicted}");
    // and halving h divides the fin error by about 16 (fourth order)
    let x0 = p.initial(&surge(1.0), &Actuators::default());
    let fine = run(&p, x0, cmd, dt / 2.0, 20);
    let coarse = run(&p, x0, cmd, dt, 10);
    let exact = 0.2 * (1.0 - (-0.1_f64 / 0.1).exp());
    let ratio = (coarse[10][13] - exact).abs() / (fine[20][13] - exact).abs();
    assert!((13.0..19.0).contains(&ratio), "order ratio {ratio}");
    // negative control: a different time constant misses the solution by far
    let slow = Actuated::new(Remus100::mss(), dynamics(1.2, inf, 0.12, inf)).unwrap();
    let xs = run(&slow, x0, cmd, dt, 100);
    assert!((xs[100][12] - 1000.0 * (1.0 - (-1.0_f64).exp())).abs() > 10.0);
}

#[test]
fn the_rate_limit_holds_exactly() {
    let rate = 0.05; // rad/s, slow against the lag (T = 0.1 s)
    let p = Actuated::new(Remus100::mss(), dynamics(0.0, f64::INFINITY, 0.1, rate)).unwrap();
    let cmd = Actuators {
        rpm: 1200.0,
        delta_r: 0.3,
        delta_s: -1.0, // beyond the 20 deg limit: the target is -20 deg
    };
    let dt = 0.05;
    let x0 = p.initial(&surge(2.0), &Actuators::default());
    let xs = run(&p, x0, cmd, dt, 200 * 20);
    let dmax = 20f64.to_radians();
    let mut on_slope = 0;
    for (k, w) in xs.windows(2).enumerate() {
        for i in [13, 14] {
            let step = (w[1][i] - w[0][i]).abs();
            assert!(step <= rate * dt * (1.0 + 1e-12), "k = {k}: |dδ| = {step}");
        }
        assert!(w[1][14] >= -dmax && w[1][13] <= 0.3);
        // on the slope (far from the target) the deflection is R t exactly
        let t = (k + 1) as f64 * dt;
        if 0.3 - rate * t > rate * 0.1 + 1e-9 {
            assert!((w[1][13] - rate * t).abs() < 1e-12, "t = {t}: {}", w[1][13]);
            on_slope += 1;
        }
        // the static propeller takes the command at once (held)
        assert_eq!(w[1][12], 1200.0);
    }
    assert!(on_slope > 100);
    // ends at the targets
    let last = xs[xs.len() - 1];
    assert!((last[13] - 0.3).abs() < 1e-9 && (last[14] + dmax).abs() < 1e-9);
    // negative control: without the rate limit the first step is far larger
    let free = Actuated::new(
        Remus100::mss(),
        dynamics(0.0, f64::INFINITY, 0.1, f64::INFINITY),
    )
    .unwrap();
    let xs = run(&free, x0, cmd, dt, 1);
    assert!(xs[1][13] > 10.0 * rate * dt);
}

#[test]
fn dynamics_off_is_the_static_vehicle_bit_for_bit() {
    let p = Actuated::new(Remus100::mss(), ActuatorDynamics::off()).unwrap();
    let v = Remus100::mss();
    let cmd = Actuators {
        rpm: 1525.0,
        delta_r: 0.5, // saturated at 20 deg
        delta_s: 0.05,
    };
    let dt = 0.05;
    let mut x = surge(2.54);
    let mut y = p.initial(&x, &Actuators::default());
    for k in 0..2000 {
        let t = k as f64 * dt;
        x = v.step(t, &x, &cmd, dt, 2);
        y = p.step(t, &y, &cmd, dt, 2);
        for i in 0..12 {
            assert_eq!(x[i].to_bits(), y[i].to_bits(), "k = {k}, state {i}");
        }
    }
    let a = v.applied(&cmd);
    assert_eq!((y[12], y[13], y[14]), (a.rpm, a.delta_r, a.delta_s));
}

#[test]
fn turning_circle_with_fast_actuators_matches_mss() {
    // PVS's fin lag (0.1 s) with a 0.5 rad/s rate limit (a rudder servo
    // class figure) and a 0.5 s propeller lag, starting from rest actuators.
    let p = Actuated::new(Remus100::mss(), dynamics(0.5, f64::INFINITY, 0.1, 0.5)).unwrap();
    let dt = 0.05;
    p.check_step(dt).unwrap();
    for (deg, mss) in [(10.0_f64, 32.30), (15.0, 24.47)] {
        let cmd = Actuators {
            rpm: 1525.0,
            delta_r: deg.to_radians(),
            delta_s: 0.0,
        };
        let x0 = p.initial(
            &surge(2.54),
            &Actuators {
                rpm: 1525.0,
                delta_r: 0.0,
                delta_s: 0.0,
            },
        );
        let xs = run(&p, x0, cmd, dt, 6000);
        let half = &xs[3000..];
        let ext = |i: usize| {
            let (lo, hi) = half
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x[i]), b.max(x[i])));
            hi - lo
        };
        let d = 0.5 * (ext(0) + ext(1));
        assert!(
            (d - mss).abs() / mss < 0.03,
            "δ_r = {deg}°: {d} m vs MSS {mss}"
        );
        // the rudder reached its command by the rate limit: 10° at 0.5 rad/s takes 0.35 s
        let k = (deg.to_radians() / 0.5 / dt).ceil() as usize;
        assert!(xs[k][13] < deg.to_radians() && xs[k + 40][13] > 0.99 * deg.to_radians());
    }
}

#[test]
fn forces_are_the_static_forces_of_the_positions() {
    let p = Actuated::new(Remus100::mss(), dynamics(1.0, f64::INFINITY, 0.1, 1.0)).unwrap();
    let v = Remus100::mss();
    let a = Actuators {
        rpm: 900.0,
        delta_r: 0.1,
        delta_s: -0.2,
    };
    let mut x6 = surge(1.5);
    x6[7] = 0.1;
    x6[11] = 0.05;
    let x = p.initial(&x6, &a);
    let nu_r = v.body().relative_velocity(&x6, &v.current);
    assert_eq!(p.forces(&x), v.actuator_forces(&nu_r, &a));
}
