//! The C API's contract, exercised from Rust: statuses for NULL, misaligned,
//! uninitialised and unconfigured storage; configuration rejected with the
//! parameter named and the previous configuration kept; steps identical to
//! the core's; reset back to the initial state.
use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{
    AdaptiveFuzzy, Backstepping, Controller, FuzzyConfig, Gains2, Robust, RobustConfig,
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
        assert_eq!(
            auv_dynamic_f64_step(c, std::ptr::null(), 0.01, &mut cmd, std::ptr::null_mut()),
            AUV_E_NULL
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
