//! Foundation figures: reference tables of the cap functions and transfer rates, and the
//! bumpy-wall energy supply and dissipation against bumpiness.

use super::Figure;

pub(super) fn figures() -> Vec<Figure> {
    Vec::new()
}
