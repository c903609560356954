//! Indirect adaptive fuzzy kinetic controller with input saturation (Z21
//! §3.2, eq. 30–32; SPEC §9) on the 3-D kinematic layer.
//!
//! For each actuated channel ∇ ∈ {u, q, r}, error ∇_e (u_e = u − u_d,
//! q_e = q − q_d, r_e = r − r_d):
//!
//! ```text
//! S(x) = [s_1 … s_N]/Σ s_i,   s_i(x) = exp(−(x − κ_i)²/η²)           N = 7 Gaussian nodes
//! τ̄ = |ξ̂ᵀS| + D̂ + k|∇_e|
//! τ  = −sign(∇_e) τ̄ (1 + ĝ) · b                                     (30–31)
//! ξ̂̇ = ζ_ξ ∇_e S,   D̂̇ = ζ_D |∇_e|,   ĝ̇ = ζ_g ĝ³ |∇_e| τ̄             (32)
//! ```
//! `b` selects the units the gains refer to: b = 1 (SI: τ̄, D̂, ξ̂ᵀS in N,
//! N m) or b = the nominal inertia of the channel (m11, m55, m66), so that
//! τ̄, D̂, ξ̂ᵀS are accelerations (m/s², rad/s²) and (1 + ĝ) b an inertia.
//! Three forms of the law ([`FuzzyLaw`]):
//!
//! * **Paper** (Z21 as printed): sign(), ĝ unbounded, SI. ĝ must grow to
//!   ≈ 1/g = the inertia (≈ 10³) and ĝ̇ ∝ ĝ³ escapes in finite time.
//! * **Practical** (configuration `practical_si`): keeps the continuous part
//!   −sign(∇_e)·k|∇_e| = −k ∇_e as it is, smooths the bound terms with a
//!   boundary layer and projects ĝ onto [0, ĝ_max]:
//!   `τ = −[k ∇_e + tanh(∇_e/ϵ)(|ξ̂ᵀS| + D̂)] (1 + ĝ) b` (→ Z21's law as ϵ → 0).
//!   In SI units with Z21's ζ the estimates hardly move (D̂, ξ̂ᵀS of a few N
//!   against loads of 10²–10³ N, N m): it is a proportional law whose gain ĝ
//!   ramps to its bound.
//! * **Certainty-equivalent** (configuration `practical`): the fuzzy system
//!   approximates the unknown f′ (Z21 eq. 27) and the law cancels the
//!   approximation instead of bounding it; D̂ keeps the boundary layer; the
//!   adaptation runs on the distance of ∇_e to a dead zone [−δ, δ]:
//!
//! ```text
//! τ   = −[k ∇_e + ξ̂ᵀS + tanh(∇_e/ϵ) D̂] (1 + ĝ) b
//! ∇_Δ = ∇_e − δ·sat(∇_e/δ)                     (0 inside the dead zone)
//! ξ̂̇ = ζ_ξ ∇_Δ S,   D̂̇ = ζ_D |∇_Δ|,   ĝ̇ = ζ_g ĝ³ |∇_Δ| τ̄,   ĝ ∈ [0, ĝ_max]
//! ```
//!
//! Why the certainty-equivalent form. With ė = g·τ + f′ (g = 1/m) and
//! τ = −b(1+ĝ)(k e + ξ̂ᵀS + …), the cross term e·ξ̃ᵀS of ½e² + ½ξ̃ᵀξ̃/ζ_ξ
//! (ξ̃ = ξ̂ − ξ*) cancels *exactly* against ξ̃ᵀξ̂̇/ζ_ξ, as in Z21's own
//! eq. 38; in Z21's bound form −sign(e)|ξ̂ᵀS| it is only bounded. In
//! practice the bound form inside a boundary layer supplies the load only
//! as |ξ̂ᵀS|·|tanh(e/ϵ)|, i.e. with a standing error of the order of ϵ, and
//! the estimates then integrate that error without end (drift, then
//! chattering once the in-layer gain (|ξ̂ᵀS| + D̂)(1 + ĝ)/ϵ passes ≈ 2/dt);
//! the cancelling form is an integral action on e (ξ̂ᵀS converges to the
//! steady load) and adds no gain. The dead zone (Slotine & Li's adaptation
//! on the distance to the boundary layer) stops D̂̇ ≥ 0 and ĝ̇ ≥ 0, which
//! have no equilibrium for e ≠ 0, from integrating the residual error of
//! the time-varying disturbance for ever.
//!
//! Fuzzy inputs (a documented design choice; Z21 does not print them): each
//! channel's basis is evaluated at its own velocity error ∇_e, with N
//! centres evenly spaced on [−span, span] and a common width η equal to the
//! centre spacing (spans: 2 m/s for u, 0.5 rad/s for q and r). Estimates are
//! advanced by forward Euler over the control period after the command
//! ([`FuzzyConfig::channel_law`] gives the law of one tick as a pure
//! function: the command and the estimates' rates).
//!
//! Fault policy ([`super::supervisor`]). After a measurement gap
//! ([`Controller::recover`]) the kinematic layer recovers: ϖ at the 3-D
//! foot of the normal from the position, the α̇, β̇ filters restarted. ξ̂,
//! D̂, ĝ are kept: they estimate the unknown dynamics, the disturbance bound
//! and the input gain — the vehicle's, which a gap does not change — not an
//! integral of a path error. The bumpless start (certainty-equivalent law)
//! moves each ξ̂ along S so that the first command is the applied one. No
//! anti-windup beyond the law's own: Z21 models the saturated input as an
//! unknown gain, which ĝ estimates (freezing it under saturation would undo
//! that design).
//!
//! ## Velocity (SPEC §13; [`AdaptiveFuzzy::with_velocity`])
//!
//! The 5-DOF plant's ν is over ground; in a current the vehicle's velocity
//! through the water is ν_r = ν − R_IBᵀV_c (a DVL in water-track), handed
//! beside the state ([`AdaptiveFuzzy::step_with_water_velocity`], or
//! [`Controller::observe_water_velocity`] in the simulation loops). The
//! kinetic layer always uses ν_r: u_e = u_r − u_d (q and r are the same
//! over ground and through the water). The kinematic layer (SPEC §8) uses
//! ν_r with [`VelocityRef::Water`] (the default) and the state's ground ν
//! with [`VelocityRef::Ground`]. Without a current ν_r = ν and both are
//! the law as before, bit for bit.

use super::kinematic3::{guidance_velocity, Diagnostics3, Kinematic3, Kinematic3Config};
use super::{Controller, VelocityRef};
use crate::error::{finite, non_negative, positive, Error, RunError};
use crate::math;
use crate::model::{DoPanParams, Forces3};
use crate::path::Path;
use crate::Real;
use nalgebra::SVector;

/// Number of fuzzy nodes (Z21 uses seven).
pub const NODES: usize = 7;

/// Normalised Gaussian fuzzy basis on evenly spaced centres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyBasis<T: Real = f64> {
    centres: [T; NODES],
    inv_width2: T,
}

impl<T: Real> FuzzyBasis<T> {
    /// Centres evenly spaced on [−span, span], width = their spacing.
    pub fn new(span: T) -> Result<Self, Error> {
        positive("span", span)?;
        let step = T::c(2.0) * span / T::from_count(NODES - 1);
        Ok(FuzzyBasis {
            centres: core::array::from_fn(|i| -span + step * T::from_count(i)),
            inv_width2: T::c(1.0) / (step * step),
        })
    }

    /// One basis per channel [u, q, r] from the channels' spans.
    pub fn channels(span: [T; 3]) -> Result<[FuzzyBasis<T>; 3], Error> {
        Ok([
            FuzzyBasis::new(span[0])?,
            FuzzyBasis::new(span[1])?,
            FuzzyBasis::new(span[2])?,
        ])
    }

    /// S(x) (sums to 1).
    #[inline]
    pub fn eval(&self, x: T) -> SVector<T, NODES> {
        let mut s = SVector::<T, NODES>::from_fn(|i, _| {
            let d = x - self.centres[i];
            math::exp(-d * d * self.inv_width2)
        });
        let sum = s.sum();
        if sum > T::c(0.0) {
            s /= sum;
        } else {
            // Far outside the centres every node underflows: the nearest end node takes it all.
            s.fill(T::c(0.0));
            s[if x > T::c(0.0) { NODES - 1 } else { 0 }] = T::c(1.0);
        }
        s
    }
}

/// The kinetic law's form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FuzzyLaw<T: Real = f64> {
    /// Z21 eq. 30–32 as printed: sign(∇_e), ĝ unbounded.
    Paper,
    /// Z21's bound form −sign(∇_e)|ξ̂ᵀS| with the boundary layer
    /// tanh(∇_e/ϵ) on the bound terms (ϵ per channel: m/s, rad/s, rad/s) and
    /// ĝ projected onto [0, g_max] (configuration `practical_si`).
    Practical { boundary: [T; 3], g_max: T },
    /// The fuzzy approximation cancelled (−ξ̂ᵀS), the boundary layer on D̂
    /// alone, ĝ projected onto [0, g_max], and the adaptation on the distance
    /// of ∇_e to the dead zone [−δ, δ] (`dead_zone` = δ per channel: m/s,
    /// rad/s, rad/s; 0 = none) (configuration `practical`).
    CertaintyEquivalent {
        boundary: [T; 3],
        g_max: T,
        dead_zone: [T; 3],
    },
}

impl<T: Real> FuzzyLaw<T> {
    /// The projection bound of ĝ (None: unbounded, the paper law).
    pub fn g_max(&self) -> Option<T> {
        match *self {
            FuzzyLaw::Paper => None,
            FuzzyLaw::Practical { g_max, .. } | FuzzyLaw::CertaintyEquivalent { g_max, .. } => {
                Some(g_max)
            }
        }
    }
}

/// Gains and initial estimates of the three channels [u, q, r].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyConfig<T: Real = f64> {
    /// The kinematic layer.
    pub kinematic: Kinematic3Config<T>,
    /// k4, k5, k6: proportional gains of τ̄ (in the units `scale` selects).
    pub k: [T; 3],
    /// ζ_ξ, ζ_D, ζ_g per channel.
    pub zeta_xi: [T; 3],
    pub zeta_d: [T; 3],
    pub zeta_g: [T; 3],
    /// Initial ĝ, D̂ per channel (ξ̂ starts at 0).
    pub g0: [T; 3],
    pub d0: [T; 3],
    /// Fuzzy input spans per channel.
    pub span: [T; 3],
    /// Output scale b per channel: 1 for SI, or the nominal inertia for acceleration units.
    pub scale: [T; 3],
    /// Law form.
    pub law: FuzzyLaw<T>,
}

impl FuzzyConfig<f64> {
    /// Z21 §4's adaptation gains (ζ_ξu = 0.2, ζ_Du = 0.2, ζ_gu = 0.1, ζ_ξq = 0.1,
    /// ζ_Dq = 0.5, ζ_gq = 0.2, ζ_ξr = 0.1, ζ_Dr = 0.2, ζ_gr = 0.2) with the
    /// paper's law in SI units. Not printed by Z21 (documented placeholders
    /// \[G\]): k4 = 2000 N s/m, k5 = k6 = 50 000 N m s, ĝ0 = 0.1, D̂0 = 0.
    pub const Z21: FuzzyConfig<f64> = FuzzyConfig {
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

    /// The practical design in SI units (SPEC §8–9; configuration
    /// `practical_si`, the `practical` of issue 4): the kinematic layer with
    /// γ = 20 m² and the 0.4 rad/s limit, the boundary-layer bound law
    /// ([`FuzzyLaw::Practical`], ϵ = 0.05 m/s, rad/s) with ĝ ∈ [0, 1], SI
    /// units, the same k4..k6 and ζ as [`Self::Z21`]. k5 = k6 = 5·10⁴ N m s:
    /// at 2·10⁴ the yaw loop falls into a ±0.6 rad limit cycle through the
    /// filtered β̇ feed-forward on two of the four Case 1 starts; 10⁵
    /// saturates half the time. Its adaptation does next to nothing: D̂ and
    /// ξ̂ᵀS stay of the order of 1 N (N m) against loads of 10²–10³, and ĝ
    /// reaches its bound within 2 s.
    pub const PRACTICAL_SI: FuzzyConfig<f64> = FuzzyConfig {
        kinematic: Kinematic3Config::PRACTICAL,
        law: FuzzyLaw::Practical {
            boundary: [0.05; 3],
            g_max: 1.0,
        },
        ..Self::Z21
    };

    /// The practical design (SPEC §8–9; configuration `practical`): the
    /// kinematic layer of [`Self::PRACTICAL_SI`], the certainty-equivalent
    /// law ([`FuzzyLaw::CertaintyEquivalent`]) in acceleration units with
    /// b = the nominal inertias (m11, m55, m66) of [`DoPanParams::DO_PAN`].
    /// auv-core's choices (documented, PARAMETERS.md \[G\]):
    /// * ĝ(0) = 1, so (1 + ĝ) b = 2b: Z21's proof reads ĝ b as the estimate
    ///   of the inertia (ĝ ≈ 1/g), the nominal inertia its natural start;
    ///   ĝ ∈ [0, 1.5]: room for an inertia 1.5× the nominal (ĝ̇ ≥ 0 makes ĝ a
    ///   ramp, not an estimate; at 3 it raises the yaw gain of the mismatched
    ///   Case 2 until it chatters);
    /// * k4 = 1.8 s⁻¹, k5 = k6 = 12.3 s⁻¹: the SI gains of `practical_si`
    ///   (2000 N s/m, 5·10⁴ N m s) divided by b, i.e. the same proportional
    ///   action at ĝ = 1;
    /// * ζ_ξ = 2 for every channel (10–20× Z21's 0.2 / 0.1: ξ̂ᵀS grows at
    ///   ζ_ξ |S|² ∇_e with |S|² ≈ 0.4, and at Z21's values it learns the
    ///   pitch load (≈ 0.25 rad/s²) from errors of 0.01 rad/s far slower than
    ///   a run lasts); ζ_D, ζ_g as Z21;
    /// * ϵ = 0.1 (m/s, rad/s): at 0.05 the in-layer gain D̂(1 + ĝ)/ϵ, added
    ///   to k(1 + ĝ), takes the yaw loop past its discrete-time limit after
    ///   Case 2's sudden disturbance and it chatters;
    /// * δ = 0.01 m/s, 0.005 rad/s, 0.005 rad/s: below the errors the
    ///   transients leave and above the residue of the Z21 disturbance.
    pub const PRACTICAL: FuzzyConfig<f64> = FuzzyConfig {
        kinematic: Kinematic3Config::PRACTICAL,
        k: [1.8, 12.3, 12.3],
        zeta_xi: [2.0; 3],
        g0: [1.0; 3],
        scale: [
            DoPanParams::DO_PAN.m11,
            DoPanParams::DO_PAN.m55,
            DoPanParams::DO_PAN.m66,
        ],
        law: FuzzyLaw::CertaintyEquivalent {
            boundary: [0.1; 3],
            g_max: 1.5,
            dead_zone: [0.01, 0.005, 0.005],
        },
        ..Self::Z21
    };
}

impl<T: Real> FuzzyConfig<T> {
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
        let boundary = match self.law {
            FuzzyLaw::Paper => return Ok(()),
            FuzzyLaw::Practical { boundary, .. } => boundary,
            FuzzyLaw::CertaintyEquivalent {
                boundary,
                dead_zone,
                ..
            } => {
                for d in dead_zone {
                    non_negative("dead_zone", d)?;
                }
                boundary
            }
        };
        for b in boundary {
            positive("boundary", b)?;
        }
        let g_max = self.law.g_max().unwrap_or(T::INFINITY);
        finite("g_max", g_max)?;
        if !(g_max >= T::c(0.0)) {
            return Err(Error::OutOfRange {
                field: "g_max",
                value: g_max.to_f64(),
                allowed: "[0, inf)",
            });
        }
        for g in self.g0 {
            if g > g_max {
                return Err(Error::OutOfRange {
                    field: "g0",
                    value: g.to_f64(),
                    allowed: "[0, g_max]",
                });
            }
        }
        Ok(())
    }
}

/// Adaptive state of one channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel<T: Real = f64> {
    /// ξ̂ (fuzzy weights).
    pub xi: SVector<T, NODES>,
    /// D̂ (bound of disturbance + approximation error).
    pub d: T,
    /// ĝ (input-gain compensation).
    pub g: T,
    /// ξ̂ᵀS at the last tick (the fuzzy approximation).
    pub approx: T,
    /// The part of the last command supplied by ξ̂ᵀS and D̂ (N, N m).
    pub adaptive: T,
}

impl<T: Real> Channel<T> {
    /// The estimates advanced by forward Euler over `dt` with the rates of
    /// `law` (ĝ then projected onto [0, g_max] when `g_max` is given);
    /// `approx` and `adaptive` record the tick's values.
    pub fn advanced(&self, law: &ChannelLaw<T>, dt: T, g_max: Option<T>) -> Channel<T> {
        let g = self.g + law.g_rate * dt;
        Channel {
            xi: self.xi + law.xi_rate * dt,
            d: self.d + law.d_rate * dt,
            g: g_max.map_or(g, |m| math::clamp(g, T::c(0.0), m)),
            approx: law.approx,
            adaptive: law.adaptive,
        }
    }
}

/// One channel's law at one tick (SPEC §9), evaluated without advancing
/// anything: the command and the continuous-time rates of the estimates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelLaw<T: Real = f64> {
    /// Commanded force or moment τ (N, N m).
    pub tau: T,
    /// The part of τ supplied by ξ̂ᵀS and D̂ (N, N m): τ at k = 0.
    pub adaptive: T,
    /// τ̄ = |ξ̂ᵀS| + D̂ + k|∇_e| (units of the gains).
    pub tbar: T,
    /// ξ̂ᵀS.
    pub approx: T,
    /// The error the estimates adapt on: ∇_e, or ∇_Δ outside the dead zone.
    pub adapt_error: T,
    /// ξ̂̇ = ζ_ξ ∇ S, D̂̇ = ζ_D |∇|, ĝ̇ = ζ_g ĝ³ |∇| τ̄ with ∇ = `adapt_error`.
    pub xi_rate: SVector<T, NODES>,
    pub d_rate: T,
    pub g_rate: T,
}

impl<T: Real> FuzzyConfig<T> {
    /// The law of channel `i` (0 = u, 1 = q, 2 = r) at error `e` = ∇_e with
    /// estimates `c` and basis values `s` = S(∇_e) (SPEC §9, Z21 eq. 30–32;
    /// the forms of [`FuzzyLaw`]). Pure.
    pub fn channel_law(
        &self,
        i: usize,
        s: &SVector<T, NODES>,
        c: &Channel<T>,
        e: T,
    ) -> ChannelLaw<T> {
        if i >= 3 {
            // Not a channel: a NaN law (the tick reports a non-finite
            // command) rather than an index panic — and with this test the
            // compiler drops every bounds check below, so no panic path
            // reaches a firmware image.
            let nan = T::c(f64::NAN);
            return ChannelLaw {
                tau: nan,
                adaptive: nan,
                tbar: nan,
                approx: nan,
                adapt_error: nan,
                xi_rate: SVector::repeat(nan),
                d_rate: nan,
                g_rate: nan,
            };
        }
        let approx = c.xi.dot(s);
        let tbar = approx.abs() + c.d + self.k[i] * e.abs();
        // −sign(e)·k|e| = −k e is continuous: only the bound terms are
        // discontinuous at e = 0, so the boundary layers smooth those alone
        // (a tanh on k|e| as well would make the law quadratic, i.e.
        // gainless, near e = 0).
        let (adaptive, adapt_error) = match self.law {
            FuzzyLaw::Paper => (math::signum0(e) * (approx.abs() + c.d), e),
            FuzzyLaw::Practical { boundary, .. } => {
                (math::tanh(e / boundary[i]) * (approx.abs() + c.d), e)
            }
            FuzzyLaw::CertaintyEquivalent {
                boundary,
                dead_zone,
                ..
            } => {
                let dz = dead_zone[i];
                let outside = if dz > T::c(0.0) {
                    e - dz * (e / dz).clamp(-T::c(1.0), T::c(1.0))
                } else {
                    e
                };
                (approx + math::tanh(e / boundary[i]) * c.d, outside)
            }
        };
        let gain = (T::c(1.0) + c.g) * self.scale[i];
        ChannelLaw {
            tau: -(self.k[i] * e + adaptive) * gain,
            adaptive: -adaptive * gain,
            tbar,
            approx,
            adapt_error,
            xi_rate: s * (self.zeta_xi[i] * adapt_error),
            d_rate: self.zeta_d[i] * adapt_error.abs(),
            g_rate: self.zeta_g[i] * c.g * c.g * c.g * adapt_error.abs() * tbar,
        }
    }
}

/// The Z21 adaptive fuzzy controller. Output: commanded (τ_u, τ_q, τ_r)
/// (before the plant's saturation).
#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveFuzzy<P, T: Real = f64> {
    kin: Kinematic3<P, T>,
    cfg: FuzzyConfig<T>,
    basis: [FuzzyBasis<T>; 3],
    ch: [Channel<T>; 3],
    velocity: VelocityRef,
    /// ν_r of [`Controller::observe_water_velocity`] for the next tick.
    water: Option<[T; 3]>,
}

impl<P: Path<3, T>, T: Real> AdaptiveFuzzy<P, T> {
    /// The controller on `path` from `varpi0`.
    pub fn new(path: P, cfg: FuzzyConfig<T>, varpi0: T) -> Result<Self, Error> {
        cfg.validate()?;
        let kin = Kinematic3::new(path, cfg.kinematic, varpi0)?;
        let basis = FuzzyBasis::channels(cfg.span)?;
        Ok(AdaptiveFuzzy {
            kin,
            cfg,
            basis,
            ch: Self::initial_channels(&cfg),
            velocity: VelocityRef::Water,
            water: None,
        })
    }

    /// The velocity the kinematic layer uses (default [`VelocityRef::Water`];
    /// module documentation).
    pub fn with_velocity(mut self, velocity: VelocityRef) -> Self {
        self.velocity = velocity;
        self
    }

    /// The velocity the kinematic layer uses.
    pub fn velocity(&self) -> VelocityRef {
        self.velocity
    }

    /// One tick from the state `x` (ν over ground) and the water-relative
    /// velocity `nu_r` = (u_r, v_r, w_r) (body axes, m/s): the kinematic
    /// layer on ν_r or ν ([`Self::with_velocity`]), the kinetic layer on ν_r.
    pub fn step_with_water_velocity(
        &mut self,
        x: &SVector<T, 10>,
        nu_r: &[T; 3],
        dt: T,
    ) -> Result<(Forces3<T>, Diagnostics3<T>), RunError> {
        if !nu_r.iter().all(|v| v.is_finite()) {
            return Err(RunError::NonFiniteState);
        }
        let nu = guidance_velocity(self.velocity, x, nu_r);
        let k = self.kin.step_with_velocity(x, &nu, dt)?;
        let errors = [nu_r[0] - k.u_d, x[8] - k.q_d, x[9] - k.r_d];
        let mut tau = [T::c(0.0); 3];
        let mut next = self.ch;
        let g_max = self.cfg.law.g_max();
        for i in 0..3 {
            let s = self.basis[i].eval(errors[i]);
            let law = self.cfg.channel_law(i, &s, &self.ch[i], errors[i]);
            tau[i] = law.tau;
            next[i] = self.ch[i].advanced(&law, dt, g_max);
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

    fn initial_channels(cfg: &FuzzyConfig<T>) -> [Channel<T>; 3] {
        core::array::from_fn(|i| Channel {
            xi: SVector::zeros(),
            d: cfg.d0[i],
            g: cfg.g0[i],
            approx: T::c(0.0),
            adaptive: T::c(0.0),
        })
    }

    /// Adaptive states of the channels [u, q, r].
    pub fn channels(&self) -> &[Channel<T>; 3] {
        &self.ch
    }
    /// The kinematic layer.
    pub fn kinematic(&self) -> &Kinematic3<P, T> {
        &self.kin
    }
    /// The configuration.
    pub fn config(&self) -> &FuzzyConfig<T> {
        &self.cfg
    }
}

impl<P: Path<3, T>, T: Real> Controller<10, T> for AdaptiveFuzzy<P, T> {
    type Command = Forces3<T>;
    type Diagnostics = Diagnostics3<T>;

    /// [`AdaptiveFuzzy::step_with_water_velocity`] with the ν_r of the last
    /// [`Controller::observe_water_velocity`], or the state's ν (no current).
    fn step(
        &mut self,
        x: &SVector<T, 10>,
        dt: T,
    ) -> Result<(Forces3<T>, Diagnostics3<T>), RunError> {
        let nu_r = self.water.take().unwrap_or([x[5], x[6], x[7]]);
        self.step_with_water_velocity(x, &nu_r, dt)
    }

    fn reset(&mut self) {
        self.kin.reset();
        self.ch = Self::initial_channels(&self.cfg);
        self.water = None;
    }
    fn observe_water_velocity(&mut self, nu_r: &[T; 3]) {
        self.water = Some(*nu_r);
    }

    /// After a measurement gap: the kinematic layer recovers
    /// ([`Kinematic3::recover`]: ϖ at the foot of the normal from the
    /// position, the α̇, β̇ filters restarted). The estimates ξ̂, D̂, ĝ are
    /// kept: they estimate the unknown dynamics f′, the bound of the
    /// disturbance and approximation error, and the input gain (Z21
    /// eq. 27–32) — properties of the vehicle and its load, which the gap
    /// did not change (as the robust law keeps p̂, d̂) — not integrals of a
    /// path error. The law has no other state.
    fn recover(&mut self, x: &SVector<T, 10>) -> Result<(), RunError> {
        self.kin.recover(x)
    }

    /// Bumpless start: [`Controller::recover`] at `x`, then, for the
    /// certainty-equivalent law ([`FuzzyLaw::CertaintyEquivalent`]), the
    /// smallest change of each channel's ξ̂ (along S(∇_e)) that makes the
    /// first command at `x` the applied one: the law
    /// τ = −[k ∇_e + ξ̂ᵀS + tanh(∇_e/ϵ) D̂](1 + ĝ) b solved for ξ̂ᵀS,
    ///
    /// ```text
    /// a = −τ_a/((1 + ĝ) b) − k ∇_e − tanh(∇_e/ϵ) D̂,   ξ̂ += S (a − ξ̂ᵀS)/|S|²
    /// ```
    /// The bound forms (paper, practical_si) see ξ̂ only through
    /// sign(∇_e)|ξ̂ᵀS|, which cannot reach every command (its sign is that of
    /// −∇_e): they start as after a gap, the first command the law's.
    fn bumpless_start(&mut self, x: &SVector<T, 10>, applied: &Forces3<T>) -> Result<(), RunError> {
        self.kin.recover(x)?;
        let FuzzyLaw::CertaintyEquivalent { boundary, .. } = self.cfg.law else {
            return Ok(());
        };
        // The first tick's virtual inputs (the filters just restarted: the
        // same for any dt).
        // The velocities of the coming tick (the last observed ν_r, or the
        // state's ν without a current), as in `step`.
        let nu_r = self.water.unwrap_or([x[5], x[6], x[7]]);
        let nu = guidance_velocity(self.velocity, x, &nu_r);
        let k = self.kin.peek(x, &nu, T::c(1.0))?;
        let errors = [nu_r[0] - k.u_d, x[8] - k.q_d, x[9] - k.r_d];
        let tau = [applied.tau_u, applied.tau_q, applied.tau_r];
        let mut next = self.ch;
        for i in 0..3 {
            let c = &mut next[i];
            let (e, s) = (errors[i], self.basis[i].eval(errors[i]));
            let gain = (T::c(1.0) + c.g) * self.cfg.scale[i];
            let a = -tau[i] / gain - self.cfg.k[i] * e - math::tanh(e / boundary[i]) * c.d;
            let ss = s.dot(&s);
            if ss > T::c(0.0) {
                c.xi += s * ((a - c.xi.dot(&s)) / ss);
            }
        }
        if !next.iter().all(|c| c.xi.iter().all(|v| v.is_finite())) {
            return Err(RunError::NonFiniteEstimate);
        }
        self.ch = next;
        Ok(())
    }

    fn uses_rates(&self) -> bool {
        self.kin.uses_rates()
    }
    fn observe_rates(&mut self, xdot: &SVector<T, 10>) {
        self.kin.observe_rates(xdot)
    }
}

impl_cast!(FuzzyConfig {
    kinematic: c,
    k: a,
    zeta_xi: a,
    zeta_d: a,
    zeta_g: a,
    g0: a,
    d0: a,
    span: a,
    scale: a,
    law: c
});

impl<T: Real> FuzzyLaw<T> {
    /// The same law in precision `U`.
    pub fn cast<U: Real>(&self) -> FuzzyLaw<U> {
        match *self {
            FuzzyLaw::Paper => FuzzyLaw::Paper,
            FuzzyLaw::Practical { boundary, g_max } => FuzzyLaw::Practical {
                boundary: crate::cast_array(boundary),
                g_max: crate::cast(g_max),
            },
            FuzzyLaw::CertaintyEquivalent {
                boundary,
                g_max,
                dead_zone,
            } => FuzzyLaw::CertaintyEquivalent {
                boundary: crate::cast_array(boundary),
                g_max: crate::cast(g_max),
                dead_zone: crate::cast_array(dead_zone),
            },
        }
    }
}
