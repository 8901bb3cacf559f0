//! The storage layouts the integrator is compiled for, chosen once from a system's shape: the
//! couples' fixed-size arrays ([`Pair`], [`Star`]) and run-time vectors for everything else
//! ([`Any`]). A study keeps its generic core in a [`Shaped`] and dispatches to it with
//! [`by_shape!`](crate::by_shape), once per call, so the stepping loops inside stay monomorphic.
//!
//! [`Pair`]: crate::sim::dynamics::Pair
//! [`Star`]: crate::sim::dynamics::Star
//! [`Any`]: crate::sim::dynamics::Any

/// A study core compiled for one layout.
#[derive(Debug, Clone)]
pub enum Shaped<A, B, W> {
    /// 2 bodies joined by 1 contact, in registers.
    Pair(A),
    /// 3 bodies, contacts from the first two to the third, in registers.
    Star(B),
    /// Any size, on vectors.
    Any(W),
}

/// Evaluates `$body` with `$v` bound to the core inside a [`Shaped`].
#[macro_export]
macro_rules! by_shape {
    ($x:expr, $v:ident => $body:expr) => {
        match $x {
            $crate::sim::shape::Shaped::Pair($v) => $body,
            $crate::sim::shape::Shaped::Star($v) => $body,
            $crate::sim::shape::Shaped::Any($v) => $body,
        }
    };
}

/// Builds a [`Shaped`] by calling the generic function `$make::<L>(args…)` for the fixed
/// layout that fits the system `$sys`, else for [`Any`](crate::sim::dynamics::Any).
#[macro_export]
macro_rules! build_by_shape {
    ($sys:expr, $make:ident ( $($arg:expr),* )) => {{
        use $crate::sim::dynamics::{Any, Layout, Pair, Star};
        if Pair::of(&$sys).is_some() {
            $crate::sim::shape::Shaped::Pair($make::<Pair>($($arg),*))
        } else if Star::of(&$sys).is_some() {
            $crate::sim::shape::Shaped::Star($make::<Star>($($arg),*))
        } else {
            $crate::sim::shape::Shaped::Any($make::<Any>($($arg),*))
        }
    }};
}
