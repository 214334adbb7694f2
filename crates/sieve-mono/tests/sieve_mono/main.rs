//! Integration tests of the Chapter 6 monosized sieving model.

mod drain;
mod first;
mod flux;
mod optimum;
mod quasi;
mod reading;
mod spacings;
mod velocity;
