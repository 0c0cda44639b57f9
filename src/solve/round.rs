//! Rounding of `f64` by truncation through `i64`: a conversion each way, where `f64::floor`,
//! `ceil` and `round` are libm calls on baseline x86-64 (no SSE4.1 `roundsd`). For values well
//! inside the `i64` range, as grid positions and sample counts are.

/// `x` rounded toward zero: `floor(x)` for `x >= 0`.
#[inline(always)]
pub(crate) fn trunc(x: f64) -> f64 {
    x as i64 as f64
}

/// `ceil(x)`.
#[inline(always)]
pub(crate) fn ceil(x: f64) -> f64 {
    let t = trunc(x);
    if t < x { t + 1.0 } else { t }
}

/// `x` rounded to the nearest integer, halves up, for `x >= -0.5`.
#[inline(always)]
pub(crate) fn nearest(x: f64) -> f64 {
    trunc(x + 0.5)
}
