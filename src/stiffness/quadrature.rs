//! Gauss-Legendre quadrature.

/// Nodes and weights of the `n`-point Gauss-Legendre rule mapped to `[a, b]` (nodes are the
/// roots of `P_n`, found by Newton's method from Tricomi's estimate; Press et al.,
/// Numerical Recipes, section 4.6). Exact for polynomials of degree `2n - 1`.
pub fn gauss_legendre(n: usize, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> {
    let (mid, half) = ((a + b) / 2.0, (b - a) / 2.0);
    (0..n).map(move |i| {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        (mid + half * x, half * w)
    })
}

#[cfg(test)]
mod tests {
    use super::gauss_legendre;

    #[test]
    fn integrates_polynomials_of_degree_2n_minus_1_exactly() {
        // int_0^2 x^7 dx = 2^8 / 8 = 32
        let s: f64 = gauss_legendre(4, 0.0, 2.0)
            .map(|(x, w)| w * x.powi(7))
            .sum();
        assert!((s - 32.0).abs() < 1e-12, "{s}");
        let s: f64 = gauss_legendre(32, 0.0, std::f64::consts::PI)
            .map(|(x, w)| w * x.sin())
            .sum();
        assert!((s - 2.0).abs() < 1e-13, "{s}");
    }
}
