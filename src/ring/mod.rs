//! The top compression ring: its face profile and its elastic load.
//!
//! * [`profile`]: the asymmetric parabolic barrel face h_s(x) (DESIGN item 5).
//! * [`elastic`]: elastic pressure from tangential tension, tension from the free gap,
//!   and the thermal butting check of the end gap.

pub mod elastic;
pub mod profile;

pub use elastic::RingElastic;
pub use profile::BarrelProfile;
