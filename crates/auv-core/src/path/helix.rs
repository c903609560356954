//! Helix about a vertical axis (SPEC §11, Z21 Case 2):
//!
//! ```text
//! x = c_x + R cos(c ϖ),   y = c_y + R sin(c ϖ),   z = z0 + dz ϖ
//! P′ = (−R c sin(cϖ),  R c cos(cϖ),  dz)         |P′| = √(R²c² + dz²)  (constant)
//! P″ = (−R c² cos(cϖ), −R c² sin(cϖ), 0)
//! P‴ = ( R c³ sin(cϖ), −R c³ cos(cϖ), 0)
//! curvature κ = R c² / (R²c² + dz²)
//! ```
//!
//! ϖ is **not** arc length: ds/dϖ = |P′| (guidance uses ϖ̇ = ṡ/|P′|). c > 0
//! turns from +x towards +y, so the tangent's heading ψ_p grows (in NED, x
//! north and y east, a right turn: clockwise seen from above); z is down, so
//! dz > 0 descends. Z21 Case 2 is
//! R = 80 m, c = 0.2618 rad, z0 = 50 m, dz = 0.5 m: |P′| = 20.95 m,
//! κ = 0.012493 1/m (PARAMETERS.md).

use super::{Path, PathPoint};
use crate::error::{finite, Error};
use crate::math;
use crate::Real;
use nalgebra::Vector3;

/// Helix path; see the module documentation for its parametrization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Helix<T: Real = f64> {
    center: [T; 2],
    radius: T,
    c: T,
    z0: T,
    dz: T,
    speed: T,
}

impl<T: Real> Helix<T> {
    /// Helix about the vertical axis through `center` (m) with `radius`
    /// R > 0 (m), angular rate `c` ≠ 0 (rad per unit ϖ), depth `z0` (m) at
    /// ϖ = 0 and depth rate `dz` (m per unit ϖ; 0 gives a horizontal circle).
    ///
    /// Errors: [`Error::NotFinite`] for a non-finite value,
    /// [`Error::DegeneratePath`] for `radius` ≤ 0 or `c` = 0.
    pub fn new(center: [T; 2], radius: T, c: T, z0: T, dz: T) -> Result<Self, Error> {
        finite("center", center[0])?;
        finite("center", center[1])?;
        finite("radius", radius)?;
        finite("c", c)?;
        finite("z0", z0)?;
        finite("dz", dz)?;
        if !(radius > T::c(0.0)) {
            return Err(Error::DegeneratePath {
                field: "radius",
                reason: "radius must be > 0",
                index: None,
            });
        }
        if c == T::c(0.0) {
            return Err(Error::DegeneratePath {
                field: "c",
                reason: "c must be non-zero (c = 0 is a vertical line)",
                index: None,
            });
        }
        let speed = math::hypot(radius * c, dz);
        if !speed.is_finite() {
            return Err(Error::OutOfRange {
                field: "radius",
                value: radius.to_f64(),
                allowed: "values with a finite |P'| = sqrt(R^2 c^2 + dz^2)",
            });
        }
        Ok(Helix {
            center,
            radius,
            c,
            z0,
            dz,
            speed,
        })
    }

    /// The helix of Z21 Case 2: centre (0, 0), R = 80 m, c = 0.2618,
    /// z0 = 50 m, dz = 0.5 m (SPEC §11).
    pub fn z21_case2() -> Self {
        Helix::new(
            [T::c(0.0), T::c(0.0)],
            T::c(80.0),
            T::c(0.2618),
            T::c(50.0),
            T::c(0.5),
        )
        .expect("the Z21 helix is valid")
    }

    /// Radius R, m.
    pub fn radius(&self) -> T {
        self.radius
    }

    /// Angular rate c, rad per unit ϖ.
    pub fn c(&self) -> T {
        self.c
    }

    /// Depth rate dz, m per unit ϖ.
    pub fn dz(&self) -> T {
        self.dz
    }

    /// Curvature κ = R c² / (R²c² + dz²), 1/m.
    pub fn curvature(&self) -> T {
        self.radius * self.c * self.c / (self.speed * self.speed)
    }
}

impl<T: Real> Path<3, T> for Helix<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<3, T> {
        let (s, co) = math::sin_cos(self.c * mu);
        let (r, c) = (self.radius, self.c);
        let (rc, rc2) = (r * c, r * c * c);
        let rc3 = rc2 * c;
        PathPoint {
            p: Vector3::new(
                self.center[0] + r * co,
                self.center[1] + r * s,
                self.z0 + self.dz * mu,
            ),
            d1: Vector3::new(-rc * s, rc * co, self.dz),
            d2: Vector3::new(-rc2 * co, -rc2 * s, T::c(0.0)),
            d3: Vector3::new(rc3 * s, -rc3 * co, T::c(0.0)),
        }
    }
    #[inline]
    fn speed(&self, _mu: T) -> T {
        self.speed
    }
}
