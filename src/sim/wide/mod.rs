//! The dynamically sized path: equations and the event-driven RK4 on vectors sized at run time,
//! for systems no fixed-size layout is compiled for (rings of 2 … 1000 blades) and for the
//! Jenkins law (a slider state per contact). The couples under the other laws keep the
//! fixed-size path of [`super::dynamics`] and [`super::integrator`], whose hot loop works on
//! arrays in registers.

pub mod cores;
pub mod dynamics;
pub mod integrator;

pub use dynamics::{WideDynamics, WideState};
pub use integrator::WideIntegrator;
