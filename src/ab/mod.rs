//! A/B comparison: two frames of the same size and the two scenes they show.
//!
//! The editor's comparison panel and `lightlab diff` both go through here, so their figures
//! agree: [`frames::compare`] measures how far two 8-bit frames are apart (RMSE, p99 and max,
//! in 8-bit steps), [`frames::diff_image`] paints the difference in false colour on the scale
//! its legend shows, and [`params::differences`] lists the parameters that differ between the
//! two scenes ("Point light 2 · attenuation.linear 0.09 → 0.14").

pub mod frames;
pub mod params;

pub use frames::{FrameDiff, SizeMismatch, compare, compare_where, diff_image, false_colour};
pub use params::{Difference, differences};
