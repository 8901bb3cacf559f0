//! The fixed-size specialisations the integrator is compiled for, chosen once from a system's
//! shape. A study keeps its generic core in a [`BySize`] and dispatches to it with
//! [`by_size!`](crate::by_size), once per call, so the stepping loops inside stay monomorphic.

use crate::model::params::ParamError;
use crate::model::system::System;

/// A study core compiled for one layout: 2 bodies joined by 1 contact ([`Pair`]), or 3 bodies
/// with contacts from the first two to the third ([`Star`]).
///
/// [`Pair`]: crate::sim::dynamics::Pair
/// [`Star`]: crate::sim::dynamics::Star
#[derive(Debug, Clone)]
pub enum BySize<A, B> {
    /// 2 bodies, 1 contact.
    B2C1(A),
    /// 3 bodies, 2 contacts.
    B3C2(B),
}

/// Evaluates `$body` with `$v` bound to the core inside a [`BySize`].
#[macro_export]
macro_rules! by_size {
    ($x:expr, $v:ident => $body:expr) => {
        match $x {
            $crate::sim::shape::BySize::B2C1($v) => $body,
            $crate::sim::shape::BySize::B3C2($v) => $body,
        }
    };
}

/// Builds a [`BySize`] by calling the generic function `$make::<N, C, L>(args…)` for the
/// layout that fits the system `$sys`; an error for a system no layout fits.
#[macro_export]
macro_rules! build_by_size {
    ($sys:expr, $make:ident ( $($arg:expr),* )) => {{
        use $crate::sim::dynamics::{Layout, Pair, Star};
        if $sys.dof() == 2 && Pair::fits(&$sys) {
            Ok($crate::sim::shape::BySize::B2C1($make::<2, 1, Pair>($($arg),*)))
        } else if $sys.dof() == 3 && Star::fits(&$sys) {
            Ok($crate::sim::shape::BySize::B3C2($make::<3, 2, Star>($($arg),*)))
        } else {
            Err($crate::sim::shape::unsupported(&$sys))
        }
    }};
}

/// The error for a system no integrator is compiled for.
pub fn unsupported(sys: &System) -> ParamError {
    ParamError::BadValue {
        key: "model".into(),
        value: format!("{} bodies, {} contacts", sys.dof(), sys.contacts.len()),
        allowed: "a layout the time integrator is compiled for: 2 bodies joined by one \
                  contact, or 3 bodies with contacts from the first two to the third"
            .into(),
    }
}

/// A study core for any system: compiled for a fixed-size layout ([`BySize`]'s two), or on the
/// dynamically sized path of [`crate::sim::wide`] (rings, and every system under the Jenkins
/// law, whose contacts carry a slider state).
#[derive(Debug, Clone)]
pub enum Shaped<A, B, W> {
    /// 2 bodies, 1 contact.
    B2C1(A),
    /// 3 bodies, 2 contacts.
    B3C2(B),
    /// Any size, on vectors.
    Wide(W),
}

/// Evaluates `$body` with `$v` bound to the core inside a [`Shaped`].
#[macro_export]
macro_rules! by_shape {
    ($x:expr, $v:ident => $body:expr) => {
        match $x {
            $crate::sim::shape::Shaped::B2C1($v) => $body,
            $crate::sim::shape::Shaped::B3C2($v) => $body,
            $crate::sim::shape::Shaped::Wide($v) => $body,
        }
    };
}

/// Builds a [`Shaped`]: `$make::<N, C, L>(args…)` for the fixed layout that fits `$sys`, else
/// (and always under the Jenkins law) `$wide(args…)`.
#[macro_export]
macro_rules! build_by_shape {
    ($sys:expr, $make:ident ( $($arg:expr),* ), $wide:path) => {{
        use $crate::sim::dynamics::{Layout, Pair, Star};
        let fixed = $sys.friction.tangential_stiffness().is_none();
        if fixed && $sys.dof() == 2 && Pair::fits(&$sys) {
            $crate::sim::shape::Shaped::B2C1($make::<2, 1, Pair>($($arg),*))
        } else if fixed && $sys.dof() == 3 && Star::fits(&$sys) {
            $crate::sim::shape::Shaped::B3C2($make::<3, 2, Star>($($arg),*))
        } else {
            $crate::sim::shape::Shaped::Wide($wide($($arg),*))
        }
    }};
}
