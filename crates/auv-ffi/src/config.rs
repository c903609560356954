//! Plain C structs of numbers: gains, paths, vehicle parameters, commands.
//! Conversions to the core's types validate nothing themselves: the core's
//! constructors do, once, at configure time.

use auv_core::control::Gains2;
use auv_core::model::{DoPanParams, Forces2, Forces3, InfanteParams};
use auv_core::path::{Circle, Helix, Line, Line3, Path, PathPoint, Polynomial, MAX_COEFFS};
use auv_core::Error;

/// Path kind: a straight line (2-D: `point` = start, `heading`; 3-D:
/// `start`, `direction`).
pub const AUV_PATH_LINE: u32 = 1;
/// Path kind: a circle (`point` = centre, `radius`, `clockwise`).
pub const AUV_PATH_CIRCLE: u32 = 2;
/// Path kind: a polynomial x(μ) = Σ x[i] μⁱ, y(μ) = Σ y[i] μⁱ, `n_coeffs` ≤ 16.
pub const AUV_PATH_POLYNOMIAL: u32 = 3;
/// Path kind (3-D): a helix about a vertical axis (`center`, `radius`, `c`, `z0`, `dz`).
pub const AUV_PATH_HELIX: u32 = 4;
/// Capacity of the polynomial coefficient arrays.
pub const AUV_MAX_COEFFS: usize = 16;
const _: () = assert!(AUV_MAX_COEFFS == MAX_COEFFS);

/// Gains of the 2-D controllers (LS07 Table III by default).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvGains2F64 {
    /// Desired surge speed u_d, m/s.
    pub u_d: f64,
    /// Heading-error gain k1, 1/s.
    pub k1: f64,
    /// Virtual-target gain k2, 1/s.
    pub k2: f64,
    /// Yaw-rate error gain k3, 1/s.
    pub k3: f64,
    /// Surge-speed error gain k4, 1/s.
    pub k4: f64,
    /// Backstepping coupling weight k5, 1/s².
    pub k5: f64,
    /// Approach-angle gain k_δ, 1/m.
    pub k_delta: f64,
    /// Approach angle ψ_a, rad, in (0, π/2).
    pub psi_a: f64,
}

impl From<AuvGains2F64> for Gains2 {
    fn from(g: AuvGains2F64) -> Self {
        Gains2 {
            u_d: g.u_d,
            k1: g.k1,
            k2: g.k2,
            k3: g.k3,
            k4: g.k4,
            k5: g.k5,
            k_delta: g.k_delta,
            psi_a: g.psi_a,
        }
    }
}
impl From<Gains2> for AuvGains2F64 {
    fn from(g: Gains2) -> Self {
        AuvGains2F64 {
            u_d: g.u_d,
            k1: g.k1,
            k2: g.k2,
            k3: g.k3,
            k4: g.k4,
            k5: g.k5,
            k_delta: g.k_delta,
            psi_a: g.psi_a,
        }
    }
}

/// A planar path: `kind` selects which fields are read.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvPath2F64 {
    /// `AUV_PATH_LINE`, `AUV_PATH_CIRCLE` or `AUV_PATH_POLYNOMIAL`.
    pub kind: u32,
    /// Polynomial: number of coefficients used in `x` and `y` (1..=16).
    pub n_coeffs: u32,
    /// Circle: non-zero for clockwise.
    pub clockwise: u32,
    /// Reserved, 0.
    pub reserved: u32,
    /// Line: start point; circle: centre (m).
    pub point: [f64; 2],
    /// Line: heading from the x axis (rad).
    pub heading: f64,
    /// Circle: radius (m).
    pub radius: f64,
    /// Polynomial coefficients of x, lowest power first.
    pub x: [f64; AUV_MAX_COEFFS],
    /// Polynomial coefficients of y, lowest power first.
    pub y: [f64; AUV_MAX_COEFFS],
}

/// The planar paths of the API (no waypoint splines: they allocate).
// The polynomial's fixed coefficient arrays make it the large variant; boxing
// it would need a heap, which the API does not have.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path2Ffi {
    /// Straight line.
    Line(Line),
    /// Circle.
    Circle(Circle),
    /// Polynomial.
    Polynomial(Polynomial),
}

impl Path<2> for Path2Ffi {
    #[inline]
    fn point(&self, mu: f64) -> PathPoint<2> {
        match self {
            Path2Ffi::Line(p) => p.point(mu),
            Path2Ffi::Circle(p) => p.point(mu),
            Path2Ffi::Polynomial(p) => p.point(mu),
        }
    }
    #[inline]
    fn speed(&self, mu: f64) -> f64 {
        match self {
            Path2Ffi::Line(p) => p.speed(mu),
            Path2Ffi::Circle(p) => p.speed(mu),
            Path2Ffi::Polynomial(p) => p.speed(mu),
        }
    }
}

impl AuvPath2F64 {
    /// LS07/LJ08 Table I polynomial.
    pub fn table_i() -> Self {
        let mut p = AuvPath2F64 {
            kind: AUV_PATH_POLYNOMIAL,
            n_coeffs: 5,
            ..Default::default()
        };
        p.x[..5].copy_from_slice(&[0.0, 0.866, -0.02, 1e-5, 1.5e-6]);
        p.y[..5].copy_from_slice(&[0.0, 0.5, -5e-4, 1e-5, 1e-7]);
        p
    }

    /// The core's path (validated by its constructor).
    pub fn build(&self) -> Result<Path2Ffi, Error> {
        match self.kind {
            AUV_PATH_LINE => Ok(Path2Ffi::Line(Line::new(self.point, self.heading)?)),
            AUV_PATH_CIRCLE => Ok(Path2Ffi::Circle(Circle::new(
                self.point,
                self.radius,
                self.clockwise != 0,
            )?)),
            AUV_PATH_POLYNOMIAL => {
                let n = self.n_coeffs as usize;
                if n == 0 || n > AUV_MAX_COEFFS {
                    return Err(Error::BadLength {
                        field: "n_coeffs",
                        len: n,
                        allowed: "1 to 16 coefficients",
                    });
                }
                Ok(Path2Ffi::Polynomial(Polynomial::new(
                    &self.x[..n],
                    &self.y[..n],
                )?))
            }
            _ => Err(kind_error()),
        }
    }
}

fn kind_error() -> Error {
    Error::OutOfRange {
        field: "kind",
        value: f64::NAN,
        allowed: "one of the AUV_PATH_* constants",
    }
}

/// A path in space (NED, z down): `kind` selects which fields are read.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvPath3F64 {
    /// `AUV_PATH_LINE` or `AUV_PATH_HELIX`.
    pub kind: u32,
    /// Reserved, 0.
    pub reserved: u32,
    /// Line: start point (m).
    pub start: [f64; 3],
    /// Line: direction (any non-zero length).
    pub direction: [f64; 3],
    /// Helix: axis position (m).
    pub center: [f64; 2],
    /// Helix: radius R > 0 (m).
    pub radius: f64,
    /// Helix: angular rate c ≠ 0 (rad per unit ϖ).
    pub c: f64,
    /// Helix: depth at ϖ = 0 (m).
    pub z0: f64,
    /// Helix: depth rate (m per unit ϖ).
    pub dz: f64,
}

/// The spatial paths of the API.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path3Ffi {
    /// Straight line.
    Line(Line3),
    /// Helix.
    Helix(Helix),
}

impl Path<3> for Path3Ffi {
    #[inline]
    fn point(&self, mu: f64) -> PathPoint<3> {
        match self {
            Path3Ffi::Line(p) => p.point(mu),
            Path3Ffi::Helix(p) => p.point(mu),
        }
    }
    #[inline]
    fn speed(&self, mu: f64) -> f64 {
        match self {
            Path3Ffi::Line(p) => p.speed(mu),
            Path3Ffi::Helix(p) => p.speed(mu),
        }
    }
}

impl AuvPath3F64 {
    /// Z21 Case 1: the line y = 5 m, z = 50 m along x.
    pub fn z21_case1() -> Self {
        AuvPath3F64 {
            kind: AUV_PATH_LINE,
            start: [0.0, 5.0, 50.0],
            direction: [1.0, 0.0, 0.0],
            ..Default::default()
        }
    }

    /// The core's path (validated by its constructor).
    pub fn build(&self) -> Result<Path3Ffi, Error> {
        match self.kind {
            AUV_PATH_LINE => Ok(Path3Ffi::Line(Line3::new(self.start, self.direction)?)),
            AUV_PATH_HELIX => Ok(Path3Ffi::Helix(Helix::new(
                self.center,
                self.radius,
                self.c,
                self.z0,
                self.dz,
            )?)),
            _ => Err(kind_error()),
        }
    }
}

/// Parameters of the 2-D Infante model (SPEC §1; PARAMETERS.md), the
/// scenario keys of `[vehicle]`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvInfanteParamsF64 {
    /// Mass m, kg.
    pub m: f64,
    /// Yaw moment of inertia I_z, kg m².
    pub Iz: f64,
    /// Added mass X_u̇, kg.
    pub X_udot: f64,
    /// Added mass Y_v̇, kg.
    pub Y_vdot: f64,
    /// Added inertia N_ṙ, kg m².
    pub N_rdot: f64,
    /// Quadratic surge drag X_uu, kg/m.
    pub X_uu: f64,
    /// Surge drag due to sway X_vv, kg/m.
    pub X_vv: f64,
    /// Linear sway damping Y_v, kg/m.
    pub Y_v: f64,
    /// Quadratic sway damping Y_v|v|, kg/m.
    pub Y_vv: f64,
    /// Sway force due to yaw rate Y_r, kg.
    pub Y_r: f64,
    /// Munk-type yaw moment N_v, kg.
    pub N_v: f64,
    /// Quadratic yaw moment N_v|v|, kg.
    pub N_vv: f64,
    /// Yaw damping N_r, kg m.
    pub N_r: f64,
}

impl From<AuvInfanteParamsF64> for InfanteParams {
    fn from(p: AuvInfanteParamsF64) -> Self {
        InfanteParams {
            m: p.m,
            Iz: p.Iz,
            X_udot: p.X_udot,
            Y_vdot: p.Y_vdot,
            N_rdot: p.N_rdot,
            X_uu: p.X_uu,
            X_vv: p.X_vv,
            Y_v: p.Y_v,
            Y_vv: p.Y_vv,
            Y_r: p.Y_r,
            N_v: p.N_v,
            N_vv: p.N_vv,
            N_r: p.N_r,
        }
    }
}
impl From<InfanteParams> for AuvInfanteParamsF64 {
    fn from(p: InfanteParams) -> Self {
        AuvInfanteParamsF64 {
            m: p.m,
            Iz: p.Iz,
            X_udot: p.X_udot,
            Y_vdot: p.Y_vdot,
            N_rdot: p.N_rdot,
            X_uu: p.X_uu,
            X_vv: p.X_vv,
            Y_v: p.Y_v,
            Y_vv: p.Y_vv,
            Y_r: p.Y_r,
            N_v: p.N_v,
            N_vv: p.N_vv,
            N_r: p.N_r,
        }
    }
}

/// Parameters of the 5-DOF Do & Pan vehicle (Z21; PARAMETERS.md), in the
/// order of the core's `DoPanParams::NAMES`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvDoPanParamsF64 {
    /// m11, m22, m33 (kg), m55, m66 (kg m²), d11, d22, d33, d55, d66,
    /// d_u2, d_v2, d_v3, d_w2, d_w3, W (N), GM_L (m), tau_u_max (N),
    /// tau_q_max, tau_r_max (N m): see `DoPanParams` for each.
    pub values: [f64; 20],
}

impl From<AuvDoPanParamsF64> for DoPanParams {
    fn from(p: AuvDoPanParamsF64) -> Self {
        DoPanParams::from_array(p.values)
    }
}
impl From<DoPanParams> for AuvDoPanParamsF64 {
    fn from(p: DoPanParams) -> Self {
        AuvDoPanParamsF64 {
            values: p.to_array(),
        }
    }
}

/// Surge force F (N) and yaw torque Γ (N m) of the 2-D plant.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvForces2F64 {
    /// Surge force F, N.
    pub f: f64,
    /// Yaw torque Γ, N m.
    pub gamma: f64,
}
impl From<Forces2> for AuvForces2F64 {
    fn from(c: Forces2) -> Self {
        AuvForces2F64 {
            f: c.f,
            gamma: c.gamma,
        }
    }
}
impl From<AuvForces2F64> for Forces2 {
    fn from(c: AuvForces2F64) -> Self {
        Forces2 {
            f: c.f,
            gamma: c.gamma,
        }
    }
}

/// Surge force τ_u (N), pitch and yaw moments τ_q, τ_r (N m) of the 3-D plant.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvForces3F64 {
    /// Surge force τ_u, N.
    pub tau_u: f64,
    /// Pitch moment τ_q, N m.
    pub tau_q: f64,
    /// Yaw moment τ_r, N m.
    pub tau_r: f64,
}
impl From<Forces3> for AuvForces3F64 {
    fn from(c: Forces3) -> Self {
        AuvForces3F64 {
            tau_u: c.tau_u,
            tau_q: c.tau_q,
            tau_r: c.tau_r,
        }
    }
}
impl From<AuvForces3F64> for Forces3 {
    fn from(c: AuvForces3F64) -> Self {
        Forces3 {
            tau_u: c.tau_u,
            tau_q: c.tau_q,
            tau_r: c.tau_r,
        }
    }
}
