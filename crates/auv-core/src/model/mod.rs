//! Vehicle models (plants). A plant is pure: `derivative(&self, t, x, input)`
//! with parameters validated at construction and inverse masses precomputed.

pub mod actuators;
pub mod current;
pub mod disturbance;
pub mod do_pan;
pub mod infante;
pub mod reduction;
pub mod remus100;
pub mod rich;
pub mod six_dof;

pub use actuators::{Actuated, ActuatorDynamics, State15};
#[cfg(feature = "alloc")]
pub use current::VelocitySeries;
pub use current::{ground_velocity_body, Current2, InCurrent};
pub use disturbance::Disturbance;
#[cfg(feature = "alloc")]
pub use disturbance::Series;
pub use do_pan::{DoPan, DoPanParams, DoPanPlant, Forces3, State3};
pub use infante::{Forces2, Infante, InfanteParams, KinematicCommand, KinematicInfante};
pub use reduction::{
    do_pan_form, infante_form, remus100_do_pan, remus100_infante, ActuatedDoPan, ActuatedInfante,
    InfanteExtended, InfanteExtension, ReductionOptions,
};
pub use remus100::{Actuators, Fins, Horizontal3, Propeller, Remus100, Remus100Params};
pub use rich::{InfanteRich, RichTerms};
pub use six_dof::{
    CrossFlow, CrossFlowCd, Forces6, LiftDrag, SixDof, SixDofParams, SixDofPlant, State6, StripRule,
};

use crate::integrate::rk4_substeps;
use crate::Real;
use nalgebra::SVector;

/// A continuous-time vehicle model ẋ = f(t, x, input).
pub trait Plant<const N: usize, T: Real = f64> {
    /// The input held over a control period (zero-order hold).
    type Input: Copy + Default;

    /// ẋ at time `t`, state `x`, input `input`.
    fn derivative(&self, t: T, x: &SVector<T, N>, input: &Self::Input) -> SVector<T, N>;

    /// Apply a held input that sets states directly (a perfectly tracking
    /// inner loop, as the kinematic model's u and r). The default does nothing.
    #[inline]
    fn hold(&self, _x: &mut SVector<T, N>, _input: &Self::Input) {}

    /// The velocity relative to the water, (u_r, v_r, w_r) in body axes
    /// (m/s), at time `t` for a state `x` whose velocity channels are over
    /// ground (the 5-DOF plant in a current, SPEC §13: a DVL in water-track);
    /// `None` when the state's velocity is itself the water-relative one
    /// (no current, or a plant whose states are water-relative, as the 2-D
    /// plants). The simulation loops hand it to the controller
    /// ([`crate::control::Controller::observe_water_velocity`]). Default:
    /// `None`.
    #[inline]
    fn water_velocity(&self, _t: T, _x: &SVector<T, N>) -> Option<[T; 3]> {
        None
    }

    /// Integrate over one control period `dt` with the input held, by
    /// `substeps` RK4 steps (≥ 1).
    #[inline]
    fn step(
        &self,
        t: T,
        x: &SVector<T, N>,
        input: &Self::Input,
        dt: T,
        substeps: u32,
    ) -> SVector<T, N> {
        let mut x0 = *x;
        self.hold(&mut x0, input);
        rk4_substeps(
            |ti, xi| self.derivative(ti, xi, input),
            t,
            &x0,
            dt,
            substeps,
        )
    }
}
