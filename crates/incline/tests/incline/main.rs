//! Integration tests of the incline crate: scenes, the shooting of §4.3, physics checks,
//! the trends of Figs. 4.2, 4.3, 4.5, 4.8 and the extremes of issue 3.

mod budget;
mod edges;
mod elastic;
mod explore;
mod failures;
mod physics;
mod range;
mod scene;
mod updates;
