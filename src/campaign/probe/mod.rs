//! Margins measured in the loop by probe flights: the growth-rate detector
//! ([`detector`]) and the boundary searches ([`search`]).

pub mod detector;
pub mod search;
