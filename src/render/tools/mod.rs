//! What is built on the renderer: images of any size and timed frames ([`headless`]), the
//! bench ([`bench`](mod@bench)), the GPU frame timer ([`frame_timer`]) and the light range meter
//! ([`light_range`]).

pub mod bench;
pub mod frame_timer;
pub mod headless;
pub mod light_range;
