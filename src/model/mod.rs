//! What is simulated: parameters, friction laws, excitation and delay, the general system
//! description, the one builder of shapes, mistuning draws, and RK4 stability limits.

pub mod blade;
pub mod channel;
pub mod excitation;
pub mod friction;
pub mod grid;
pub mod leaves;
pub mod mistuning;
pub mod params;
pub mod samples;
pub mod stability;
pub mod system;
pub mod topology;

pub use friction::{Friction, Law};
pub use params::{BladeModel, Coupling, Direction, Model, ParamError, Params};
pub use system::System;
