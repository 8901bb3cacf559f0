//! How the couple is simulated: RK4 with stick/slip events, and the drivers that pull
//! amplitude points and time samples out of it.

pub mod couple;
pub mod family;
pub mod history;
pub mod integrator;
pub mod period;
pub mod steady;
pub mod sweep;

pub use couple::{ContactMode, Couple, State};
pub use history::{TimeHistory, TimeSample};
pub use integrator::{Energy, Integrator};
pub use period::{PeriodPoint, SimError};
pub use steady::{Steady, SteadyPoint};
pub use sweep::Sweep;
