//! Vibration statistics and boundary-condition assembly: the rates at which momentum and
//! energy (and, at a sieve, mass) are transferred between a granular flow and a vibrating
//! boundary (Chapters 3 and 5).
//!
//! ```
//! use boundary::vibration::{Vibration, VibrationStats};
//! let v = Vibration::from_statistics(VibrationStats::diagonal(1.0, 0.0, 3.0, 0.0)).unwrap();
//! assert_eq!(v.b()[1][1], 3.0);
//! ```

pub mod bumpy;
mod error;
pub mod flow;
pub mod model;
pub mod reference;
pub mod sieve;
pub mod vibration;

pub use error::BoundaryError;
pub use flow::FlowState;
pub use model::{ModelDescription, Term};
pub use vibration::Vibration;
