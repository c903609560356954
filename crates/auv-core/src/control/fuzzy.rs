//! Indirect adaptive fuzzy kinetic controller with input saturation (Z21
//! §3.2, eq. 30–32; SPEC §9) on the 3-D kinematic layer.
//!
//! For each actuated channel ∇ ∈ {u, q, r}, error ∇_e (u_e = u − u_d,
//! q_e = q − q_d, r_e = r − r_d):
//!
//! ```text
//! S(x) = [s_1 … s_N]/Σ s_i,   s_i(x) = exp(−(x − κ_i)²/η²)           N = 7 Gaussian nodes
//! τ̄ = |ξ̂ᵀS| + D̂ + k|∇_e|
//! τ  = −σ(∇_e) τ̄ (1 + ĝ) · b                                       (30–31)
//! ξ̂̇ = ζ_ξ ∇_e S,   D̂̇ = ζ_D |∇_e|,   ĝ̇ = ζ_g ĝ³ |∇_e| τ̄             (32)
//! ```
//! Z21 ("paper" law): σ = sign, b = 1 (τ̄ in N, N m), ĝ unbounded. ĝ
//! estimates 1/g = the inertia (≈ 10³ in SI), and ĝ̇ ∝ ĝ³ can escape in
//! finite time; sign() chatters at the control rate. The "practical" law
//! keeps the continuous part −sign(∇_e)·k|∇_e| = −k ∇_e as it is, smooths the
//! discontinuous part with a boundary layer, and projects ĝ onto [0, ĝ_max]:
//!
//! ```text
//! τ = −[k ∇_e + tanh(∇_e/ϵ)(|ξ̂ᵀS| + D̂)] (1 + ĝ) · b      (→ Z21's law as ϵ → 0)
//! ``` `b` selects the units the gains refer to: b = 1 (SI, Z21) or
//! b = the nominal inertia of the channel (m11, m55, m66), so that τ̄, D̂, ξ̂ are
//! accelerations and ĝ an O(1) correction of the inertia (SPEC §9).
//!
//! Fuzzy inputs (a documented design choice; Z21 does not print them): each
//! channel's basis is evaluated at its own velocity error ∇_e, with N
//! centres evenly spaced on [−span, span] and a common width η equal to the
//! centre spacing (spans: 2 m/s for u, 0.5 rad/s for q and r). Estimates are
//! advanced by forward Euler over the control period after the command.

use super::kinematic3::{Diagnostics3, Kinematic3, Kinematic3Config};
use super::Controller;
use crate::error::{finite, non_negative, positive, Error, RunError};
use crate::math;
use crate::model::Forces3;
use crate::path::Path;
use nalgebra::SVector;

/// Number of fuzzy nodes (Z21 uses seven).
pub const NODES: usize = 7;

/// Normalised Gaussian fuzzy basis on evenly spaced centres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyBasis {
    centres: [f64; NODES],
    inv_width2: f64,
}

impl FuzzyBasis {
    /// Centres evenly spaced on [−span, span], width = their spacing.
    pub fn new(span: f64) -> Result<Self, Error> {
        positive("span", span)?;
        let step = 2.0 * span / (NODES - 1) as f64;
        Ok(FuzzyBasis {
            centres: core::array::from_fn(|i| -span + step * i as f64),
            inv_width2: 1.0 / (step * step),
        })
    }

    /// One basis per channel [u, q, r] from the channels' spans.
    pub fn channels(span: [f64; 3]) -> Result<[FuzzyBasis; 3], Error> {
        Ok([
            FuzzyBasis::new(span[0])?,
            FuzzyBasis::new(span[1])?,
            FuzzyBasis::new(span[2])?,
        ])
    }

    /// S(x) (sums to 1).
    #[inline]
    pub fn eval(&self, x: f64) -> SVector<f64, NODES> {
        let mut s = SVector::<f64, NODES>::from_fn(|i, _| {
            let d = x - self.centres[i];
            math::exp(-d * d * self.inv_width2)
        });
        let sum = s.sum();
        if sum > 0.0 {
            s /= sum;
        } else {
            // Far outside the centres every node underflows: the nearest end node takes it all.
            s.fill(0.0);
            s[if x > 0.0 { NODES - 1 } else { 0 }] = 1.0;
        }
        s
    }
}

/// The kinetic law's form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FuzzyLaw {
    /// Z21 eq. 30–32 as printed: sign(∇_e), ĝ unbounded.
    Paper,
    /// Boundary layer tanh(∇_e/ϵ) (ϵ per channel: m/s, rad/s, rad/s) and ĝ projected onto [0, g_max].
    Practical { boundary: [f64; 3], g_max: f64 },
}

/// Gains and initial estimates of the three channels [u, q, r].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyConfig {
    /// The kinematic layer.
    pub kinematic: Kinematic3Config,
    /// k4, k5, k6: proportional gains of τ̄ (in the units `scale` selects).
    pub k: [f64; 3],
    /// ζ_ξ, ζ_D, ζ_g per channel.
    pub zeta_xi: [f64; 3],
    pub zeta_d: [f64; 3],
    pub zeta_g: [f64; 3],
    /// Initial ĝ, D̂ per channel (ξ̂ starts at 0).
    pub g0: [f64; 3],
    pub d0: [f64; 3],
    /// Fuzzy input spans per channel.
    pub span: [f64; 3],
    /// Output scale b per channel: 1 for SI, or the nominal inertia for acceleration units.
    pub scale: [f64; 3],
    /// Law form.
    pub law: FuzzyLaw,
}

impl FuzzyConfig {
    /// Z21 §4's adaptation gains (ζ_ξu = 0.2, ζ_Du = 0.2, ζ_gu = 0.1, ζ_ξq = 0.1,
    /// ζ_Dq = 0.5, ζ_gq = 0.2, ζ_ξr = 0.1, ζ_Dr = 0.2, ζ_gr = 0.2) with the
    /// paper's law in SI units. Not printed by Z21 (documented placeholders
    /// \[G\]): k4 = 2000 N s/m, k5 = k6 = 50 000 N m s, ĝ0 = 0.1, D̂0 = 0.
    pub const Z21: FuzzyConfig = FuzzyConfig {
        kinematic: Kinematic3Config::Z21,
        k: [2000.0, 50000.0, 50000.0],
        zeta_xi: [0.2, 0.1, 0.1],
        zeta_d: [0.2, 0.5, 0.2],
        zeta_g: [0.1, 0.2, 0.2],
        g0: [0.1; 3],
        d0: [0.0; 3],
        span: [2.0, 0.5, 0.5],
        scale: [1.0; 3],
        law: FuzzyLaw::Paper,
    };

    /// The practical design (SPEC §8–9): the kinematic layer with γ = 20 m²
    /// and the 0.4 rad/s limit, the boundary-layer law (ϵ = 0.05 m/s, rad/s)
    /// with ĝ ∈ [0, 1], SI units, the same k4..k6 and ζ as [`Self::Z21`].
    /// k5 = k6 = 5·10⁴ N m s: at 2·10⁴ the yaw loop falls into a ±0.6 rad
    /// limit cycle through the filtered β̇ feed-forward on two of the four
    /// Case 1 starts; 10⁵ saturates half the time.
    pub const PRACTICAL: FuzzyConfig = FuzzyConfig {
        kinematic: Kinematic3Config::PRACTICAL,
        law: FuzzyLaw::Practical {
            boundary: [0.05; 3],
            g_max: 1.0,
        },
        ..Self::Z21
    };

    fn validate(&self) -> Result<(), Error> {
        // Field names are the scenario keys of each channel (u, q, r).
        const K: [&str; 3] = ["k4", "k5", "k6"];
        const XI: [&str; 3] = ["zeta_xiu", "zeta_xiq", "zeta_xir"];
        const D: [&str; 3] = ["zeta_Du", "zeta_Dq", "zeta_Dr"];
        const G: [&str; 3] = ["zeta_gu", "zeta_gq", "zeta_gr"];
        for i in 0..3 {
            positive(K[i], self.k[i])?;
            non_negative(XI[i], self.zeta_xi[i])?;
            non_negative(D[i], self.zeta_d[i])?;
            non_negative(G[i], self.zeta_g[i])?;
            non_negative("g0", self.g0[i])?;
            non_negative("D0", self.d0[i])?;
            positive("span", self.span[i])?;
            positive("scale", self.scale[i])?;
        }
        if let FuzzyLaw::Practical { boundary, g_max } = self.law {
            for b in boundary {
                positive("boundary", b)?;
            }
            finite("g_max", g_max)?;
            if !(g_max >= 0.0) {
                return Err(Error::OutOfRange {
                    field: "g_max",
                    value: g_max,
                    allowed: "[0, inf)",
                });
            }
            for g in self.g0 {
                if g > g_max {
                    return Err(Error::OutOfRange {
                        field: "g0",
                        value: g,
                        allowed: "[0, g_max]",
                    });
                }
            }
        }
        Ok(())
    }
}

/// Adaptive state of one channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    /// ξ̂ (fuzzy weights).
    pub xi: SVector<f64, NODES>,
    /// D̂ (bound of disturbance + approximation error).
    pub d: f64,
    /// ĝ (input-gain compensation).
    pub g: f64,
    /// ξ̂ᵀS at the last tick (the fuzzy approximation).
    pub approx: f64,
}

/// The Z21 adaptive fuzzy controller. Output: commanded (τ_u, τ_q, τ_r)
/// (before the plant's saturation).
#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveFuzzy<P> {
    kin: Kinematic3<P>,
    cfg: FuzzyConfig,
    basis: [FuzzyBasis; 3],
    ch: [Channel; 3],
}

impl<P: Path<3>> AdaptiveFuzzy<P> {
    /// The controller on `path` from `varpi0`.
    pub fn new(path: P, cfg: FuzzyConfig, varpi0: f64) -> Result<Self, Error> {
        cfg.validate()?;
        let kin = Kinematic3::new(path, cfg.kinematic, varpi0)?;
        let basis = FuzzyBasis::channels(cfg.span)?;
        Ok(AdaptiveFuzzy {
            kin,
            cfg,
            basis,
            ch: Self::initial_channels(&cfg),
        })
    }

    fn initial_channels(cfg: &FuzzyConfig) -> [Channel; 3] {
        core::array::from_fn(|i| Channel {
            xi: SVector::zeros(),
            d: cfg.d0[i],
            g: cfg.g0[i],
            approx: 0.0,
        })
    }

    /// Adaptive states of the channels [u, q, r].
    pub fn channels(&self) -> &[Channel; 3] {
        &self.ch
    }
    /// The kinematic layer.
    pub fn kinematic(&self) -> &Kinematic3<P> {
        &self.kin
    }
    /// The configuration.
    pub fn config(&self) -> &FuzzyConfig {
        &self.cfg
    }
}

impl<P: Path<3>> Controller<10> for AdaptiveFuzzy<P> {
    type Command = Forces3;
    type Diagnostics = Diagnostics3;

    fn step(&mut self, x: &SVector<f64, 10>, dt: f64) -> Result<(Forces3, Diagnostics3), RunError> {
        let k = self.kin.step(x, dt)?;
        let errors = [x[5] - k.u_d, x[8] - k.q_d, x[9] - k.r_d];
        let mut tau = [0.0; 3];
        let mut next = self.ch;
        for i in 0..3 {
            let e = errors[i];
            let c = &self.ch[i];
            let s = self.basis[i].eval(e);
            let approx = c.xi.dot(&s);
            let tbar = approx.abs() + c.d + self.cfg.k[i] * e.abs();
            // −sign(e)·k|e| = −k e is continuous: only the bound terms
            // |ξ̂ᵀS| + D̂ are discontinuous at e = 0, so the boundary layer of the
            // practical law smooths those alone (a tanh on k|e| as well would
            // make the law quadratic, i.e. gainless, near e = 0).
            let core = match self.cfg.law {
                FuzzyLaw::Paper => {
                    let sign = if e > 0.0 {
                        1.0
                    } else if e < 0.0 {
                        -1.0
                    } else {
                        0.0
                    };
                    sign * tbar
                }
                FuzzyLaw::Practical { boundary, .. } => {
                    self.cfg.k[i] * e + math::tanh(e / boundary[i]) * (approx.abs() + c.d)
                }
            };
            tau[i] = -core * (1.0 + c.g) * self.cfg.scale[i];
            let n = &mut next[i];
            n.approx = approx;
            n.xi = c.xi + s * (self.cfg.zeta_xi[i] * e * dt);
            n.d = c.d + self.cfg.zeta_d[i] * e.abs() * dt;
            n.g = c.g + self.cfg.zeta_g[i] * c.g * c.g * c.g * e.abs() * tbar * dt;
            if let FuzzyLaw::Practical { g_max, .. } = self.cfg.law {
                n.g = n.g.clamp(0.0, g_max);
            }
        }
        if !tau.iter().all(|t| t.is_finite()) {
            return Err(RunError::NonFiniteCommand);
        }
        if !next
            .iter()
            .all(|c| c.g.is_finite() && c.d.is_finite() && c.xi.iter().all(|v| v.is_finite()))
        {
            return Err(RunError::NonFiniteEstimate);
        }
        self.ch = next;
        Ok((
            Forces3 {
                tau_u: tau[0],
                tau_q: tau[1],
                tau_r: tau[2],
            },
            Diagnostics3 { kin: k, errors },
        ))
    }

    fn reset(&mut self) {
        self.kin.reset();
        self.ch = Self::initial_channels(&self.cfg);
    }
    fn uses_rates(&self) -> bool {
        self.kin.uses_rates()
    }
    fn observe_rates(&mut self, xdot: &SVector<f64, 10>) {
        self.kin.observe_rates(xdot)
    }
}
