//! Path-following controllers. Every controller runs at a fixed rate:
//! `step(measurement, dt) -> (command, diagnostics)`, owning and advancing its
//! internal states (the virtual-target parameter μ, adaptive estimates).
//! Construction validates gains; the step path never panics or allocates.

pub mod allocation;
pub mod backstepping;
pub mod fsmc;
pub mod fuzzy;
pub mod kinematic;
pub mod kinematic3;
pub mod los;
pub mod los3;
pub mod open_loop;
pub mod robust;
pub mod steering;
pub mod supervisor;

pub use allocation::{Allocated, Allocated3, Allocation, DepthAutopilot, DepthGains, Saturation};
pub use backstepping::{Backstepping, Signals};
pub use fsmc::{FsmcConfig, FuzzySmc};
pub use fuzzy::{AdaptiveFuzzy, Channel, ChannelLaw, FuzzyBasis, FuzzyConfig, FuzzyLaw};
pub use kinematic::{layer1_in_current, Kinematic, Layer1};
pub use kinematic3::{
    guidance_velocity, Diagnostics3, FlowRates, Geometry3, Kinematic3, Kinematic3Config,
    Kinematic3Out, RateFilter,
};
pub use los::{Los, LosConfig, LosDiagnostics, LosGuidance, LosSignals};
pub use los3::{Los3, Los3Config, Los3Diagnostics, Los3Guidance, Los3Signals};
pub use open_loop::{OpenLoop, OpenLoopDiagnostics, Schedule};
pub use robust::{Projection, Q3Rule, Robust, RobustConfig, Variant};
pub use steering::{
    five_dof, run_steered, run_steered3, SteerSample, SteerSample3, SteeredPlant, SteeredPlant3,
};
pub use supervisor::{FaultCounts, FaultPolicy, Status, Supervisor, Tick};

use crate::error::{finite, positive, Error, RunError};
use crate::guidance::ApproachAngle;
use crate::{cast, Real};
use nalgebra::SVector;

/// Smallest total speed v_t (m/s) at which the 2-D laws are evaluated: β and
/// ψ are undefined at v_t = 0.
pub const MIN_SPEED: f64 = 1e-6;
/// Smallest admissible value of the denominator 1 − q3 cos²β.
pub const MIN_DENOMINATOR: f64 = 1e-6;

/// A fixed-rate controller of an N-state plant.
pub trait Controller<const N: usize, T: Real = f64> {
    /// The command held over the control period.
    type Command: Copy;
    /// What the controller reports about a tick.
    type Diagnostics: Copy;

    /// One control tick from the measured state; advances internal states by `dt`.
    fn step(
        &mut self,
        x: &SVector<T, N>,
        dt: T,
    ) -> Result<(Self::Command, Self::Diagnostics), RunError>;

    /// Restore the initial internal state.
    fn reset(&mut self);

    /// Whether the controller reads the plant's state derivative (an IMU:
    /// accelerations and angular rates) before each tick. Default: no.
    fn uses_rates(&self) -> bool {
        false
    }

    /// Receive the state derivative at the coming tick's measurement (called
    /// by [`crate::sim::run`] when [`Self::uses_rates`]).
    fn observe_rates(&mut self, _xdot: &SVector<T, N>) {}

    /// Receive the velocity relative to the water, (u_r, v_r, w_r) in body
    /// axes (m/s), that goes with the coming tick's measurement, when the
    /// measured state's velocity is over ground ([`crate::model::Plant::water_velocity`]:
    /// the 5-DOF plant in a current, SPEC §13). Called by [`crate::sim::run`]
    /// and [`crate::realistic::run_realistic`] before the tick; the Z21
    /// controllers use it in the next [`Self::step`] and then forget it
    /// (without one a tick uses the state's velocity). Default: nothing.
    fn observe_water_velocity(&mut self, _nu_r: &[T; 3]) {}

    /// Recover from a measurement gap longer than the fault policy's limit
    /// ([`FaultPolicy::gap_limit`]): reset the integrators of tracking errors
    /// and re-initialise the virtual target from the vehicle's position in
    /// `x` (the foot of the normal from it, [`crate::guidance::project_target`]).
    /// What each controller resets is documented on its implementation.
    /// Default: nothing.
    fn recover(&mut self, _x: &SVector<T, N>) -> Result<(), RunError> {
        Ok(())
    }

    /// Bumpless start (a controller switched in during flight): initialise
    /// the internal states from the current state `x` and the command the
    /// actuators hold, `applied`, so that the first command continues it as
    /// far as the law's free states allow. Default: [`Self::recover`].
    fn bumpless_start(
        &mut self,
        x: &SVector<T, N>,
        _applied: &Self::Command,
    ) -> Result<(), RunError> {
        self.recover(x)
    }

    /// Anti-windup: the command the actuators applied (after magnitude and
    /// rate limits) for the command this tick returned. A controller with
    /// integrators or adaptive estimates freezes them for the tick when the
    /// two differ (documented per controller). Default: nothing.
    fn observe_applied(&mut self, _commanded: &Self::Command, _applied: &Self::Command) {}
}

/// A command whose components can be checked for finiteness (the safe
/// command of a [`FaultPolicy`]).
pub trait FiniteCommand: Copy {
    /// Every component is finite.
    fn is_finite(&self) -> bool;
}

impl<T: Real> FiniteCommand for crate::model::Forces2<T> {
    fn is_finite(&self) -> bool {
        self.f.is_finite() && self.gamma.is_finite()
    }
}

impl<T: Real> FiniteCommand for crate::model::KinematicCommand<T> {
    fn is_finite(&self) -> bool {
        self.u.is_finite() && self.r.is_finite()
    }
}

impl<T: Real> FiniteCommand for crate::model::Forces3<T> {
    fn is_finite(&self) -> bool {
        self.tau_u.is_finite() && self.tau_q.is_finite() && self.tau_r.is_finite()
    }
}

/// Which velocity the kinematic (guidance) layer of a Lapierre-type law uses
/// (SPEC §13); the kinetic layer always uses the water-relative one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VelocityRef {
    /// The water-relative velocity (a DVL in water-track): in 2-D the (u, v)
    /// of the measurement; in 3-D the ν_r handed beside the state
    /// ([`Controller::observe_water_velocity`], or
    /// `step_with_water_velocity` of [`AdaptiveFuzzy`] and [`FuzzySmc`]).
    #[default]
    Water,
    /// The ground velocity (a DVL in bottom-lock, GNSS at the surface): in
    /// 2-D read from the plant's (ẋ, ẏ) before each tick
    /// ([`Controller::observe_rates`]); in 3-D the state's ν (the 5-DOF
    /// plant's ν is over ground). The kinetic layer keeps the water-relative
    /// velocity.
    Ground,
}

/// The ground-velocity measurement of a 2-D controller: (ẋ, ẏ) of the last
/// [`Controller::observe_rates`], or none yet.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct GroundFix<T: Real = f64> {
    pub(crate) mode: VelocityRef,
    pub(crate) inertial: Option<[T; 2]>,
}

impl<T: Real> GroundFix<T> {
    /// The current in body axes ν_c = R(ψ_B)ᵀ(ẋ, ẏ) − (u, v) (ground mode with a
    /// reading), else `None` (water mode: the laws as before, bit for bit).
    #[inline]
    pub(crate) fn current_body(&self, x: &SVector<T, 6>) -> Option<[T; 2]> {
        match (self.mode, self.inertial) {
            (VelocityRef::Ground, Some([xd, yd])) => {
                let (s, c) = crate::math::sin_cos(x[2]);
                Some([c * xd + s * yd - x[3], -s * xd + c * yd - x[4]])
            }
            _ => None,
        }
    }
}

/// Gains of the 2-D controllers (LS07 Table III: all 1, ψ_a = π/4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains2<T: Real = f64> {
    /// Desired surge speed u_d, m/s (constant: u̇_d = ü_d = 0).
    pub u_d: T,
    /// Heading-error gain k1, 1/s.
    pub k1: T,
    /// Virtual-target gain k2, 1/s.
    pub k2: T,
    /// Yaw-rate error gain k3, 1/s (dynamic controller).
    pub k3: T,
    /// Surge-speed error gain k4, 1/s (dynamic controller).
    pub k4: T,
    /// Backstepping coupling weight k5, 1/s² (dynamic controller).
    pub k5: T,
    /// Approach-angle gain k_δ, 1/m.
    pub k_delta: T,
    /// Approach angle ψ_a, rad, in (0, π/2).
    pub psi_a: T,
}

impl Gains2<f64> {
    /// LS07 Table III: k1 = … = k5 = 1, k_δ = 1, ψ_a = π/4, u_d = 1 m/s.
    pub const LS07: Gains2 = Gains2 {
        u_d: 1.0,
        k1: 1.0,
        k2: 1.0,
        k3: 1.0,
        k4: 1.0,
        k5: 1.0,
        k_delta: 1.0,
        psi_a: core::f64::consts::FRAC_PI_4,
    };
}

impl<T: Real> Gains2<T> {
    /// [`Gains2::LS07`] in precision `T`.
    pub fn ls07() -> Self {
        Gains2::LS07.cast()
    }

    /// The gains in precision `U`.
    pub fn cast<U: Real>(&self) -> Gains2<U> {
        Gains2 {
            u_d: cast(self.u_d),
            k1: cast(self.k1),
            k2: cast(self.k2),
            k3: cast(self.k3),
            k4: cast(self.k4),
            k5: cast(self.k5),
            k_delta: cast(self.k_delta),
            psi_a: cast(self.psi_a),
        }
    }

    /// Validate the gains a controller uses; `dynamic` also checks k3..k5.
    pub(crate) fn validate(&self, dynamic: bool) -> Result<ApproachAngle<T>, Error> {
        positive("u_d", self.u_d)?;
        positive("k1", self.k1)?;
        positive("k2", self.k2)?;
        if dynamic {
            positive("k3", self.k3)?;
            positive("k4", self.k4)?;
            positive("k5", self.k5)?;
        }
        ApproachAngle::new(self.psi_a, self.k_delta)
    }
}

impl<T: Real> Default for Gains2<T> {
    /// [`Gains2::LS07`].
    fn default() -> Self {
        Self::ls07()
    }
}

/// What a 2-D controller reports about one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics2<T: Real = f64> {
    /// Virtual-target parameter μ used in this tick.
    pub mu: T,
    /// Along-track error s1, m.
    pub s1: T,
    /// Cross-track error y1, m.
    pub y1: T,
    /// Velocity-to-tangent angle ψ (SPEC §3), rad.
    pub psi_e: T,
    /// Approach angle δ(y1), rad.
    pub delta: T,
    /// Backstepping error ε = r − ζ, rad/s (0 for the kinematic controller).
    pub eps: T,
    /// Lyapunov value: V1 = ½(ψ−δ)² (kinematic) or V2 = ½k5(ψ−δ)² + ½ε² + ½(u−u_d)² (dynamic).
    pub lyapunov: T,
    /// Arc-length rate of the virtual target ṡ, m/s.
    pub sdot: T,
    /// Total speed v_t, m/s.
    pub vt: T,
    /// Denominator 1 − q3 cos²β of the solved yaw law.
    pub denominator: T,
    /// Times ψ has wrapped across ±π so far (ζ and ε then jump by 2πk1).
    pub psi_wraps: u32,
}

/// Reject a non-finite measurement or a non-positive time step.
#[inline]
pub(crate) fn check_input<T: Real, const N: usize>(
    x: &SVector<T, N>,
    dt: T,
) -> Result<(), RunError> {
    if !(dt > T::c(0.0) && dt.is_finite()) {
        return Err(RunError::InvalidTimeStep { dt: dt.to_f64() });
    }
    if !x.iter().all(|v| v.is_finite()) {
        return Err(RunError::NonFiniteState);
    }
    Ok(())
}

/// The state `x` with the water-relative velocity `nu_r` in place of ν.
#[inline]
pub(crate) fn with_water_velocity<T: Real>(x: &SVector<T, 10>, nu_r: &[T; 3]) -> SVector<T, 10> {
    let mut xr = *x;
    xr[5] = nu_r[0];
    xr[6] = nu_r[1];
    xr[7] = nu_r[2];
    xr
}

/// Validate an initial virtual-target parameter.
pub(crate) fn check_mu0<T: Real>(mu0: T) -> Result<T, Error> {
    finite("mu0", mu0)
}

/// Tracks wraps of ψ across ±π between ticks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct WrapCounter<T: Real = f64> {
    last: Option<T>,
    count: u32,
}

impl<T: Real> WrapCounter<T> {
    #[inline]
    pub(crate) fn update(&mut self, psi: T) -> u32 {
        if let Some(last) = self.last {
            if (psi - last).abs() > T::pi() {
                self.count = self.count.saturating_add(1);
            }
        }
        self.last = Some(psi);
        self.count
    }
}
