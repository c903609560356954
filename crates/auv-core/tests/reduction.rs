//! The reductions of a 6-DOF vehicle (`model::reduction`): the REMUS 100 in
//! the extended Infante form against the full 6-DOF model on the same turns,
//! the coefficients against values derived by hand from the 6-DOF matrices,
//! the Do & Pan form, and the zero extension giving the Infante model bit
//! for bit.

use auv_core::model::six_dof::CrossFlowCd;
use auv_core::model::{
    do_pan_form, infante_form, remus100_infante, ActuatedInfante, Actuators, Forces2, Infante,
    InfanteExtended, InfanteExtension, InfanteParams, Plant, ReductionOptions, Remus100,
    Remus100Params, SixDof, State6,
};
use nalgebra::{Matrix6, Vector3, Vector6};

/// MSS's measure: the mean of the x and y extents over the second half of a
/// 300 s turn at 1525 rpm started at 2.54 m/s (h = 0.05 s).
fn diameter<const N: usize, P: Plant<N, Input = Actuators>>(
    plant: &P,
    mut x: nalgebra::SVector<f64, N>,
    ix: usize,
    iy: usize,
    delta_r_deg: f64,
) -> f64 {
    let cmd = Actuators {
        rpm: 1525.0,
        delta_r: delta_r_deg.to_radians(),
        delta_s: 0.0,
    };
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for k in 0..6000 {
        x = plant.step(k as f64 * 0.05, &x, &cmd, 0.05, 1);
        if (k + 1) as f64 * 0.05 >= 150.0 {
            xmin = xmin.min(x[ix]);
            xmax = xmax.max(x[ix]);
            ymin = ymin.min(x[iy]);
            ymax = ymax.max(x[iy]);
        }
    }
    0.5 * ((xmax - xmin) + (ymax - ymin))
}

fn full_diameter(v: &Remus100, deg: f64) -> f64 {
    let mut x = State6::zeros();
    x[6] = 2.54;
    diameter(v, x, 0, 1, deg)
}

fn reduced_diameter(v: &Remus100, model: InfanteExtended, deg: f64) -> f64 {
    let plant = ActuatedInfante { model, vehicle: *v };
    diameter(
        &plant,
        nalgebra::Vector6::new(0.0, 0.0, 0.0, 2.54, 0.0, 0.0),
        0,
        1,
        deg,
    )
}

/// One REMUS 100 cross-flow station by hand: ½ρ d C_d Δx with MSS's 21
/// stations weighted L/20 and C_d = C_d(Re → 0) κ(L/d) = 1.20769 · κ_sub(8.42)
/// (DNV-RP-C205, κ interpolated between L/d = 5 and 10).
fn strip_c_by_hand(rho: f64) -> f64 {
    let (l, d) = (1.6, 0.19);
    let ar: f64 = l / d;
    let kappa = 0.62 + (0.68 - 0.62) * (ar - 5.0) / 5.0;
    0.5 * rho * d * 1.20769 * kappa * (l / 20.0)
}

/// The diameters of docs/vehicles.md's reduction table for δ_r = `deg`:
/// (6-DOF, Infante form, without Y_Γ, separable), m.
fn doc_row(deg: f64) -> [f64; 4] {
    let doc = include_str!("../../../docs/vehicles.md");
    let prefix = format!("| {deg}° | ");
    let line = doc
        .lines()
        .find(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("no row {prefix} in docs/vehicles.md"));
    let cells: Vec<f64> = line[prefix.len()..]
        .split('|')
        .filter(|c| !c.trim().is_empty())
        .map(|c| {
            let first = c.trim().split(' ').next().unwrap();
            first
                .parse()
                .unwrap_or_else(|_| panic!("cell {c:?} of {line}"))
        })
        .collect();
    [cells[0], cells[1], cells[2], cells[3]]
}

/// Issue 12: the reduced 3-DOF model in the Infante form against the full
/// 6-DOF model on the same turn, turning diameter within 2 %. Negative
/// controls: without the fin side force (Y_Γ = 0), and with the cross-flow
/// strips replaced by their separable part Y_v|v| v|v| + N_r|r| r|r| (C_d at
/// Re → 0), the diameters are off by more than 5 %.
#[test]
fn infante_form_turns_within_2_percent_of_the_6dof_model() {
    let full = Remus100::mss();
    let reduced = remus100_infante(&full, None).unwrap();
    let params = *reduced.model().params();
    let mut no_fin_side_force = *reduced.extension();
    no_fin_side_force.Y_gamma = 0.0;
    let without = InfanteExtended::new(params, no_fin_side_force).unwrap();
    // The separable part of the strips, by the strips themselves.
    let mut sep_p = params;
    let mut sep_e = *reduced.extension();
    let cf = full.body().params().cross_flow;
    let frozen = auv_core::model::CrossFlow {
        cd: CrossFlowCd::Constant(cf.coefficient(&Vector6::zeros())),
        ..cf
    };
    let rho = full.body().params().rho;
    sep_p.Y_vv = frozen.forces(rho, &Vector6::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0))[1];
    sep_e.N_rr = frozen.forces(rho, &Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0))[5];
    sep_e.cross_flow = None;
    let separable = InfanteExtended::new(sep_p, sep_e).unwrap();
    for deg in [5.0, 10.0, 15.0] {
        let d6 = full_diameter(&full, deg);
        let d3 = reduced_diameter(&full, reduced, deg);
        let d0 = reduced_diameter(&full, without, deg);
        let ds = reduced_diameter(&full, separable, deg);
        let rel = (d3 - d6) / d6;
        let rel0 = (d0 - d6) / d6;
        let rels = (ds - d6) / d6;
        println!(
            "delta_r = {deg} deg: Infante form D = {d3:.3} m, 6-DOF {d6:.3} m ({:+.2} %); \
             without the fin side force {d0:.3} m ({:+.2} %); separable cross-flow {ds:.3} m ({:+.2} %)",
            100.0 * rel,
            100.0 * rel0,
            100.0 * rels
        );
        assert!(rel.abs() <= 0.02, "{deg}: {d3} vs {d6}");
        assert!(rel0.abs() > 0.05, "negative control {deg}: {d0} vs {d6}");
        // docs/vehicles.md prints the diameters with 2 decimals.
        for (got, doc) in [d6, d3, d0, ds].iter().zip(doc_row(deg)) {
            assert!(
                (got - doc).abs() <= 0.005,
                "docs/vehicles.md {deg}°: {got} vs {doc}"
            );
        }
        assert!(rels.abs() > 0.05, "negative control {deg}: {ds} vs {d6}");
    }
}

/// The coefficients against values derived by hand from the REMUS 100's
/// matrices (module docs of `model::reduction`): with MSS's C_A mask the only
/// horizontal Coriolis terms are the rigid body's, +m v r in surge and
/// −m u r in sway; with the full C_A (mask of ones) Kirchhoff's terms appear:
/// X_vr = m + M_A,22 = M_22, m_ur = M_11, N_v = −(M_A,22 − M_A,11) = M_11 − M_22
/// (the destabilising Munk moment).
#[test]
fn infante_coefficients_match_hand_derivation() {
    let v = Remus100::mss();
    let body = v.body();
    let p = body.params();
    let m = p.mass;
    let big_m = body.mass_matrix();
    let red = remus100_infante(&v, None).unwrap();
    let (ip, e, im) = (red.model().params(), red.extension(), red.model());
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{what}: {a} vs {b}"
        )
    };
    close(im.m_u, big_m[(0, 0)], "m_u");
    close(im.m_v, big_m[(1, 1)], "m_v");
    close(im.m_r, big_m[(5, 5)], "m_r");
    close(im.m_ur, m, "m_ur");
    close(ip.Y_r, 0.0, "Y_r");
    // PARAMETERS.md: m_u = 32.764, m_v = 62.194, m_r = 7.815 (3 decimals).
    // (relative 2e-3: PARAMETERS.md's m is for rho = 1025, the preset's 1026.)
    for (got, want) in [(im.m_u, 32.764), (im.m_v, 62.194), (im.m_r, 7.815)] {
        assert!((got - want).abs() < 2e-3 * want, "{got} vs {want}");
    }
    // docs/vehicles.md, 2 decimals (x_r 3).
    for (got, doc) in [
        (im.m_u, 32.79),
        (im.m_v, 62.23),
        (im.m_r, 7.82),
        (im.m_ur, 31.93),
        (ip.X_uu, -6.23),
    ] {
        assert!((got - doc).abs() <= 0.005, "{got} vs the docs' {doc}");
    }
    assert!((v.fins().rudder_x + 0.808).abs() <= 5e-4);
    // Surge drag ½ρ S C_D0 (u² + v²): X_uu = X_vv = −6.227 (PARAMETERS.md).
    let drag = 0.5 * p.rho * p.lift_drag.area * p.lift_drag.cd0;
    close(ip.X_uu, -drag, "X_uu");
    close(ip.X_vv, -drag, "X_vv");
    assert!((ip.X_uu + 6.227).abs() < 5e-3, "{}", ip.X_uu);
    close(e.X_vr, m, "X_vr");
    close(ip.Y_v, 0.0, "Y_v");
    close(ip.N_v, 0.0, "N_v");
    close(ip.N_r, 0.0, "N_r");
    close(e.X_u, -p.linear_damping[0], "X_u");
    close(e.u_decay, 3.0, "u_decay");
    close(e.Y_vl, -p.linear_damping[1], "Y_vl");
    close(e.N_rl, -p.linear_damping[5], "N_rl");
    close(e.Y_gamma, 1.0 / v.fins().rudder_x, "Y_gamma");
    assert!(e.Y_gamma < 0.0, "a stern rudder: Y and N of opposite signs");
    close(
        ip.Y_vv,
        0.0,
        "Y_vv (no quadratic damping; the strips are kept)",
    );
    close(e.N_rr, 0.0, "N_rr");
    // The strips are the 6-DOF model's: the same Y and N at a sample (v, r).
    let cf = e.cross_flow.expect("the REMUS 100 has cross-flow strips");
    assert_eq!(cf, p.cross_flow);
    let (y, n) = e.cross_flow_forces(0.3, -0.2);
    let f = p
        .cross_flow
        .forces(p.rho, &Vector6::new(0.0, 0.3, 0.0, 0.0, 0.0, -0.2));
    assert!(y == f[1] && n == f[5] && y != 0.0 && n != 0.0);
    // Frozen C_d: a constant C_d equal to the cylinder's at the given sway speed.
    let fr = remus100_infante(&v, Some(0.3)).unwrap();
    let cd = p
        .cross_flow
        .coefficient(&Vector6::new(0.0, 0.3, 0.0, 0.0, 0.0, 0.0));
    assert_eq!(
        fr.extension().cross_flow.unwrap().cd,
        CrossFlowCd::Constant(cd)
    );

    // The design model at u0 = 1.5 m/s: the linear terms folded at u0.
    let dm = red.design_model(1.5).unwrap();
    let dp = dm.params();
    close(dp.Y_v, -p.linear_damping[1] / 1.5, "design Y_v");
    close(dp.N_r, -p.linear_damping[5] / 1.5, "design N_r");
    close(
        dp.X_uu,
        ip.X_uu - p.linear_damping[0] * (-3.0f64 * 1.5).exp() / 1.5,
        "design X_uu",
    );
    close(dp.Y_vv, -21.0 * strip_c_by_hand(p.rho), "design Y_v|v|");
    assert_eq!(red.design_model(0.0).unwrap_err().field(), "design_speed");

    // The full C_A: Kirchhoff's terms, by hand.
    let mut pf = Remus100Params::<f64>::mss();
    pf.body.ca_mask = Matrix6::from_element(1.0);
    let full = SixDof::new(pf.body).unwrap();
    let red = infante_form(&full, &ReductionOptions::default()).unwrap();
    let mm = full.mass_matrix();
    close(red.extension().X_vr, mm[(1, 1)], "X_vr (full C_A)");
    close(red.model().m_ur, mm[(0, 0)], "m_ur (full C_A)");
    close(
        red.model().params().Y_r,
        m - mm[(0, 0)],
        "Y_r = X_udot (full C_A)",
    );
    close(
        red.model().params().N_v,
        mm[(0, 0)] - mm[(1, 1)],
        "N_v (full C_A)",
    );
    assert!(red.model().params().N_v < 0.0);
    close(red.extension().Y_gamma, 0.0, "no rudder given");
}

/// In the plane (w = p = q = 0, φ = θ = 0) the reduction's surge, sway and
/// yaw forces equal the 6-DOF model's (cross-flow strips, fins and propeller
/// included), and the zero extension gives the Infante model bit for bit.
#[test]
fn reduction_is_exact_in_the_plane_and_zero_extension_is_infante() {
    let v = Remus100::<f64>::mss();
    let plant = ActuatedInfante {
        model: remus100_infante(&v, None).unwrap(),
        vehicle: v,
    };
    let cmd = Actuators {
        rpm: 1200.0,
        delta_r: 0.2,
        delta_s: 0.0,
    };
    for (u, vv, r, psi) in [(2.0, 0.15, 0.12, 0.4), (1.2, -0.3, -0.2, -2.0)] {
        let x3 = nalgebra::Vector6::new(1.0, 2.0, psi, u, vv, r);
        let mut x6 = State6::zeros();
        x6[0] = 1.0;
        x6[1] = 2.0;
        x6[5] = psi;
        x6[6] = u;
        x6[7] = vv;
        x6[11] = r;
        let d3 = plant.derivative(0.0, &x3, &cmd);
        let d6 = v.try_derivative(&x6, &cmd).unwrap();
        let m = v.body().mass_matrix();
        // The 6-DOF accelerations of the plane rows are M⁻¹ f; f in those rows
        // is M ν̇ over all six. The reduction's force is M_h ν̇_h.
        let nud = Vector6::new(d6[6], d6[7], d6[8], d6[9], d6[10], d6[11]);
        let f6 = m * nud;
        let f3 = [m[(0, 0)] * d3[3], m[(1, 1)] * d3[4], m[(5, 5)] * d3[5]];
        for (k, i) in [(0usize, 0usize), (1, 1), (2, 5)] {
            assert!(
                (f3[k] - f6[i]).abs() < 1e-10 * (1.0 + f6[i].abs()),
                "row {i}: {} vs {}",
                f3[k],
                f6[i]
            );
        }
        for i in 0..3 {
            let d6i = [d6[0], d6[1], d6[5]][i];
            assert!((d3[i] - d6i).abs() < 1e-12, "kinematics {i}");
        }
    }
    // Zero extension: the Infante model bit for bit over a run.
    let base = Infante::infante();
    let ext = InfanteExtended::new(InfanteParams::INFANTE, InfanteExtension::default()).unwrap();
    let (mut a, mut b) = (
        nalgebra::Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
        nalgebra::Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
    );
    let input = Forces2 {
        f: 300.0,
        gamma: 120.0,
    };
    for k in 0..2000 {
        a = base.step(k as f64 * 0.01, &a, &input, 0.01, 1);
        b = ext.step(k as f64 * 0.01, &b, &input, 0.01, 1);
    }
    assert_eq!(a, b);
    // Negative control: a nonzero extension changes the run.
    let e = InfanteExtension {
        Y_vl: -1.0,
        ..Default::default()
    };
    let ext = InfanteExtended::new(InfanteParams::INFANTE, e).unwrap();
    let c = ext.step(
        0.0,
        &nalgebra::Vector6::new(0.0, 0.0, 0.0, 1.0, 0.5, 0.0),
        &input,
        0.01,
        1,
    );
    let d = base.step(
        0.0,
        &nalgebra::Vector6::new(0.0, 0.0, 0.0, 1.0, 0.5, 0.0),
        &input,
        0.01,
        1,
    );
    assert_ne!(c, d);
}

/// The Do & Pan form of the REMUS 100, by hand: the diagonal of M, the
/// linear damping (D₁₁ faded at the design speed), the surge drag, the
/// cross-flow in sway and heave, GM_L = z_G.
#[test]
fn do_pan_coefficients_match_hand_derivation() {
    let v = Remus100::mss();
    let body = v.body();
    let p = body.params();
    let mm = body.mass_matrix();
    let opts = ReductionOptions {
        design_speed: 1.5,
        ..ReductionOptions::default()
    };
    let dp = do_pan_form(body, &opts, [30.0, 10.0, 10.0]).unwrap();
    let q = dp.params();
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{what}: {a} vs {b}"
        )
    };
    for (got, i, name) in [
        (q.m11, 0, "m11"),
        (q.m22, 1, "m22"),
        (q.m33, 2, "m33"),
        (q.m55, 4, "m55"),
        (q.m66, 5, "m66"),
    ] {
        close(got, mm[(i, i)], name);
    }
    close(q.d11, p.linear_damping[0] * (-3.0f64 * 1.5).exp(), "d11");
    close(q.d22, p.linear_damping[1], "d22");
    close(q.d55, p.linear_damping[4], "d55");
    close(q.d66, p.linear_damping[5], "d66");
    close(
        q.d_u2,
        0.5 * p.rho * p.lift_drag.area * p.lift_drag.cd0,
        "d_u2",
    );
    close(q.d_v2, 21.0 * strip_c_by_hand(p.rho), "d_v2");
    close(q.d_w2, q.d_v2, "d_w2 (an axisymmetric hull)");
    close(q.W, p.weight, "W");
    close(q.GM_L, 0.02, "GM_L = z_G");
    assert_eq!((q.tau_u_max, q.tau_q_max, q.tau_r_max), (30.0, 10.0, 10.0));
    // W ≠ B is refused, naming the field.
    let mut pb = Remus100Params::<f64>::mss();
    pb.body.buoyancy *= 1.01;
    let b = SixDof::new(pb.body).unwrap();
    assert_eq!(
        do_pan_form(&b, &opts, [30.0, 10.0, 10.0])
            .unwrap_err()
            .field(),
        "buoyancy"
    );
}

/// Vehicles the Infante form cannot hold are refused with the offending
/// field: a CG off the centre line couples sway and yaw in M.
#[test]
fn unrepresentable_vehicles_are_refused() {
    let mut p = Remus100Params::<f64>::mss();
    p.body.r_g = Vector3::new(0.05, 0.0, 0.02);
    let b = SixDof::new(p.body).unwrap();
    assert_eq!(
        infante_form(&b, &ReductionOptions::default())
            .unwrap_err()
            .field(),
        "mass_matrix"
    );
    let opts = ReductionOptions {
        rudder_x: Some(0.0),
        ..ReductionOptions::default()
    };
    let v = Remus100::mss();
    assert_eq!(
        infante_form(v.body(), &opts).unwrap_err().field(),
        "rudder_x"
    );
    let opts = ReductionOptions {
        freeze_cross_flow_cd: Some(-1.0),
        ..ReductionOptions::default()
    };
    assert_eq!(
        infante_form(v.body(), &opts).unwrap_err().field(),
        "freeze_cross_flow_cd"
    );
}
