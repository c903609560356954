//! The core's published defaults and presets, keyed by scenario key, for the
//! Python scenario schema (`auvpath.scenario.schema` builds its defaults from
//! `_core.presets()`, so no number is written twice).
//!
//! Conversion only: each entry copies a constant of `auv-core` (the source is
//! named in that constant's doc comment) under the name the scenario format
//! gives it.

use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::DepthGains;
use auv_core::control::{
    FlowRates, FsmcConfig, FuzzyConfig, FuzzyLaw, Gains2, Kinematic3Config, Los3Config, LosConfig,
    Q3Rule, RobustConfig, Variant,
};
use auv_core::model::disturbance::Z21_SUDDEN_WINDOW;
use auv_core::model::{DoPanParams, InfanteParams, RichTerms};
use auv_core::realistic::{MAX_LATENCY, MAX_OUTAGES};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A dict of `key => value` pairs (values of any convertible type).
macro_rules! dict {
    ($py:expr, { $($key:expr => $value:expr),* $(,)? }) => {{
        let d = PyDict::new($py);
        $( d.set_item($key, $value)?; )*
        d
    }};
}

/// The scenario spelling of a variant and a q̂3 rule.
pub(crate) fn variant_name(v: Variant) -> &'static str {
    match v {
        Variant::Lyapunov => "lyapunov",
        _ => "paper",
    }
}

pub(crate) fn q3_rule_name(r: Q3Rule) -> &'static str {
    match r {
        Q3Rule::Lj08Printed => "lj08_printed",
        _ => "derived",
    }
}

fn gains<'py>(py: Python<'py>, g: &Gains2) -> PyResult<Bound<'py, PyDict>> {
    Ok(dict!(py, {
        "u_d" => g.u_d, "k1" => g.k1, "k2" => g.k2, "k3" => g.k3, "k4" => g.k4, "k5" => g.k5,
        "k_delta" => g.k_delta, "psi_a" => g.psi_a,
    }))
}

/// The 2-D LOS controller's defaults (`LosConfig::DEFAULT`).
fn los<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let c = LosConfig::DEFAULT;
    Ok(dict!(py, {
        "guidance" => "alos", "form" => "heading",
        "lookahead" => c.lookahead, "kappa" => c.kappa, "gamma" => c.gamma,
        "beta_max" => c.beta_max, "k_psi" => c.k_psi, "k_r" => c.k_r, "k_i" => c.k_i,
        "rate_filter" => c.rate_filter, "u_d" => c.u_d, "k4" => c.k4, "k2" => c.k2,
    }))
}

/// The 3-D LOS controller's defaults (`Los3Config::DEFAULT`).
fn los3<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let c = Los3Config::DEFAULT;
    Ok(dict!(py, {
        "guidance" => "alos",
        "lookahead_h" => c.lookahead_h, "lookahead_v" => c.lookahead_v,
        "gamma_h" => c.gamma_h, "gamma_v" => c.gamma_v,
        "kappa_h" => c.kappa_h, "kappa_v" => c.kappa_v,
        "projection_bound" => c.projection_bound, "projection_margin" => c.projection_margin,
        "k_psi" => c.k_psi, "k_r" => c.k_r, "k_i_psi" => c.k_i_psi,
        "k_theta" => c.k_theta, "k_q" => c.k_q, "k_i_theta" => c.k_i_theta,
        "u_d" => c.u_d, "k_u" => c.k_u, "k_s" => c.k_s, "rate_filter" => c.rate_filter,
    }))
}

fn robust<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let c = RobustConfig::new(
        Gains2::LS07,
        LJ08_Q_BOUNDS,
        DEFAULT_LAMBDA_P,
        DEFAULT_LAMBDA_D,
    );
    let d = gains(py, &c.gains)?;
    d.set_item("q1", c.q_bounds[0])?;
    d.set_item("q2", c.q_bounds[1])?;
    d.set_item("q3", c.q_bounds[2])?;
    d.set_item("lambda_p", c.lambda_p)?;
    d.set_item("lambda_d", c.lambda_d)?;
    d.set_item("variant", variant_name(c.variant))?;
    d.set_item("q3_rule", q3_rule_name(c.q3_rule))?;
    d.set_item("switching", c.switching)?;
    d.set_item("dwell_time", c.dwell_time)?;
    d.set_item("hysteresis", c.hysteresis)?;
    d.set_item("projection", c.projection.is_some())?;
    d.set_item("anti_windup", c.anti_windup)?;
    Ok(d)
}

/// The kinematic layer; `rate_limit = 0` stands for "no limit" and `t_f`
/// is present only for filtered flow-angle rates.
fn kinematic3<'py>(py: Python<'py>, k: &Kinematic3Config) -> PyResult<Bound<'py, PyDict>> {
    let d = dict!(py, {
        "u_d" => k.u_d, "k1" => k.k1, "k2" => k.k2, "k3" => k.k3,
        "psi_a" => k.psi_a, "theta_a" => k.theta_a, "k_psi" => k.k_psi, "k_theta" => k.k_theta,
        "gamma" => k.gamma, "rate_limit" => k.rate_limit.unwrap_or(0.0),
        "cos_theta_e" => k.cos_theta_e, "pitch_limit" => k.pitch_limit,
    });
    match k.flow_rates {
        FlowRates::Filtered { t_f } => {
            d.set_item("flow_rates", "filtered")?;
            d.set_item("t_f", t_f)?;
        }
        FlowRates::Imu => d.set_item("flow_rates", "imu")?,
    }
    Ok(d)
}

fn fuzzy<'py>(py: Python<'py>, c: &FuzzyConfig) -> PyResult<Bound<'py, PyDict>> {
    let d = kinematic3(py, &c.kinematic)?;
    let own = dict!(py, {
        "k4" => c.k[0], "k5" => c.k[1], "k6" => c.k[2],
        "zeta_xiu" => c.zeta_xi[0], "zeta_Du" => c.zeta_d[0], "zeta_gu" => c.zeta_g[0],
        "zeta_xiq" => c.zeta_xi[1], "zeta_Dq" => c.zeta_d[1], "zeta_gq" => c.zeta_g[1],
        "zeta_xir" => c.zeta_xi[2], "zeta_Dr" => c.zeta_d[2], "zeta_gr" => c.zeta_g[2],
        "g0" => c.g0, "D0" => c.d0, "span" => c.span,
        "units" => if c.scale == [1.0; 3] { "si" } else { "acceleration" },
    });
    d.update(own.as_mapping())?;
    match c.law {
        FuzzyLaw::Paper => {}
        FuzzyLaw::Practical { boundary, g_max } => {
            d.set_item("boundary", boundary)?;
            d.set_item("g_max", g_max)?;
        }
        FuzzyLaw::CertaintyEquivalent {
            boundary,
            g_max,
            dead_zone,
        } => {
            d.set_item("boundary", boundary)?;
            d.set_item("g_max", g_max)?;
            d.set_item("dead_zone", dead_zone)?;
        }
    }
    Ok(d)
}

fn fsmc<'py>(
    py: Python<'py>,
    c: &FsmcConfig,
    kin: &Kinematic3Config,
) -> PyResult<Bound<'py, PyDict>> {
    let d = kinematic3(py, kin)?;
    let own = dict!(py, {
        "k1f" => c.kf[0], "k2f" => c.kf[1], "k3f" => c.kf[2],
        "k4f" => c.kf[3], "k5f" => c.kf[4], "k6f" => c.kf[5],
        "zeta_uf" => c.zeta[0], "zeta_qf" => c.zeta[1], "zeta_rf" => c.zeta[2],
        "span" => c.span, "t_fd" => c.t_f,
    });
    d.update(own.as_mapping())?;
    Ok(d)
}

/// A 3-D configuration: the `config` of a fuzzy or FSMC controller.
pub(crate) struct Config3 {
    pub name: &'static str,
    /// The fuzzy controller's preset (with its kinematic layer).
    pub fuzzy: FuzzyConfig,
    /// The FSMC's kinematic layer (its `config` selects only that); `None`:
    /// a configuration of the fuzzy controller only.
    pub fsmc: Option<Kinematic3Config>,
}

/// The 3-D configurations by name, one line each. `practical_si` is a fuzzy
/// law (issue 4's, in SI units); its kinematic layer is `practical`'s.
pub(crate) const CONFIGS_3D: [Config3; 3] = [
    Config3 {
        name: "practical",
        fuzzy: FuzzyConfig::PRACTICAL,
        fsmc: Some(Kinematic3Config::PRACTICAL),
    },
    Config3 {
        name: "practical_si",
        fuzzy: FuzzyConfig::PRACTICAL_SI,
        fsmc: None,
    },
    Config3 {
        name: "paper",
        fuzzy: FuzzyConfig::Z21,
        fsmc: Some(Kinematic3Config::Z21),
    },
];

/// Every default and preset of the core, keyed by scenario section and key:
///
/// - `vehicle`: `infante`, `infante_rich` (the Infante preset plus the
///   placeholder unmodelled terms), `do_pan`;
/// - `controller`: `ls07` (the 2-D gains, LS07 Table III), `robust` (the
///   gains plus the LJ08 options), `los` (2-D LOS), `los3` (3-D LOS), `fuzzy` and `fsmc` each by `config`
///   (fuzzy: `practical`, `practical_si`, `paper`; fsmc: `practical`, `paper`);
/// - `autopilot`: the REMUS 100 depth/pitch autopilot gains (`DepthGains::REMUS100`);
/// - `disturbance`: `z21_sudden_window`, the [t0, t1] s of Z21's sudden extra.
#[pyfunction]
pub fn presets(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let infante = crate::named_dict(
        py,
        &InfanteParams::NAMES,
        &InfanteParams::INFANTE.to_array(),
    )?;
    let rich = infante.copy()?;
    rich.set_item("munk", RichTerms::DEFAULT.munk)?;
    rich.set_item("N_rr", RichTerms::DEFAULT.n_rr)?;
    rich.set_item("surge_coriolis", RichTerms::DEFAULT.surge_coriolis)?;
    let do_pan = crate::named_dict(py, &DoPanParams::NAMES, &DoPanParams::DO_PAN.to_array())?;
    let fuzzy_configs = PyDict::new(py);
    let fsmc_configs = PyDict::new(py);
    for c in &CONFIGS_3D {
        fuzzy_configs.set_item(c.name, fuzzy(py, &c.fuzzy)?)?;
        if let Some(k) = &c.fsmc {
            fsmc_configs.set_item(c.name, fsmc(py, &FsmcConfig::Z21, k)?)?;
        }
    }
    Ok(dict!(py, {
        "vehicle" => dict!(py, { "infante" => infante, "infante_rich" => rich, "do_pan" => do_pan }),
        "controller" => dict!(py, {
            "ls07" => gains(py, &Gains2::LS07)?,
            "robust" => robust(py)?,
            "los" => los(py)?,
            "los3" => los3(py)?,
            "fuzzy" => fuzzy_configs,
            "fsmc" => fsmc_configs,
        }),
        "disturbance" => dict!(py, { "z21_sudden_window" => Z21_SUDDEN_WINDOW }),
        "faults" => dict!(py, {
            "timeout" => auv_core::control::supervisor::DEFAULT_TIMEOUT,
            "gap_limit" => auv_core::control::supervisor::DEFAULT_GAP_LIMIT,
        }),
        "sensors" => dict!(py, { "max_latency" => MAX_LATENCY, "max_outages" => MAX_OUTAGES }),
        "autopilot" => dict!(py, {
            "k_z" => DepthGains::REMUS100.k_z,
            "k_zi" => DepthGains::REMUS100.k_zi,
            "theta_max" => DepthGains::REMUS100.theta_max,
            "k_theta" => DepthGains::REMUS100.k_theta,
            "k_q" => DepthGains::REMUS100.k_q,
        }),
    }))
}
