//! Closed-form and high-accuracy references for the measured quantities.
//!
//! These are written independently of the engine: they share no code with it, so a mistake in
//! a law shows up as a disagreement.
//!
//! - [`linear_dashpot`]: the damped linear oscillator, with the contact ending at δ = 0 or at
//!   f_n = 0 (Schwager & Pöschel 2007).
//! - [`hertz`]: Hertz's elastic impact (Johnson 1985).
//! - [`ode`]: a fine RK4 solution of a two-body normal-force ODE, for laws without a closed form
//!   (damped Hertz).
//! - [`luding`]: Luding's piecewise law and its plastic and adhesive collisions.
//! - [`motion`]: a sphere sliding, rolling and spinning on a wall.
//! - [`collision`]: the references of a collision case, chosen from its law.

pub mod collision;
pub mod gamma;
pub mod hertz;
pub mod linear_dashpot;
pub mod luding;
pub mod motion;
pub mod ode;

/// A reference value and where it comes from.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Reference {
    pub quantity: String,
    pub value: f64,
    pub source: String,
}
