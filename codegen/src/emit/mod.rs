//! Emission: derived equations -> formatted Rust modules and Markdown reports. Nothing here
//! differentiates: the emitter prints what `symbolic` derived.

pub mod expression;
pub mod function;
pub mod mass_factor;
pub mod module;
pub mod report;
