//! Smooth interpolating spline through waypoints, in the plane (D = 2) or in
//! space (D = 3), with analytic derivatives.
//!
//! # Parameter
//!
//! The path parameter μ is the **cumulative chord length** of the waypoint
//! polygon:
//!
//! ```text
//! t_0 = 0,   t_i = t_{i−1} + |p_i − p_{i−1}|        (i = 1 … n)
//! P(t_i) = p_i
//! ```
//!
//! so μ at waypoint i equals the length of the polygon up to that waypoint
//! ([`Spline::knots`]), and μ runs over [0, t_n] with t_n =
//! [`Spline::length_parameter`]. The chord length is close to, but not
//! exactly, the arc length of the curve: |P′(μ)| ≈ 1, not = 1, because the
//! curve between two waypoints is not their chord (for evenly spaced
//! waypoints |P′| stays within about 0.9 … 1.1). Guidance must therefore use
//! μ̇ = ṡ / |P′(μ)| as for any other path. Chord length is used rather than
//! uniform knots because it keeps |P′| near 1 when the spacing varies.
//!
//! # Interpolant
//!
//! Piecewise quintic, C⁴ at every interior knot: P, P′, P″, P‴ and P⁗ are
//! continuous, hence so are the curvature and its arc-length derivative (and
//! the derivative of the latter). The unknowns are the first and second
//! derivatives at every knot, d_i = P′(t_i) and a_i = P″(t_i). On segment i,
//! with h = t_{i+1} − t_i and the local variable s = μ − t_i ∈ [0, h], the
//! quintic Hermite interpolant of (p_i, d_i, a_i) and (p_{i+1}, d_{i+1},
//! a_{i+1}) is
//!
//! ```text
//! P(s) = c0 + c1 s + c2 s² + c3 s³ + c4 s⁴ + c5 s⁵
//! c0 = p_i,  c1 = d_i,  c2 = a_i / 2
//! A  = p_{i+1} − p_i − d_i h − a_i h²/2
//! B  = d_{i+1} − d_i − a_i h
//! C  = a_{i+1} − a_i
//! c3 = (10 A − 4 B h + C h²/2) / h³
//! c4 = (−15 A + 7 B h − C h²) / h⁴
//! c5 = (6 A − 3 B h + C h²/2) / h⁵
//! ```
//!
//! (the three last lines solve P(h) = p_{i+1}, P′(h) = d_{i+1},
//! P″(h) = a_{i+1}). P, P′, P″ are continuous at the knots by construction.
//! Writing u = (p_{i+1} − p_i)/h (a unit vector with chord-length knots), the
//! third and fourth derivatives at the two ends of the segment are
//!
//! ```text
//! h² P‴(0⁺) =  60 u − 36 d_i − 24 d_{i+1} −  9 a_i h +  3 a_{i+1} h
//! h² P‴(h⁻) =  60 u − 24 d_i − 36 d_{i+1} −  3 a_i h +  9 a_{i+1} h
//! h³ P⁗(0⁺) = −360 u + 192 d_i + 168 d_{i+1} + 36 a_i h − 24 a_{i+1} h
//! h³ P⁗(h⁻) =  360 u − 168 d_i − 192 d_{i+1} − 24 a_i h + 36 a_{i+1} h
//! ```
//!
//! Requiring P‴ and P⁗ to be continuous at each of the n − 1 interior knots
//! gives 2(n − 1) linear equations for the 2(n + 1) unknowns (d_i, a_i). The
//! four end conditions close the system:
//!
//! ```text
//! P″(t_0) = P‴(t_0) = 0,     P″(t_n) = P‴(t_n) = 0
//! ```
//!
//! The matrix is block tridiagonal (2×2 blocks in (d_i, a_i)) and the same for
//! every coordinate, so it is factored once and solved for the D coordinates
//! together. It is solved as a band matrix (3 sub- and 3 super-diagonals) by
//! Gaussian elimination with partial pivoting, which is safe whatever the
//! spacing (a block Thomas sweep does not pivot across blocks). Lengths are
//! taken in units of the waypoints' overall size and the unknowns made
//! dimensionless (a_i ℓ_i, ℓ_i the shorter neighbouring segment), and every
//! equation is scaled to unit largest coefficient, so the result does not
//! depend on the unit of length and the pivot test means the same for every
//! input. For evenly spaced waypoints the scaled matrix has a condition
//! number of a few tens, independent of n.
//!
//! # Beyond the ends
//!
//! For μ < t_0 and μ > t_n the path continues along the straight tangent
//! lines at the end waypoints:
//!
//! ```text
//! P(μ) = p_0 + d_0 (μ − t_0)     (μ < t_0)
//! P(μ) = p_n + d_n (μ − t_n)     (μ > t_n)
//! ```
//!
//! Because P″ = P‴ = 0 at both ends, the whole curve is C³ on ℝ: the
//! curvature and its arc-length derivative are continuous (both are 0 at the
//! end waypoints). [`Path::point`] is defined for every finite μ; it finds the
//! segment by binary search over the knots (O(log n)) and never allocates.
//!
//! # Validation, regularity and waypoint placement
//!
//! The constructor rejects fewer than two waypoints, non-finite coordinates
//! and consecutive waypoints that coincide (closer than 10⁻⁹ times the
//! diagonal of the waypoints' bounding box). After solving it checks
//!
//! * C³: P‴ continuous at every interior knot and 0 at the ends, to 10⁻⁶
//!   relative. This holds to rounding unless one segment is some 10⁴–10⁵ times
//!   shorter than its neighbours, where the solve loses P‴ to cancellation
//!   (P⁗ degrades first: its continuity is ~10⁻⁷ relative at a spacing ratio
//!   of 10³ and ~10⁻⁴ at 10⁴); such inputs are rejected;
//! * regularity: |P′| at 17 points of every segment (16 intervals), with the
//!   intervals bisected until a bound on |P″| proves |P′| ≥ 0.025 between the
//!   samples. A sample below 0.05, or an interval that cannot be proven,
//!   rejects the spline as not regular (waypoints too close or too sharp a
//!   turn). The refinement catches a P′ that passes through zero between two
//!   samples, e.g. a path that doubles back on itself.
//!
//! A high-degree interpolant overshoots between widely uneven waypoint
//! spacing: a long straight leg followed by a tight turn makes the curve
//! bulge out on the leg and swing wide in the turn. Long straight legs (e.g.
//! of a lawn-mower survey) want intermediate waypoints, spaced comparably to
//! the waypoints of the turns (a spacing ratio of a few, not of tens), and a
//! turn wants waypoints on it. For example, with 100 m legs every 20 m,
//! waypoints every 25 m on the legs and three on each half-circle turn of
//! radius 10 m, the largest curvature is 0.113 1/m (0.1 on the circle) and the
//! curve leaves the legs by at most 0.3 m; with no waypoint on the turns
//! (straight from one leg's end to the next leg's start) it leaves them by
//! 3.8 m. A U-turn much narrower than the legs are long is not rejected but
//! swings far out (0.1 m wide after 10 m legs: 2.6 m to either side).

use super::{Path, PathPoint};
use crate::error::Error;
use crate::{cast, cast_array, Real};
use alloc::vec::Vec;
use nalgebra::SVector;

/// Field name reported in construction errors.
const FIELD: &str = "points";
/// Two consecutive waypoints closer than this fraction of the bounding-box
/// diagonal are taken as repeated.
const REPEAT_TOL: f64 = 1e-9;
/// Smallest accepted |P′| on the sampling grid.
const MIN_SPEED: f64 = 0.05;
/// Sampling intervals per segment for the regularity check.
const SAMPLES_PER_SEGMENT: usize = 16;
/// Largest number of bisections of a sampling interval in the regularity
/// check (an interval that still cannot be proven regular is rejected).
const MAX_REFINE: u32 = 12;
/// Smallest accepted pivot of the (row-scaled) elimination.
const MIN_PIVOT: f64 = 1e-13;
/// Largest accepted jump of P‴ at a knot (relative to |P‴| there plus
/// 1/scale²) after the solve.
const C3_TOL: f64 = 1e-6;
/// Reason reported when the system cannot be solved accurately.
const UNEVEN: &str = "waypoint spacing too uneven for an accurate spline (a segment far shorter than its neighbours); space the waypoints more evenly";

/// Interpolating C⁴ quintic spline through waypoints.
///
/// * μ is the cumulative chord length of the waypoint polygon: μ at waypoint
///   i is [`knots`](Spline::knots)`()[i]`, and μ ∈ [0, t_n] with t_n =
///   [`length_parameter`](Spline::length_parameter)`()`. |P′| ≈ 1, not
///   exactly 1: guidance uses μ̇ = ṡ / |P′|.
/// * P, P′, P″, P‴, P⁗ are continuous at every interior waypoint;
///   P″ = P‴ = 0 at the end waypoints, beyond which the path continues along
///   the straight tangent lines, so the curve is C³ on ℝ (curvature and its
///   arc-length derivative continuous everywhere).
/// * Construction solves one banded linear system and verifies C³ and
///   regularity (|P′| ≥ 0.05 on a refined grid); evaluation is O(log n) and
///   allocation-free.
/// * Long straight legs (e.g. of a lawn-mower survey) want intermediate
///   waypoints spaced like those of the turns, and turns want waypoints on
///   them: a high-degree interpolant overshoots between widely uneven
///   spacing.
///
/// The equations are set out at the top of the source file
/// (`path/spline.rs`).
#[derive(Clone, Debug, PartialEq)]
pub struct Spline<const D: usize, T: Real = f64> {
    /// t_0 = 0, …, t_n: μ at each waypoint (n + 1 entries, n ≥ 1).
    knots: Vec<T>,
    /// n segments; segment i covers [t_i, t_{i+1}].
    segments: Vec<Segment<D, T>>,
    /// p_n and d_n = P′(t_n), for the straight extension beyond t_n (the one
    /// before t_0 uses c0 and c1 of the first segment).
    end: [SVector<T, D>; 2],
}

/// Planar waypoint spline.
pub type Spline2<T = f64> = Spline<2, T>;
/// Spatial waypoint spline.
pub type Spline3<T = f64> = Spline<3, T>;

/// One quintic piece: P(t_i + s) = Σ_k c[k] s^k.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Segment<const D: usize, T: Real = f64> {
    c: [SVector<T, D>; 6],
}

impl<const D: usize, T: Real> Segment<D, T> {
    /// The piece in precision `U`.
    fn cast<U: Real>(&self) -> Segment<D, U> {
        Segment {
            c: self.c.map(|v| v.map(cast)),
        }
    }

    /// P′ at local s.
    #[inline]
    fn d1(&self, s: T) -> SVector<T, D> {
        let c = &self.c;
        let k = T::c;
        c[1] + (c[2] * k(2.0) + (c[3] * k(3.0) + (c[4] * k(4.0) + c[5] * (k(5.0) * s)) * s) * s) * s
    }

    /// P, P′, P″, P‴, P⁗ at local s (Horner).
    #[inline]
    fn eval(&self, s: T) -> [SVector<T, D>; 5] {
        let c = &self.c;
        let k = T::c;
        let p = c[0] + (c[1] + (c[2] + (c[3] + (c[4] + c[5] * s) * s) * s) * s) * s;
        let d2 = c[2] * k(2.0) + (c[3] * k(6.0) + (c[4] * k(12.0) + c[5] * (k(20.0) * s)) * s) * s;
        let d3 = c[3] * k(6.0) + (c[4] * k(24.0) + c[5] * (k(60.0) * s)) * s;
        let d4 = c[4] * k(24.0) + c[5] * (k(120.0) * s);
        [p, self.d1(s), d2, d3, d4]
    }
}

/// Construction (in `f64` for both precisions: the solve and the regularity
/// proof need the headroom; an `f32` spline stores the rounded coefficients).
impl<const D: usize> Segment<D, f64> {
    /// The quintic Hermite piece with P(0) = p0, P′(0) = d0, P″(0) = a0 and
    /// P(h) = p1, P′(h) = d1, P″(h) = a1.
    fn hermite(
        h: f64,
        (p0, d0, a0): (SVector<f64, D>, SVector<f64, D>, SVector<f64, D>),
        (p1, d1, a1): (SVector<f64, D>, SVector<f64, D>, SVector<f64, D>),
    ) -> Self {
        let h2 = h * h;
        let a = p1 - p0 - d0 * h - a0 * (0.5 * h2);
        let b = d1 - d0 - a0 * h;
        let c = a1 - a0;
        let h3 = h2 * h;
        let c3 = (a * 10.0 - b * (4.0 * h) + c * (0.5 * h2)) / h3;
        let c4 = (a * -15.0 + b * (7.0 * h) - c * h2) / (h3 * h);
        let c5 = (a * 6.0 - b * (3.0 * h) + c * (0.5 * h2)) / (h3 * h2);
        Segment {
            c: [p0, d0, a0 * 0.5, c3, c4, c5],
        }
    }

    /// An upper bound of |P″| on [0, h]: Σ_k k(k−1) |c_k| h^(k−2).
    fn d2_bound(&self, h: f64) -> f64 {
        let n = |k: usize| self.c[k].norm();
        2.0 * n(2) + h * (6.0 * n(3) + h * (12.0 * n(4) + h * (20.0 * n(5))))
    }

    /// Regularity on [0, h]: |P′| ≥ [`MIN_SPEED`] at every sample of the grid
    /// (refined where needed) and |P′| ≥ `MIN_SPEED / 2` everywhere, proven
    /// with the bound M₂ ≥ |P″|: between two samples a < b,
    /// |P′(s)| ≥ max(|P′(a)| − (s − a) M₂, |P′(b)| − (b − s) M₂)
    /// ≥ (|P′(a)| + |P′(b)| − (b − a) M₂) / 2.
    /// A plain grid would miss a zero of P′ between two samples (e.g. a path
    /// that doubles back on itself).
    fn is_regular(&self, h: f64) -> bool {
        let m2 = self.d2_bound(h);
        let mut a = 0.0;
        let mut va = self.d1(a).norm();
        for k in 1..=SAMPLES_PER_SEGMENT {
            let b = h * (k as f64 / SAMPLES_PER_SEGMENT as f64);
            let vb = self.d1(b).norm();
            if !self.regular_on(a, b, va, vb, m2, MAX_REFINE) {
                return false;
            }
            (a, va) = (b, vb);
        }
        true
    }

    /// [`Self::is_regular`] on [a, b] with |P′(a)| = va, |P′(b)| = vb,
    /// bisecting at most `depth` more times.
    fn regular_on(&self, a: f64, b: f64, va: f64, vb: f64, m2: f64, depth: u32) -> bool {
        if !(va >= MIN_SPEED && vb >= MIN_SPEED) {
            return false;
        }
        if 0.5 * (va + vb - (b - a) * m2) >= 0.5 * MIN_SPEED {
            return true;
        }
        if depth == 0 {
            return false;
        }
        let mid = 0.5 * (a + b);
        let vm = self.d1(mid).norm();
        self.regular_on(a, mid, va, vm, m2, depth - 1)
            && self.regular_on(mid, b, vm, vb, m2, depth - 1)
    }
}

impl<const D: usize, T: Real> Spline<D, T> {
    /// The spline through `points` (at least two, finite, no two consecutive
    /// ones equal).
    ///
    /// Errors (all with `field = "points"`): [`Error::BadLength`] for fewer
    /// than two waypoints, [`Error::NotFinite`] for a NaN or infinite
    /// coordinate, [`Error::OutOfRange`] when coordinate differences
    /// overflow, and [`Error::DegeneratePath`] for
    /// * a repeated waypoint (`index` = the second of the pair),
    /// * spacing too uneven to solve accurately (`index` = the knot where
    ///   P‴ is not continuous, or `None` for a singular system),
    /// * a spline that is not regular (`index` = the segment where |P′| may
    ///   fall below 0.05: waypoints too close or too sharp a turn).
    ///
    /// The spline is built in `f64` whatever `T` (the points widen exactly)
    /// and its coefficients are rounded to `T`: an `f64` spline is bit for bit
    /// the one built from `f64` points.
    pub fn new(points: &[[T; D]]) -> Result<Self, Error> {
        let points: Vec<[f64; D]> = points.iter().map(|p| cast_array(*p)).collect();
        Ok(Spline::<D, f64>::build(&points)?.cast())
    }

    /// The spline in precision `U`.
    pub fn cast<U: Real>(&self) -> Spline<D, U> {
        Spline {
            knots: self.knots.iter().map(|&t| cast(t)).collect(),
            segments: self.segments.iter().map(Segment::cast).collect(),
            end: self.end.map(|v| v.map(cast)),
        }
    }
}

impl<const D: usize> Spline<D, f64> {
    fn build(points: &[[f64; D]]) -> Result<Self, Error> {
        let m = points.len();
        if m < 2 {
            return Err(Error::BadLength {
                field: FIELD,
                len: m,
                allowed: "at least 2 waypoints",
            });
        }
        if points.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::NotFinite { field: FIELD });
        }
        let pts: Vec<SVector<f64, D>> = points.iter().map(|p| SVector::from(*p)).collect();
        let n = m - 1; // number of segments

        // Overall scale: diagonal of the bounding box.
        let (mut lo, mut hi) = (pts[0], pts[0]);
        for p in &pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let scale = (hi - lo).norm();
        if !scale.is_finite() {
            return Err(Error::OutOfRange {
                field: FIELD,
                value: scale.to_f64(),
                allowed: "waypoint coordinate differences that do not overflow",
            });
        }

        // Chord lengths, unit chord directions and knots.
        let mut h = Vec::with_capacity(n);
        let mut u = Vec::with_capacity(n);
        let mut knots = Vec::with_capacity(m);
        knots.push(0.0);
        let mut t = 0.0;
        for (i, w) in pts.windows(2).enumerate() {
            let delta = w[1] - w[0];
            let len = delta.norm();
            if len <= REPEAT_TOL * scale {
                return Err(Error::DegeneratePath {
                    field: FIELD,
                    reason: "repeated waypoint",
                    index: Some(i + 1),
                });
            }
            h.push(len);
            u.push(delta / len);
            t += len;
            knots.push(t);
        }
        if !t.is_finite() {
            return Err(Error::OutOfRange {
                field: FIELD,
                value: t.to_f64(),
                allowed: "a total chord length that does not overflow",
            });
        }

        let singular = Error::DegeneratePath {
            field: FIELD,
            reason: UNEVEN,
            index: None,
        };
        // Solve for (d_i, a_i ℓ_i) with lengths in units of `scale`.
        let hn: Vec<f64> = h.iter().map(|&hi| hi / scale).collect();
        let mut x = solve_band(assemble(&hn, &u)).ok_or(singular)?;
        // The end conditions a_0 = a_n = 0 hold to rounding; make them exact.
        x[1] = SVector::zeros();
        x[2 * n + 1] = SVector::zeros();

        let mut segments = Vec::with_capacity(n);
        for i in 0..n {
            let node = |k: usize| (pts[k], x[2 * k], x[2 * k + 1] / local_length(&h, k));
            segments.push(Segment::hermite(h[i], node(i), node(i + 1)));
        }
        let end = [pts[n], x[2 * n]];
        if segments
            .iter()
            .flat_map(|s| s.c.iter())
            .chain(end.iter())
            .any(|c| c.iter().any(|v| !v.is_finite()))
        {
            return Err(singular);
        }

        // C³ on ℝ, verified: P‴ continuous at the interior knots and 0 at the
        // ends. It holds to rounding unless the spacing is extremely uneven
        // (a segment ~10⁵ times shorter than its neighbours), where the
        // elimination loses P‴ (and first P⁗) to cancellation.
        let p3_floor = 1.0 / (scale * scale);
        for k in 0..=n {
            let zero = SVector::zeros();
            let left = k.checked_sub(1).map_or(zero, |j| segments[j].eval(h[j])[3]);
            let right = segments.get(k).map_or(zero, |s| s.eval(0.0)[3]);
            let jump = (left - right).norm();
            if jump.is_nan() || jump > C3_TOL * (left.norm() + right.norm() + p3_floor) {
                return Err(Error::DegeneratePath {
                    field: FIELD,
                    reason: UNEVEN,
                    index: Some(k),
                });
            }
        }

        // Regularity: |P′| on an adaptively refined grid of every segment.
        for (i, seg) in segments.iter().enumerate() {
            if !seg.is_regular(h[i]) {
                return Err(Error::DegeneratePath {
                    field: FIELD,
                    reason: "spline is not regular (|P'| ~ 0): waypoints too close or too sharp a turn; add intermediate points",
                    index: Some(i),
                });
            }
        }

        Ok(Spline {
            knots,
            segments,
            end,
        })
    }
}

impl<const D: usize, T: Real> Spline<D, T> {
    /// μ at each waypoint: t_0 = 0 and t_i = t_{i−1} + |p_i − p_{i−1}|.
    pub fn knots(&self) -> &[T] {
        &self.knots
    }

    /// t_n, the cumulative chord length of the waypoint polygon (μ at the
    /// last waypoint). Approximately, not exactly, the curve's arc length.
    pub fn length_parameter(&self) -> T {
        self.knots[self.knots.len() - 1]
    }

    /// Index of the segment that holds μ ∈ [t_0, t_n] (at an interior knot's
    /// exact value the one starting there, at t_n the last one).
    #[inline]
    fn segment_index(&self, mu: T) -> usize {
        let n = self.segments.len();
        self.knots
            .partition_point(|&t| t <= mu)
            .saturating_sub(1)
            .min(n - 1)
    }

    /// P … P⁗ of segment `i`'s polynomial at μ (any μ, also outside the
    /// segment; used to check continuity across knots).
    #[cfg(test)]
    fn eval_segment(&self, i: usize, mu: T) -> [SVector<T, D>; 5] {
        self.segments[i].eval(mu - self.knots[i])
    }
}

impl<const D: usize, T: Real> Path<D, T> for Spline<D, T> {
    fn point(&self, mu: T) -> PathPoint<D, T> {
        let n = self.segments.len();
        let t_n = self.knots[n];
        let line = |p: SVector<T, D>, d: SVector<T, D>, s: T| PathPoint {
            p: p + d * s,
            d1: d,
            d2: SVector::zeros(),
            d3: SVector::zeros(),
        };
        if mu > t_n {
            return line(self.end[0], self.end[1], mu - t_n);
        }
        // NaN also lands here (and yields NaN).
        if mu.is_nan() || mu < self.knots[0] {
            let first = &self.segments[0];
            return line(first.c[0], first.c[1], mu - self.knots[0]);
        }
        let i = self.segment_index(mu);
        let [p, d1, d2, d3, _] = self.segments[i].eval(mu - self.knots[i]);
        PathPoint { p, d1, d2, d3 }
    }
}

// ---------------------------------------------------------------------------
// Linear system
// ---------------------------------------------------------------------------

/// Sub-diagonals of the system matrix.
const KL: usize = 3;
/// Super-diagonals of the system matrix (before pivoting fill-in).
const KU: usize = 3;
/// Stored band width: offsets −KL ..= KU + KL (row swaps of partial pivoting
/// widen the upper band by KL).
const BW: usize = 2 * KL + KU + 1;

/// Band matrix with its right-hand sides, one row per equation.
struct Band<const D: usize> {
    /// rows[r][c + KL − r] = entry (r, c).
    rows: Vec<[f64; BW]>,
    rhs: Vec<SVector<f64, D>>,
}

impl<const D: usize> Band<D> {
    #[inline]
    fn slot(r: usize, c: usize) -> Option<usize> {
        (c + KL >= r && c <= r + KL + KU).then(|| c + KL - r)
    }

    #[inline]
    fn get(&self, r: usize, c: usize) -> f64 {
        Self::slot(r, c).map_or(0.0, |k| self.rows[r][k])
    }

    #[inline]
    fn set(&mut self, r: usize, c: usize, v: f64) {
        if let Some(k) = Self::slot(r, c) {
            self.rows[r][k] = v;
        }
    }

    /// Add `coef` (coefficients of d_k, a_k, d_{k+1}, a_{k+1}) times `sign`
    /// to row r, starting at knot k's columns.
    fn add4(&mut self, r: usize, k: usize, coef: [f64; 4], sign: f64) {
        for (j, v) in coef.iter().enumerate() {
            let c = 2 * k + j;
            let old = self.get(r, c);
            self.set(r, c, old + sign * v);
        }
    }
}

/// P‴(0⁺), P‴(h⁻), P⁗(0⁺) and P⁗(h⁻) of a segment of length h as affine
/// forms: the coefficients of (d_i, a_i, d_{i+1}, a_{i+1}) and the factor of
/// the unit chord u (the module-level formulas divided by h² resp. h³).
fn d3_left(h: f64) -> ([f64; 4], f64) {
    let h2 = h * h;
    ([-36.0 / h2, -9.0 / h, -24.0 / h2, 3.0 / h], 60.0 / h2)
}
fn d3_right(h: f64) -> ([f64; 4], f64) {
    let h2 = h * h;
    ([-24.0 / h2, -3.0 / h, -36.0 / h2, 9.0 / h], 60.0 / h2)
}
fn d4_left(h: f64) -> ([f64; 4], f64) {
    let (h2, h3) = (h * h, h * h * h);
    ([192.0 / h3, 36.0 / h2, 168.0 / h3, -24.0 / h2], -360.0 / h3)
}
fn d4_right(h: f64) -> ([f64; 4], f64) {
    let (h2, h3) = (h * h, h * h * h);
    (
        [-168.0 / h3, -24.0 / h2, -192.0 / h3, 36.0 / h2],
        360.0 / h3,
    )
}

/// ℓ_k: the shorter of the segments next to knot k, the natural length
/// scale of P″(t_k).
fn local_length(h: &[f64], k: usize) -> f64 {
    match (k.checked_sub(1).and_then(|j| h.get(j)), h.get(k)) {
        (Some(&l), Some(&r)) => l.min(r),
        (Some(&l), None) => l,
        (None, Some(&r)) => r,
        (None, None) => 1.0,
    }
}

/// The system for x = (d_0, b_0, d_1, b_1, …, d_n, b_n) with the
/// dimensionless b_k = a_k ℓ_k, rows scaled to unit maximum coefficient (so
/// that the pivot test of [`solve_band`] is independent of the units and of
/// the waypoint spacing). `h`: segment lengths, `u`: unit chord vectors.
///
/// ```text
/// row 0        a_0 = 0
/// row 1        P‴(t_0⁺) = 0                     (segment 0)
/// row 2k       P‴(t_k⁻) − P‴(t_k⁺) = 0          (k = 1 … n−1)
/// row 2k+1     P⁗(t_k⁻) − P⁗(t_k⁺) = 0
/// row 2n       P‴(t_n⁻) = 0                     (segment n−1)
/// row 2n+1     a_n = 0
/// ```
fn assemble<const D: usize>(h: &[f64], u: &[SVector<f64, D>]) -> Band<D> {
    let n = h.len();
    let size = 2 * (n + 1);
    let mut band = Band {
        rows: alloc::vec![[0.0; BW]; size],
        rhs: alloc::vec![SVector::zeros(); size],
    };
    band.set(0, 1, 1.0);
    let (coef, k) = d3_left(h[0]);
    band.add4(1, 0, coef, 1.0);
    band.rhs[1] = u[0] * -k;
    for j in 1..n {
        let (r3, kr3) = d3_right(h[j - 1]);
        let (l3, kl3) = d3_left(h[j]);
        band.add4(2 * j, j - 1, r3, 1.0);
        band.add4(2 * j, j, l3, -1.0);
        band.rhs[2 * j] = u[j] * kl3 - u[j - 1] * kr3;
        let (r4, kr4) = d4_right(h[j - 1]);
        let (l4, kl4) = d4_left(h[j]);
        band.add4(2 * j + 1, j - 1, r4, 1.0);
        band.add4(2 * j + 1, j, l4, -1.0);
        band.rhs[2 * j + 1] = u[j] * kl4 - u[j - 1] * kr4;
    }
    let (coef, k) = d3_right(h[n - 1]);
    band.add4(2 * n, n - 1, coef, 1.0);
    band.rhs[2 * n] = u[n - 1] * -k;
    band.set(2 * n + 1, 2 * n + 1, 1.0);

    // Unknown a_k = b_k / ℓ_k: divide its column by ℓ_k.
    for k in 0..=n {
        let l = local_length(h, k);
        let c = 2 * k + 1;
        for r in c.saturating_sub(KU)..=(c + KL).min(size - 1) {
            let v = band.get(r, c);
            band.set(r, c, v / l);
        }
    }

    // Equilibrate: every row to unit largest coefficient.
    for (row, b) in band.rows.iter_mut().zip(band.rhs.iter_mut()) {
        let m = row.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if m > 0.0 {
            row.iter_mut().for_each(|v| *v /= m);
            *b /= m;
        }
    }
    band
}

/// Gaussian elimination with partial pivoting on the band, then back
/// substitution. `None` if a pivot is (numerically) zero or not finite.
fn solve_band<const D: usize>(mut m: Band<D>) -> Option<Vec<SVector<f64, D>>> {
    let size = m.rhs.len();
    for j in 0..size {
        let last = (j + KL).min(size - 1);
        let cmax = (j + KL + KU).min(size - 1);
        let (mut p, mut best) = (j, m.get(j, j).abs());
        for r in j + 1..=last {
            let v = m.get(r, j).abs();
            if v > best {
                (p, best) = (r, v);
            }
        }
        if !best.is_finite() || best < MIN_PIVOT {
            return None;
        }
        if p != j {
            for c in j..=cmax {
                let (a, b) = (m.get(j, c), m.get(p, c));
                m.set(j, c, b);
                m.set(p, c, a);
            }
            m.rhs.swap(j, p);
        }
        let pivot = m.get(j, j);
        for r in j + 1..=last {
            let f = m.get(r, j) / pivot;
            if f != 0.0 {
                for c in j + 1..=cmax {
                    let v = m.get(r, c) - f * m.get(j, c);
                    m.set(r, c, v);
                }
                let bj = m.rhs[j];
                m.rhs[r] -= bj * f;
                m.set(r, j, 0.0);
            }
        }
    }
    for j in (0..size).rev() {
        let cmax = (j + KL + KU).min(size - 1);
        let mut acc = m.rhs[j];
        for c in j + 1..=cmax {
            acc -= m.rhs[c] * m.get(j, c);
        }
        m.rhs[j] = acc / m.get(j, j);
    }
    Some(m.rhs)
}

#[cfg(test)]
mod tests {
    use super::super::Frame2;
    use super::*;
    use crate::math;
    use alloc::format;
    use alloc::vec;
    use nalgebra::DMatrix;

    extern crate std;
    use std::println;

    const EPS: f64 = f64::EPSILON;

    // ----- waypoint sets ---------------------------------------------------

    /// Lawn-mower survey: `legs` legs of 100 m along x, waypoints every 25 m,
    /// 20 m between legs, turns on half circles of radius 10 m through the
    /// waypoints at the given angles (measured from the turn's centre, from
    /// −90° at the leg end to +90° at the next leg's start).
    fn lawnmower(legs: usize, turn_deg: &[f64]) -> Vec<[f64; 2]> {
        let mut pts = Vec::new();
        for leg in 0..legs {
            let y = 20.0 * leg as f64;
            let forward = leg % 2 == 0;
            for k in 0..=4 {
                let x = 25.0 * k as f64;
                pts.push([if forward { x } else { 100.0 - x }, y]);
            }
            if leg + 1 < legs {
                let (cx, side) = if forward { (100.0, 1.0) } else { (0.0, -1.0) };
                for &deg in turn_deg {
                    let (s, c) = math::sin_cos(deg.to_radians());
                    pts.push([cx + side * 10.0 * c, y + 10.0 + 10.0 * s]);
                }
            }
        }
        pts
    }

    /// A turn-rich planar set with uneven (ratio ≤ 3) spacing.
    fn irregular2() -> Vec<[f64; 2]> {
        vec![
            [0.0, 0.0],
            [12.0, 3.0],
            [20.0, 15.0],
            [18.0, 30.0],
            [30.0, 42.0],
            [48.0, 40.0],
            [60.0, 28.0],
            [75.0, 30.0],
            [80.0, 45.0],
        ]
    }

    /// Helix-like spatial set: radius 20 m, 10 m climb per turn, 8 points
    /// per turn, two turns, the last point slightly off the helix.
    fn helix() -> Vec<[f64; 3]> {
        let mut pts: Vec<[f64; 3]> = (0..=16)
            .map(|k| {
                let th = k as f64 * core::f64::consts::FRAC_PI_4;
                let (s, c) = math::sin_cos(th);
                [
                    20.0 * c,
                    20.0 * s,
                    10.0 * th / (2.0 * core::f64::consts::PI),
                ]
            })
            .collect();
        pts[16][2] += 1.5;
        pts
    }

    // ----- helpers ---------------------------------------------------------

    fn sv<const D: usize>(p: &[f64; D]) -> SVector<f64, D> {
        SVector::from(*p)
    }

    fn bbox_scale<const D: usize>(pts: &[[f64; D]]) -> f64 {
        let mut lo = sv(&pts[0]);
        let mut hi = lo;
        for p in pts {
            lo = lo.inf(&sv(p));
            hi = hi.sup(&sv(p));
        }
        (hi - lo).norm()
    }

    /// Rigorous bounds M_j ≥ sup |P^(j)| over all segments (j = 0 … 5), from
    /// the coefficients: |P^(j)(s)| ≤ Σ_k |c_k| k!/(k−j)! h^(k−j) on [0, h].
    /// (The straight extensions are bounded by the same numbers for j ≥ 1.)
    fn bounds<const D: usize>(sp: &Spline<D>) -> [f64; 6] {
        let mut m = [0.0_f64; 6];
        for (i, seg) in sp.segments.iter().enumerate() {
            let h = sp.knots[i + 1] - sp.knots[i];
            for (j, mj) in m.iter_mut().enumerate() {
                let mut sum = 0.0;
                for k in j..6 {
                    let fall: f64 = ((k - j + 1)..=k).map(|v| v as f64).product();
                    sum += seg.c[k].norm() * fall * math::powi(h, (k - j) as i32);
                }
                *mj = mj.max(sum);
            }
        }
        m
    }

    /// μ values to probe: inside every segment, at and around every knot,
    /// and beyond both ends.
    fn probes<const D: usize>(sp: &Spline<D>) -> Vec<f64> {
        let t = sp.knots();
        let tn = sp.length_parameter();
        let mut mu = vec![-0.3 * tn, -7.0, -1e-3, -1e-6, 1e-6, 1e-3];
        for w in t.windows(2) {
            for k in 0..7 {
                mu.push(w[0] + (w[1] - w[0]) * (0.05 + 0.15 * k as f64));
            }
        }
        for &tk in t {
            mu.extend_from_slice(&[tk - 1e-3, tk - 1e-6, tk, tk + 1e-6, tk + 1e-3]);
        }
        mu.extend_from_slice(&[tn + 7.0, tn * 1.3]);
        mu
    }

    fn derivs<const D: usize>(pt: &PathPoint<D>) -> [SVector<f64, D>; 4] {
        [pt.p, pt.d1, pt.d2, pt.d3]
    }

    // ----- checks shared by the 2-D and 3-D tests -------------------------

    fn check_interpolation<const D: usize>(pts: &[[f64; D]]) {
        let sp = Spline::new(pts).unwrap();
        let scale = bbox_scale(pts);
        assert_eq!(sp.knots().len(), pts.len());
        let mut t = 0.0;
        for (i, p) in pts.iter().enumerate() {
            if i > 0 {
                t += (sv(p) - sv(&pts[i - 1])).norm();
            }
            assert!((sp.knots()[i] - t).abs() <= 1e-12 * t.max(1.0));
            let err = (sp.point(sp.knots()[i]).p - sv(p)).norm();
            assert!(
                err <= 1e-9 * scale,
                "waypoint {i}: |P(t_i) - p_i| = {err:e}"
            );
            // The polynomial on the left of the knot reaches it too.
            if i > 0 {
                let err = (sp.eval_segment(i - 1, sp.knots()[i])[0] - sv(p)).norm();
                assert!(err <= 1e-9 * scale, "waypoint {i} from the left: {err:e}");
            }
        }
        assert_eq!(sp.length_parameter(), sp.knots()[pts.len() - 1]);
    }

    fn check_knot_continuity<const D: usize>(pts: &[[f64; D]]) {
        let sp = Spline::new(pts).unwrap();
        let m = bounds(&sp);
        let t = sp.knots();
        for (k, &tk) in t.iter().enumerate().take(t.len() - 1).skip(1) {
            let left = sp.eval_segment(k - 1, tk);
            let right = sp.eval_segment(k, tk);
            for j in 0..5 {
                let jump = (left[j] - right[j]).norm();
                assert!(
                    jump <= 1e-8 * m[j],
                    "derivative {j} jumps by {jump:e} at knot {k} (scale {:e})",
                    m[j]
                );
            }
        }
    }

    /// P′, P″, P‴ of `point()` against central differences of the next lower
    /// derivative, f′(μ) ≈ (f(μ+δ) − f(μ−δ)) / (2δ).
    ///
    /// Error bound: truncation δ²/6 · sup|f‴| where f is C² (f = P and P′
    /// everywhere, f = P″ inside [t_0, t_n]); within δ of an end f = P″ is
    /// only C¹ (P⁗ jumps to 0), bound δ/2 · sup|f″|. Rounding: each f value
    /// is off by a few ulps of its magnitude, divided by 2δ. The differences
    /// use the exactly computed (μ+δ) − (μ−δ) as the denominator.
    fn check_finite_differences<const D: usize>(pts: &[[f64; D]]) {
        let sp = Spline::new(pts).unwrap();
        let m = bounds(&sp);
        let tn = sp.length_parameter();
        let delta = 1e-5 * tn;
        let mut worst = [0.0_f64; 3];
        for mu in probes(&sp) {
            let (lo, hi) = (mu - delta, mu + delta);
            let (a, b, c) = (sp.point(lo), sp.point(hi), sp.point(mu));
            let (fa, fb, fc) = (derivs(&a), derivs(&b), derivs(&c));
            let near_end = mu.abs() < 2.0 * delta || (mu - tn).abs() < 2.0 * delta;
            for j in 0..3 {
                let fd = (fb[j] - fa[j]) / (hi - lo);
                let err = (fd - fc[j + 1]).norm();
                let trunc = if j == 2 && near_end {
                    0.5 * delta * m[4]
                } else {
                    delta * delta / 6.0 * m[j + 3]
                };
                let mag = fa[j].norm().max(fb[j].norm()) + if j == 0 { mu.abs() } else { 0.0 };
                let round = 16.0 * EPS * mag / delta;
                let tol = 2.0 * (trunc + round) + 1e-300;
                worst[j] = worst[j].max(err / tol);
                assert!(
                    err <= tol,
                    "derivative {} at mu = {mu}: |analytic - FD| = {err:e} > tol {tol:e}",
                    j + 1
                );
            }
        }
        println!("FD check D={D}: worst err/tol = {worst:?}");
    }

    fn check_end_conditions<const D: usize>(pts: &[[f64; D]]) {
        let sp = Spline::new(pts).unwrap();
        let m = bounds(&sp);
        let n = sp.segments.len();
        let tn = sp.length_parameter();
        let scale = bbox_scale(pts);
        // P″ = P‴ = 0 at both ends, from the polynomials.
        let start = sp.eval_segment(0, 0.0);
        let stop = sp.eval_segment(n - 1, tn);
        for (name, e) in [("t_0", &start), ("t_n", &stop)] {
            assert!(
                e[2].norm() <= 1e-9 * m[2],
                "P'' at {name} = {:e}",
                e[2].norm()
            );
            assert!(
                e[3].norm() <= 1e-9 * m[3],
                "P''' at {name} = {:e}",
                e[3].norm()
            );
        }
        // C³ with the straight extensions: their values at the ends.
        let ext_start = derivs(&sp.point(-0.0 - 1e-300));
        let ext_stop = derivs(&sp.point(tn + tn * EPS));
        for j in 0..4 {
            let tol = 1e-9 * if j == 0 { scale } else { m[j] };
            let e0 = (start[j] - ext_start[j]).norm();
            let e1 = (stop[j] - ext_stop[j]).norm();
            assert!(
                e0 <= tol && e1 <= tol,
                "derivative {j}: jumps {e0:e}, {e1:e}"
            );
        }
        // The extensions are straight lines.
        for mu in [-50.0, -1.0, tn + 1.0, tn + 50.0] {
            let pt = sp.point(mu);
            assert_eq!(pt.d2, SVector::<f64, D>::zeros());
            assert_eq!(pt.d3, SVector::<f64, D>::zeros());
        }
        let d0 = start[1];
        let err = (sp.point(-10.0).p - (sv(&pts[0]) - d0 * 10.0)).norm();
        assert!(err <= 1e-12 * scale);
    }

    // ----- tests -----------------------------------------------------------

    #[test]
    fn interpolates_waypoints() {
        check_interpolation(&lawnmower(4, &[-45.0, 0.0, 45.0]));
        check_interpolation(&lawnmower(3, &[-30.0, 30.0]));
        check_interpolation(&irregular2());
        check_interpolation(&helix());
    }

    #[test]
    fn c4_across_interior_knots() {
        check_knot_continuity(&lawnmower(4, &[-45.0, 0.0, 45.0]));
        check_knot_continuity(&lawnmower(3, &[-30.0, 30.0]));
        check_knot_continuity(&irregular2());
        check_knot_continuity(&helix());
    }

    #[test]
    fn derivatives_match_finite_differences() {
        check_finite_differences(&lawnmower(4, &[-45.0, 0.0, 45.0]));
        check_finite_differences(&irregular2());
        check_finite_differences(&helix());
    }

    #[test]
    fn end_conditions_and_straight_extensions() {
        check_end_conditions(&lawnmower(4, &[-45.0, 0.0, 45.0]));
        check_end_conditions(&irregular2());
        check_end_conditions(&helix());
    }

    /// Max |c_c|, max |g_c|, min and max |P′| on a grid of `per_seg`
    /// intervals per segment.
    fn frame_stats(sp: &Spline2, per_seg: usize) -> (f64, f64, f64, f64) {
        let (mut kmax, mut gmax, mut smin, mut smax) = (0.0_f64, 0.0_f64, f64::INFINITY, 0.0_f64);
        for w in sp.knots().windows(2) {
            for k in 0..=per_seg {
                let mu = w[0] + (w[1] - w[0]) * (k as f64 / per_seg as f64);
                let f = Frame2::from_point(&sp.point(mu)).unwrap();
                kmax = kmax.max(f.cc.abs());
                gmax = gmax.max(f.gc.abs());
                smin = smin.min(f.speed);
                smax = smax.max(f.speed);
            }
        }
        (kmax, gmax, smin, smax)
    }

    fn point_of(e: &[SVector<f64, 2>; 5]) -> PathPoint<2> {
        PathPoint {
            p: e[0],
            d1: e[1],
            d2: e[2],
            d3: e[3],
        }
    }

    #[test]
    fn curvature_continuous_across_knots() {
        for pts in [
            lawnmower(4, &[-45.0, 0.0, 45.0]),
            lawnmower(3, &[-30.0, 30.0]),
            irregular2(),
        ] {
            let sp = Spline::new(&pts).unwrap();
            let t = sp.knots();
            let n = t.len() - 1;
            let (kmax, gmax, _, _) = frame_stats(&sp, 64);
            assert!(kmax > 0.0 && gmax > 0.0);
            // Both polynomials at every interior knot.
            for (k, &tk) in t.iter().enumerate().take(n).skip(1) {
                let fl = Frame2::from_point(&point_of(&sp.eval_segment(k - 1, tk))).unwrap();
                let fr = Frame2::from_point(&point_of(&sp.eval_segment(k, tk))).unwrap();
                assert!(
                    (fl.cc - fr.cc).abs() <= 1e-9 * kmax,
                    "c_c jumps at knot {k}: {} vs {}",
                    fl.cc,
                    fr.cc
                );
                assert!(
                    (fl.gc - fr.gc).abs() <= 1e-8 * gmax,
                    "g_c jumps at knot {k}: {} vs {}",
                    fl.gc,
                    fr.gc
                );
            }
            // Through `point()` just either side of every knot, including the
            // ends (where c_c = g_c = 0 on the straight extensions): over a
            // step 2δ, c_c moves by at most 2δ · max|dc_c/dμ| and g_c by
            // O(δ), since both are C¹ in μ across the knots.
            let delta = 1e-7 * sp.length_parameter();
            for (k, &tk) in t.iter().enumerate() {
                let a = Frame2::from_point(&sp.point(tk - delta)).unwrap();
                let b = Frame2::from_point(&sp.point(tk + delta)).unwrap();
                assert!(
                    (a.cc - b.cc).abs() <= 2.0 * delta * gmax * 1.3 + 1e-12,
                    "c_c at knot {k}"
                );
                assert!(
                    (a.gc - b.gc).abs() <= 1e-4 * gmax,
                    "g_c at knot {k}: {} vs {}",
                    a.gc,
                    b.gc
                );
            }
            for mu in [-1.0, t[n] + 1.0] {
                let f = Frame2::from_point(&sp.point(mu)).unwrap();
                assert_eq!((f.cc, f.gc), (0.0, 0.0));
            }
        }
    }

    #[test]
    fn two_points_give_a_unit_speed_line() {
        let sp = Spline2::new(&[[1.0, 2.0], [4.0, 6.0]]).unwrap();
        assert_eq!(sp.knots(), &[0.0, 5.0]);
        let u = SVector::<f64, 2>::new(0.6, 0.8);
        for mu in [-30.0, -1.0, 0.0, 0.7, 2.5, 4.99, 5.0, 12.0] {
            let pt = sp.point(mu);
            let line = SVector::<f64, 2>::new(1.0, 2.0) + u * mu;
            assert!((pt.p - line).norm() <= 1e-13 * (1.0 + mu.abs()), "P({mu})");
            assert!((pt.d1 - u).norm() <= 1e-14, "P'({mu}) = {:?}", pt.d1);
            assert!((pt.d1.norm() - 1.0).abs() <= 1e-14);
            assert!(pt.d2.norm() <= 1e-14 && pt.d3.norm() <= 1e-14);
        }
        // Unevenly spaced collinear waypoints: still the straight line at
        // unit speed (chord length is arc length there).
        let sp = Spline3::new(&[
            [0.0, 0.0, 0.0],
            [1.0, 2.0, 2.0],
            [1.5, 3.0, 3.0],
            [4.0, 8.0, 8.0],
        ])
        .unwrap();
        assert_eq!(sp.knots(), &[0.0, 3.0, 4.5, 12.0]);
        for k in 0..=120 {
            let mu = -3.0 + 0.15 * k as f64;
            let pt = sp.point(mu);
            assert!(
                (pt.d1.norm() - 1.0).abs() <= 1e-12,
                "|P'({mu})| = {}",
                pt.d1.norm()
            );
            assert!(
                pt.d2.norm() <= 1e-12 && pt.d3.norm() <= 1e-11,
                "P''({mu}) or P'''"
            );
        }
    }

    #[test]
    fn lawnmower_survey_is_regular_with_moderate_curvature() {
        // Turns on half circles of radius 10 m: the ideal curvature there is
        // 0.1 1/m; on the legs it is 0.
        for turn in [&[-45.0, 0.0, 45.0][..], &[-30.0, 30.0][..]] {
            let pts = lawnmower(5, turn);
            let sp = Spline::new(&pts).unwrap();
            let (kmax, gmax, smin, smax) = frame_stats(&sp, 200);
            // Largest distance from the leg lines while on the legs (0 < x < 100).
            let mut dev = 0.0_f64;
            for k in 0..=50_000 {
                let p = sp.point(sp.length_parameter() * (k as f64 / 50_000.0)).p;
                if p[0] > 0.0 && p[0] < 100.0 {
                    let leg = math::floor(p[1] / 20.0 + 0.5) * 20.0;
                    dev = dev.max((p[1] - leg).abs());
                }
            }
            let msg = format!(
                "turn points {turn:?}: max |c_c| = {kmax:.4} 1/m, max |g_c| = {gmax:.4} 1/m², \
                 |P'| in [{smin:.3}, {smax:.3}], max deviation from the legs {dev:.3} m"
            );
            println!("{msg}");
            assert!(kmax.is_finite() && kmax < 0.15, "{msg}");
            assert!(gmax.is_finite() && gmax < 0.05, "{msg}");
            assert!(smin > 0.85 && smax < 1.15, "{msg}");
            assert!(dev < 0.6, "{msg}");
        }
    }

    #[test]
    fn rejects_bad_input() {
        let few = Error::BadLength {
            field: "points",
            len: 1,
            allowed: "at least 2 waypoints",
        };
        assert_eq!(Spline2::new(&[[0.0, 0.0]]), Err(few));
        assert_eq!(
            Spline3::<f64>::new(&[]).unwrap_err(),
            Error::BadLength {
                field: "points",
                len: 0,
                allowed: "at least 2 waypoints"
            }
        );
        let nan = Error::NotFinite { field: "points" };
        assert_eq!(
            Spline2::new(&[[0.0, 0.0], [1.0, f64::NAN], [2.0, 0.0]]),
            Err(nan)
        );
        assert_eq!(
            Spline3::new(&[[0.0, 0.0, f64::INFINITY], [1.0, 0.0, 0.0]]),
            Err(nan)
        );

        let repeated = |i| Error::DegeneratePath {
            field: "points",
            reason: "repeated waypoint",
            index: Some(i),
        };
        assert_eq!(
            Spline2::new(&[[0.0, 0.0], [5.0, 0.0], [5.0, 0.0], [9.0, 1.0]]),
            Err(repeated(2))
        );
        assert_eq!(Spline2::new(&[[0.0, 0.0], [0.0, 0.0]]), Err(repeated(1)));
        // Closer than 1e-9 of the 100 m extent counts as repeated.
        assert_eq!(
            Spline2::new(&[[0.0, 0.0], [50.0, 0.0], [100.0, 0.0], [100.0, 5e-8]]),
            Err(repeated(3))
        );
        assert_eq!(Spline::<0>::new(&[[], []]), Err(repeated(1)));
        // Repetition of a non-consecutive waypoint (a closed loop) is fine.
        assert!(Spline2::new(&[
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 10.0],
            [0.0, 10.0],
            [0.0, 0.0]
        ])
        .is_ok());

        // Coordinate differences overflowing.
        assert!(matches!(
            Spline2::new(&[[-1e308, 0.0], [1e308, 0.0]]),
            Err(Error::OutOfRange {
                field: "points",
                ..
            })
        ));
    }

    #[test]
    fn rejects_irregular_splines() {
        let irregular = |i| {
            Error::DegeneratePath {
            field: "points",
            reason: "spline is not regular (|P'| ~ 0): waypoints too close or too sharp a turn; add intermediate points",
            index: Some(i),
        }
        };
        // A hairpin: back along the first leg after a turn of almost 180°.
        assert_eq!(
            Spline2::new(&[[0.0, 0.0], [10.0, 0.0], [0.0, 0.5]]),
            Err(irregular(0))
        );
        // Doubling back on the same line: P′ passes through 0 exactly (its
        // y-component is 0 throughout). The zero falls between the 17
        // samples of the base grid, where |P′| stays above the threshold:
        // only the proven bound with refinement catches it.
        let back = [[0.0, 0.0], [10.0, 0.0], [9.0, 0.0]];
        assert_eq!(Spline2::new(&back), Err(irregular(0)));
        // The same solve, without the check.
        let (h, u) = ([10.0, 1.0], [SVector::x(), -SVector::<f64, 2>::x()]);
        let x = solve_band(assemble(&[1.0, 0.1], &u)).unwrap();
        let node = |k: usize| (sv(&back[k]), x[2 * k], x[2 * k + 1] / local_length(&h, k));
        let seg = Segment::hermite(h[0], node(0), node(1));
        let min_on = |samples: usize| {
            (0..=samples)
                .map(|k| seg.d1(10.0 * (k as f64 / samples as f64)).norm())
                .fold(f64::INFINITY, f64::min)
        };
        let (coarse, fine) = (min_on(SAMPLES_PER_SEGMENT), min_on(100_000));
        assert!(
            coarse >= MIN_SPEED && fine < 0.01,
            "coarse {coarse}, fine {fine}"
        );
        // In one dimension every reversal is a zero of P′.
        assert_eq!(Spline::<1>::new(&[[0.0], [1.0], [0.5]]), Err(irregular(0)));
    }

    #[test]
    fn rejects_extremely_uneven_spacing() {
        let uneven = |r: f64| {
            Spline2::new(&[
                [0.0, 0.0],
                [1.0, 0.0],
                [1.0 + 1.0 / r, 1.0 / r],
                [2.0, 0.5],
                [3.0, 0.0],
            ])
        };
        // Spacing ratio 10⁴: accepted, P‴ continuous to ~1e-7 relative.
        let sp = uneven(1e4).unwrap();
        let m = bounds(&sp);
        for k in 1..4 {
            let t = sp.knots()[k];
            let (l, r) = (sp.eval_segment(k - 1, t), sp.eval_segment(k, t));
            assert!((l[3] - r[3]).norm() <= 1e-6 * m[3], "P''' at {k}");
        }
        // Ratio 10⁶: P‴ would jump by ~1e-4 relative; rejected.
        assert_eq!(
            uneven(1e6).unwrap_err(),
            Error::DegeneratePath {
                field: "points",
                reason: UNEVEN,
                index: Some(1)
            }
        );
        // Ratio 10⁸: (numerically) singular system.
        assert!(matches!(
            uneven(1e8),
            Err(Error::DegeneratePath {
                field: "points",
                reason: UNEVEN,
                ..
            })
        ));
    }

    #[test]
    fn helix_curvature() {
        // Curvature of the helix of radius R and pitch 2πc: R / (R² + c²).
        let pts = helix();
        let sp = Spline3::new(&pts).unwrap();
        let c = 10.0 / (2.0 * core::f64::consts::PI);
        let ideal = 20.0 / (400.0 + c * c);
        let t = sp.knots();
        for k in 0..=200 {
            // The middle turn, away from the straight ends.
            let mu = t[4] + (t[12] - t[4]) * (k as f64 / 200.0);
            let pt = sp.point(mu);
            let kappa = pt.d1.cross(&pt.d2).norm() / math::powi(pt.d1.norm(), 3);
            assert!(
                (kappa / ideal - 1.0).abs() < 0.05,
                "kappa({mu}) = {kappa}, helix {ideal}"
            );
        }
    }

    #[test]
    fn band_solver_matches_dense_lu() {
        let mut sets: Vec<Vec<[f64; 2]>> = vec![lawnmower(5, &[-45.0, 0.0, 45.0]), irregular2()];
        sets.push(
            (0..120)
                .map(|k| [k as f64, math::sin(0.1 * k as f64)])
                .collect(),
        );
        sets.push(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.001, 0.001],
            [2.0, 0.5],
            [3.0, 0.0],
        ]);
        let mut x = 0.0;
        let mut step = 1.0;
        sets.push(
            (0..30)
                .map(|k| {
                    let p = [x, if k % 2 == 0 { 0.0 } else { 0.3 * step }];
                    x += step;
                    step *= 1.5;
                    p
                })
                .collect(),
        );
        for pts in &sets {
            let scale = bbox_scale(pts);
            let (h, u): (Vec<f64>, Vec<SVector<f64, 2>>) = pts
                .windows(2)
                .map(|w| {
                    let d = sv(&w[1]) - sv(&w[0]);
                    (d.norm() / scale, d / d.norm())
                })
                .unzip();
            let band = assemble(&h, &u);
            let size = band.rhs.len();
            let a = DMatrix::from_fn(size, size, |r, c| band.get(r, c));
            let b = DMatrix::from_fn(size, 2, |r, c| band.rhs[r][c]);
            let dense = a.clone().lu().solve(&b).unwrap();
            let x = solve_band(band).unwrap();
            let xm = DMatrix::from_fn(size, 2, |r, c| x[r][c]);
            let sing = a.clone().svd(false, false).singular_values;
            let cond = sing.max() / sing.min();
            let diff = (&xm - &dense).amax() / dense.amax();
            let resid = (&a * &xm - &b).amax();
            println!(
                "n = {}: cond {cond:.2e}, |band - dense| / |x| = {diff:.1e}, residual {resid:.1e}",
                pts.len()
            );
            assert!(
                diff <= 1e3 * cond * EPS && diff < 1e-9,
                "diff {diff:e}, cond {cond:e}"
            );
            assert!(resid <= 1e-13, "residual {resid:e}");
        }
    }

    #[test]
    fn invariant_under_scaling_and_translation() {
        let pts = irregular2();
        let (k, shift) = (1000.0, SVector::<f64, 2>::new(5e4, -3e4));
        let big: Vec<[f64; 2]> = pts.iter().map(|p| (sv(p) * k + shift).into()).collect();
        let (a, b) = (Spline2::new(&pts).unwrap(), Spline2::new(&big).unwrap());
        for (ta, tb) in a.knots().iter().zip(b.knots()) {
            assert!((tb - k * ta).abs() <= 1e-12 * tb.max(1.0));
        }
        for mu in probes(&a) {
            let (pa, pb) = (a.point(mu), b.point(k * mu));
            assert!((pb.p - (pa.p * k + shift)).norm() <= 1e-9 * k, "P at {mu}");
            assert!((pb.d1 - pa.d1).norm() <= 1e-11, "P' at {mu}");
            assert!(
                (pb.d2 * k - pa.d2).norm() <= 1e-10 * (1.0 + pa.d2.norm()),
                "P'' at {mu}"
            );
            assert!(
                (pb.d3 * (k * k) - pa.d3).norm() <= 1e-9 * (1.0 + pa.d3.norm()),
                "P''' at {mu}"
            );
        }
    }

    /// Construction on arbitrary (also nonsensical) input returns an error
    /// or a spline; evaluation never panics and is finite for finite μ.
    #[test]
    fn never_panics() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut ok, mut err) = (0, 0);
        for case in 0..2000 {
            let count = 1 + (rnd() * 12.0) as usize;
            let mag = [1e-6, 1.0, 1e3, 1e150][case % 4];
            let mut pts: Vec<[f64; 3]> = Vec::new();
            for _ in 0..count {
                let r = rnd();
                let p = match pts.last() {
                    Some(&q) if r < 0.1 => q,
                    Some(&q) if r < 0.2 => [q[0] + mag * 1e-7 * rnd(), q[1], q[2]],
                    _ => [
                        mag * (rnd() - 0.5),
                        mag * (rnd() - 0.5),
                        if case % 3 == 0 { 0.0 } else { mag * rnd() },
                    ],
                };
                pts.push(p);
            }
            match Spline3::new(&pts) {
                Ok(sp) => {
                    ok += 1;
                    let tn = sp.length_parameter();
                    for mu in [-1e300, -tn, 0.0, 0.5 * tn, tn, 2.0 * tn, rnd() * tn, 1e300] {
                        let pt = sp.point(mu);
                        if mu.abs() < 1e200 {
                            let all = pt.p.iter().chain(&pt.d1).chain(&pt.d2).chain(&pt.d3);
                            assert!(all.copied().all(f64::is_finite), "{pts:?} at {mu}");
                        }
                    }
                    for mu in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                        let _ = sp.point(mu);
                    }
                }
                Err(_) => err += 1,
            }
        }
        println!("never_panics: {ok} accepted, {err} rejected");
        assert!(ok > 100 && err > 100, "ok {ok}, err {err}");
    }
}
