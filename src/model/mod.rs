//! What is simulated: parameters, friction laws, excitation and delay, RK4 stability limits.

pub mod excitation;
pub mod friction;
pub mod params;
pub mod stability;

pub use excitation::Excitation;
pub use friction::{Friction, Law};
pub use params::{Direction, Model, ParamError, Params};
