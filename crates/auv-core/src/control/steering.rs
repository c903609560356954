//! A 2-D path-following controller steering a REMUS-100-type vehicle at
//! constant depth: the fixed-rate loop of [`crate::sim::run`] with the
//! control allocation and the depth autopilot of [`super::allocation`]
//! between the controller and the actuators.
//!
//! ```text
//! x_k (12 states) → [x, y, ψ, u, v, r] → controller.step → (F, Γ)_k
//!                 → (z, θ, q) → depth autopilot → δ_s
//!                 → allocation at ν_r(x_k) → (rpm, δ_r, δ_s)_k, saturation, achieved (F, Γ)
//!                 → plant.step (RK4, actuators held) → x_{k+1}
//! ```
//!
//! The plant is the full 6-DOF [`Remus100`] or the horizontal-plane reduction
//! [`ActuatedInfante`] driven by the same actuators ([`SteeredPlant`]): the
//! same controller, allocation and actuator model on both, so the difference
//! of the two runs is the unmodelled out-of-plane dynamics. For the reduced
//! plant the recorded 12-state has z = z₀, φ = θ = 0, w = p = q = 0.

use super::allocation::{Allocated, Allocation, DepthAutopilot};
use super::Controller;
use crate::error::RunError;
use crate::model::reduction::ActuatedInfante;
use crate::model::remus100::Remus100;
use crate::model::six_dof::State6;
use crate::model::{Forces2, Plant};
use crate::sim::{Failure, Outcome, SimConfig};
use crate::Real;
use nalgebra::{Vector3, Vector6};

/// The plant a steered run integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SteeredPlant<T: Real = f64> {
    /// The full 6-DOF vehicle.
    SixDof(Remus100<T>),
    /// Its horizontal-plane reduction (Infante form) with the same actuators.
    Reduced(ActuatedInfante<T>),
}

impl<T: Real> SteeredPlant<T> {
    /// The vehicle whose actuators are allocated.
    pub fn vehicle(&self) -> &Remus100<T> {
        match self {
            SteeredPlant::SixDof(v) => v,
            SteeredPlant::Reduced(r) => &r.vehicle,
        }
    }
}

/// One recorded tick of a steered run.
#[derive(Clone, Copy, Debug)]
pub struct SteerSample<'a, C: Controller<6, T>, T: Real = f64> {
    /// Tick index k.
    pub k: usize,
    /// Time t_k, s.
    pub t: T,
    /// The 12-state x_k (η then ν).
    pub state: &'a State6<T>,
    /// The controller's demand (F, Γ).
    pub demand: &'a Forces2<T>,
    /// The allocation: actuator commands, saturation, achieved (F, Γ).
    pub allocated: &'a Allocated<T>,
    /// The autopilot's pitch reference θ_d, rad (0 without autopilot).
    pub theta_d: T,
    /// The controller's diagnostics.
    pub diagnostics: &'a C::Diagnostics,
    /// The controller after the tick.
    pub controller: &'a C,
}

fn planar<T: Real>(x: &State6<T>) -> Vector6<T> {
    Vector6::new(x[0], x[1], x[5], x[6], x[7], x[11])
}

/// Run `controller` steering `plant` from `x0` (12 states; for the reduced
/// plant only x, y, z, ψ, u, v, r are read). `autopilot`: the depth/pitch
/// autopilot on the stern planes (`None`: δ_s = 0). Each tick goes to `sink`.
pub fn run_steered<T, C, S>(
    plant: &SteeredPlant<T>,
    controller: &mut C,
    mut autopilot: Option<&mut DepthAutopilot<T>>,
    x0: &State6<T>,
    cfg: &SimConfig<T>,
    mut sink: S,
) -> Outcome<T>
where
    T: Real,
    C: Controller<6, T, Command = Forces2<T>>,
    S: FnMut(&SteerSample<'_, C, T>),
{
    let vehicle = *plant.vehicle();
    let alloc = Allocation::new(vehicle);
    let current: Vector3<T> = vehicle.current;
    let mut x = *x0;
    if let SteeredPlant::Reduced(_) = plant {
        for i in [3, 4, 8, 9, 10] {
            x[i] = T::zero();
        }
    }
    let mut xr = planar(&x);
    let mut failure = None;
    let mut samples = 0;
    for k in 0..=cfg.steps {
        let t = T::from_count(k) * cfg.dt;
        if !x.iter().all(|v| v.is_finite()) {
            failure = Some(Failure {
                step: k,
                t,
                error: RunError::NonFiniteState,
            });
            break;
        }
        if let SteeredPlant::SixDof(v) = plant {
            if let Err(error) = v.body().check_attitude(&x) {
                failure = Some(Failure { step: k, t, error });
                break;
            }
        }
        let (demand, diagnostics) = match controller.step(&planar(&x), cfg.dt) {
            Ok(out) => out,
            Err(error) => {
                failure = Some(Failure { step: k, t, error });
                break;
            }
        };
        let (delta_s, theta_d) = match autopilot.as_deref_mut() {
            Some(ap) => ap.step(x[2], x[4], x[10], cfg.dt),
            None => (T::zero(), T::zero()),
        };
        let nu_r = vehicle.body().relative_velocity(&x, &current);
        let allocated = alloc.allocate(&nu_r, &demand, delta_s);
        sink(&SteerSample {
            k,
            t,
            state: &x,
            demand: &demand,
            allocated: &allocated,
            theta_d,
            diagnostics: &diagnostics,
            controller,
        });
        samples += 1;
        if k < cfg.steps {
            let cmd = allocated.actuators;
            match plant {
                SteeredPlant::SixDof(v) => x = v.step(t, &x, &cmd, cfg.dt, cfg.substeps),
                SteeredPlant::Reduced(r) => {
                    xr = r.step(t, &xr, &cmd, cfg.dt, cfg.substeps);
                    for (i, j) in [(0, 0), (1, 1), (2, 5), (3, 6), (4, 7), (5, 11)] {
                        x[j] = xr[i];
                    }
                }
            }
        }
    }
    Outcome { samples, failure }
}
