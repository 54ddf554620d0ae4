//! The stages of a run, one file each, and the standard list in the order they run: each
//! takes what the ones before it produced (see the module comment of [`crate::run`]).

mod comparison;
mod criteria;
mod identify;
mod simulate;

pub use comparison::Comparison;
pub use criteria::Criteria;
pub use identify::Identify;
pub use simulate::Simulate;

use super::Stage;

/// The stages of `airmotor run`, in order.
pub fn standard() -> Vec<Box<dyn Stage>> {
    vec![
        Box::new(Simulate),
        Box::new(Identify),
        Box::new(Criteria),
        Box::new(Comparison),
    ]
}
