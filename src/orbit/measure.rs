//! What is measured on an orbit: one period-k window marched from its state and recorded
//! by the library's [`Recorder`], as `steady_state` records its window.

use super::period_map::PeriodMap;
use crate::error::Result;
use crate::measure::{Recorder, SteadyState};

/// RMS, impact regime and Poincare points over one orbit period from `state`, on the sample
/// grid of the map's settings (the grid of a marched record, which starts on a system period
/// too).
pub fn measure(map: &mut PeriodMap, state: [f64; 6]) -> Result<SteadyState> {
    measure_over(map, state, 1)
}

/// [`measure`] over `maps` orbit periods (two: the record halves compare whole periods).
pub fn measure_over(map: &mut PeriodMap, state: [f64; 6], maps: u32) -> Result<SteadyState> {
    let settings = map.settings().clone();
    let record = map.cycles() as u64 * maps as u64;
    let mut rec = Recorder::new(
        map.model(),
        map.operating_point(),
        0.0,
        record,
        map.system_period(),
        &settings,
    );
    let last = map.observe_over(state, maps, &mut rec)?;
    Ok(rec.finish(last, 0))
}
