//! The C API's contract, exercised from Rust: statuses for NULL, misaligned,
//! uninitialised and unconfigured storage; configuration rejected with the
//! parameter named and the previous configuration kept; steps identical to
//! the core's; reset back to the initial state; the fault policy (hold,
//! stale, recovered, bumpless start, anti-windup) identical to the core's
//! `Supervisor`, in f32 and f64.
use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{
    AdaptiveFuzzy, Backstepping, Controller, FaultPolicy, FuzzyConfig, Gains2, Los, LosConfig,
    LosGuidance, Robust, RobustConfig, Status, Supervisor,
};
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Forces2, Forces3, Infante, Plant};
use auv_core::path::{Line3, Polynomial};
use auv_ffi::*;
use nalgebra::{SVector, Vector6};
use std::ffi::CStr;
use std::mem::MaybeUninit;

const X0: [f64; 6] = [-20.0, 30.0, 0.0, 0.5, 0.0, 0.0];
const X0_3: [f64; 10] = [10.0, 10.0, 55.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0];

fn field(p: *const std::ffi::c_char) -> String {
    // SAFETY: the API returns a NUL-terminated string.
    unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned()
}

fn dynamic_default() -> AuvDynamicConfigF64 {
    let mut cfg = MaybeUninit::uninit();
    // SAFETY: a valid out pointer.
    let status = unsafe { auv_dynamic_f64_default_config(cfg.as_mut_ptr()) };
    assert_eq!(status, AUV_OK);
    // SAFETY: written by the call above.
    unsafe { cfg.assume_init() }
}

fn new_dynamic(cfg: &AuvDynamicConfigF64) -> Box<AuvDynamicF64> {
    let mut c = Box::new(AuvDynamicF64 {
        opaque: [0; AUV_DYNAMIC_F64_WORDS],
    });
    // SAFETY: valid, exclusive storage and config.
    unsafe {
        assert_eq!(auv_dynamic_f64_init(&mut *c), AUV_OK);
        assert_eq!(auv_dynamic_f64_configure(&mut *c, cfg), AUV_OK);
    }
    c
}

#[test]
fn storage_errors_are_statuses() {
    let cfg = dynamic_default();
    let mut cmd = AuvForces2F64::default();
    // SAFETY: every pointer is NULL, or valid storage (possibly uninitialised
    // for the API, which is what is tested).
    unsafe {
        assert_eq!(auv_dynamic_f64_init(std::ptr::null_mut()), AUV_E_NULL);
        assert_eq!(
            auv_dynamic_f64_configure(std::ptr::null_mut(), &cfg),
            AUV_E_NULL
        );
        let mut words = vec![0u64; AUV_DYNAMIC_F64_WORDS + 1];
        // Never initialised: refused.
        let c = words.as_mut_ptr().cast::<AuvDynamicF64>();
        assert_eq!(auv_dynamic_f64_configure(c, &cfg), AUV_E_UNINIT);
        // Misaligned by 4 bytes: refused.
        let odd = words
            .as_mut_ptr()
            .cast::<u8>()
            .add(4)
            .cast::<AuvDynamicF64>();
        assert_eq!(auv_dynamic_f64_init(odd), AUV_E_ALIGN);
        // Initialised, not configured.
        assert_eq!(auv_dynamic_f64_init(c), AUV_OK);
        assert_eq!(
            auv_dynamic_f64_step(c, X0.as_ptr(), 0.01, &mut cmd, std::ptr::null_mut()),
            AUV_E_NOT_CONFIGURED
        );
        assert_eq!(auv_dynamic_f64_reset(c), AUV_E_NOT_CONFIGURED);
        // Another kind of object is not this one.
        assert_eq!(auv_robust_f64_reset(c.cast()), AUV_E_UNINIT);
        assert_eq!(auv_dynamic_f64_configure(c, std::ptr::null()), AUV_E_NULL);
        assert_eq!(auv_dynamic_f64_configure(c, &cfg), AUV_OK);
        // No measurement is not an error but a held command (the fault
        // policy; tested below).
        assert_eq!(
            auv_dynamic_f64_step(c, std::ptr::null(), 0.01, &mut cmd, std::ptr::null_mut()),
            AUV_HOLD
        );
        assert_eq!(
            auv_dynamic_f64_step(
                c,
                X0.as_ptr(),
                0.01,
                std::ptr::null_mut(),
                std::ptr::null_mut()
            ),
            AUV_E_NULL
        );
        assert_eq!(
            auv_dynamic_f64_step(c, X0.as_ptr(), 0.0, &mut cmd, std::ptr::null_mut()),
            AUV_E_TIME_STEP
        );
        assert_eq!(
            field(auv_status_name(AUV_E_CONFIG)),
            "configuration parameter rejected"
        );
        assert_eq!(field(auv_status_name(9999)), "unknown status");
    }
}

#[test]
fn rejected_configuration_keeps_the_previous_one() {
    let cfg = dynamic_default();
    let mut c = new_dynamic(&cfg);
    let reference = new_dynamic(&cfg);
    let mut bad = cfg;
    bad.gains.k1 = f64::NAN;
    let mut bad_model = cfg;
    bad_model.model.m = -1.0;
    let mut bad_path = cfg;
    bad_path.path.n_coeffs = 17;
    let (mut a, mut b) = (AuvForces2F64::default(), AuvForces2F64::default());
    // SAFETY: valid storage and pointers.
    unsafe {
        for (cfg, name) in [
            (bad, "k1"),
            (bad_model, "model.m"),
            (bad_path, "path.n_coeffs"),
        ] {
            assert_eq!(auv_dynamic_f64_configure(&mut *c, &cfg), AUV_E_CONFIG);
            assert_eq!(field(auv_dynamic_f64_error_field(&*c)), name);
        }
        let mut reference = reference;
        for _ in 0..50 {
            let n = std::ptr::null_mut();
            assert_eq!(
                auv_dynamic_f64_step(&mut *c, X0.as_ptr(), 0.01, &mut a, n),
                AUV_OK
            );
            assert_eq!(
                auv_dynamic_f64_step(&mut *reference, X0.as_ptr(), 0.01, &mut b, n),
                AUV_OK
            );
            assert_eq!(a, b);
        }
        // A successful configure clears the name.
        assert_eq!(auv_dynamic_f64_configure(&mut *c, &cfg), AUV_OK);
        assert_eq!(field(auv_dynamic_f64_error_field(&*c)), "");
    }
}

/// A closed loop through the API, against the same loop on the core's types.
#[test]
fn dynamic_steps_are_the_core_steps_and_reset_restarts() {
    let cfg = dynamic_default();
    let mut c = new_dynamic(&cfg);
    let plant = Infante::infante();
    let mut core = Backstepping::new(plant, Polynomial::table_i(), Gains2::LS07, 0.0).unwrap();
    let mut p = Box::new(AuvInfanteF64 {
        opaque: [0; AUV_INFANTE_F64_WORDS],
    });
    let mut params = AuvInfanteParamsF64::default();
    let mut first = AuvForces2F64::default();
    // SAFETY: valid storage and pointers.
    unsafe {
        assert_eq!(auv_infante_f64_default_params(&mut params), AUV_OK);
        assert_eq!(auv_infante_f64_init(&mut *p), AUV_OK);
        assert_eq!(auv_infante_f64_configure(&mut *p, &params), AUV_OK);
        let mut x = X0;
        let mut xc = Vector6::from(X0);
        let mut diag = AuvDiagnostics2F64::default();
        for k in 0..300 {
            let mut cmd = AuvForces2F64::default();
            assert_eq!(
                auv_dynamic_f64_step(&mut *c, x.as_ptr(), 0.01, &mut cmd, &mut diag),
                AUV_OK
            );
            let (want, d) = core.step(&xc, 0.01).unwrap();
            assert_eq!(Forces2::from(cmd), want, "tick {k}");
            assert_eq!(diag.y1, d.y1);
            assert_eq!(
                auv_infante_f64_step(&*p, x.as_mut_ptr(), &cmd, 0.01, 1),
                AUV_OK
            );
            xc = plant.step(0.0, &xc, &want, 0.01, 1);
            assert_eq!(Vector6::from(x), xc);
            if k == 0 {
                first = cmd;
            }
        }
        let mut read = AuvDiagnostics2F64::default();
        assert_eq!(auv_dynamic_f64_diagnostics(&*c, &mut read), AUV_OK);
        assert_eq!((read, read.ticks), (diag, 300));
        assert_eq!(auv_dynamic_f64_reset(&mut *c), AUV_OK);
        let mut again = AuvForces2F64::default();
        let n = std::ptr::null_mut();
        assert_eq!(
            auv_dynamic_f64_step(&mut *c, X0.as_ptr(), 0.01, &mut again, n),
            AUV_OK
        );
        assert_eq!(again, first);
        // A plant step that diverges leaves the state alone.
        let mut huge = [0.0, 0.0, 0.0, 1e300, 0.0, 0.0];
        let cmd = AuvForces2F64 { f: 0.0, gamma: 0.0 };
        assert_eq!(
            auv_infante_f64_step(&*p, huge.as_mut_ptr(), &cmd, 0.01, 1),
            AUV_E_NON_FINITE_STATE
        );
        assert_eq!(huge[3], 1e300);
    }
}

#[test]
fn robust_steps_are_the_core_steps() {
    let mut cfg = MaybeUninit::uninit();
    let mut c = Box::new(AuvRobustF64 {
        opaque: [0; AUV_ROBUST_F64_WORDS],
    });
    let model = Infante::infante();
    let core_cfg = RobustConfig::new(
        Gains2 {
            u_d: 2.0,
            ..Gains2::LS07
        },
        LJ08_Q_BOUNDS,
        DEFAULT_LAMBDA_P,
        DEFAULT_LAMBDA_D,
    );
    let mut core = Robust::new(model, Polynomial::table_i(), core_cfg, 0.0).unwrap();
    // SAFETY: valid storage and pointers.
    unsafe {
        assert_eq!(auv_robust_f64_default_config(cfg.as_mut_ptr()), AUV_OK);
        let cfg = cfg.assume_init();
        assert_eq!(auv_robust_f64_init(&mut *c), AUV_OK);
        let mut bad = cfg;
        bad.q_bounds[2] = [0.5, 1.5];
        assert_eq!(auv_robust_f64_configure(&mut *c, &bad), AUV_E_CONFIG);
        assert_eq!(field(auv_robust_f64_error_field(&*c)), "q3");
        bad = cfg;
        bad.variant = 7;
        assert_eq!(auv_robust_f64_configure(&mut *c, &bad), AUV_E_CONFIG);
        assert_eq!(field(auv_robust_f64_error_field(&*c)), "variant");
        assert_eq!(auv_robust_f64_configure(&mut *c, &cfg), AUV_OK);
        let mut x = Vector6::from(X0);
        let mut diag = AuvRobustDiagnosticsF64::default();
        for k in 0..300 {
            let mut cmd = AuvForces2F64::default();
            let xa: [f64; 6] = x.into();
            assert_eq!(
                auv_robust_f64_step(&mut *c, xa.as_ptr(), 0.01, &mut cmd, &mut diag),
                AUV_OK
            );
            let (want, _) = core.step(&x, 0.01).unwrap();
            assert_eq!(Forces2::from(cmd), want, "tick {k}");
            assert_eq!(diag.p_hat, core.p_hat());
            x = model.step(0.0, &x, &want, 0.01, 1);
        }
        assert!(
            diag.switches.iter().sum::<u64>() > 0,
            "q-hat never switched: {diag:?}"
        );
    }
}

#[test]
fn fuzzy_and_do_pan_steps_are_the_core_steps() {
    let mut cfg = MaybeUninit::uninit();
    let mut pcfg = MaybeUninit::uninit();
    let mut c = Box::new(AuvFuzzyF64 {
        opaque: [0; AUV_FUZZY_F64_WORDS],
    });
    let mut p = Box::new(AuvDoPanF64 {
        opaque: [0; AUV_DO_PAN_F64_WORDS],
    });
    let line = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0]).unwrap();
    let mut core = AdaptiveFuzzy::new(line, FuzzyConfig::PRACTICAL, 10.0).unwrap();
    let plant = DoPanPlant::new(DoPan::do_pan(), Disturbance::Z21 { sudden: false }).unwrap();
    // SAFETY: valid storage and pointers.
    unsafe {
        assert_eq!(auv_fuzzy_f64_default_config(cfg.as_mut_ptr()), AUV_OK);
        let mut cfg = cfg.assume_init();
        cfg.varpi0 = 10.0;
        assert_eq!(auv_do_pan_f64_default_config(pcfg.as_mut_ptr()), AUV_OK);
        let pcfg = pcfg.assume_init();
        assert_eq!(auv_fuzzy_f64_init(&mut *c), AUV_OK);
        let mut bad = cfg;
        bad.path.direction = [0.0; 3];
        assert_eq!(auv_fuzzy_f64_configure(&mut *c, &bad), AUV_E_CONFIG);
        assert_eq!(field(auv_fuzzy_f64_error_field(&*c)), "path.direction");
        assert_eq!(auv_fuzzy_f64_configure(&mut *c, &cfg), AUV_OK);
        assert_eq!(auv_do_pan_f64_init(&mut *p), AUV_OK);
        let mut bad_p = pcfg;
        bad_p.disturbance = 9;
        assert_eq!(auv_do_pan_f64_configure(&mut *p, &bad_p), AUV_E_CONFIG);
        assert_eq!(field(auv_do_pan_f64_error_field(&*p)), "disturbance");
        assert_eq!(auv_do_pan_f64_configure(&mut *p, &pcfg), AUV_OK);
        let mut x = X0_3;
        let mut xc = SVector::<f64, 10>::from(X0_3);
        let mut diag = AuvFuzzyDiagnosticsF64::default();
        for k in 0..400 {
            let t = k as f64 * 0.05;
            let mut cmd = AuvForces3F64::default();
            let mut applied = AuvForces3F64::default();
            assert_eq!(
                auv_fuzzy_f64_step(&mut *c, x.as_ptr(), 0.05, &mut cmd, &mut diag),
                AUV_OK
            );
            let (want, d) = core.step(&xc, 0.05).unwrap();
            assert_eq!(Forces3::from(cmd), want, "tick {k}");
            assert_eq!(diag.d_e, [d.kin.xe, d.kin.ye, d.kin.ze]);
            let st = auv_do_pan_f64_step(&*p, t, x.as_mut_ptr(), &cmd, 0.05, 1, &mut applied);
            assert_eq!(st, AUV_OK);
            xc = plant.step(t, &xc, &want, 0.05, 1);
            assert_eq!(SVector::<f64, 10>::from(x), xc);
            assert_eq!(Forces3::from(applied), plant.applied(&want));
        }
        // 20 s of the Z21 Case 1 start: on the line within 0.5 m.
        assert!(
            diag.d_e[1].abs() < 0.5 && diag.d_e[2].abs() < 0.5,
            "{diag:?}"
        );
    }
}

/// In a current (0.3 m/s across the Z21 Case 1 line) the C fuzzy controller
/// fed the plant's velocity through the water before each step
/// (`auv_do_pan_f64_water_velocity`, then `auv_fuzzy_f64_observe_water_velocity`)
/// gives the core's `sim::run` commands bit for bit; without it the commands
/// differ (the state's ground velocity in both layers). A non-finite ν_r is
/// refused and not kept; NULL is `AUV_E_NULL`.
#[test]
fn fuzzy_in_a_current_takes_the_water_velocity() {
    let mut cfg = MaybeUninit::uninit();
    let mut pcfg = MaybeUninit::uninit();
    let new = || {
        Box::new(AuvFuzzyF64 {
            opaque: [0; AUV_FUZZY_F64_WORDS],
        })
    };
    let (mut fed, mut blind) = (new(), new());
    let mut p = Box::new(AuvDoPanF64 {
        opaque: [0; AUV_DO_PAN_F64_WORDS],
    });
    let current = [0.0, 0.3, 0.0];
    let plant =
        DoPanPlant::new(DoPan::do_pan(), Disturbance::Current { velocity: current }).unwrap();
    let line = Line3::new([0.0, 5.0, 50.0], [1.0, 0.0, 0.0]).unwrap();
    let mut core = AdaptiveFuzzy::new(line, FuzzyConfig::PRACTICAL, 10.0).unwrap();
    // SAFETY: valid storage and pointers.
    unsafe {
        assert_eq!(auv_fuzzy_f64_default_config(cfg.as_mut_ptr()), AUV_OK);
        let mut cfg = cfg.assume_init();
        cfg.varpi0 = 10.0;
        for c in [&mut fed, &mut blind] {
            assert_eq!(auv_fuzzy_f64_init(&mut **c), AUV_OK);
            assert_eq!(auv_fuzzy_f64_configure(&mut **c, &cfg), AUV_OK);
        }
        assert_eq!(auv_do_pan_f64_default_config(pcfg.as_mut_ptr()), AUV_OK);
        let mut pcfg = pcfg.assume_init();
        pcfg.disturbance = AUV_DISTURBANCE_CURRENT;
        pcfg.current = current;
        assert_eq!(auv_do_pan_f64_init(&mut *p), AUV_OK);
        assert_eq!(auv_do_pan_f64_configure(&mut *p, &pcfg), AUV_OK);
        let bad = [f64::NAN, 0.0, 0.0];
        assert_eq!(
            auv_fuzzy_f64_observe_water_velocity(&mut *fed, bad.as_ptr()),
            AUV_E_NON_FINITE_STATE
        );
        assert_eq!(
            auv_fuzzy_f64_observe_water_velocity(&mut *fed, std::ptr::null()),
            AUV_E_NULL
        );
        let mut x = X0_3;
        let mut xc = SVector::<f64, 10>::from(X0_3);
        let mut apart = 0.0f64;
        for k in 0..400 {
            let t = k as f64 * 0.05;
            let mut nu_r = [0.0; 3];
            assert_eq!(
                auv_do_pan_f64_water_velocity(&*p, t, x.as_ptr(), nu_r.as_mut_ptr()),
                AUV_OK
            );
            assert_eq!(Some(nu_r), plant.water_velocity(t, &xc));
            assert_eq!(
                auv_fuzzy_f64_observe_water_velocity(&mut *fed, nu_r.as_ptr()),
                AUV_OK
            );
            let (mut cmd, mut other) = (AuvForces3F64::default(), AuvForces3F64::default());
            let null = std::ptr::null_mut();
            assert_eq!(
                auv_fuzzy_f64_step(&mut *fed, x.as_ptr(), 0.05, &mut cmd, null),
                AUV_OK
            );
            assert_eq!(
                auv_fuzzy_f64_step(&mut *blind, x.as_ptr(), 0.05, &mut other, null),
                AUV_OK
            );
            core.observe_water_velocity(&nu_r);
            let (want, _) = core.step(&xc, 0.05).unwrap();
            assert_eq!(Forces3::from(cmd), want, "tick {k}");
            apart = apart.max((other.tau_r - cmd.tau_r).abs());
            let st =
                auv_do_pan_f64_step(&*p, t, x.as_mut_ptr(), &cmd, 0.05, 1, std::ptr::null_mut());
            assert_eq!(st, AUV_OK);
            xc = plant.step(t, &xc, &want, 0.05, 1);
            assert_eq!(SVector::<f64, 10>::from(x), xc);
        }
        assert!(apart > 1.0, "without ν_r the yaw moment differs: {apart}");
    }
}

/// After a measurement gap beyond `gap_limit` (the default 0.5 s) the C
/// fuzzy controller recovers: the recovered tick's target is the foot of the
/// normal from the vehicle on the Z21 Case 1 line (ϖ = x, the arc length
/// from (0, 5, 50), x_e = 0), 4 m ahead of where the target was when the
/// measurements stopped (before issue 10's 3-D recovery the status read
/// recovered and the target stayed behind).
#[test]
fn fuzzy_recovers_the_target_after_a_gap() {
    let mut cfg = MaybeUninit::uninit();
    let mut c = Box::new(AuvFuzzyF64 {
        opaque: [0; AUV_FUZZY_F64_WORDS],
    });
    let plant = DoPanPlant::new(DoPan::do_pan(), Disturbance::None).unwrap();
    let dt = 0.05;
    // SAFETY: valid storage and pointers (NULL where the API allows it).
    unsafe {
        assert_eq!(auv_fuzzy_f64_default_config(cfg.as_mut_ptr()), AUV_OK);
        let mut cfg = cfg.assume_init();
        cfg.timeout = 2.0;
        assert_eq!(auv_fuzzy_f64_init(&mut *c), AUV_OK);
        assert_eq!(auv_fuzzy_f64_configure(&mut *c, &cfg), AUV_OK);
        let mut x = SVector::<f64, 10>::from(X0_3);
        let mut diag = AuvFuzzyDiagnosticsF64::default();
        let mut before = f64::NAN;
        for k in 0..260 {
            let gap = (200..220).contains(&k);
            let mut cmd = AuvForces3F64::default();
            let p = if gap { std::ptr::null() } else { x.as_ptr() };
            let st = auv_fuzzy_f64_step(&mut *c, p, dt, &mut cmd, &mut diag);
            match k {
                200 => before = diag.varpi,
                220 => {
                    assert_eq!(st, AUV_RECOVERED);
                    assert!(diag.d_e[0].abs() < 1e-9, "x_e = {}", diag.d_e[0]);
                    assert!(
                        (diag.varpi - x[0]).abs() < 1e-9,
                        "{} vs {}",
                        diag.varpi,
                        x[0]
                    );
                    assert!(diag.varpi - before > 3.5, "{} vs {before}", diag.varpi);
                }
                _ if gap => assert_eq!(st, AUV_HOLD, "tick {k}"),
                _ => assert_eq!(st, AUV_OK, "tick {k}"),
            }
            x = plant.step(k as f64 * dt, &x, &Forces3::from(cmd), dt, 1);
        }
        // And on the line again.
        assert!(diag.d_e.iter().all(|e| e.abs() < 0.5), "{diag:?}");
    }
}

/// The f32 API is the core's f32 controller, and an f32 block is not an f64 one.
#[test]
fn f32_dynamic_steps_are_the_core_f32_steps() {
    let mut cfg = MaybeUninit::uninit();
    let mut c = Box::new(AuvDynamicF32 {
        opaque: [0; AUV_DYNAMIC_F32_WORDS],
    });
    let plant = Infante::<f32>::new(auv_core::model::InfanteParams::INFANTE.cast()).unwrap();
    let path = Polynomial::<f32>::new(
        &[0.0, 0.866, -0.02, 1e-5, 1.5e-6],
        &[0.0, 0.5, -5e-4, 1e-5, 1e-7],
    )
    .unwrap();
    let mut core = Backstepping::new(plant, path, Gains2::LS07.cast(), 0.0).unwrap();
    // SAFETY: valid storage and pointers.
    unsafe {
        assert_eq!(auv_dynamic_f32_default_config(cfg.as_mut_ptr()), AUV_OK);
        let cfg = cfg.assume_init();
        assert_eq!(auv_dynamic_f32_init(&mut *c), AUV_OK);
        assert_eq!(auv_dynamic_f32_configure(&mut *c, &cfg), AUV_OK);
        assert_eq!(
            auv_dynamic_f64_reset((&mut *c as *mut AuvDynamicF32).cast()),
            AUV_E_UNINIT
        );
        let mut x: nalgebra::Vector6<f32> = nalgebra::Vector6::from(X0.map(|v| v as f32));
        for k in 0..300 {
            let mut cmd = AuvForces2F32::default();
            let xa: [f32; 6] = x.into();
            let st =
                auv_dynamic_f32_step(&mut *c, xa.as_ptr(), 0.01, &mut cmd, std::ptr::null_mut());
            assert_eq!(st, AUV_OK);
            let (want, _) = core.step(&x, 0.01).unwrap();
            assert_eq!(Forces2::from(cmd), want, "tick {k}");
            x = plant.step(0.0, &x, &want, 0.01, 1);
        }
        assert!(x.iter().all(|v| v.is_finite()));
    }
}

/// The C status of a core tick status.
fn c_status(s: Status) -> u32 {
    match s {
        Status::Ok => AUV_OK,
        Status::Hold => AUV_HOLD,
        Status::Stale => AUV_STALE,
        Status::Recovered => AUV_RECOVERED,
    }
}

/// The fault policy of the C API against the core's `Supervisor` around the
/// same controller, for one controller and precision: a NULL and a NaN
/// measurement hold the last command and leave the states untouched (the
/// next valid tick equals the supervisor's, which saw the same gap); past
/// the timeout the safe command (stale); after a gap the controller
/// recovers; dt ≤ 0 or NaN is an error that changes nothing; a bad policy
/// is rejected by name keeping the previous configuration; reset, the
/// bumpless start and the applied command act as the core's.
macro_rules! fault_policy_test {
    ($test:ident, $T:ty, $N:literal, $x0:expr, $Block:ident, $words:ident, $Cmd:ident,
     $default:ident, $init:ident, $configure:ident, $step:ident, $reset:ident,
     $observe:ident, $start:ident, $error_field:ident, $core:expr, $safe:expr, $tweak:expr, $fld:ident) => {
        #[test]
        fn $test() {
            type T = $T;
            let dt: T = 0.01;
            // Timeout 5.5 ticks, gap limit 3.5 ticks: two missing ticks hold
            // and the next is ordinary; six go stale, and the next recovers.
            let policy = FaultPolicy::new(0.055 as T, 0.035 as T, $safe).unwrap();
            let sup = std::cell::RefCell::new(Supervisor::new($core, policy));
            let mut c = Box::new($Block {
                opaque: [0; $words],
            });
            let cp: *mut $Block = &mut *c;
            let mut cfg = MaybeUninit::uninit();
            let n = std::ptr::null_mut();
            // The measurement at tick k: the start, drifting.
            let meas = |k: usize| -> [T; $N] {
                let mut x: [T; $N] = $x0;
                x[0] += 0.02 * k as T;
                x[1] -= 0.01 * k as T;
                x
            };
            // SAFETY: valid storage and pointers (NULL where the API allows it).
            unsafe {
                assert_eq!($default(cfg.as_mut_ptr()), AUV_OK);
                let mut cfg = cfg.assume_init();
                $tweak(&mut cfg);
                cfg.timeout = 0.055;
                cfg.gap_limit = 0.035;
                cfg.safe_command = $safe.into();
                assert_eq!($init(cp), AUV_OK);
                assert_eq!($configure(cp, &cfg), AUV_OK);
                let mut k = 0;
                // One tick through both; `x` None: NULL; the API's status is
                // the supervisor's and the command the same bits.
                let mut tick = |x: Option<[T; $N]>, dt: T| -> (u32, $Cmd) {
                    let mut cmd = $Cmd::default();
                    let p = x.as_ref().map_or(std::ptr::null(), |x| x.as_ptr());
                    let st = $step(cp, p, dt, &mut cmd, n);
                    let want = sup
                        .borrow_mut()
                        .step(x.map(SVector::from).as_ref(), dt)
                        .unwrap();
                    assert_eq!(st, c_status(want.status), "tick {k}");
                    assert_eq!(cmd, want.command.into(), "tick {k}");
                    k += 1;
                    (st, cmd)
                };
                for i in 0..20 {
                    assert_eq!(tick(Some(meas(i)), dt).0, AUV_OK);
                }
                let (_, last) = tick(Some(meas(20)), dt);
                // NULL, then NaN: the last command held.
                assert_eq!(tick(None, dt), (AUV_HOLD, last));
                let mut bad_x = meas(21);
                bad_x[2] = T::NAN;
                assert_eq!(tick(Some(bad_x), dt), (AUV_HOLD, last));
                // States untouched: the next valid tick is the supervisor's.
                assert_eq!(tick(Some(meas(22)), dt).0, AUV_OK);
                // Six missing ticks: five held, then the safe command.
                for _ in 0..5 {
                    assert_eq!(tick(None, dt).0, AUV_HOLD);
                }
                assert_eq!(tick(None, dt), (AUV_STALE, $safe.into()));
                // A valid measurement after the gap: recovered.
                assert_eq!(tick(Some(meas(29)), dt).0, AUV_RECOVERED);
                assert_eq!(tick(Some(meas(30)), dt).0, AUV_OK);
                // An invalid time step is an error that changes nothing.
                for bad_dt in [0.0, -dt, T::NAN, T::INFINITY] {
                    let mut cmd = $Cmd::default();
                    let x = meas(31);
                    assert_eq!($step(cp, x.as_ptr(), bad_dt, &mut cmd, n), AUV_E_TIME_STEP);
                    assert_eq!(cmd, $Cmd::default());
                }
                assert_eq!(tick(Some(meas(31)), dt).0, AUV_OK);
                // A bad policy is rejected by name; the previous one is kept.
                let mut bad = cfg;
                bad.timeout = -1.0;
                let mut bad_gap = cfg;
                bad_gap.gap_limit = T::NAN;
                let mut bad_safe = cfg;
                let mut inf_cmd = bad_safe.safe_command;
                inf_cmd.$fld = T::INFINITY;
                bad_safe.safe_command = inf_cmd;
                for (cfg, name) in [
                    (bad, "timeout"),
                    (bad_gap, "gap_limit"),
                    (bad_safe, "safe_command"),
                ] {
                    assert_eq!($configure(cp, &cfg), AUV_E_CONFIG);
                    assert_eq!(field($error_field(cp)), name);
                }
                assert_eq!(tick(Some(meas(32)), dt).0, AUV_OK);
                for _ in 0..6 {
                    tick(None, dt);
                }
                assert_eq!(tick(None, dt), (AUV_STALE, $safe.into()));
                // Anti-windup: the applied command (here half the commanded
                // one) reaches the controller as the core's does.
                let (_, cmd) = tick(Some(meas(40)), dt);
                let half = |v: T| 0.5 * v;
                let mut applied = cmd;
                applied.$fld = half(applied.$fld);
                assert_eq!($observe(cp, &cmd, &applied), AUV_OK);
                sup.borrow_mut()
                    .observe_applied(&cmd.into(), &applied.into());
                assert_eq!(tick(Some(meas(41)), dt).0, AUV_OK);
                // Bumpless start: the held command is the applied one.
                let x = meas(50);
                assert_eq!($start(cp, x.as_ptr(), &applied), AUV_OK);
                sup.borrow_mut()
                    .start_from(&SVector::from(x), applied.into())
                    .unwrap();
                assert_eq!(tick(None, dt), (AUV_HOLD, applied));
                assert_eq!(tick(Some(meas(51)), dt).0, AUV_OK);
                let mut bad_x = meas(52);
                bad_x[0] = T::NAN;
                assert_eq!($start(cp, bad_x.as_ptr(), &applied), AUV_E_NON_FINITE_STATE);
                assert_eq!(tick(Some(meas(52)), dt).0, AUV_OK);
                // Reset: back to the start for both.
                assert_eq!($reset(cp), AUV_OK);
                sup.borrow_mut().reset();
                assert_eq!(tick(None, dt), (AUV_HOLD, $safe.into()));
                for i in 0..5 {
                    assert_eq!(tick(Some(meas(i)), dt).0, AUV_OK);
                }
            }
        }
    };
}

fn dynamic_core_f64() -> Backstepping<Polynomial, f64> {
    Backstepping::new(Infante::infante(), Polynomial::table_i(), Gains2::LS07, 0.0).unwrap()
}

fn table_i_f32() -> Polynomial<f32> {
    Polynomial::<f32>::new(
        &[0.0, 0.866, -0.02, 1e-5, 1.5e-6],
        &[0.0, 0.5, -5e-4, 1e-5, 1e-7],
    )
    .unwrap()
}

fn infante_f32() -> Infante<f32> {
    Infante::<f32>::new(auv_core::model::InfanteParams::INFANTE.cast()).unwrap()
}

fn dynamic_core_f32() -> Backstepping<Polynomial<f32>, f32> {
    Backstepping::new(infante_f32(), table_i_f32(), Gains2::LS07.cast(), 0.0).unwrap()
}

fn robust_config<T: auv_core::Real>(anti_windup: bool) -> RobustConfig<T> {
    let gains = Gains2 {
        u_d: 2.0,
        ..Gains2::LS07
    };
    let mut cfg = RobustConfig::new(
        gains.cast(),
        LJ08_Q_BOUNDS.map(auv_core::cast_array),
        auv_core::cast_array(DEFAULT_LAMBDA_P),
        auv_core::cast_array(DEFAULT_LAMBDA_D),
    );
    cfg.anti_windup = anti_windup;
    cfg
}

fn fuzzy_core<T: auv_core::Real>() -> AdaptiveFuzzy<Line3<T>, T> {
    let line = Line3::new([0.0, 5.0, 50.0].map(T::c), [1.0, 0.0, 0.0].map(T::c)).unwrap();
    AdaptiveFuzzy::new(line, FuzzyConfig::PRACTICAL.cast(), T::c(0.0)).unwrap()
}

fn no_tweak<C>(_: &mut C) {}

/// The robust controller without anti-windup (`anti_windup` = 0): the
/// applied command is then ignored, as by the core's unprotected law.
fn robust_no_anti_windup<T: auv_core::Real>(cfg: &mut AuvRobustConfig<T>) {
    cfg.anti_windup = 0;
}

fault_policy_test!(
    dynamic_f64_fault_policy_is_the_supervisors,
    f64,
    6,
    X0,
    AuvDynamicF64,
    AUV_DYNAMIC_F64_WORDS,
    AuvForces2F64,
    auv_dynamic_f64_default_config,
    auv_dynamic_f64_init,
    auv_dynamic_f64_configure,
    auv_dynamic_f64_step,
    auv_dynamic_f64_reset,
    auv_dynamic_f64_observe_applied,
    auv_dynamic_f64_start_from,
    auv_dynamic_f64_error_field,
    dynamic_core_f64(),
    Forces2 {
        f: 10.0,
        gamma: -1.0
    },
    no_tweak,
    gamma
);
fault_policy_test!(
    dynamic_f32_fault_policy_is_the_supervisors,
    f32,
    6,
    X0.map(|v| v as f32),
    AuvDynamicF32,
    AUV_DYNAMIC_F32_WORDS,
    AuvForces2F32,
    auv_dynamic_f32_default_config,
    auv_dynamic_f32_init,
    auv_dynamic_f32_configure,
    auv_dynamic_f32_step,
    auv_dynamic_f32_reset,
    auv_dynamic_f32_observe_applied,
    auv_dynamic_f32_start_from,
    auv_dynamic_f32_error_field,
    dynamic_core_f32(),
    Forces2::<f32> {
        f: 10.0,
        gamma: -1.0
    },
    no_tweak,
    gamma
);
fault_policy_test!(
    robust_f64_fault_policy_is_the_supervisors,
    f64,
    6,
    X0,
    AuvRobustF64,
    AUV_ROBUST_F64_WORDS,
    AuvForces2F64,
    auv_robust_f64_default_config,
    auv_robust_f64_init,
    auv_robust_f64_configure,
    auv_robust_f64_step,
    auv_robust_f64_reset,
    auv_robust_f64_observe_applied,
    auv_robust_f64_start_from,
    auv_robust_f64_error_field,
    Robust::new(
        Infante::infante(),
        Polynomial::table_i(),
        robust_config(true),
        0.0
    )
    .unwrap(),
    Forces2 {
        f: 10.0,
        gamma: -1.0
    },
    no_tweak,
    gamma
);
fault_policy_test!(
    robust_f32_fault_policy_is_the_supervisors,
    f32,
    6,
    X0.map(|v| v as f32),
    AuvRobustF32,
    AUV_ROBUST_F32_WORDS,
    AuvForces2F32,
    auv_robust_f32_default_config,
    auv_robust_f32_init,
    auv_robust_f32_configure,
    auv_robust_f32_step,
    auv_robust_f32_reset,
    auv_robust_f32_observe_applied,
    auv_robust_f32_start_from,
    auv_robust_f32_error_field,
    Robust::new(infante_f32(), table_i_f32(), robust_config(true), 0.0).unwrap(),
    Forces2::<f32> {
        f: 10.0,
        gamma: -1.0
    },
    no_tweak,
    gamma
);
fault_policy_test!(
    robust_f64_without_anti_windup_is_the_cores,
    f64,
    6,
    X0,
    AuvRobustF64,
    AUV_ROBUST_F64_WORDS,
    AuvForces2F64,
    auv_robust_f64_default_config,
    auv_robust_f64_init,
    auv_robust_f64_configure,
    auv_robust_f64_step,
    auv_robust_f64_reset,
    auv_robust_f64_observe_applied,
    auv_robust_f64_start_from,
    auv_robust_f64_error_field,
    Robust::new(
        Infante::infante(),
        Polynomial::table_i(),
        robust_config(false),
        0.0
    )
    .unwrap(),
    Forces2 {
        f: 10.0,
        gamma: -1.0
    },
    robust_no_anti_windup,
    gamma
);
fault_policy_test!(
    fuzzy_f64_fault_policy_is_the_supervisors,
    f64,
    10,
    X0_3,
    AuvFuzzyF64,
    AUV_FUZZY_F64_WORDS,
    AuvForces3F64,
    auv_fuzzy_f64_default_config,
    auv_fuzzy_f64_init,
    auv_fuzzy_f64_configure,
    auv_fuzzy_f64_step,
    auv_fuzzy_f64_reset,
    auv_fuzzy_f64_observe_applied,
    auv_fuzzy_f64_start_from,
    auv_fuzzy_f64_error_field,
    fuzzy_core::<f64>(),
    Forces3 {
        tau_u: 5.0,
        tau_q: 0.5,
        tau_r: -0.5
    },
    no_tweak,
    tau_r
);
fault_policy_test!(
    fuzzy_f32_fault_policy_is_the_supervisors,
    f32,
    10,
    X0_3.map(|v| v as f32),
    AuvFuzzyF32,
    AUV_FUZZY_F32_WORDS,
    AuvForces3F32,
    auv_fuzzy_f32_default_config,
    auv_fuzzy_f32_init,
    auv_fuzzy_f32_configure,
    auv_fuzzy_f32_step,
    auv_fuzzy_f32_reset,
    auv_fuzzy_f32_observe_applied,
    auv_fuzzy_f32_start_from,
    auv_fuzzy_f32_error_field,
    fuzzy_core::<f32>(),
    Forces3::<f32> {
        tau_u: 5.0,
        tau_q: 0.5,
        tau_r: -0.5
    },
    no_tweak,
    tau_r
);

/// `anti_windup` takes 0 or 1; another value is rejected by name.
#[test]
fn robust_anti_windup_flag_is_validated() {
    let mut cfg = MaybeUninit::uninit();
    let mut c = Box::new(AuvRobustF64 {
        opaque: [0; AUV_ROBUST_F64_WORDS],
    });
    // SAFETY: valid storage and pointers.
    unsafe {
        assert_eq!(auv_robust_f64_default_config(cfg.as_mut_ptr()), AUV_OK);
        let mut cfg = cfg.assume_init();
        assert_eq!(cfg.anti_windup, 1);
        assert_eq!(auv_robust_f64_init(&mut *c), AUV_OK);
        cfg.anti_windup = 2;
        assert_eq!(auv_robust_f64_configure(&mut *c, &cfg), AUV_E_CONFIG);
        assert_eq!(field(auv_robust_f64_error_field(&*c)), "anti_windup");
    }
}

fault_policy_test!(
    los_f64_fault_policy_is_the_supervisors,
    f64,
    6,
    X0,
    AuvLosF64,
    AUV_LOS_F64_WORDS,
    AuvForces2F64,
    auv_los_f64_default_config,
    auv_los_f64_init,
    auv_los_f64_configure,
    auv_los_f64_step,
    auv_los_f64_reset,
    auv_los_f64_observe_applied,
    auv_los_f64_start_from,
    auv_los_f64_error_field,
    Los::new(
        Infante::infante(),
        Polynomial::table_i(),
        LosConfig::DEFAULT,
        0.0
    )
    .unwrap(),
    Forces2 {
        f: 10.0,
        gamma: -1.0
    },
    no_tweak,
    gamma
);

fault_policy_test!(
    los_f32_fault_policy_is_the_supervisors,
    f32,
    6,
    X0.map(|v| v as f32),
    AuvLosF32,
    AUV_LOS_F32_WORDS,
    AuvForces2F32,
    auv_los_f32_default_config,
    auv_los_f32_init,
    auv_los_f32_configure,
    auv_los_f32_step,
    auv_los_f32_reset,
    auv_los_f32_observe_applied,
    auv_los_f32_start_from,
    auv_los_f32_error_field,
    Los::new(infante_f32(), table_i_f32(), LosConfig::DEFAULT.cast(), 0.0).unwrap(),
    Forces2::<f32> {
        f: 10.0,
        gamma: -1.0
    },
    no_tweak,
    gamma
);

/// Every guidance law of the C API is the core's, tick for tick (commands
/// and the LOS diagnostics ψ_d, r_d, ṙ_d, ψ̃, y_int / β̂, in f64 and f32
/// bit for bit, with the plant stepped in between); the defaults are the
/// core's; an unknown guidance, a bad gain or β_max ≥ π/2 is rejected by
/// name keeping the previous configuration.
#[test]
fn los_steps_are_the_core_steps_and_bad_gains_are_rejected() {
    #[allow(clippy::too_many_arguments)]
    fn run<T: auv_core::Real, B>(
        default: unsafe extern "C" fn(*mut AuvLosConfig<T>) -> u32,
        init: unsafe extern "C" fn(*mut B) -> u32,
        configure: unsafe extern "C" fn(*mut B, *const AuvLosConfig<T>) -> u32,
        step: unsafe extern "C" fn(
            *mut B,
            *const T,
            T,
            *mut AuvForces2<T>,
            *mut AuvLosDiagnostics<T>,
        ) -> u32,
        error_field: unsafe extern "C" fn(*const B) -> *const std::ffi::c_char,
        block: &mut B,
        model: Infante<T>,
        path: Polynomial<T>,
    ) {
        let n = std::ptr::null_mut();
        let mut cfg = MaybeUninit::uninit();
        // SAFETY: valid storage and pointers.
        unsafe {
            assert_eq!(default(cfg.as_mut_ptr()), AUV_OK);
            let cfg0 = cfg.assume_init();
            assert_eq!(cfg0.guidance, AUV_LOS_ALOS);
            assert_eq!(cfg0.lookahead, T::c(LosConfig::DEFAULT.lookahead));
            assert_eq!(cfg0.beta_max, T::c(LosConfig::DEFAULT.beta_max));
            assert_eq!(init(block), AUV_OK);
            for (code, guidance) in [
                (AUV_LOS_PLOS_HEADING, LosGuidance::PlosHeading),
                (AUV_LOS_PLOS_COURSE, LosGuidance::PlosCourse),
                (AUV_LOS_ILOS, LosGuidance::Ilos),
                (AUV_LOS_ALOS, LosGuidance::Alos),
            ] {
                let cfg = AuvLosConfig {
                    guidance: code,
                    ..cfg0
                };
                assert_eq!(configure(block, &cfg), AUV_OK);
                let core_cfg = LosConfig {
                    guidance,
                    ..LosConfig::DEFAULT
                };
                let mut core = Los::new(model, path, core_cfg.cast(), T::zero()).unwrap();
                let mut x = Vector6::from(X0.map(T::c));
                let dt = T::c(0.01);
                for k in 0..300_usize {
                    let (mut cmd, mut diag) = (AuvForces2::default(), AuvLosDiagnostics::default());
                    assert_eq!(step(block, x.as_ptr(), dt, &mut cmd, &mut diag), AUV_OK);
                    let (want, d) = core.step(&x, dt).unwrap();
                    assert_eq!(cmd, want.into(), "{guidance:?} tick {k}");
                    let got = [
                        diag.psi_d,
                        diag.r_d,
                        diag.rdot_d,
                        diag.psi_tilde,
                        diag.estimate,
                    ];
                    let exp = [d.psi_d, d.r_d, d.rdot_d, d.psi_tilde, d.estimate];
                    assert_eq!(got, exp, "{guidance:?} tick {k}");
                    assert_eq!(diag.base.y1, d.common.y1);
                    assert_eq!(diag.base.ticks, k as u32 + 1);
                    x = model.step(T::from_count(k) * dt, &x, &want, dt, 1);
                }
                // The adaptive laws did adapt (a negative control for the
                // estimate's field: 0 for PLOS).
                let mut diag = AuvLosDiagnostics::default();
                let _ = step(block, x.as_ptr(), dt, &mut AuvForces2::default(), &mut diag);
                let plos = matches!(guidance, LosGuidance::PlosHeading | LosGuidance::PlosCourse);
                assert_eq!(diag.estimate == T::zero(), plos, "{guidance:?}");
            }
            // Rejections keep the previous configuration (ALOS, last above).
            let mut reference =
                Los::new(model, path, LosConfig::DEFAULT.cast(), T::zero()).unwrap();
            assert_eq!(configure(block, &cfg0), AUV_OK);
            let x = X0.map(T::c);
            let mut cmd = AuvForces2::default();
            assert_eq!(step(block, x.as_ptr(), T::c(0.01), &mut cmd, n), AUV_OK);
            for (bad, name) in [
                (
                    AuvLosConfig {
                        guidance: 4,
                        ..cfg0
                    },
                    "guidance",
                ),
                (
                    AuvLosConfig {
                        lookahead: T::zero(),
                        ..cfg0
                    },
                    "lookahead",
                ),
                (
                    AuvLosConfig {
                        beta_max: T::c(1.6),
                        ..cfg0
                    },
                    "beta_max",
                ),
                (
                    AuvLosConfig {
                        k_i: T::c(-1.0),
                        ..cfg0
                    },
                    "k_i",
                ),
                (
                    AuvLosConfig {
                        rate_filter: T::NAN,
                        ..cfg0
                    },
                    "rate_filter",
                ),
                (
                    AuvLosConfig {
                        mu0: T::INFINITY,
                        ..cfg0
                    },
                    "mu0",
                ),
            ] {
                assert_eq!(configure(block, &bad), AUV_E_CONFIG, "{name}");
                assert_eq!(field(error_field(block)), name);
            }
            let xv = Vector6::from(x);
            reference.step(&xv, T::c(0.01)).unwrap();
            let (want, _) = reference.step(&xv, T::c(0.01)).unwrap();
            assert_eq!(step(block, x.as_ptr(), T::c(0.01), &mut cmd, n), AUV_OK);
            assert_eq!(cmd, want.into());
        }
    }
    let mut b64 = Box::new(AuvLosF64 {
        opaque: [0; AUV_LOS_F64_WORDS],
    });
    run::<f64, _>(
        auv_los_f64_default_config,
        auv_los_f64_init,
        auv_los_f64_configure,
        auv_los_f64_step,
        auv_los_f64_error_field,
        &mut b64,
        Infante::infante(),
        Polynomial::table_i(),
    );
    let mut b32 = Box::new(AuvLosF32 {
        opaque: [0; AUV_LOS_F32_WORDS],
    });
    run::<f32, _>(
        auv_los_f32_default_config,
        auv_los_f32_init,
        auv_los_f32_configure,
        auv_los_f32_step,
        auv_los_f32_error_field,
        &mut b32,
        infante_f32(),
        table_i_f32(),
    );
}
