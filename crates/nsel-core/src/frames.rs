//! Reference frames: zero-sized markers so a Hill-frame vector cannot be mixed with an inertial one,
//! the Hill (LVLH) frame of a state, and the exact relative state of a deputy in a chief's Hill frame.
//!
//! The Hill frame of a state (r, v) has axes radial `o_r = r/|r|`, cross-track `o_c = h/|h|` and
//! in-track `o_i = o_c x o_r` (Fig 1), and rotates with angular velocity `omega = h / |r|^2`.
//! The same axes are the local radial / in-track / cross-track frame in which burns are given.

use core::marker::PhantomData;
use core::ops::{Add, Mul, Neg, Sub};

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::math::require_finite_result;
use crate::{CartesianState, Error, Result};

/// Marker: the inertial frame, EME2000 (mean equator and equinox of J2000.0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Inertial;

/// Marker: the rotating Hill frame (radial, in-track, cross-track) of a reference state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hill;

/// A 3-vector tagged with the frame its components are expressed in.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound = ""))]
pub struct FrameVector<F> {
    xyz: Vector3<f64>,
    frame: PhantomData<F>,
}

impl<F> FrameVector<F> {
    /// A vector from its three components in frame `F`.
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Self::from_vector(Vector3::new(x, y, z))
    }

    /// A vector from components already expressed in frame `F`.
    pub fn from_vector(xyz: Vector3<f64>) -> Self {
        Self {
            xyz,
            frame: PhantomData,
        }
    }

    /// The components, dropping the frame tag.
    pub fn into_vector(self) -> Vector3<f64> {
        self.xyz
    }

    /// The components as an array.
    pub fn to_array(&self) -> [f64; 3] {
        [self.xyz.x, self.xyz.y, self.xyz.z]
    }

    /// Euclidean norm.
    pub fn norm(&self) -> f64 {
        self.xyz.norm()
    }
}

impl<F> Add for FrameVector<F> {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        Self::from_vector(self.xyz + rhs.xyz)
    }
}

impl<F> Sub for FrameVector<F> {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        Self::from_vector(self.xyz - rhs.xyz)
    }
}

impl<F> Neg for FrameVector<F> {
    type Output = Self;
    fn neg(self) -> Self {
        Self::from_vector(-self.xyz)
    }
}

impl<F> Mul<f64> for FrameVector<F> {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self::from_vector(self.xyz * k)
    }
}

/// The Hill frame of a reference state: its orientation and angular velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillFrame {
    /// Rows are `o_r`, `o_i`, `o_c` in inertial coordinates: maps inertial components to Hill ones.
    inertial_to_hill: Matrix3<f64>,
    /// Angular velocity of the frame, `h / |r|^2`, inertial components, rad/s.
    omega: Vector3<f64>,
}

impl HillFrame {
    /// The Hill frame of `state`.
    ///
    /// # Errors
    /// Non-finite input, or a state at the origin or with r parallel to v (no orbit plane).
    pub fn of(state: &CartesianState) -> Result<Self> {
        state.validate()?;
        let h = state.r.cross(&state.v);
        if h.norm_squared() == 0.0 {
            return Err(Error::DegenerateState {
                reason: "position and velocity are parallel: the Hill frame is undefined",
            });
        }
        let o_r = state.r.normalize();
        let o_c = h.normalize();
        let o_i = o_c.cross(&o_r);
        Ok(Self {
            inertial_to_hill: Matrix3::from_rows(&[
                o_r.transpose(),
                o_i.transpose(),
                o_c.transpose(),
            ]),
            omega: h / state.r.norm_squared(),
        })
    }

    /// Inertial components to Hill components (a rotation only: no omega x rho term).
    pub fn to_hill(&self, v: FrameVector<Inertial>) -> FrameVector<Hill> {
        FrameVector::from_vector(self.inertial_to_hill * v.into_vector())
    }

    /// Hill components to inertial components (a rotation only).
    pub fn to_inertial(&self, v: FrameVector<Hill>) -> FrameVector<Inertial> {
        FrameVector::from_vector(self.inertial_to_hill.transpose() * v.into_vector())
    }

    /// Angular velocity of the frame in inertial components, rad/s.
    pub fn angular_velocity(&self) -> FrameVector<Inertial> {
        FrameVector::from_vector(self.omega)
    }
}

/// Relative state of a deputy in a chief's rotating Hill frame: X = (x, y, z, x', y', z') of Eq (2).
/// Units: m, m/s. The velocity is measured in the rotating frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillState {
    /// Relative position (x radial, y in-track, z cross-track), m.
    pub position: FrameVector<Hill>,
    /// Relative velocity seen in the rotating frame, m/s.
    pub velocity: FrameVector<Hill>,
}

impl HillState {
    /// The state as the 6-vector (x, y, z, x', y', z').
    pub fn to_vector(&self) -> Vector6<f64> {
        let (p, v) = (self.position.into_vector(), self.velocity.into_vector());
        Vector6::new(p.x, p.y, p.z, v.x, v.y, v.z)
    }

    /// A state from the 6-vector (x, y, z, x', y', z').
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        Self {
            position: FrameVector::new(x[0], x[1], x[2]),
            velocity: FrameVector::new(x[3], x[4], x[5]),
        }
    }
}

/// Exact relative state of `deputy` in the Hill frame of `chief`, by inertial differencing:
/// `rho = C (r_d - r_c)` and `rho' = C (v_d - v_c - omega x (r_d - r_c))`.
///
/// # Errors
/// As [`HillFrame::of`] for the chief; non-finite deputy.
pub fn state_inertial_to_hill(
    chief: &CartesianState,
    deputy: &CartesianState,
) -> Result<HillState> {
    deputy.validate()?;
    let frame = HillFrame::of(chief)?;
    let dr = deputy.r - chief.r;
    let dv = deputy.v - chief.v - frame.omega.cross(&dr);
    let state = HillState {
        position: frame.to_hill(FrameVector::from_vector(dr)),
        velocity: frame.to_hill(FrameVector::from_vector(dv)),
    };
    require_finite_result("the Hill state", state.to_vector().iter())?;
    Ok(state)
}

/// Inverse of [`state_inertial_to_hill`]: the deputy's inertial state from its Hill state,
/// `r_d = r_c + C^T rho` and `v_d = v_c + C^T rho' + omega x (C^T rho)`.
///
/// # Errors
/// As [`HillFrame::of`] for the chief; non-finite relative state.
pub fn state_hill_to_inertial(
    chief: &CartesianState,
    relative: &HillState,
) -> Result<CartesianState> {
    let frame = HillFrame::of(chief)?;
    let dr = frame.to_inertial(relative.position).into_vector();
    let dv = frame.to_inertial(relative.velocity).into_vector() + frame.omega.cross(&dr);
    let deputy = CartesianState {
        r: chief.r + dr,
        v: chief.v + dv,
    };
    deputy.validate()?;
    Ok(deputy)
}
