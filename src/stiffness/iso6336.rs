//! ISO 6336-1:2019 method B single stiffness of a spur pair without profile shift.

/// Single-pair stiffness `k_t` [N/m] by ISO 6336-1 method B:
/// `q' = 0.04723 + 0.15551/z_n1 + 0.25791/z_n2` [mm um/N] (pinion = fewer teeth),
/// `c'_th = 1/q'` [N/(mm um)], `c' = c'_th C_M C_R C_B` with `C_M = 0.8`, `C_R = 1` (solid blanks),
/// `C_B = [1 + 0.5 (1.2 - h_fP/m)] [1 - 0.02 (20 - alpha0_deg)]` with `h_fP = 1.25 m`,
/// and `k_t = c' B` (B in mm), times 1e6 to N/m.
pub fn iso6336_single_stiffness(za: u32, zb: u32, face_width: f64, alpha0: f64) -> f64 {
    let (z1, z2) = (za.min(zb) as f64, za.max(zb) as f64);
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2;
    let c_th = 1.0 / q;
    let c_m = 0.8;
    let c_r = 1.0;
    let h_fp_over_m = 1.25;
    let c_b = (1.0 + 0.5 * (1.2 - h_fp_over_m)) * (1.0 - 0.02 * (20.0 - alpha0.to_degrees()));
    let c_prime = c_th * c_m * c_r * c_b; // N/(mm um)
    c_prime * (face_width * 1e3) * 1e6
}
