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
//! The plant is the full 6-DOF [`Remus100`] (with or without actuator
//! dynamics, [`Actuated`]) or the horizontal-plane reduction
//! [`ActuatedInfante`] driven by the same actuators ([`SteeredPlant`]): the
//! same controller, allocation and actuator model on both, so the difference
//! of the two runs is the unmodelled out-of-plane dynamics. For the reduced
//! plant the recorded 12-state has z = z₀, φ = θ = 0, w = p = q = 0.

use super::allocation::{Allocated, Allocated3, Allocation, DepthAutopilot};
use super::Controller;
use crate::error::RunError;
use crate::model::actuators::{Actuated, State15};
use crate::model::reduction::{ActuatedDoPan, ActuatedInfante};
use crate::model::remus100::{Actuators, Remus100};
use crate::model::six_dof::State6;
use crate::model::{Forces2, Forces3, Plant, State3};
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
    /// The full 6-DOF vehicle behind actuator dynamics (state 15), from the
    /// actuator positions given (clamped to the limits).
    Actuated(Actuated<T>, Actuators<T>),
}

impl<T: Real> SteeredPlant<T> {
    /// The vehicle whose actuators are allocated.
    pub fn vehicle(&self) -> &Remus100<T> {
        match self {
            SteeredPlant::SixDof(v) => v,
            SteeredPlant::Reduced(r) => &r.vehicle,
            SteeredPlant::Actuated(a, _) => a.vehicle(),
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
    /// The actuator positions acting at t_k (with actuator dynamics: their
    /// state; otherwise the clamped command of the tick).
    pub positions: &'a Actuators<T>,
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
    let mut x15 = match plant {
        SteeredPlant::Actuated(a, p0) => a.initial(&x, p0),
        _ => State15::zeros(),
    };
    let mut xr = planar(&x);
    let mut failure = None;
    let mut samples = 0;
    for k in 0..=cfg.steps {
        let t = T::from_count(k) * cfg.dt;
        let finite = match plant {
            SteeredPlant::Actuated(..) => x15.iter().all(|v| v.is_finite()),
            _ => x.iter().all(|v| v.is_finite()),
        };
        if !finite {
            failure = Some(Failure {
                step: k,
                t,
                error: RunError::NonFiniteState,
            });
            break;
        }
        if !matches!(plant, SteeredPlant::Reduced(_)) {
            if let Err(error) = vehicle.body().check_attitude(&x) {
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
        let positions = match plant {
            SteeredPlant::Actuated(a, _) => {
                // The channels without a time constant take the command at once.
                let mut held = x15;
                a.hold(&mut held, &allocated.actuators);
                Actuated::positions(&held)
            }
            _ => vehicle.applied(&allocated.actuators),
        };
        sink(&SteerSample {
            k,
            t,
            state: &x,
            demand: &demand,
            allocated: &allocated,
            positions: &positions,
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
                SteeredPlant::Actuated(a, _) => {
                    x15 = a.step(t, &x15, &cmd, cfg.dt, cfg.substeps);
                    x = x15.fixed_rows::<12>(0).into_owned();
                }
            }
        }
    }
    Outcome { samples, failure }
}

// ------------------------------------------------------------------ 3-D

/// The plant a 3-D steered run integrates ([`run_steered3`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SteeredPlant3<T: Real = f64> {
    /// The full 6-DOF vehicle (static actuators).
    SixDof(Remus100<T>),
    /// The full 6-DOF vehicle behind actuator dynamics (state 15).
    Actuated(Actuated<T>),
    /// Its 5-DOF reduction (Do & Pan form) with the same actuators.
    Reduced(ActuatedDoPan<T>),
}

impl<T: Real> SteeredPlant3<T> {
    /// The vehicle whose actuators are allocated.
    pub fn vehicle(&self) -> &Remus100<T> {
        match self {
            SteeredPlant3::SixDof(v) => v,
            SteeredPlant3::Actuated(a) => a.vehicle(),
            SteeredPlant3::Reduced(r) => &r.vehicle,
        }
    }
}

/// One recorded tick of a 3-D steered run.
#[derive(Clone, Copy, Debug)]
pub struct SteerSample3<'a, C: Controller<10, T>, T: Real = f64> {
    /// Tick index k.
    pub k: usize,
    /// Time t_k, s.
    pub t: T,
    /// The 12-state x_k (η then ν; φ = p = 0 for the reduced plant).
    pub state: &'a State6<T>,
    /// The actuator positions acting at t_k (with actuator dynamics: their
    /// state; otherwise the clamped command of the tick).
    pub positions: &'a Actuators<T>,
    /// The controller's demand (τ_u, τ_q, τ_r).
    pub demand: &'a Forces3<T>,
    /// The allocation: actuator commands, saturation, achieved forces.
    pub allocated: &'a Allocated3<T>,
    /// The controller's diagnostics.
    pub diagnostics: &'a C::Diagnostics,
    /// The controller after the tick.
    pub controller: &'a C,
}

/// The controllers' 10-state (x, y, z, θ, ψ, u, v, w, q, r) of a 12-state.
#[inline]
pub fn five_dof<T: Real>(x: &State6<T>) -> State3<T> {
    State3::from([x[0], x[1], x[2], x[4], x[5], x[6], x[7], x[8], x[10], x[11]])
}

/// The 12-state of a reduced 10-state (φ = p = 0).
#[inline]
fn six_of_five<T: Real>(x: &State3<T>) -> State6<T> {
    let z = T::zero();
    State6::from([
        x[0], x[1], x[2], z, x[3], x[4], x[5], x[6], x[7], z, x[8], x[9],
    ])
}

/// Run a 3-D `controller` (the fuzzy, FSMC or 3-D LOS law of SPEC §9–§12,
/// designed on a 5-DOF model) steering `plant` from `x0` (12 states; the
/// reduced plant reads x, y, z, θ, ψ, u, v, w, q, r). Each tick:
///
/// ```text
/// x_k (12) → (x, y, z, θ, ψ, u, v, w, q, r) → controller.step → (τ_u, τ_q, τ_r)_k
///          → allocation at ν_r(x_k) → (rpm, δ_r, δ_s)_k, saturation, achieved forces
///          → controller.observe_applied(demand, achieved)
///          → plant.step (RK4, commands held) → x_{k+1}
/// ```
///
/// Roll is left to the vehicle's passive stability (the 5-DOF laws neither
/// see nor command it; φ, p recorded). A controller reading rates (an IMU)
/// receives the 10 rows of the plant's derivative under the held command.
/// `positions0`: the actuator positions at t = 0 with actuator dynamics
/// (ignored otherwise).
pub fn run_steered3<T, C, S>(
    plant: &SteeredPlant3<T>,
    controller: &mut C,
    x0: &State6<T>,
    positions0: &Actuators<T>,
    cfg: &SimConfig<T>,
    mut sink: S,
) -> Outcome<T>
where
    T: Real,
    C: Controller<10, T, Command = Forces3<T>>,
    S: FnMut(&SteerSample3<'_, C, T>),
{
    let vehicle = *plant.vehicle();
    let alloc = Allocation::new(vehicle);
    let current: Vector3<T> = vehicle.current;
    let mut x = *x0;
    let mut x15 = State15::zeros();
    let mut x10 = five_dof(&x);
    match plant {
        SteeredPlant3::Actuated(a) => x15 = a.initial(&x, positions0),
        SteeredPlant3::Reduced(_) => x = six_of_five(&x10),
        SteeredPlant3::SixDof(_) => {}
    }
    let imu = controller.uses_rates();
    let mut held = Actuators::default();
    let mut failure = None;
    let mut samples = 0;
    for k in 0..=cfg.steps {
        let t = T::from_count(k) * cfg.dt;
        let finite = match plant {
            SteeredPlant3::Actuated(_) => x15.iter().all(|v| v.is_finite()),
            _ => x.iter().all(|v| v.is_finite()),
        };
        if !finite {
            failure = Some(Failure {
                step: k,
                t,
                error: RunError::NonFiniteState,
            });
            break;
        }
        if !matches!(plant, SteeredPlant3::Reduced(_)) {
            if let Err(error) = vehicle.body().check_attitude(&x) {
                failure = Some(Failure { step: k, t, error });
                break;
            }
        }
        if imu {
            let d10 = match plant {
                SteeredPlant3::SixDof(v) => five_dof(&v.derivative(t, &x, &held)),
                SteeredPlant3::Actuated(a) => {
                    let d = a.derivative(t, &x15, &held);
                    five_dof(&d.fixed_rows::<12>(0).into_owned())
                }
                SteeredPlant3::Reduced(r) => r.derivative(t, &x10, &held),
            };
            controller.observe_rates(&d10);
        }
        // The velocity through the water: the allocation's, and the one a
        // 3-D law's kinetic layer (and a "water" kinematic layer) acts on
        // (SPEC §13), handed to it before the tick as in sim::run.
        let nu_r = match plant {
            SteeredPlant3::Reduced(r) => r.relative_velocity(&x10).1,
            _ => vehicle.body().relative_velocity(&x, &current),
        };
        controller.observe_water_velocity(&[nu_r[0], nu_r[1], nu_r[2]]);
        let (demand, diagnostics) = match controller.step(&x10, cfg.dt) {
            Ok(out) => out,
            Err(error) => {
                failure = Some(Failure { step: k, t, error });
                break;
            }
        };
        let allocated = alloc.allocate3(&nu_r, &demand);
        controller.observe_applied(&demand, &allocated.achieved);
        let cmd = allocated.actuators;
        let positions = match plant {
            SteeredPlant3::Actuated(a) => {
                // The channels without a time constant take the command at once.
                let mut held15 = x15;
                a.hold(&mut held15, &cmd);
                Actuated::positions(&held15)
            }
            _ => vehicle.applied(&cmd),
        };
        sink(&SteerSample3 {
            k,
            t,
            state: &x,
            positions: &positions,
            demand: &demand,
            allocated: &allocated,
            diagnostics: &diagnostics,
            controller,
        });
        samples += 1;
        if k < cfg.steps {
            match plant {
                SteeredPlant3::SixDof(v) => x = v.step(t, &x, &cmd, cfg.dt, cfg.substeps),
                SteeredPlant3::Actuated(a) => {
                    x15 = a.step(t, &x15, &cmd, cfg.dt, cfg.substeps);
                    x = x15.fixed_rows::<12>(0).into_owned();
                }
                SteeredPlant3::Reduced(r) => {
                    x10 = r.step(t, &x10, &cmd, cfg.dt, cfg.substeps);
                    x = six_of_five(&x10);
                }
            }
            if !matches!(plant, SteeredPlant3::Reduced(_)) {
                x10 = five_dof(&x);
            }
            held = cmd;
        }
    }
    Outcome { samples, failure }
}
