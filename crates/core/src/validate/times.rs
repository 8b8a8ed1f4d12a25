//! When the run stops and writes: a positive end time and output interval, and non-negative
//! settings of the stop-at-rest rule and of sleeping (`numerics.sleep`).

use super::context::Ctx;
use crate::scene::{OutputSpec, RestSpec, SceneError};
use crate::schema::SleepSpec;

pub(super) fn times(
    cx: &Ctx<'_>,
    end_time: f64,
    output: &OutputSpec,
    rest: &RestSpec,
    sleep: &SleepSpec,
) -> Result<(), SceneError> {
    cx.positive(end_time, "end_time")?;
    cx.positive(output.interval, "output.interval")?;
    cx.non_negative(rest.speed_m_s, "rest.speed_m_s")?;
    cx.non_negative(rest.hold_time_s, "rest.hold_time_s")?;
    cx.non_negative(rest.min_time_s, "rest.min_time_s")?;
    if let Some(v) = sleep.speed_m_s {
        cx.positive(v, "numerics.sleep.speed_m_s")?;
    }
    if let Some(t) = sleep.hold_time_s {
        cx.non_negative(t, "numerics.sleep.hold_time_s")?;
    }
    if sleep.enabled && sleep.speed_m_s.is_none() && rest.speed_m_s <= 0.0 {
        return Err(cx.err(
            "numerics.sleep.speed_m_s",
            "a positive speed (m/s): sleeping needs a bound, and rest.speed_m_s is 0",
        ));
    }
    Ok(())
}
