//! How a system is solved: the RK4 integrator with stick/slip events and stuck groups, one
//! implementation generic over its storage (fixed-size arrays for the couples, vectors for
//! rings), and the studies (sweep, steady, time history) that pull response
//! points and time samples out of it behind one [`Study`] interface.

pub mod dynamics;
pub mod hb;
pub mod history;
pub mod integrator;
pub mod layout;
pub mod period;
pub mod run;
pub mod settle;
pub mod shape;
pub mod snapshot;
pub mod steady;
pub mod study;
pub mod sweep;

pub use dynamics::{ContactState, State};
pub use history::{TimeHistory, TimeSample};
pub use integrator::{Energy, Integrator};
pub use period::{PeriodPoint, SimError};
pub use run::{RunError, RunOutput, StudyKind};
pub use snapshot::Snapshot;
pub use steady::{Steady, SteadyPoint};
pub use study::Study;
pub use sweep::Sweep;
