//! The fuzzy sliding-mode baseline (Z21 eq. 43–44, SPEC §10) one tick at a
//! time, on prepared states and independent of any closed-loop outcome: the
//! command is the law as SPEC writes it, the weight law moves ξ̂ by
//! g_j j_e S_j dt / ζ_j (direction and size), and in V = ½ j_e² + ½ ζ_j ξ̃_jᵀξ̃_j
//! the weights' term cancels the cross term the estimate ρ̂_j = ξ̂_jᵀS_j leaves
//! in j_e·ė_j on the plant.
//!
//! (The closed-loop numbers of the FSMC are in `z21_acceptance.rs`.)

use auv_core::control::{
    Controller, FsmcConfig, FuzzyBasis, FuzzySmc, Kinematic3Config, RateFilter,
};
use auv_core::model::{DoPan, Forces3, State3};
use auv_core::path::{Line3, Path3};

const NODES: usize = auv_core::control::fuzzy::NODES;

fn config() -> FsmcConfig {
    FsmcConfig {
        kinematic: Kinematic3Config::PRACTICAL,
        ..FsmcConfig::Z21
    }
}

/// Z21 Case 1's line y = 5, z = 50 along x.
fn controller() -> FuzzySmc<Path3> {
    let line: Path3 = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into();
    FuzzySmc::new(DoPan::do_pan(), line, config(), 9.0).unwrap()
}

/// Prepared states [x, y, z, θ, ψ, u, v, w, q, r] near the line, with velocity
/// errors of both signs in every channel.
fn prepared_states() -> Vec<State3> {
    let mut out = vec![];
    for (y, z, theta, psi) in [(6.0, 51.0, 0.1, 0.2), (4.0, 48.5, -0.2, -0.3)] {
        for (u, q, r) in [(4.6, 0.15, -0.2), (3.3, -0.25, 0.1), (4.1, 0.05, 0.3)] {
            out.push(State3::from([10.0, y, z, theta, psi, u, 0.2, -0.1, q, r]));
        }
    }
    out
}

/// Prepared weights: non-zero, different per node and channel, of size
/// `scale` (N, N m).
fn prepared_xi(scale: f64) -> [[f64; NODES]; 3] {
    core::array::from_fn(|j| {
        core::array::from_fn(|i| scale * ((1.0 + 0.5 * j as f64) * (i as f64 - 2.5) + 0.3))
    })
}

/// Nominal g_j = (1/m11, 1/m55, 1/m66) and the plant's kinetic index of each
/// channel [u, q, r] in [u̇, v̇, ẇ, q̇, ṙ].
fn g_nominal() -> [f64; 3] {
    let p = DoPan::<f64>::do_pan();
    let p = p.params();
    [1.0 / p.m11, 1.0 / p.m55, 1.0 / p.m66]
}
const KINETIC_INDEX: [usize; 3] = [0, 3, 4];

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// SPEC §10 written out, over a sequence of ticks (so that the filtered
/// q̇_d, ṙ_d are not zero; they are rebuilt here from the recorded q_d, r_d
/// with filters of their own), with prepared weights:
///   τ_u = [u̇_d − f_u − k1f u_e − x_e cosθ_e cosψ_e / cos α − k2f sgn(u_e)]/g_u − ρ̂_u
///   τ_q = [q̇_d − f_q − k3f q_e − θ_e + θ_app − k4f sgn(q_e)]/g_q − ρ̂_q
///   τ_r = [ṙ_d − f_r − k5f r_e − ψ_e + ψ_app − k6f sgn(r_e)]/g_r − ρ̂_r
/// with f the nominal model's free accelerations, u̇_d = 0, ρ̂_j = ξ̂_jᵀS_j(j_e)
/// at the weights before the tick. Tolerance: the library sums the same
/// terms in the same order up to the division by g; 1e-12 of the sum of the
/// terms' magnitudes.
#[test]
fn command_is_the_spec_law_with_the_estimate_subtracted() {
    let cfg = config();
    let model = DoPan::do_pan();
    let g = g_nominal();
    let basis = FuzzyBasis::channels(cfg.span).unwrap();
    let mut c = controller();
    c.set_xi(prepared_xi(100.0));
    let (mut qd_f, mut rd_f) = (
        RateFilter::new(cfg.t_f, false),
        RateFilter::new(cfg.t_f, false),
    );
    let dt = 0.01;
    let mut nonzero_rates = 0;
    for x in prepared_states() {
        let xi = c.xi();
        let (cmd, d) = c.step(&x, dt).unwrap();
        let k = d.kin;
        let e = [x[5] - k.u_d, x[8] - k.q_d, x[9] - k.r_d];
        assert_eq!(d.errors, e);
        let (qd_dot, rd_dot) = (qd_f.update(k.q_d, dt), rd_f.update(k.r_d, dt));
        nonzero_rates += (qd_dot != 0.0 && rd_dot != 0.0) as usize;
        let free = model.kinetics(&x, &Forces3::default(), &[0.0; 5]);
        let kf = cfg.kf;
        let terms: [Vec<f64>; 3] = [
            vec![
                -free[0],
                -kf[0] * e[0],
                -k.xe * k.theta_e.cos() * k.psi_e.cos() / k.alpha.cos(),
                -kf[1] * sgn(e[0]),
            ],
            vec![
                qd_dot,
                -free[3],
                -kf[2] * e[1],
                -k.theta_e,
                k.theta_app,
                -kf[3] * sgn(e[1]),
            ],
            vec![
                rd_dot,
                -free[4],
                -kf[4] * e[2],
                -k.psi_e,
                k.psi_app,
                -kf[5] * sgn(e[2]),
            ],
        ];
        let got = [cmd.tau_u, cmd.tau_q, cmd.tau_r];
        for j in 0..3 {
            let s = basis[j].eval(e[j]);
            let rho: f64 = (0..NODES).map(|i| xi[j][i] * s[i]).sum();
            assert!(rho.abs() > 1.0, "channel {j}: ρ̂ = {rho} too small to test");
            assert!(
                (c.rho()[j] - rho).abs() <= 1e-12 * rho.abs(),
                "channel {j}: rho() {} vs ξ̂ᵀS {rho}",
                c.rho()[j]
            );
            let v: f64 = terms[j].iter().sum();
            let want = v / g[j] - rho;
            let scale = terms[j].iter().map(|t| t.abs()).sum::<f64>() / g[j] + rho.abs();
            assert!(
                (got[j] - want).abs() <= 1e-12 * scale,
                "{x:?} channel {j}: τ {} vs SPEC §10 {want}",
                got[j]
            );
        }
    }
    assert!(nonzero_rates >= 4, "the filtered rates must take part");
}

/// SPEC §10 weight law ξ̂̇_j = g_j j_e S_j(j_e)/ζ_j by forward Euler over the
/// tick: from prepared weights, every node of every channel moves by
/// g_j j_e S_ji dt/ζ_j — in the direction of j_e (S > 0, g > 0, ζ > 0) and by
/// this amount. ζ differ per channel (1.0, 0.5, 0.2), so a mix-up shows.
/// The weights start at 0 (as after construction), so Δξ̂ is read without
/// cancellation: tolerance 4ε|Δξ̂|. (The steps are small — g_j = 1/m is
/// ~1e-3..1e-4, so |Δξ̂| ~ 1e-6 per tick here: in N, N m the FSMC's weights
/// learn slowly.)
#[test]
fn weight_law_moves_each_weight_by_g_e_s_over_zeta() {
    let cfg = config();
    let g = g_nominal();
    let basis = FuzzyBasis::channels(cfg.span).unwrap();
    let dt = 0.05;
    for x in prepared_states() {
        let mut c = controller();
        let xi0 = c.xi();
        assert_eq!(xi0, [[0.0; NODES]; 3]);
        let (_, d) = c.step(&x, dt).unwrap();
        let xi1 = c.xi();
        for j in 0..3 {
            let ej = d.errors[j];
            assert!(ej != 0.0);
            let s = basis[j].eval(ej);
            for i in 0..NODES {
                let want = g[j] * ej * s[i] / cfg.zeta[j] * dt;
                let got = xi1[j][i] - xi0[j][i];
                assert!(
                    (got - want).abs() <= 4.0 * f64::EPSILON * want.abs(),
                    "{x:?} channel {j} node {i}: Δξ̂ {got:e} vs g e S dt/ζ = {want:e}"
                );
                assert!(
                    want != 0.0 && got.signum() == ej.signum(),
                    "direction of j_e"
                );
            }
        }
    }
    // reset forgets the weights
    let mut c = controller();
    c.set_xi(prepared_xi(1.0));
    c.reset();
    assert_eq!(c.xi(), [[0.0; NODES]; 3]);
}

/// SPEC §10 Lyapunov bookkeeping: with the plant equal to the nominal model
/// and no disturbance (ξ* = 0, so ξ̃ = ξ̂), the estimate's part of the command,
/// −ρ̂_j, contributes to j̇ the amount Δj̇ = −b_j ρ̂_j, b_j the plant's input
/// gain of the channel (read from its kinetics with a probe force; = g_j
/// when the model is exact), hence the cross term j_e Δj̇ = −g_j j_e ξ̂_jᵀS_j
/// in V̇; the weights' term ζ_j ξ̂_jᵀ ξ̂̇_j = g_j j_e ξ̂_jᵀS_j cancels it. Δj̇ is
/// taken from the plant's kinetics, ξ̂̇ as the tick's Δξ̂/dt. A flipped law
/// doubles the sum, frozen weights leave the cross term. The weights are
/// prepared small (~1e-3) because Δξ̂, read as a difference, carries
/// ε|ξ̂|/|Δξ̂| relative error and |Δξ̂| ~ 1e-6 (g_j ~ 1e-3..1e-4); the
/// ratio is independent of the weights' size otherwise. Measured worst
/// |sum|/|cross| 2.5e-12 (printed); asserted ≤ 1e-10.
#[test]
fn weight_law_cancels_the_estimates_cross_term_in_v_dot() {
    let cfg = config();
    let plant = DoPan::do_pan();
    let dt = 0.05;
    let mut worst: f64 = 0.0;
    for x in prepared_states() {
        let mut c = controller();
        c.set_xi(prepared_xi(1e-3));
        let xi0 = c.xi();
        let (_, d) = c.step(&x, dt).unwrap();
        let xi1 = c.xi();
        let rho = c.rho();
        for j in 0..3 {
            // The plant's input gain of channel j, from its kinetics with a
            // probe force (large, so that the difference is not rounding).
            let probe = 1e4;
            let mut f = [0.0; 3];
            f[j] = probe;
            let push = Forces3 {
                tau_u: f[0],
                tau_q: f[1],
                tau_r: f[2],
            };
            let k = KINETIC_INDEX[j];
            let gain = (plant.kinetics(&x, &push, &[0.0; 5])[k]
                - plant.kinetics(&x, &Forces3::default(), &[0.0; 5])[k])
                / probe;
            // The estimate's part −ρ̂_j of the command moves j̇ by −gain·ρ̂_j.
            let cross = d.errors[j] * (-gain * rho[j]);
            let adapt: f64 = (0..NODES)
                .map(|i| cfg.zeta[j] * xi0[j][i] * (xi1[j][i] - xi0[j][i]) / dt)
                .sum();
            assert!(cross.abs() > 1e-12, "channel {j}: cross term {cross:e}");
            assert!(
                (cross + adapt).abs() <= 1e-10 * cross.abs(),
                "{x:?} channel {j}: cross {cross:e} + weights' term {adapt:e}"
            );
            worst = worst.max((cross + adapt).abs() / cross.abs());
        }
    }
    eprintln!("FSMC: worst |cross + weights' term| / |cross| = {worst:.1e}");
}

/// At a zero velocity error the sliding term k sgn(j_e) vanishes (sgn(0) =
/// 0, SPEC §10): the command is then [v̇_d − f − …]/g − ρ̂ without it, and the
/// weights do not move (ξ̂̇ ∝ j_e). The state is prepared with u = u_d and
/// q, r set to the q_d, r_d the kinematic layer computes at it (q_d, r_d do
/// not depend on q, r at the first tick: the flow-angle rates start at 0),
/// so every j_e is exactly 0.
#[test]
fn zero_velocity_error_has_no_sliding_term_and_no_adaptation() {
    let x0 = State3::from([10.0, 6.0, 51.0, 0.1, 0.2, 4.0, 0.2, -0.1, 0.0, 0.0]);
    let (_, d) = controller().step(&x0, 0.05).unwrap();
    let mut x = x0;
    x[8] = d.kin.q_d;
    x[9] = d.kin.r_d;
    let mut c = controller();
    c.set_xi(prepared_xi(100.0));
    let (cmd, d) = c.step(&x, 0.05).unwrap();
    assert_eq!(d.errors, [0.0; 3], "prepared: every velocity error is 0");
    assert_eq!(c.xi(), prepared_xi(100.0), "ξ̂̇ = g e S/ζ = 0");
    // Against a controller without the sliding gains, whose command differs
    // only by the −k sgn(e)/g terms.
    let cfg = FsmcConfig {
        kf: {
            let mut kf = config().kf;
            kf[1] = 0.0;
            kf[3] = 0.0;
            kf[5] = 0.0;
            kf
        },
        ..config()
    };
    let line: Path3 = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0])
        .unwrap()
        .into();
    let mut plain = FuzzySmc::new(DoPan::do_pan(), line, cfg, 9.0).unwrap();
    plain.set_xi(prepared_xi(100.0));
    let (cmd0, _) = plain.step(&x, 0.05).unwrap();
    assert_eq!(cmd, cmd0);
}

/// The fuzzy basis of both Z21 kinetic laws (SPEC §9, the FSMC's S_j):
/// S(x) = [s_1..s_7]/Σ s_i, s_i = exp(−(x − κ_i)²/η²), centres κ_i evenly
/// spaced on [−span, span] and width η = their spacing; it sums to 1, and far
/// outside the centres (every s_i underflowing) the nearest end node takes
/// it all. Written out here, compared to the rounding of exp's argument.
#[test]
fn fuzzy_basis_is_the_normalised_gaussian_of_spec_9() {
    for span in [0.5, 2.0] {
        let basis = FuzzyBasis::new(span).unwrap();
        let step = 2.0 * span / 6.0;
        for x in [
            -1.3 * span,
            -0.4 * span,
            0.0,
            0.05 * span,
            0.7 * span,
            2.5 * span,
        ] {
            let arg: [f64; NODES] = core::array::from_fn(|i| {
                let d = x - (-span + step * i as f64);
                d * d / (step * step)
            });
            let raw = arg.map(|a| (-a).exp());
            let sum: f64 = raw.iter().sum();
            let s = basis.eval(x);
            for i in 0..NODES {
                let want = raw[i] / sum;
                // exp turns the argument's rounding (a few ε relative) into
                // an error of a few ε·|arg| relative; the sum adds ~7ε.
                let tol = (16.0 + 4.0 * arg[i]) * f64::EPSILON * want;
                assert!(
                    (s[i] - want).abs() <= tol,
                    "span {span}, x {x}: S[{i}] {} vs {want}",
                    s[i]
                );
            }
            assert!((s.sum() - 1.0).abs() <= 8.0 * f64::EPSILON);
        }
        for (x, node) in [(1e3 * span, NODES - 1), (-1e3 * span, 0)] {
            let s = basis.eval(x);
            for i in 0..NODES {
                assert_eq!(s[i], if i == node { 1.0 } else { 0.0 }, "x {x}: S[{i}]");
            }
        }
    }
}
