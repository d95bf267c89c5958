//! # railmodal-response
//!
//! The time-response contract shared by both response paths — the closed
//! form (`railmodal-duhamel`) and the numeric stepper
//! (`railmodal-timestep`), which may not depend on each other — so that any
//! two responses compare channel by channel:
//!
//! - [`channels`]: every output channel of a model (a DOF's or sensor's
//!   displacement, velocity or acceleration; a link's deflection or total
//!   force; a wheel's rise), each a [`ChannelRow`] linear in q, q', q'', h,
//!   h' plus a constant;
//! - [`Response`]: channel values at a list of times, and
//!   [`Response::compare`];
//! - [`Wheel`] and [`ContactMode`]: the rail links as one-sided contacts.
//!
//! Architecture invariant: depends on `railmodal-assembly` and
//! `railmodal-model` only, and does no I/O.

#![deny(missing_docs)]

mod channels;
mod wheels;

pub use channels::{
    Channel, ChannelDifference, ChannelRow, MEASURE_FLOOR, Measure, PEAK_FLOOR, Response, Subject, channels,
    dynamic_channels,
};
pub use wheels::{ContactMode, Wheel, wheels};
