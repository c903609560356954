//! Plain C structs of numbers: gains, paths, vehicle parameters, commands.
//! Conversions to the core's types validate nothing themselves: the core's
//! constructors do, once, at configure time.

use auv_core::control::Gains2;
use auv_core::model::{DoPanParams, Forces2, Forces3, InfanteParams};
use auv_core::path::{Circle, Helix, Line, Line3, Path, PathPoint, Polynomial, MAX_COEFFS};
use auv_core::{cast_array, Error, Real};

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
pub struct AuvGains2<T: Real> {
    /// Desired surge speed u_d, m/s.
    pub u_d: T,
    /// Heading-error gain k1, 1/s.
    pub k1: T,
    /// Virtual-target gain k2, 1/s.
    pub k2: T,
    /// Yaw-rate error gain k3, 1/s.
    pub k3: T,
    /// Surge-speed error gain k4, 1/s.
    pub k4: T,
    /// Backstepping coupling weight k5, 1/s².
    pub k5: T,
    /// Approach-angle gain k_δ, 1/m.
    pub k_delta: T,
    /// Approach angle ψ_a, rad, in (0, π/2).
    pub psi_a: T,
}

impl<T: Real> From<AuvGains2<T>> for Gains2<T> {
    fn from(g: AuvGains2<T>) -> Self {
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
impl<T: Real> From<Gains2<T>> for AuvGains2<T> {
    fn from(g: Gains2<T>) -> Self {
        AuvGains2 {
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
pub struct AuvPath2<T: Real> {
    /// `AUV_PATH_LINE`, `AUV_PATH_CIRCLE` or `AUV_PATH_POLYNOMIAL`.
    pub kind: u32,
    /// Polynomial: number of coefficients used in `x` and `y` (1..=16).
    pub n_coeffs: u32,
    /// Circle: non-zero for clockwise.
    pub clockwise: u32,
    /// Reserved, 0.
    pub reserved: u32,
    /// Line: start point; circle: centre (m).
    pub point: [T; 2],
    /// Line: heading from the x axis (rad).
    pub heading: T,
    /// Circle: radius (m).
    pub radius: T,
    /// Polynomial coefficients of x, lowest power first.
    pub x: [T; AUV_MAX_COEFFS],
    /// Polynomial coefficients of y, lowest power first.
    pub y: [T; AUV_MAX_COEFFS],
}

/// The planar paths of the API (no waypoint splines: they allocate).
// The polynomial's fixed coefficient arrays make it the large variant; boxing
// it would need a heap, which the API does not have.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path2Ffi<T: Real> {
    /// Straight line.
    Line(Line<T>),
    /// Circle.
    Circle(Circle<T>),
    /// Polynomial.
    Polynomial(Polynomial<T>),
}

impl<T: Real> Path<2, T> for Path2Ffi<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<2, T> {
        match self {
            Path2Ffi::Line(p) => p.point(mu),
            Path2Ffi::Circle(p) => p.point(mu),
            Path2Ffi::Polynomial(p) => p.point(mu),
        }
    }
    #[inline]
    fn speed(&self, mu: T) -> T {
        match self {
            Path2Ffi::Line(p) => p.speed(mu),
            Path2Ffi::Circle(p) => p.speed(mu),
            Path2Ffi::Polynomial(p) => p.speed(mu),
        }
    }
}

impl<T: Real> AuvPath2<T> {
    /// LS07/LJ08 Table I polynomial.
    pub fn table_i() -> Self {
        let mut p = AuvPath2 {
            kind: AUV_PATH_POLYNOMIAL,
            n_coeffs: 5,
            ..Default::default()
        };
        p.x[..5].copy_from_slice(&cast_array([0.0, 0.866, -0.02, 1e-5, 1.5e-6]));
        p.y[..5].copy_from_slice(&cast_array([0.0, 0.5, -5e-4, 1e-5, 1e-7]));
        p
    }

    /// The core's path (validated by its constructor).
    pub fn build(&self) -> Result<Path2Ffi<T>, Error> {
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
pub struct AuvPath3<T: Real> {
    /// `AUV_PATH_LINE` or `AUV_PATH_HELIX`.
    pub kind: u32,
    /// Reserved, 0.
    pub reserved: u32,
    /// Line: start point (m).
    pub start: [T; 3],
    /// Line: direction (any non-zero length).
    pub direction: [T; 3],
    /// Helix: axis position (m).
    pub center: [T; 2],
    /// Helix: radius R > 0 (m).
    pub radius: T,
    /// Helix: angular rate c ≠ 0 (rad per unit ϖ).
    pub c: T,
    /// Helix: depth at ϖ = 0 (m).
    pub z0: T,
    /// Helix: depth rate (m per unit ϖ).
    pub dz: T,
}

/// The spatial paths of the API.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path3Ffi<T: Real> {
    /// Straight line.
    Line(Line3<T>),
    /// Helix.
    Helix(Helix<T>),
}

impl<T: Real> Path<3, T> for Path3Ffi<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<3, T> {
        match self {
            Path3Ffi::Line(p) => p.point(mu),
            Path3Ffi::Helix(p) => p.point(mu),
        }
    }
    #[inline]
    fn speed(&self, mu: T) -> T {
        match self {
            Path3Ffi::Line(p) => p.speed(mu),
            Path3Ffi::Helix(p) => p.speed(mu),
        }
    }
}

impl<T: Real> AuvPath3<T> {
    /// Z21 Case 1: the line y = 5 m, z = 50 m along x.
    pub fn z21_case1() -> Self {
        AuvPath3 {
            kind: AUV_PATH_LINE,
            start: cast_array([0.0, 5.0, 50.0]),
            direction: cast_array([1.0, 0.0, 0.0]),
            ..Default::default()
        }
    }

    /// The core's path (validated by its constructor).
    pub fn build(&self) -> Result<Path3Ffi<T>, Error> {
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
pub struct AuvInfanteParams<T: Real> {
    /// Mass m, kg.
    pub m: T,
    /// Yaw moment of inertia I_z, kg m².
    pub Iz: T,
    /// Added mass X_u̇, kg.
    pub X_udot: T,
    /// Added mass Y_v̇, kg.
    pub Y_vdot: T,
    /// Added inertia N_ṙ, kg m².
    pub N_rdot: T,
    /// Quadratic surge drag X_uu, kg/m.
    pub X_uu: T,
    /// Surge drag due to sway X_vv, kg/m.
    pub X_vv: T,
    /// Linear sway damping Y_v, kg/m.
    pub Y_v: T,
    /// Quadratic sway damping Y_v|v|, kg/m.
    pub Y_vv: T,
    /// Sway force due to yaw rate Y_r, kg.
    pub Y_r: T,
    /// Munk-type yaw moment N_v, kg.
    pub N_v: T,
    /// Quadratic yaw moment N_v|v|, kg.
    pub N_vv: T,
    /// Yaw damping N_r, kg m.
    pub N_r: T,
}

impl<T: Real> From<AuvInfanteParams<T>> for InfanteParams<T> {
    fn from(p: AuvInfanteParams<T>) -> Self {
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
impl<T: Real> From<InfanteParams<T>> for AuvInfanteParams<T> {
    fn from(p: InfanteParams<T>) -> Self {
        AuvInfanteParams {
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
pub struct AuvDoPanParams<T: Real> {
    /// m11, m22, m33 (kg), m55, m66 (kg m²), d11, d22, d33, d55, d66,
    /// d_u2, d_v2, d_v3, d_w2, d_w3, W (N), GM_L (m), tau_u_max (N),
    /// tau_q_max, tau_r_max (N m): see `DoPanParams` for each.
    pub values: [T; 20],
}

impl<T: Real> From<AuvDoPanParams<T>> for DoPanParams<T> {
    fn from(p: AuvDoPanParams<T>) -> Self {
        DoPanParams::from_array(p.values)
    }
}
impl<T: Real> From<DoPanParams<T>> for AuvDoPanParams<T> {
    fn from(p: DoPanParams<T>) -> Self {
        AuvDoPanParams {
            values: p.to_array(),
        }
    }
}

/// Surge force F (N) and yaw torque Γ (N m) of the 2-D plant.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvForces2<T: Real> {
    /// Surge force F, N.
    pub f: T,
    /// Yaw torque Γ, N m.
    pub gamma: T,
}
impl<T: Real> From<Forces2<T>> for AuvForces2<T> {
    fn from(c: Forces2<T>) -> Self {
        AuvForces2 {
            f: c.f,
            gamma: c.gamma,
        }
    }
}
impl<T: Real> From<AuvForces2<T>> for Forces2<T> {
    fn from(c: AuvForces2<T>) -> Self {
        Forces2 {
            f: c.f,
            gamma: c.gamma,
        }
    }
}

/// Surge force τ_u (N), pitch and yaw moments τ_q, τ_r (N m) of the 3-D plant.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvForces3<T: Real> {
    /// Surge force τ_u, N.
    pub tau_u: T,
    /// Pitch moment τ_q, N m.
    pub tau_q: T,
    /// Yaw moment τ_r, N m.
    pub tau_r: T,
}
impl<T: Real> From<Forces3<T>> for AuvForces3<T> {
    fn from(c: Forces3<T>) -> Self {
        AuvForces3 {
            tau_u: c.tau_u,
            tau_q: c.tau_q,
            tau_r: c.tau_r,
        }
    }
}
impl<T: Real> From<AuvForces3<T>> for Forces3<T> {
    fn from(c: AuvForces3<T>) -> Self {
        Forces3 {
            tau_u: c.tau_u,
            tau_q: c.tau_q,
            tau_r: c.tau_r,
        }
    }
}

/// `AuvGains2` in f64.
pub type AuvGains2F64 = AuvGains2<f64>;
/// `AuvGains2` in f32.
pub type AuvGains2F32 = AuvGains2<f32>;
/// `AuvPath2` in f64.
pub type AuvPath2F64 = AuvPath2<f64>;
/// `AuvPath2` in f32.
pub type AuvPath2F32 = AuvPath2<f32>;
/// `AuvPath3` in f64.
pub type AuvPath3F64 = AuvPath3<f64>;
/// `AuvPath3` in f32.
pub type AuvPath3F32 = AuvPath3<f32>;
/// `AuvInfanteParams` in f64.
pub type AuvInfanteParamsF64 = AuvInfanteParams<f64>;
/// `AuvInfanteParams` in f32.
pub type AuvInfanteParamsF32 = AuvInfanteParams<f32>;
/// `AuvDoPanParams` in f64.
pub type AuvDoPanParamsF64 = AuvDoPanParams<f64>;
/// `AuvDoPanParams` in f32.
pub type AuvDoPanParamsF32 = AuvDoPanParams<f32>;
/// `AuvForces2` in f64.
pub type AuvForces2F64 = AuvForces2<f64>;
/// `AuvForces2` in f32.
pub type AuvForces2F32 = AuvForces2<f32>;
/// `AuvForces3` in f64.
pub type AuvForces3F64 = AuvForces3<f64>;
/// `AuvForces3` in f32.
pub type AuvForces3F32 = AuvForces3<f32>;
