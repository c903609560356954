//! Nothing allocates in a control tick or an RK4 step: a counting global
//! allocator (test-only; the core itself forbids `unsafe`) watches a few
//! thousand ticks of each controller, and of a whole `sim::run` whose sink
//! writes into preallocated buffers.

use auv_core::control::{Backstepping, Controller, Gains2, Kinematic};
use auv_core::model::{Infante, KinematicInfante, Plant};
use auv_core::path::{Circle, Path2, Polynomial, Spline2};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;
// Per-thread count, so tests running in parallel do not see each other.
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = f();
    (ALLOCATIONS.with(Cell::get) - before, r)
}

#[test]
fn control_ticks_and_rk4_do_not_allocate() {
    let plant = Infante::infante();
    let spline: Path2 = Spline2::new(&[[0.0, 0.0], [30.0, 5.0], [60.0, 0.0], [90.0, -10.0]])
        .unwrap()
        .into();
    for path in [
        Polynomial::table_i().into(),
        Circle::new([0.0, 0.0], 20.0, false).unwrap().into(),
        spline,
    ] {
        let mut dynamic = Backstepping::new(plant, path.clone(), Gains2::LS07, 0.0).unwrap();
        let mut kin = Kinematic::new(plant, path, Gains2::LS07, 0.0).unwrap();
        let kplant = KinematicInfante(plant);
        let (n, ok) = count(|| {
            let mut x = Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0);
            let mut xk = x;
            let mut ok = true;
            for _ in 0..2000 {
                let (f, _) = dynamic.step(&x, 0.01).unwrap();
                x = plant.step(0.0, &x, &f, 0.01, 2);
                let (c, _) = kin.step(&xk, 0.01).unwrap();
                xk = kplant.step(0.0, &xk, &c, 0.01, 1);
                ok &= x.iter().chain(xk.iter()).all(|v| v.is_finite());
            }
            ok
        });
        assert!(ok);
        assert_eq!(n, 0, "{n} allocations in 2000 ticks");
    }
}

#[test]
fn simulation_loop_does_not_allocate() {
    let plant = Infante::infante();
    let mut ctrl =
        Backstepping::new(plant, Path2::from(Polynomial::table_i()), Gains2::LS07, 0.0).unwrap();
    let cfg = SimConfig::new(0.01, 50.0, 1).unwrap();
    let mut y1 = vec![0.0; cfg.samples()];
    let (n, out) = count(|| {
        run(
            &plant,
            &mut ctrl,
            &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
            &cfg,
            |s| y1[s.k] = s.diagnostics.y1,
        )
    });
    assert!(out.failure.is_none());
    assert_eq!(out.samples, cfg.samples());
    assert_eq!(n, 0);
    assert!(y1[cfg.steps].abs() < 0.1);
}
