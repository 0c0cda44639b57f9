//! ISO 6336-1:2006 dynamic factor `K_v` by method B (its C_v table for spur gears). A
//! model's inputs to it are `model::dynamic_factor`'s, and the simulated dynamic-to-static
//! mesh force ratio a designer compares it with is `measure::mesh_force_ratio`.

use serde::Serialize;

/// The speed range of ISO 6336-1 method B that `N` falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, strum::Display)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum SpeedRange {
    /// `N <= N_S`.
    Subcritical,
    /// `N_S < N <= 1.15`.
    MainResonance,
    /// `1.15 < N < 1.5`.
    Intermediate,
    /// `N >= 1.5`.
    Supercritical,
}

/// `K_v` of one stage at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DynamicFactor {
    /// Resonance ratio `N = n1 / n_E1` (mesh frequency over the stage's resonance).
    pub resonance_ratio: f64,
    /// Lower limit of the main resonance range `N_S`.
    pub n_s: f64,
    pub range: SpeedRange,
    pub k_v: f64,
}

/// What method B needs of one stage (application factor `K_A = 1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodBInput {
    pub contact_ratio: f64,
    /// Single stiffness `c'` and mesh stiffness `c_gamma_alpha` [N/(mm um)].
    pub c_single: f64,
    pub c_mesh: f64,
    /// Transverse tangential load per face width at the reference circle `F_t / b` [N/mm].
    pub load_per_width: f64,
    /// Effective base pitch and profile deviations `f_pb,eff`, `f_f,eff` \[um\].
    pub f_pb_eff: f64,
    pub f_f_eff: f64,
    /// Tip relief `C_a` \[um\].
    pub tip_relief: f64,
}

/// `C_v1..C_v7` of ISO 6336-1 method B for spur gears (`eps_gamma = eps_alpha`).
fn cv(eps: f64) -> [f64; 7] {
    let (cv2, cv3, cv4, cv6) = if eps <= 2.0 {
        (0.34, 0.23, 0.90, 0.47)
    } else {
        (
            0.57 / (eps - 0.3),
            0.096 / (eps - 1.56),
            (0.57 - 0.05 * eps) / (eps - 1.44),
            0.12 / (eps - 1.74),
        )
    };
    let cv7 = if eps <= 1.5 {
        0.75
    } else if eps <= 2.5 {
        0.125 * (std::f64::consts::PI * (eps - 2.0)).sin() + 0.875
    } else {
        1.0
    };
    [0.32, cv2, cv3, cv4, 0.47, cv6, cv7]
}

/// `K_v` by method B at resonance ratio `n`: with `B_p = c' f_pb,eff / (F_t/b)`,
/// `B_f = c' f_f,eff / (F_t/b)`, `B_k = |1 - c_ga C_a / (F_t/b)|`, `N_S = 0.85`, or
/// `0.5 + 0.35 sqrt(F_t / (100 b))` below 100 N/mm:
/// subcritical `K_v = N (C_v1 B_p + C_v2 B_f + C_v3 B_k) + 1`; main resonance
/// `C_v1 B_p + C_v2 B_f + C_v4 B_k + 1`; supercritical `C_v5 B_p + C_v6 B_f + C_v7`;
/// intermediate linear between `N = 1.15` and `N = 1.5`.
pub fn method_b(n: f64, i: &MethodBInput) -> DynamicFactor {
    let w = i.load_per_width;
    let n_s = if w < 100.0 {
        0.5 + 0.35 * (w / 100.0).sqrt()
    } else {
        0.85
    };
    let bp = i.c_single * i.f_pb_eff / w;
    let bf = i.c_single * i.f_f_eff / w;
    let bk = (1.0 - i.c_mesh * i.tip_relief / w).abs();
    let c = cv(i.contact_ratio);
    let main = c[0] * bp + c[1] * bf + c[3] * bk + 1.0;
    let supercritical = c[4] * bp + c[5] * bf + c[6];
    let (range, k_v) = if n <= n_s {
        (
            SpeedRange::Subcritical,
            n * (c[0] * bp + c[1] * bf + c[2] * bk) + 1.0,
        )
    } else if n <= 1.15 {
        (SpeedRange::MainResonance, main)
    } else if n < 1.5 {
        (
            SpeedRange::Intermediate,
            supercritical + (main - supercritical) / 0.35 * (1.5 - n),
        )
    } else {
        (SpeedRange::Supercritical, supercritical)
    };
    DynamicFactor {
        resonance_ratio: n,
        n_s,
        range,
        k_v,
    }
}
