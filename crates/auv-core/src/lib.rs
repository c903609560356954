//! # auv-core
//!
//! Path-following guidance and control of autonomous underwater vehicles:
//! vehicle models, parametric paths, Serret–Frenet virtual-target guidance
//! with approach angles, nonlinear controllers and RK4 integration, all
//! stepped at a fixed rate. `no_std`-capable; nothing in a control tick
//! allocates.
//!
//! ## Frames and sign conventions (2-D)
//! Inertial frame {U} with x, y in the horizontal plane; yaw ψ_B about z;
//! body velocities u (surge), v (sway), r (yaw rate):
//!
//! ```text
//! ẋ = u cos ψ_B − v sin ψ_B,   ẏ = u sin ψ_B + v cos ψ_B,   ψ̇_B = r
//! ```
//! Angles in radians; angle differences wrapped to (−π, π]. SI units.
//!
//! ## Frames and sign conventions (3-D)
//! NED inertial frame (z down); body {B} with u forward, v starboard, w
//! down; pitch θ positive nose-up, no roll (5 DOF: u, v, w, q, r):
//!
//! ```text
//! ẋ = u cosθ cosψ − v sinψ + w sinθ cosψ,  ẏ = u cosθ sinψ + v cosψ + w sinθ sinψ
//! ż = −u sinθ + w cosθ,  θ̇ = q,  ψ̇ = r / cosθ
//! ```
//! Path frame {F} at the virtual target P(ϖ): R_IF = R_z(ψ_p) R_y(θ_p), x_F
//! along the tangent.
//!
//! ## Notation
//! | symbol | meaning | unit |
//! |---|---|---|
//! | P(μ), μ | path and its parameter (virtual target) | m, – |
//! | ψ_F, c_c, g_c | tangent angle, signed curvature, dc_c/ds | rad, 1/m, 1/m² |
//! | s1, y1 | along-track, cross-track error in the path frame | m |
//! | β, v_t | sideslip atan2(v, u), total speed √(u²+v²) | rad, m/s |
//! | ψ | ψ_B + β − ψ_F: velocity angle to the tangent | rad |
//! | δ(y1) | approach angle −ψ_a tanh(k_δ y1) | rad |
//! | ṡ | virtual-target arc-length rate | m/s |
//! | F, Γ | surge force, yaw torque | N, N m |
//! | ϖ | 3-D path parameter (virtual target) | – |
//! | ψ_p, θ_p, c1, c2 | path azimuth, elevation, dψ_p/ds, dθ_p/ds | rad, rad, 1/m, 1/m |
//! | x_e, y_e, z_e | errors in the path frame | m |
//! | ψ_e, θ_e | velocity azimuth, elevation relative to the path | rad |
//! | α, β | flow angles θ_e + θ_p − θ, ψ_e + ψ_p − ψ | rad |
//! | τ_u, τ_q, τ_r | surge force, pitch and yaw moments | N, N m, N m |
//!
//! ## Controllers
//! | type | law | paper |
//! |---|---|---|
//! | [`control::Kinematic`] | yaw-rate law solved for r | LS07 Prop. 1 |
//! | [`control::Backstepping`] | dynamic backstepping (F, Γ) | LS07 Prop. 2 |
//! | [`control::Robust`] | hybrid adaptive/switching (F, Γ) | LJ08 §III-D |
//! | [`control::AdaptiveFuzzy`] | 3-D guidance + indirect adaptive fuzzy kinetics with saturation (as printed; boundary-layer SI; certainty-equivalent in acceleration units) | Z21 |
//! | [`control::FuzzySmc`] | 3-D guidance + fuzzy sliding mode (baseline) | Z21 eq. 43–44 |
//!
//! Papers: LS07 (Lapierre & Soetanto, Ocean Eng. 2007), LJ08 (Lapierre &
//! Jouvencel, IEEE JOE 2008), Z21 (Zhang et al., Appl. Ocean Res. 2021).
//!
//! ## Features
//! | feature | default | effect |
//! |---|---|---|
//! | `std` | yes | std math; implies `alloc` |
//! | `alloc` | with `std` | waypoint splines (segments allocated at construction) |
//! | `libm` | no | scalar math through `libm` (nalgebra's) for `no_std` targets |
//!
//! One of `std` or `libm` is required. No feature selects the precision.
//!
//! ## Precision
//! Every model, path, guidance law, controller, the integrator and the loop
//! are generic over the sealed scalar [`Real`], implemented for `f32` and
//! `f64` (nalgebra's `RealField + Copy`); both are built and tested in one
//! `cargo test`. Public types take the scalar as a trailing parameter that
//! defaults to `f64` (`Infante<T = f64>`, `Backstepping<P, T = f64>`,
//! `Path2<T = f64>`, `SimConfig<T = f64>`), so `Infante` in a type is
//! `Infante<f64>`, and the `f64` results are bit for bit those of the former
//! `f64`-only core. Constants are written once as `T::c(x)`.
//!
//! * Presets are `f64` constants (`Gains2::LS07`, `InfanteParams::INFANTE`,
//!   `FuzzyConfig::PRACTICAL`, …); every parameter struct has `cast::<U>()`,
//!   and the preset constructors are generic: `Infante::<f32>::infante()`,
//!   `Gains2::<f32>::ls07()`, `Polynomial::<f32>::table_i()`.
//! * In an expression whose scalar nothing else fixes, name it:
//!   `Infante::<f64>::infante()` (or `<Infante>::infante()`).
//! * Errors ([`Error`], [`RunError`]) carry `f64` values in both precisions.
//! * Waypoint splines are solved and verified in `f64` whatever `T`.
//! * An `f32` run of `ls07_fig3_6` (Table I, dynamic controller, dt = 0.01 s,
//!   150 s) ends 1.7e-4 m from the `f64` run and is at most 2.5e-4 m away
//!   (asserted in `tests/precision.rs`); one tick of each controller agrees
//!   with `f64` within a few ε_f32.
//!
//! ```
//! use auv_core::control::{Backstepping, Controller, Gains2};
//! use auv_core::model::Infante;
//! use auv_core::path::{Path2, Polynomial};
//! use nalgebra::Vector6;
//!
//! let path: Path2<f32> = Polynomial::table_i().into();
//! let mut ctrl = Backstepping::new(Infante::infante(), path, Gains2::ls07(), 0.0).unwrap();
//! let (cmd, _) = ctrl.step(&Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0), 0.01).unwrap();
//! assert!(cmd.f.is_finite() && cmd.gamma.is_finite());
//! ```
//!
//! ## Example
//! ```
//! use auv_core::{control::{Backstepping, Gains2}, model::Infante, path::{Path2, Polynomial}};
//! use auv_core::sim::{run, SimConfig};
//! use nalgebra::Vector6;
//!
//! let plant = Infante::infante();
//! let path: Path2 = Polynomial::table_i().into();
//! let mut ctrl = Backstepping::new(plant, path, Gains2::LS07, 0.0).unwrap();
//! let cfg = SimConfig::new(0.01, 60.0, 1).unwrap();
//! let x0 = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
//! let mut last_y1 = f64::NAN;
//! let out = run(&plant, &mut ctrl, &x0, &cfg, |s| last_y1 = s.diagnostics.y1);
//! assert!(out.failure.is_none());
//! assert!(last_y1.abs() < 0.1);
//! ```
#![no_std]
#![forbid(unsafe_code)]
// Range checks are written `!(x > 0.0)` on purpose: the negated form also
// rejects NaN, which `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("auv-core needs either the `std` feature (default) or the `libm` feature for its scalar mathematics");

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "alloc")]
extern crate alloc;

#[macro_use]
mod macros {
    /// `cast::<U>()` of a parameter struct, field by field: `s` scalar, `a`
    /// array, `aa` array of arrays, `c` nested struct, `oc` optional struct,
    /// `os` optional scalar, `k` kept as is.
    macro_rules! impl_cast {
        ($name:ident { $($f:ident : $k:tt),* $(,)? }) => {
            impl<T: $crate::Real> $name<T> {
                /// The same values in precision `U` (through `f64`: the identity for `f64`).
                pub fn cast<U: $crate::Real>(&self) -> $name<U> {
                    $name { $($f: impl_cast!(@ $k self.$f)),* }
                }
            }
        };
        (@ s $e:expr) => { $crate::cast($e) };
        (@ a $e:expr) => { $crate::cast_array($e) };
        (@ aa $e:expr) => { $e.map($crate::cast_array) };
        (@ c $e:expr) => { $e.cast() };
        (@ oc $e:expr) => { $e.map(|x| x.cast()) };
        (@ os $e:expr) => { $e.map($crate::cast) };
        (@ k $e:expr) => { $e };
    }
}

pub mod control;
pub mod error;
pub mod f32math;
pub mod guidance;
pub mod integrate;
pub mod math;
pub mod metrics;
pub mod model;
pub mod path;
pub mod real;
pub mod realistic;
pub mod sim;

pub use error::{Error, RunError};
pub use real::{cast, cast_array, Real};
