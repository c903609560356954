//! The REMUS 100 AUV as MSS models it (`CRAFT/AUV/models/remus100.m`,
//! T. I. Fossen; drag and propeller calibrated to Allen, Vorus & Prestero,
//! OCEANS 2000), on the 6-DOF model of [`super::six_dof`], with its
//! propeller and fins (PARAMETERS.md, "REMUS 100").
//!
//! ```text
//! hull: prolate spheroid, a = 1.0096 L/2, b = 1.0096 D/2 (L = 1.6 m, D = 0.19 m), ρ = 1026 kg/m³
//!     m = 4/3 π ρ a b²,  I_x = 2/5 m b²,  I_y = I_z = 1/5 m (a² + b²),  r_G = (0, 0, 0.02) m, r_B = 0
//!     W = B = m g, g = 9.8218 m/s² (WGS-84 at 63.45° N, MSS gravity.m)
//! added mass (Lamb's k-factors, Imlay 1961), e = √(1 − (b/a)²):
//!     α₀ = 2(1 − e²)/e³ (½ ln((1 + e)/(1 − e)) − e),  β₀ = 1/e² − (1 − e²)/(2e³) ln((1 + e)/(1 − e))
//!     k₁ = α₀/(2 − α₀),  k₂ = β₀/(2 − β₀),  k′ = e⁴(β₀ − α₀)/((2 − e²)(2e² − (2 − e²)(β₀ − α₀)))
//!     M_A = diag(m k₁, m k₂, m k₂, 0.3 I_x, k′ I_y, k′ I_y)
//!     C_A without the entries (5,3), (3,5), (5,1), (1,5), (6,1), (1,6), (6,2), (2,6) (no Munk moments)
//! linear damping (MSS Dmtrx.m): diag(M₁₁/T₁, M₂₂/T₂, M₃₃/T₂, 2ζ₄ω₄M₄₄, 2ζ₅ω₅M₅₅, M₆₆/T₆),
//!     T₁ = T₂ = 20 s, T₆ = 1 s, ζ₄ = 0.3, ζ₅ = 0.8, ω_i = √(W (z_G − z_B)/M_ii); D₁₁ · e^(−3 U_r)
//! hull drag and lift: S = 0.7 L D, CD_0 = 0.42 π b²/S, AR = D²/S, CL_α = π AR/(1 + √(1 + (AR/2)²)), e = 0.3
//! cross-flow: 20 strips (MSS stations), C_d of a cylinder with Re = U_cf L/10⁻⁶ (MSS)
//!
//! propeller (n = rpm/60 rev/s, saturated at 1525 rpm; V_a = 0.944 U_r; D_p = 0.14 m):
//!     n > 0:  X_p = ρ D_p⁴ (K_T0 |n| n + (K_Tmax − K_T0)/J_max · (V_a/D_p) |n|)
//!             K_p = ρ D_p⁵ (K_Q0 |n| n + (K_Qmax − K_Q0)/J_max · (V_a/D_p) |n|)
//!     n ≤ 0:  X_p = ρ D_p⁴ K_T0 |n| n,  K_p = ρ D_p⁵ K_Q0 |n| n
//!     τ₁ += (1 − t) X_p (t = 0.1),  τ₄ += K_p / 10 (MSS's scaling to match experiments)
//! fins (δ saturated at ±20°; U_rh² = u_r² + v_r², U_rv² = u_r² + w_r²; at x_r = x_s = −a):
//!     Y_r = −½ρ U_rh² A_r CL_δr δ_r,   X_r = −½ρ U_rh² A_r CL_δr δ_r²,   N = x_r Y_r
//!     Z_s = −½ρ U_rv² A_s CL_δs δ_s,   X_s = −½ρ U_rv² A_s CL_δs δ_s²,   M = −x_s Z_s
//!     A_r = A_s = 2 · 0.00665 m², CL_δr = 0.5, CL_δs = 0.7
//! ```
//!
//! Differences from MSS, none of which changes a run without current: the
//! state's ν is over ground and the current is rotated by the full R(Θ)
//! (MSS rotates it by ψ only and keeps only the r terms of ν̇_c); V_a, the
//! D₁₁ fading and the fins use the through-water speed (MSS since
//! 2026-08); one ρ = 1026 kg/m³ everywhere (MSS's cross-flow routine used
//! 1025 until 2026-10). Lamb's k-factors use the eccentricity e = √(1 − b²/a²)
//! (k₁ = 0.02704 as in PARAMETERS.md).

use super::six_dof::{CrossFlow, CrossFlowCd, LiftDrag, SixDof, SixDofParams, State6, StripRule};
use super::Plant;
use crate::error::{Error, RunError};
use crate::real::Real;
use nalgebra::{Matrix6, Vector3, Vector6};

/// Actuator commands of a single-screw vehicle with a rudder and stern planes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Actuators<T = f64> {
    /// Propeller speed, rpm.
    pub rpm: T,
    /// Rudder angle δ_r, rad (positive: Y < 0 at the stern, N > 0: turns to starboard).
    pub delta_r: T,
    /// Stern-plane angle δ_s, rad (positive: nose down).
    pub delta_s: T,
}

/// A fixed-pitch propeller with K_T, K_Q linear in the advance number J
/// (MSS `remus100.m`; the Wageningen B-series values of Allen et al. 2000).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Propeller<T = f64> {
    /// Propeller diameter D_p, m (> 0). REMUS 100: 0.14.
    pub diameter: T,
    /// K_T at J = 0 (≥ 0). REMUS 100: 0.4566.
    pub kt0: T,
    /// K_T at J = J_max. REMUS 100: 0.1798.
    pub kt_max: T,
    /// K_Q at J = 0 (≥ 0). REMUS 100: 0.0700.
    pub kq0: T,
    /// K_Q at J = J_max. REMUS 100: 0.0312.
    pub kq_max: T,
    /// J_max of the linear fits (> 0). REMUS 100: 0.6632.
    pub j_max: T,
    /// Advance-speed factor V_a = (1 − w) U_r, in (0, 1]. REMUS 100: 0.944.
    pub advance_factor: T,
    /// Thrust deduction t in [0, 1). REMUS 100: 0.1.
    pub thrust_deduction: T,
    /// Fraction of the propeller torque applied as roll moment, [0, 1].
    /// REMUS 100: 0.1 (MSS's scaling to match experiments).
    pub roll_fraction: T,
    /// |rpm| limit (> 0). REMUS 100: 1525.
    pub rpm_max: T,
}

impl<T: Real> Propeller<T> {
    /// (thrust X_p, torque K_p) at `n` rev/s and advance speed `va` m/s.
    #[inline]
    pub fn thrust_torque(&self, rho: T, n: T, va: T) -> (T, T) {
        let d = self.diameter;
        let d4 = d * d * d * d;
        let an = n.abs() * n;
        if n > T::zero() {
            let j = va / d * n.abs();
            let x = rho * d4 * (self.kt0 * an + (self.kt_max - self.kt0) / self.j_max * j);
            let k = rho * d4 * d * (self.kq0 * an + (self.kq_max - self.kq0) / self.j_max * j);
            (x, k)
        } else {
            (rho * d4 * self.kt0 * an, rho * d4 * d * self.kq0 * an)
        }
    }

    fn validate(&self) -> Result<(), Error> {
        let checks: [(&'static str, T, f64, bool, &'static str); 6] = [
            ("propeller.diameter", self.diameter, 0.0, true, "(0, inf)"),
            ("propeller.kt0", self.kt0, 0.0, false, "[0, inf)"),
            ("propeller.kq0", self.kq0, 0.0, false, "[0, inf)"),
            ("propeller.j_max", self.j_max, 0.0, true, "(0, inf)"),
            ("propeller.rpm_max", self.rpm_max, 0.0, true, "(0, inf)"),
            (
                "propeller.advance_factor",
                self.advance_factor,
                0.0,
                true,
                "(0, 1]",
            ),
        ];
        for (f, v, min, strict, allowed) in checks {
            range(f, v, min, strict, allowed)?;
        }
        finite("propeller.kt_max", self.kt_max)?;
        finite("propeller.kq_max", self.kq_max)?;
        at_most(
            "propeller.advance_factor",
            self.advance_factor,
            1.0,
            "(0, 1]",
        )?;
        range(
            "propeller.thrust_deduction",
            self.thrust_deduction,
            0.0,
            false,
            "[0, 1)",
        )?;
        if self.thrust_deduction.to_f64() >= 1.0 {
            return Err(Error::OutOfRange {
                field: "propeller.thrust_deduction",
                value: self.thrust_deduction.to_f64(),
                allowed: "[0, 1)",
            });
        }
        range(
            "propeller.roll_fraction",
            self.roll_fraction,
            0.0,
            false,
            "[0, 1]",
        )?;
        at_most("propeller.roll_fraction", self.roll_fraction, 1.0, "[0, 1]")
    }
}

/// A rudder and a pair of stern planes: lift ∝ U² δ, drag ∝ U² δ².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fins<T = f64> {
    /// Rudder area A_r, m² (≥ 0). REMUS 100: 0.0133.
    pub rudder_area: T,
    /// Rudder lift slope CL_δr, 1/rad (≥ 0). REMUS 100: 0.5.
    pub rudder_cl: T,
    /// Rudder position x_r from the CO, m. REMUS 100: −a = −0.80768.
    pub rudder_x: T,
    /// Stern-plane area A_s, m² (≥ 0). REMUS 100: 0.0133.
    pub stern_area: T,
    /// Stern-plane lift slope CL_δs, 1/rad (≥ 0). REMUS 100: 0.7.
    pub stern_cl: T,
    /// Stern-plane position x_s from the CO, m. REMUS 100: −a.
    pub stern_x: T,
    /// Deflection limit |δ| ≤ delta_max, rad, in (0, π/2). REMUS 100: 20° (PVS 15°).
    pub delta_max: T,
}

impl<T: Real> Fins<T> {
    /// The generalized force of the (saturated) fin angles at ν_r.
    #[inline]
    pub fn forces(&self, rho: T, nu_r: &Vector6<T>, delta_r: T, delta_s: T) -> Vector6<T> {
        let (u, v, w) = (nu_r[0], nu_r[1], nu_r[2]);
        let half = T::c(0.5) * rho;
        let qr = half * (u * u + v * v) * self.rudder_area * self.rudder_cl;
        let qs = half * (u * u + w * w) * self.stern_area * self.stern_cl;
        let y = -qr * delta_r;
        let z = -qs * delta_s;
        let x = -qr * delta_r * delta_r - qs * delta_s * delta_s;
        Vector6::new(x, y, z, T::zero(), -self.stern_x * z, self.rudder_x * y)
    }

    fn validate(&self) -> Result<(), Error> {
        range("fins.rudder_area", self.rudder_area, 0.0, false, "[0, inf)")?;
        range("fins.rudder_cl", self.rudder_cl, 0.0, false, "[0, inf)")?;
        finite("fins.rudder_x", self.rudder_x)?;
        range("fins.stern_area", self.stern_area, 0.0, false, "[0, inf)")?;
        range("fins.stern_cl", self.stern_cl, 0.0, false, "[0, inf)")?;
        finite("fins.stern_x", self.stern_x)?;
        range("fins.delta_max", self.delta_max, 0.0, true, "(0, pi/2)")?;
        at_most(
            "fins.delta_max",
            self.delta_max,
            core::f64::consts::FRAC_PI_2 - 1e-12,
            "(0, pi/2)",
        )
    }
}

fn finite<T: Real>(field: &'static str, v: T) -> Result<(), Error> {
    if v.to_f64().is_finite() {
        Ok(())
    } else {
        Err(Error::NotFinite { field })
    }
}

fn range<T: Real>(
    field: &'static str,
    v: T,
    min: f64,
    strict: bool,
    allowed: &'static str,
) -> Result<(), Error> {
    finite(field, v)?;
    let x = v.to_f64();
    if (strict && x > min) || (!strict && x >= min) {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field,
            value: x,
            allowed,
        })
    }
}

fn at_most<T: Real>(
    field: &'static str,
    v: T,
    max: f64,
    allowed: &'static str,
) -> Result<(), Error> {
    let x = v.to_f64();
    if x <= max {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field,
            value: x,
            allowed,
        })
    }
}

fn sqrt(x: f64) -> f64 {
    nalgebra::ComplexField::sqrt(x)
}

fn ln(x: f64) -> f64 {
    nalgebra::ComplexField::ln(x)
}

/// Lamb's k-factors (k₁, k₂, k′) of a prolate spheroid with semi-axes a > b
/// (Fossen 2021 §8.4.2; Lamb 1932).
pub fn lamb_k_factors(a: f64, b: f64) -> (f64, f64, f64) {
    let e2 = 1.0 - (b / a) * (b / a);
    let e = sqrt(e2);
    let e3 = e2 * e;
    let l = ln((1.0 + e) / (1.0 - e));
    let alpha0 = 2.0 * (1.0 - e2) / e3 * (0.5 * l - e);
    let beta0 = 1.0 / e2 - (1.0 - e2) / (2.0 * e3) * l;
    let k1 = alpha0 / (2.0 - alpha0);
    let k2 = beta0 / (2.0 - beta0);
    let kp = e2 * e2 * (beta0 - alpha0) / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * (beta0 - alpha0)));
    (k1, k2, kp)
}

/// Hull length L, m.
pub const REMUS100_LENGTH: f64 = 1.6;
/// Hull diameter D, m.
pub const REMUS100_DIAMETER: f64 = 0.19;
/// Spheroid semi-axis scale giving m = 31.9 kg (MSS).
pub const REMUS100_SPHEROID_SCALE: f64 = 1.0096;
/// Water density of the MSS model, kg/m³.
pub const REMUS100_RHO: f64 = 1026.0;
/// Gravity of the MSS model (WGS-84 at 63.446827° N), m/s².
pub const REMUS100_GRAVITY: f64 = 9.8218;

/// The REMUS 100 hull, propeller and fins (MSS `remus100.m`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Remus100Params<T = f64> {
    /// The 6-DOF hull.
    pub body: SixDofParams<T>,
    /// The propeller.
    pub propeller: Propeller<T>,
    /// The rudder and stern planes.
    pub fins: Fins<T>,
}

impl<T: Real> Remus100Params<T> {
    /// The MSS REMUS 100 (PARAMETERS.md, tag \[M\]); every derived number is
    /// computed here from the published inputs.
    pub fn mss() -> Self {
        let (l, d) = (REMUS100_LENGTH, REMUS100_DIAMETER);
        let a = REMUS100_SPHEROID_SCALE * l / 2.0;
        let b = REMUS100_SPHEROID_SCALE * d / 2.0;
        let rho = REMUS100_RHO;
        let pi = core::f64::consts::PI;
        let m = 4.0 / 3.0 * pi * rho * a * b * b;
        let ix = 0.4 * m * b * b;
        let iy = 0.2 * m * (a * a + b * b);
        let zg = 0.02;
        let w = m * REMUS100_GRAVITY;
        let (k1, k2, kp) = lamb_k_factors(a, b);
        let ma = [m * k1, m * k2, m * k2, 0.3 * ix, kp * iy, kp * iy];
        let mut mask = Matrix6::from_element(T::one());
        for (i, j) in [(4, 2), (4, 0), (5, 0), (5, 1)] {
            mask[(i, j)] = T::zero();
            mask[(j, i)] = T::zero();
        }
        // Diagonal of M = M_RB + M_A (M_RB about the CO: I + m r_G² terms).
        let mdiag = [
            m + ma[0],
            m + ma[1],
            m + ma[2],
            ix + m * zg * zg + ma[3],
            iy + m * zg * zg + ma[4],
            iy + ma[5],
        ];
        let (t1, t2, t6) = (20.0, 20.0, 1.0);
        let (z4, z5) = (0.3, 0.8);
        let w4 = sqrt(w * zg / mdiag[3]);
        let w5 = sqrt(w * zg / mdiag[4]);
        let dlin = [
            mdiag[0] / t1,
            mdiag[1] / t2,
            mdiag[2] / t2,
            mdiag[3] * 2.0 * z4 * w4,
            mdiag[4] * 2.0 * z5 * w5,
            mdiag[5] / t6,
        ];
        let s = 0.7 * l * d;
        let ar = d * d / s;
        let body = SixDofParams {
            rho: T::c(rho),
            mass: T::c(m),
            inertia: Vector3::new(T::c(ix), T::c(iy), T::c(iy)),
            r_g: Vector3::new(T::zero(), T::zero(), T::c(zg)),
            r_b: Vector3::zeros(),
            weight: T::c(w),
            buoyancy: T::c(w),
            added_mass: Matrix6::from_diagonal(&Vector6::from(ma.map(T::c))),
            ca_mask: mask,
            linear_damping: Vector6::from(dlin.map(T::c)),
            surge_damping_decay: T::c(3.0),
            quadratic_damping: Vector6::zeros(),
            lift_drag: LiftDrag {
                area: T::c(s),
                cd0: T::c(0.42 * pi * b * b / s),
                cl_alpha: T::c(pi * ar / (1.0 + sqrt(1.0 + (ar / 2.0) * (ar / 2.0)))),
                aspect_ratio: T::c(ar),
                oswald: T::c(0.3),
            },
            cross_flow: CrossFlow {
                length: T::c(l),
                diameter: T::c(d),
                strips: 20,
                rule: StripRule::Stations,
                cd: CrossFlowCd::Cylinder {
                    re_length: T::c(l),
                    viscosity: T::c(1e-6),
                },
            },
            max_pitch: T::c(85f64.to_radians()),
        };
        let s_fin = 0.00665;
        Remus100Params {
            body,
            propeller: Propeller {
                diameter: T::c(0.14),
                kt0: T::c(0.4566),
                kt_max: T::c(0.1798),
                kq0: T::c(0.0700),
                kq_max: T::c(0.0312),
                j_max: T::c(0.6632),
                advance_factor: T::c(0.944),
                thrust_deduction: T::c(0.1),
                roll_fraction: T::c(0.1),
                rpm_max: T::c(1525.0),
            },
            fins: Fins {
                rudder_area: T::c(2.0 * s_fin),
                rudder_cl: T::c(0.5),
                rudder_x: T::c(-a),
                stern_area: T::c(2.0 * s_fin),
                stern_cl: T::c(0.7),
                stern_x: T::c(-a),
                delta_max: T::c(20f64.to_radians()),
            },
        }
    }
}

/// A validated REMUS-100-type vehicle (hull, propeller, fins) in a constant
/// NED current: the plant of open-loop runs. Its input is the **commanded**
/// [`Actuators`]; the plant saturates it ([`Remus100::applied`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Remus100<T = f64> {
    body: SixDof<T>,
    propeller: Propeller<T>,
    fins: Fins<T>,
    /// Constant NED current V_c, m/s.
    pub current: Vector3<T>,
}

impl<T: Real> Remus100<T> {
    /// Validate `params` (every field; M symmetric positive definite).
    pub fn new(params: Remus100Params<T>, current: Vector3<T>) -> Result<Self, Error> {
        let body = SixDof::new(params.body)?;
        params.propeller.validate()?;
        params.fins.validate()?;
        for v in current.iter() {
            finite("current", *v)?;
        }
        Ok(Remus100 {
            body,
            propeller: params.propeller,
            fins: params.fins,
            current,
        })
    }

    /// The MSS REMUS 100 without current.
    pub fn mss() -> Self {
        match Self::new(Remus100Params::mss(), Vector3::zeros()) {
            Ok(v) => v,
            // The preset is validated by the unit tests below.
            Err(_) => unreachable!("the MSS REMUS 100 preset is valid"),
        }
    }

    /// The hull.
    pub fn body(&self) -> &SixDof<T> {
        &self.body
    }

    /// The propeller.
    pub fn propeller(&self) -> &Propeller<T> {
        &self.propeller
    }

    /// The fins.
    pub fn fins(&self) -> &Fins<T> {
        &self.fins
    }

    /// The actuator positions that act for the command `cmd` (rpm and
    /// deflections clamped to their limits).
    #[inline]
    pub fn applied(&self, cmd: &Actuators<T>) -> Actuators<T> {
        let clamp = |x: T, m: T| {
            if x > m {
                m
            } else if x < -m {
                -m
            } else {
                x
            }
        };
        Actuators {
            rpm: clamp(cmd.rpm, self.propeller.rpm_max),
            delta_r: clamp(cmd.delta_r, self.fins.delta_max),
            delta_s: clamp(cmd.delta_s, self.fins.delta_max),
        }
    }

    /// τ of propeller and fins for the applied actuators at ν_r.
    #[inline]
    pub fn actuator_forces(&self, nu_r: &Vector6<T>, applied: &Actuators<T>) -> Vector6<T> {
        let rho = self.body.params().rho;
        let speed = (nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1] + nu_r[2] * nu_r[2]).sqrt();
        let n = applied.rpm / T::c(60.0);
        let va = self.propeller.advance_factor * speed;
        let (xp, kp) = self.propeller.thrust_torque(rho, n, va);
        let mut tau = self
            .fins
            .forces(rho, nu_r, applied.delta_r, applied.delta_s);
        tau[0] += (T::one() - self.propeller.thrust_deduction) * xp;
        tau[3] += self.propeller.roll_fraction * kp;
        tau
    }

    /// ẋ under the commanded actuators; `Err(PitchLimit)` beyond the limit.
    #[inline]
    pub fn try_derivative(&self, x: &State6<T>, cmd: &Actuators<T>) -> Result<State6<T>, RunError> {
        let applied = self.applied(cmd);
        self.body.try_derivative(x, &self.current, |nu_r| {
            self.actuator_forces(nu_r, &applied)
        })
    }
}

impl<T: Real> Plant<12, T> for Remus100<T> {
    type Input = Actuators<T>;

    /// Non-finite beyond the pitch limit (see [`SixDof::check_attitude`]).
    #[inline]
    fn derivative(&self, _t: T, x: &State6<T>, cmd: &Actuators<T>) -> State6<T> {
        self.try_derivative(x, cmd)
            .unwrap_or_else(|_| State6::from_element(T::c(f64::NAN)))
    }
}

/// The horizontal-plane reduction of a [`Remus100`]: the surge, sway and yaw
/// rows of the same 6-DOF model with w = p = q = 0 and φ = θ = 0 held (the
/// depth fixed), state `[x, y, ψ, u, v, r]` (the 2-D layout), input the same
/// [`Actuators`] (δ_s acts only through its drag).
///
/// ```text
/// ν_h = (u, v, r),  ν = (u, v, 0, 0, 0, r)
/// M_h ν̇_h = S (f(ν_r) + τ(ν_r)),   M_h = S M Sᵀ,  S = the rows (1, 2, 6) of I₆
/// ẋ = u cos ψ − v sin ψ + V_cx,   ẏ = u sin ψ + v cos ψ + V_cy,   ψ̇ = r
/// ```
///
/// Every force is the 6-DOF model's (`SixDof::hydrodynamics` and
/// `Remus100::actuator_forces`): no equation is written twice. It drops the
/// roll and pitch the turn induces and the coupling through M's off-diagonal
/// m z_G terms; the turning diameter it gives is within 2 % of the full model's
/// (`tests/six_dof.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Horizontal3<T = f64> {
    vehicle: Remus100<T>,
    m_inv: nalgebra::Matrix3<T>,
}

impl<T: Real> Horizontal3<T> {
    /// The reduction of `vehicle` (M_h is a principal sub-block of a positive
    /// definite M, hence positive definite).
    pub fn new(vehicle: Remus100<T>) -> Self {
        let m = vehicle.body().mass_matrix();
        let idx = [0usize, 1, 5];
        let mh = nalgebra::Matrix3::from_fn(|i, j| m[(idx[i], idx[j])]);
        let m_inv = match nalgebra::Cholesky::new(mh) {
            Some(c) => c.inverse(),
            None => unreachable!("a principal sub-block of a positive definite M"),
        };
        Horizontal3 { vehicle, m_inv }
    }

    /// The full vehicle.
    pub fn vehicle(&self) -> &Remus100<T> {
        &self.vehicle
    }

    /// ẋ of the reduced state `[x, y, ψ, u, v, r]` under the commanded actuators.
    #[inline]
    pub fn derivative6(
        &self,
        x: &nalgebra::Vector6<T>,
        cmd: &Actuators<T>,
    ) -> nalgebra::Vector6<T> {
        let z = T::zero();
        let (psi, u, v, r) = (x[2], x[3], x[4], x[5]);
        let c = self.vehicle.current;
        let (s, co) = psi.sin_cos();
        // ν_c = R_z(ψ)ᵀ V_c (horizontal part; the vertical current is dropped in the plane).
        let (uc, vc) = (co * c[0] + s * c[1], -s * c[0] + co * c[1]);
        let nu_r = Vector6::new(u - uc, v - vc, z, z, z, r);
        let applied = self.vehicle.applied(cmd);
        let f = self.vehicle.body().hydrodynamics(z, z, &nu_r)
            + self.vehicle.actuator_forces(&nu_r, &applied);
        let acc = self.m_inv * nalgebra::Vector3::new(f[0], f[1], f[5]);
        // ν̇_c = −ω × ν_c with ω = (0, 0, r).
        nalgebra::Vector6::new(
            u * co - v * s,
            u * s + v * co,
            r,
            acc[0] + r * vc,
            acc[1] - r * uc,
            acc[2],
        )
    }
}

impl<T: Real> Plant<6, T> for Horizontal3<T> {
    type Input = Actuators<T>;

    #[inline]
    fn derivative(
        &self,
        _t: T,
        x: &nalgebra::Vector6<T>,
        cmd: &Actuators<T>,
    ) -> nalgebra::Vector6<T> {
        self.derivative6(x, cmd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_matches_parameters_md() {
        let v = Remus100::<f64>::mss();
        let m = v.body().mass_matrix();
        let expect = [32.764, 62.194, 62.194, 0.1654, 7.827, 7.815];
        for i in 0..6 {
            let rel = (m[(i, i)] - expect[i]).abs() / expect[i];
            assert!(rel < 2e-3, "M{i}{i} = {} vs {}", m[(i, i)], expect[i]);
        }
        assert!((m[(0, 4)] - 0.638).abs() < 2e-3 && (m[(4, 0)] - 0.638).abs() < 2e-3);
        assert!((m[(1, 3)] + 0.638).abs() < 2e-3 && (m[(3, 1)] + 0.638).abs() < 2e-3);
        let p = v.body().params();
        // PARAMETERS.md's 31.90 kg is 4/3 π ρ a b² with ρ = 1025; with its ρ = 1026, 31.93.
        assert!((p.mass - 31.932).abs() < 1e-3, "m = {}", p.mass);
        let dl = [1.638, 3.110, 3.110, 0.611, 11.21, 7.815];
        for (i, d) in dl.iter().enumerate() {
            let rel = (p.linear_damping[i] - d).abs() / d;
            assert!(rel < 3e-3, "D{i} = {} vs {d}", p.linear_damping[i]);
        }
        let (k1, k2, kp) = lamb_k_factors(0.80768, 0.095912);
        assert!((k1 - 0.02704).abs() < 5e-5 && (k2 - 0.9487).abs() < 5e-4);
        assert!((kp - 0.8506).abs() < 5e-4, "k' = {kp}");
        assert!((p.lift_drag.cd0 - 0.05704).abs() < 5e-5);
        assert!((p.lift_drag.cl_alpha - 0.266).abs() < 1e-3);
        // Surge drag ½ρ S CD_0 U² ≈ 6.227 U² and the fin gains.
        let drag = 0.5 * p.rho * p.lift_drag.area * p.lift_drag.cd0;
        assert!((drag - 6.227).abs() < 5e-3, "{drag}");
        let f = v
            .fins()
            .forces(p.rho, &Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0), 1.0, 1.0);
        assert!((f[1] + 3.411).abs() < 2e-3 && (f[2] + 4.776).abs() < 2e-3);
        assert!((f[5] - 2.755).abs() < 2e-3 && (f[4] + 3.857).abs() < 2e-3);
    }

    #[test]
    fn saturation_and_bad_parameters() {
        let v = Remus100::<f64>::mss();
        let a = v.applied(&Actuators {
            rpm: 3000.0,
            delta_r: -1.0,
            delta_s: 0.1,
        });
        assert_eq!(a.rpm, 1525.0);
        assert!((a.delta_r + 20f64.to_radians()).abs() < 1e-15);
        assert_eq!(a.delta_s, 0.1);
        let mut p = Remus100Params::<f64>::mss();
        p.propeller.thrust_deduction = 1.0;
        let e = Remus100::new(p, Vector3::zeros()).unwrap_err();
        assert_eq!(e.field(), "propeller.thrust_deduction");
        let mut p = Remus100Params::<f64>::mss();
        p.fins.delta_max = 2.0;
        assert_eq!(
            Remus100::new(p, Vector3::zeros()).unwrap_err().field(),
            "fins.delta_max"
        );
        let mut p = Remus100Params::<f64>::mss();
        p.body.added_mass[(0, 0)] = -40.0;
        assert_eq!(
            Remus100::new(p, Vector3::zeros()).unwrap_err().field(),
            "added_mass"
        );
        let mut p = Remus100Params::<f64>::mss();
        p.body.added_mass[(0, 1)] = 1.0;
        assert_eq!(
            Remus100::new(p, Vector3::zeros()).unwrap_err().field(),
            "added_mass"
        );
        let mut p = Remus100Params::<f64>::mss();
        p.body.ca_mask[(0, 1)] = 0.0;
        assert_eq!(
            Remus100::new(p, Vector3::zeros()).unwrap_err().field(),
            "ca_mask"
        );
        assert!(Remus100::new(
            Remus100Params::<f64>::mss(),
            Vector3::new(f64::NAN, 0.0, 0.0)
        )
        .is_err());
    }

    #[test]
    fn f32_matches_f64() {
        let v64 = Remus100::<f64>::mss();
        let v32 = Remus100::<f32>::mss();
        let x64 = State6::<f64>::from_iterator([
            1.0, 2.0, 3.0, 0.05, -0.1, 0.4, 2.0, 0.1, -0.05, 0.02, 0.03, 0.1,
        ]);
        let x32 = x64.map(|v| v as f32);
        let cmd = Actuators {
            rpm: 1200.0,
            delta_r: 0.1,
            delta_s: -0.05,
        };
        let c32 = Actuators {
            rpm: 1200.0f32,
            delta_r: 0.1,
            delta_s: -0.05,
        };
        // One f32 RK4 step through the generic Plant impl agrees with f64's.
        let s64 = v64.step(0.0, &x64, &cmd, 0.05, 1);
        let s32 = v32.step(0.0f32, &x32, &c32, 0.05, 1);
        for i in 0..12 {
            let tol = 1e-5 * (1.0 + s64[i].abs());
            assert!(
                (s32[i] as f64 - s64[i]).abs() < tol,
                "step {i}: {} vs {}",
                s32[i],
                s64[i]
            );
        }
        let d64 = v64.try_derivative(&x64, &cmd).unwrap();
        let d32 = v32.try_derivative(&x32, &c32).unwrap();
        for i in 0..12 {
            let tol = 1e-4 * (1.0 + d64[i].abs());
            assert!(
                (d32[i] as f64 - d64[i]).abs() < tol,
                "{i}: {} vs {}",
                d32[i],
                d64[i]
            );
        }
    }
}
