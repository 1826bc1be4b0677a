//! What a pass draws, on the CPU: the containers' order and which faces are culled
//! ([`draw_order`]), and which lights reach each container ([`light_lists`]).

pub mod draw_order;
pub mod light_lists;
