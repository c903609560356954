//! The adaptive laws of the Z21 fuzzy controller on prepared states,
//! independent of any closed-loop outcome (SPEC §9, Z21 eq. 30–32; the three
//! forms of `FuzzyLaw`):
//!
//! * the command and each update (ξ̂, D̂, ĝ) against the law as written:
//!   direction and size, the dead zone, the projection of ĝ;
//! * the Lyapunov bookkeeping of Z21's proof (eq. 36–40), where the theory
//!   gives it: each estimate's term cancels its cross term in V̇, for any
//!   value of the unknown it estimates;
//! * `AdaptiveFuzzy::step` advances exactly by the pure law of
//!   `FuzzyConfig::channel_law` (forward Euler, then the projection).
//!
//! Each check fails when its law's sign is flipped or its estimate frozen
//! (the mutation table of issue 7 lists which).

use auv_core::control::{
    AdaptiveFuzzy, Channel, ChannelLaw, Controller, FlowRates, FuzzyBasis, FuzzyConfig, FuzzyLaw,
    Kinematic3Config,
};
use auv_core::math::signum0 as sign;
use auv_core::model::State3;
use auv_core::path::Line3;
use auv_core::RunError;
use nalgebra::SVector;

const NODES: usize = 7;

/// The three forms with their presets: (name, configuration).
fn forms() -> [(&'static str, FuzzyConfig); 4] {
    let no_dead_zone = FuzzyConfig {
        law: match FuzzyConfig::PRACTICAL.law {
            FuzzyLaw::CertaintyEquivalent {
                boundary, g_max, ..
            } => FuzzyLaw::CertaintyEquivalent {
                boundary,
                g_max,
                dead_zone: [0.0; 3],
            },
            _ => unreachable!("the practical preset is certainty-equivalent"),
        },
        ..FuzzyConfig::PRACTICAL
    };
    [
        ("paper", FuzzyConfig::Z21),
        ("practical_si", FuzzyConfig::PRACTICAL_SI),
        ("practical", FuzzyConfig::PRACTICAL),
        ("practical, no dead zone", no_dead_zone),
    ]
}

/// A deterministic spread of numbers in [−1, 1] (no RNG dependency).
fn spread(k: usize) -> f64 {
    let x = ((k as f64 + 1.0) * 0.618_033_988_749_895).fract();
    2.0 * x - 1.0
}

/// A prepared channel: nonzero ξ̂ of both signs, D̂ > 0, ĝ in (0, 1).
fn channel(seed: usize, scale: f64) -> Channel {
    Channel {
        xi: SVector::<f64, NODES>::from_fn(|j, _| scale * spread(seed * 7 + j)),
        d: scale * (0.2 + 0.1 * spread(seed).abs()),
        g: 0.3 + 0.4 * spread(seed + 3).abs(),
        approx: 0.0,
        adaptive: 0.0,
    }
}

/// Errors per channel to prepare: both signs, inside and outside the dead
/// zones (δ = 0.01 m/s, 0.005 rad/s) and the boundary layers (ϵ ≤ 0.1).
const ERRORS: [f64; 8] = [-0.7, -0.2, -0.03, -0.004, 0.002, 0.02, 0.15, 0.9];

/// (boundary ϵ_i, dead zone δ_i) of channel `i` (ϵ = 0: sign()).
fn layer(cfg: &FuzzyConfig, i: usize) -> (f64, f64) {
    match cfg.law {
        FuzzyLaw::Paper => (0.0, 0.0),
        FuzzyLaw::Practical { boundary, .. } => (boundary[i], 0.0),
        FuzzyLaw::CertaintyEquivalent {
            boundary,
            dead_zone,
            ..
        } => (boundary[i], dead_zone[i]),
    }
}

/// The error the estimates adapt on, as SPEC §9 and the module docs write it:
/// ∇_e, or ∇_e − δ sat(∇_e/δ).
fn adapt_error(e: f64, dz: f64) -> f64 {
    if e.abs() <= dz {
        0.0
    } else {
        e - dz * sign(e)
    }
}

/// One prepared case: the law of channel `i` at error `e` with estimates `c`.
struct Case {
    label: String,
    cfg: FuzzyConfig,
    i: usize,
    e: f64,
    s: SVector<f64, NODES>,
    c: Channel,
    law: ChannelLaw,
    /// Boundary layer ϵ of the channel (0: sign()).
    eps: f64,
    /// The adaptation error the law must use: ∇_e − δ sat(∇_e/δ).
    ea: f64,
    /// σ(∇_e) of the bound terms: sign(∇_e), or tanh(∇_e/ϵ) in a boundary layer.
    sigma: f64,
}

/// Every prepared case of every form, channel and error.
fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (name, cfg) in forms() {
        let basis = FuzzyBasis::channels(cfg.span).unwrap();
        for (i, b) in basis.iter().enumerate() {
            // Estimates of the size of the channel's loads in the law's units.
            let size = if cfg.scale[i] == 1.0 { 300.0 } else { 0.3 };
            for (k, &e) in ERRORS.iter().enumerate() {
                let e = e * cfg.span[i] / 2.0;
                let s = b.eval(e);
                let c = channel(10 * i + k, size);
                let law = cfg.channel_law(i, &s, &c, e);
                let (eps, dz) = layer(&cfg, i);
                out.push(Case {
                    label: format!("{name} ch {i} e {e}"),
                    cfg,
                    i,
                    e,
                    s,
                    c,
                    law,
                    eps,
                    ea: adapt_error(e, dz),
                    sigma: if eps == 0.0 {
                        sign(e)
                    } else {
                        (e / eps).tanh()
                    },
                });
            }
        }
    }
    out
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-13 * scale.max(1.0)
}

/// τ = −(1 + ĝ) b [k∇_e + σ(∇_e)(|ξ̂ᵀS| + D̂)] for the bound forms (σ = sign
/// or tanh(∇_e/ϵ)), τ = −(1 + ĝ) b [k∇_e + ξ̂ᵀS + tanh(∇_e/ϵ) D̂] for the
/// certainty-equivalent form; `adaptive` is τ without the k term; τ̄ =
/// |ξ̂ᵀS| + D̂ + k|∇_e|. The command opposes the error: τ ∇_e < 0 for the
/// bound forms.
#[test]
fn command_is_the_spec_law() {
    for Case {
        label,
        cfg,
        i,
        e,
        s,
        c,
        law,
        eps,
        ..
    } in cases()
    {
        let approx = c.xi.dot(&s);
        let gain = (1.0 + c.g) * cfg.scale[i];
        let bound_part = match cfg.law {
            FuzzyLaw::Paper => sign(e) * (approx.abs() + c.d),
            FuzzyLaw::Practical { .. } => (e / eps).tanh() * (approx.abs() + c.d),
            FuzzyLaw::CertaintyEquivalent { .. } => approx + (e / eps).tanh() * c.d,
        };
        let tau = -gain * (cfg.k[i] * e + bound_part);
        let size = gain * (cfg.k[i] * e.abs() + approx.abs() + c.d);
        assert!(
            close(law.tau, tau, size),
            "{label}: tau {} vs {tau}",
            law.tau
        );
        assert!(
            close(law.adaptive, -gain * bound_part, size),
            "{label}: adaptive"
        );
        assert!(close(law.approx, approx, size), "{label}: approx");
        let tbar = approx.abs() + c.d + cfg.k[i] * e.abs();
        assert!(close(law.tbar, tbar, tbar), "{label}: tbar");
        if !matches!(cfg.law, FuzzyLaw::CertaintyEquivalent { .. }) {
            assert!(
                law.tau * e < 0.0,
                "{label}: tau {} does not oppose e",
                law.tau
            );
        }
    }
}

/// ξ̂̇ = ζ_ξ ∇ S with ∇ the adaptation error: every component has the sign of
/// ∇ (S > 0) and the size ζ_ξ |∇| s_j; zero inside the dead zone.
#[test]
fn xi_update_direction_and_size() {
    let mut moved = 0;
    for Case {
        label,
        cfg,
        i,
        s,
        law,
        ea,
        ..
    } in cases()
    {
        assert_eq!(law.adapt_error, ea, "{label}: adaptation error");
        for j in 0..NODES {
            let want = cfg.zeta_xi[i] * ea * s[j];
            assert!(
                close(law.xi_rate[j], want, want.abs()),
                "{label}: xi_rate[{j}]"
            );
            assert!(s[j] > 0.0);
            assert!(
                law.xi_rate[j] * ea >= 0.0,
                "{label}: xi moves against the error"
            );
        }
        if ea != 0.0 {
            moved += 1;
            // Raising ξ̂ᵀS where ∇ > 0: the fuzzy term then pushes τ down.
            assert!(law.xi_rate.dot(&s) * ea > 0.0, "{label}");
        } else {
            assert!(
                law.xi_rate.iter().all(|&v| v == 0.0),
                "{label}: inside the dead zone"
            );
        }
    }
    assert!(moved > 50, "{moved} cases outside the dead zones");
}

/// D̂̇ = ζ_D |∇| ≥ 0 for either sign of the error; zero inside the dead zone.
#[test]
fn d_update_direction_and_size() {
    for Case {
        label,
        cfg,
        i,
        law,
        ea,
        ..
    } in cases()
    {
        let want = cfg.zeta_d[i] * ea.abs();
        assert!(
            close(law.d_rate, want, want),
            "{label}: d_rate {} vs {want}",
            law.d_rate
        );
        assert_eq!(
            law.d_rate > 0.0,
            ea != 0.0,
            "{label}: D-hat grows iff outside the dead zone"
        );
    }
}

/// ĝ̇ = ζ_g ĝ³ |∇| τ̄ ≥ 0 (SPEC §9: ∝ ĝ³).
#[test]
fn g_update_direction_and_size() {
    for Case {
        label,
        cfg,
        i,
        e,
        c,
        law,
        ea,
        ..
    } in cases()
    {
        let want = cfg.zeta_g[i] * c.g.powi(3) * ea.abs() * law.tbar;
        assert!(
            close(law.g_rate, want, want),
            "{label}: g_rate {} vs {want}",
            law.g_rate
        );
        assert_eq!(
            law.g_rate > 0.0,
            ea != 0.0,
            "{label}: g-hat grows iff outside the dead zone"
        );
        // Twice ĝ: eight times the rate.
        let c2 = Channel { g: 2.0 * c.g, ..c };
        let s = FuzzyBasis::channels(cfg.span).unwrap()[i].eval(e);
        let l2 = cfg.channel_law(i, &s, &c2, e);
        assert!(
            close(l2.g_rate, 8.0 * law.g_rate, 8.0 * law.g_rate),
            "{label}: not cubic in g"
        );
    }
}

/// Forward Euler with the law's rates, then ĝ projected onto [0, g_max]
/// (practical forms) or left unbounded (paper).
#[test]
fn estimates_advance_by_euler_and_g_is_projected() {
    let dt = 0.05;
    for Case {
        label, cfg, c, law, ..
    } in cases()
    {
        let n = c.advanced(&law, dt, cfg.law.g_max());
        for j in 0..NODES {
            assert_eq!(n.xi[j], c.xi[j] + law.xi_rate[j] * dt, "{label}: xi[{j}]");
        }
        assert_eq!(n.d, c.d + law.d_rate * dt, "{label}: D");
        let g = c.g + law.g_rate * dt;
        let want = cfg.law.g_max().map_or(g, |m| g.clamp(0.0, m));
        assert_eq!(n.g, want, "{label}: g");
        assert_eq!(
            (n.approx, n.adaptive),
            (law.approx, law.adaptive),
            "{label}"
        );
    }
    // The projection binds: a rate that would carry ĝ past g_max stops at it,
    // and the paper law (no bound) goes past.
    for (name, cfg) in forms() {
        let c = Channel {
            g: 0.9,
            ..channel(1, 1.0)
        };
        let law = ChannelLaw {
            g_rate: 1e3,
            ..cfg.channel_law(0, &SVector::repeat(1.0 / 7.0), &c, 0.5)
        };
        let n = c.advanced(&law, dt, cfg.law.g_max());
        match cfg.law.g_max() {
            Some(m) => assert_eq!(n.g, m, "{name}"),
            None => assert_eq!(n.g, 0.9 + 50.0, "{name}"),
        }
    }
}

/// Lyapunov bookkeeping of Z21 eq. 36–40 for ξ̂ (the fuzzy weights) on the
/// channel ė = τ/m + f′ with f′ = ξ*ᵀS + w, the ideal weights ξ* unknown to
/// the controller and the input gain matched, m = (1 + ĝ) b. With
/// V = ½∇² + ξ̃ᵀξ̃/(2ζ_ξ), ξ̃ = ξ̂ − ξ* and ∇ the adaptation error:
/// * certainty-equivalent form: V̇ = ∇ė + ξ̃ᵀξ̂̇/ζ_ξ = −∇(k∇_e + tanh(∇_e/ϵ) D̂ − w)
///   exactly, for every ξ*: the cross term −∇ξ̃ᵀS cancels;
/// * bound forms: V̇ = −∇(k∇_e + σ(|ξ̂ᵀS| + D̂) − ξ̂ᵀS − w) with the cross
///   term cancelled as well, and −∇σ|ξ̂ᵀS| + ∇ξ̂ᵀS ≤ 0 (Z21's inequality;
///   ≤ |∇|·|ξ̂ᵀS|(1 − |tanh|) inside the boundary layer).
#[test]
fn xi_term_cancels_its_cross_term_in_v_dot() {
    for Case {
        label,
        cfg,
        i,
        e,
        s,
        c,
        law,
        sigma,
        ea,
        ..
    } in cases()
    {
        let m = (1.0 + c.g) * cfg.scale[i];
        for trial in 0..4 {
            let xi_star = SVector::<f64, NODES>::from_fn(|j, _| {
                c.xi[j] + (1.0 + c.xi.amax()) * spread(31 * trial + j + i)
            });
            let w = 0.01 * spread(trial);
            let edot = law.tau / m + xi_star.dot(&s) + w;
            let xi_tilde = c.xi - xi_star;
            let v_dot = ea * edot + xi_tilde.dot(&law.xi_rate) / cfg.zeta_xi[i];
            let approx = c.xi.dot(&s);
            let rest = match cfg.law {
                FuzzyLaw::CertaintyEquivalent { .. } => cfg.k[i] * e + sigma * c.d - w,
                _ => cfg.k[i] * e + sigma * (approx.abs() + c.d) - approx - w,
            };
            let want = -ea * rest;
            let size = ea.abs() * (cfg.k[i] * e.abs() + 3.0 * (1.0 + c.xi.amax()) + c.d);
            assert!(
                (v_dot - want).abs() <= 1e-12 * size.max(1e-300),
                "{label} trial {trial}: V-dot {v_dot} vs {want} (xi-tilde terms left over)"
            );
        }
    }
}

/// Lyapunov bookkeeping for D̂ (Z21 eq. 29, 38–40): with the disturbance-like
/// term |w| ≤ D⁺ (D⁺ unknown), D̃ = D̂ − D⁺ and V ⊃ D̃²/(2ζ_D), the estimate's
/// term D̃ D̂̇/ζ_D = |∇| D̃ turns the control's −∇σD̂ and the disturbance's
/// ∇w ≤ |∇|D⁺ into −∇σD̂ + |∇|D̂ + (∇w − |∇|D⁺): for every D⁺ the D̃ part
/// cancels and what is left is ≤ |∇|D̂(1 − |σ|) (0 outside the boundary layer).
#[test]
fn d_term_cancels_its_cross_term_in_v_dot() {
    for Case {
        label,
        cfg,
        i,
        c,
        law,
        sigma,
        ea,
        ..
    } in cases()
    {
        for trial in 0..4 {
            let d_plus = c.d * (0.5 + 1.5 * spread(trial).abs());
            let w = d_plus * spread(trial + 11);
            // The D-parts of V̇: control, disturbance, estimate.
            let v_dot = -ea * sigma * c.d + ea * w + (c.d - d_plus) * law.d_rate / cfg.zeta_d[i];
            let want = -ea * sigma * c.d + ea.abs() * c.d + (ea * w - ea.abs() * d_plus);
            assert!(
                (v_dot - want).abs() <= 1e-13 * (ea.abs() * (c.d + d_plus)).max(1e-300),
                "{label} trial {trial}: {v_dot} vs {want}"
            );
            // Non-positive apart from the boundary-layer residue (e sign(e) = |e|).
            let residue = ea.abs() * c.d * (1.0 - sigma.abs());
            assert!(v_dot <= residue + 1e-15, "{label}: {v_dot} > {residue}");
        }
    }
}

/// Lyapunov bookkeeping for ĝ (Z21 eq. 36–40): ĝ b estimates the inertia,
/// so ḡ = 1/ĝ estimates the normalised input gain γ = b/m (unknown); with
/// g̃ = ḡ − γ and V ⊃ g̃²/(2ζ_g), ḡ̇ = −ĝ̇/ĝ² = −ζ_g ĝ |∇| τ̄ and the
/// saturation bound e·γ·sat(τ) ≤ −|∇| γ ĝ τ̄ (eq. 39) give
/// −|∇|γĝτ̄ + g̃ ḡ̇/ζ_g = −|∇| τ̄ for every γ: the unknown gain drops out.
#[test]
fn g_term_cancels_its_cross_term_in_v_dot() {
    for Case {
        label,
        cfg,
        i,
        c,
        law,
        ea,
        ..
    } in cases()
    {
        let gbar_dot = -law.g_rate / (c.g * c.g);
        for gamma in [0.3, 0.8, 1.0 / c.g + 0.5, 2.5] {
            let g_tilde = 1.0 / c.g - gamma;
            let v_dot = -ea.abs() * gamma * c.g * law.tbar + g_tilde * gbar_dot / cfg.zeta_g[i];
            let want = -ea.abs() * law.tbar;
            let size = ea.abs() * law.tbar * (1.0 + gamma * c.g);
            assert!(
                (v_dot - want).abs() <= 1e-13 * size.max(1e-300),
                "{label} gamma {gamma}: {v_dot} vs {want}"
            );
        }
    }
}

/// The controller on Case 1's line (y = 5 m, z = 50 m) from ϖ = 10 m.
fn controller(cfg: FuzzyConfig) -> AdaptiveFuzzy<Line3> {
    let line = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0]).unwrap();
    AdaptiveFuzzy::new(line, cfg, 10.0).unwrap()
}

/// A vehicle off the path at tick `k`, rates of both signs.
fn vehicle(k: usize) -> State3 {
    State3::from([
        10.0 + 0.2 * k as f64,
        5.3,
        49.8,
        0.05,
        -0.03,
        3.6 + 0.1 * spread(k),
        0.05,
        -0.02,
        0.02 * spread(k + 1),
        -0.03 * spread(k + 2),
    ])
}

/// `AdaptiveFuzzy::step` is the pure law: the command of each channel and
/// the estimates after the tick equal `channel_law` at the tick's errors and
/// `Channel::advanced`, over several ticks (so that ξ̂, D̂, ĝ are nonzero).
#[test]
fn step_applies_the_pure_law() {
    for (name, cfg) in forms() {
        let mut ctrl = controller(cfg);
        let basis = FuzzyBasis::channels(cfg.span).unwrap();
        let dt = 0.05;
        for k in 0..6 {
            let x = vehicle(k);
            let before = *ctrl.channels();
            let (tau, diag) = match ctrl.step(&x, dt) {
                Ok(out) => out,
                // Z21's ĝ̇ ∝ ĝ³ in SI escapes within a few ticks (SPEC §9).
                Err(err) if name == "paper" && k >= 2 => {
                    assert_eq!(err, auv_core::RunError::NonFiniteEstimate);
                    break;
                }
                Err(err) => panic!("{name} tick {k}: {err}"),
            };
            let tau = [tau.tau_u, tau.tau_q, tau.tau_r];
            for i in 0..3 {
                let e = diag.errors[i];
                let law = cfg.channel_law(i, &basis[i].eval(e), &before[i], e);
                assert_eq!(tau[i], law.tau, "{name} tick {k} ch {i}: command");
                let want = before[i].advanced(&law, dt, cfg.law.g_max());
                assert_eq!(
                    ctrl.channels()[i],
                    want,
                    "{name} tick {k} ch {i}: estimates"
                );
            }
        }
        let ch = ctrl.channels();
        assert!(ch.iter().all(|c| c.d > 0.0), "{name}: D-hat moved");
    }
}

/// At ∇_e = 0 exactly no estimate moves and the bound terms vanish
/// (sign(0) = 0, tanh(0) = 0): τ = −(1 + ĝ) b ξ̂ᵀS in the
/// certainty-equivalent form, 0 in the bound forms; and the law stays finite
/// without a dead zone (δ = 0: ∇_Δ = ∇_e, never 0·sat(0/0)).
#[test]
fn zero_error_moves_nothing() {
    for (name, cfg) in forms() {
        let basis = FuzzyBasis::channels(cfg.span).unwrap();
        for (i, b) in basis.iter().enumerate() {
            let s = b.eval(0.0);
            let c = channel(i, 1.0);
            let law = cfg.channel_law(i, &s, &c, 0.0);
            let gain = (1.0 + c.g) * cfg.scale[i];
            let want = match cfg.law {
                FuzzyLaw::CertaintyEquivalent { .. } => -c.xi.dot(&s) * gain,
                _ => 0.0,
            };
            assert_eq!(law.tau, want, "{name} ch {i}: command");
            assert_eq!(law.adaptive, want, "{name} ch {i}: adaptive part");
            assert_eq!(law.adapt_error, 0.0, "{name} ch {i}: adaptation error");
            assert!(
                law.xi_rate.iter().all(|&v| v == 0.0) && law.d_rate == 0.0 && law.g_rate == 0.0,
                "{name} ch {i}: an estimate moves at zero error: {law:?}"
            );
        }
    }
}

/// A tick whose update leaves one estimate of one channel non-finite — ξ̂
/// alone, D̂ alone, or ĝ alone (unbounded in the paper law) — fails with
/// `NonFiniteEstimate` and commits nothing. Prepared with a rate gain at
/// f64::MAX and a surge error of 6 m/s (u = 10, u_d = 4): ζ·6 overflows while
/// the command, with ξ̂ = 0 and D̂ = 0 at the start, stays finite. Where ĝ is
/// projected the same overflow is absorbed: ĝ stops at g_max.
#[test]
fn a_lone_non_finite_estimate_fails_the_tick() {
    let mut x = vehicle(0);
    x[5] = 10.0;
    let with = |base: FuzzyConfig, f: fn(&mut FuzzyConfig)| {
        let mut cfg = base;
        f(&mut cfg);
        cfg
    };
    let lone = [
        (
            "xi",
            with(FuzzyConfig::PRACTICAL, |c| c.zeta_xi[0] = f64::MAX),
        ),
        (
            "D",
            with(FuzzyConfig::PRACTICAL, |c| c.zeta_d[0] = f64::MAX),
        ),
        (
            "g (paper)",
            with(FuzzyConfig::Z21, |c| c.zeta_g[0] = f64::MAX),
        ),
    ];
    for (name, cfg) in lone {
        let mut ctrl = controller(cfg);
        let before = *ctrl.channels();
        assert_eq!(
            ctrl.step(&x, 0.05),
            Err(RunError::NonFiniteEstimate),
            "{name}"
        );
        assert_eq!(
            *ctrl.channels(),
            before,
            "{name}: the failed tick committed"
        );
    }
    for base in [FuzzyConfig::PRACTICAL, FuzzyConfig::PRACTICAL_SI] {
        let mut ctrl = controller(with(base, |c| c.zeta_g[0] = f64::MAX));
        ctrl.step(&x, 0.05).unwrap();
        assert_eq!(Some(ctrl.channels()[0].g), base.law.g_max());
    }
}

/// `reset` returns the controller to its construction — estimates at their
/// initial values, the kinematic layer (ϖ, the rate filters) restarted —
/// so the ticks after it repeat a fresh controller's bit for bit.
#[test]
fn reset_restarts_the_estimates_and_the_kinematic_layer() {
    for (name, cfg) in forms() {
        let fresh = controller(cfg);
        let mut used = fresh.clone();
        for k in 0..2 {
            used.step(&vehicle(k), 0.05).unwrap();
        }
        assert_ne!(used, fresh, "{name}: the ticks changed nothing");
        used.reset();
        assert_eq!(used, fresh, "{name}: reset");
        let mut fresh = fresh;
        assert_eq!(used.step(&vehicle(3), 0.05), fresh.step(&vehicle(3), 0.05));
    }
}

/// The IMU hooks reach the kinematic layer: `uses_rates` is true exactly for
/// `flow_rates = Imu`, and with it the observed derivative changes the next
/// command (the sway acceleration v̇ enters β̇, β̇ enters r_d), the same
/// observation giving the same command.
#[test]
fn rate_hooks_reach_the_kinematic_layer() {
    let imu = FuzzyConfig {
        kinematic: Kinematic3Config {
            flow_rates: FlowRates::Imu,
            ..Kinematic3Config::PRACTICAL
        },
        ..FuzzyConfig::PRACTICAL
    };
    assert!(controller(imu).uses_rates());
    assert!(!controller(FuzzyConfig::PRACTICAL).uses_rates());
    let x = vehicle(0);
    let xdot =
        |vdot: f64| State3::from([3.6, 0.1, -0.05, 0.05, 0.02, 0.1, vdot, -0.1, 0.01, -0.02]);
    let command = |vdot: Option<f64>| {
        let mut ctrl = controller(imu);
        if let Some(vdot) = vdot {
            ctrl.observe_rates(&xdot(vdot));
        }
        ctrl.step(&x, 0.05).unwrap().0
    };
    let (a, b) = (command(Some(0.4)), command(Some(-0.4)));
    assert_eq!(a, command(Some(0.4)));
    assert_ne!(a, b, "the observed rates do not reach the command");
    assert_ne!(a, command(None));
}

/// A channel index past the three channels is a NaN law (the tick then
/// reports a non-finite command), never a panic.
#[test]
fn channel_law_past_the_channels_is_nan() {
    let cfg = FuzzyConfig::PRACTICAL;
    let c = channel(0, 0.3);
    let s = SVector::repeat(1.0 / 7.0);
    for i in [3, 7, usize::MAX] {
        let law = cfg.channel_law(i, &s, &c, 0.5);
        assert!(law.tau.is_nan() && law.g_rate.is_nan() && law.xi_rate.iter().all(|v| v.is_nan()));
    }
    assert!(cfg.channel_law(2, &s, &c, 0.5).tau.is_finite());
}
